#include "PeriStressController2D.hpp"
#include <core/Body.hpp>
#include <core/Bound.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/NormShearPhys.hpp>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((PeriStressController2D));

Vector2r PeriStressController2D::diagonalStress() const
{
	// Shop::getStress's sum, term by term in the same order, without its per-interaction shared_ptr copies
	Real       sxx = 0, syy = 0;
	const auto& h  = scene->cell->hSize;
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) continue;
		const auto* nsi    = static_cast<const NormShearPhys*>(I->phys.get());
		Vector3r    branch = (*scene->bodies)[I->getId1()]->state->pos - (*scene->bodies)[I->getId2()]->state->pos;
		branch -= h * I->cellDist.cast<Real>();
		const Vector3r f = nsi->normalForce + nsi->shearForce;
		sxx += f[0] * branch[0];
		syy += f[1] * branch[1];
	}
	const Real volume = h.determinant();
	return Vector2r(sxx / volume, syy / volume);
}

void PeriStressController2D::action()
{
	if (!scene->isPeriodic) throw std::runtime_error("PeriStressController2D: the scene is not periodic");
	if (!(mass > 0)) throw std::runtime_error("PeriStressController2D: mass must be set (> 0)");
	const Vector3r cellSize = scene->cell->getSize();
	if (maxBodySpan[0] <= 0) {
		for (const auto& b : *scene->bodies) {
			if (!b || !b->bound) continue;
			for (int i = 0; i < 3; i++)
				if ((b->bound->max[i] - b->bound->min[i]) < cellSize[i]) maxBodySpan[i] = math::max(maxBodySpan[i], b->bound->max[i] - b->bound->min[i]);
		}
	}
	for (int i = 0; i < 3; i++)
		if (2.1 * maxBodySpan[i] > cellSize[i])
			throw std::runtime_error("PeriStressController2D: the cell is smaller than 2.1 times the largest body span (it collapsed)");
	stress = diagonalStress();
	for (int axis = 0; axis < 2; axis++) {
		Real&      rate       = scene->cell->velGrad(axis, axis);
		const Real dampFactor = 1 - growDamping * math::sign(rate * (goal[axis] - stress[axis]));
		rate += dampFactor * scene->dt * (goal[axis] - stress[axis]) / mass;
		if (math::abs(rate) > maxStrainRate[axis]) rate = math::sign(rate) * maxStrainRate[axis];
		rate = math::max(rate, -(cellSize[axis] - 2.1 * maxBodySpan[axis]) / scene->dt);
	}
	scene->cell->velGrad(2, 2) = 0;
}

} // namespace yade
