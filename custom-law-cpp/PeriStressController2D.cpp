#include "PeriStressController2D.hpp"
#include <core/Body.hpp>
#include <core/Bound.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/NormShearPhys.hpp>
#include <algorithm>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((PeriStressController2D)(DiagonalStressCb));

namespace {
	//! F_x b_x and F_y b_y of one real interaction: Shop::getStress's term
	Vector2r virialTerms(const Scene& scene, const Interaction& I)
	{
		const auto* nsi    = static_cast<const NormShearPhys*>(I.phys.get());
		Vector3r    branch = (*scene.bodies)[I.getId1()]->state->pos - (*scene.bodies)[I.getId2()]->state->pos;
		branch -= scene.cell->hSize * I.cellDist.cast<Real>();
		return DiagonalStressCb::terms(nsi->normalForce + nsi->shearForce, branch);
	}
}

IntrCallback::FuncPtr DiagonalStressCb::stepInit()
{
	const bool controlled = std::any_of(scene->engines.begin(), scene->engines.end(), [](const shared_ptr<Engine>& e) {
		return !e->dead && dynamic_cast<const PeriStressController2D*>(e.get());
	});
	if (!scene->isPeriodic || !controlled) return nullptr; // nobody reads the sums this step (a fixed cell)
	sxx.reset();
	syy.reset();
	iter = scene->iter;
	return &DiagonalStressCb::go;
}

void DiagonalStressCb::go(IntrCallback* self_, Interaction* I)
{
	auto* self = static_cast<DiagonalStressCb*>(self_);
	self->add(virialTerms(*self->scene, *I));
}

bool DiagonalStressCb::stressNow(const Scene& current, Vector2r& stress) const
{
	if (iter < 0 || iter != current.iter || scene != &current) return false; // not run yet, or not in this step
	const Real volume = current.cell->hSize.determinant();
	stress            = Vector2r(sxx.get() / volume, syy.get() / volume);
	return true;
}

Vector2r PeriStressController2D::diagonalStress() const
{
	for (const auto& e : scene->engines) // the sums gathered during this step's InteractionLoop, if any
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get()))
			for (const auto& cb : loop->callbacks)
				if (const auto* sums = dynamic_cast<const DiagonalStressCb*>(cb.get())) {
					Vector2r stress;
					if (sums->stressNow(*scene, stress)) return stress;
				}
	// Shop::getStress's sum, term by term in the same order, without its per-interaction shared_ptr copies
	Real sxx = 0, syy = 0;
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) continue;
		const Vector2r v = virialTerms(*scene, *I);
		sxx += v[0];
		syy += v[1];
	}
	const Real volume = scene->cell->hSize.determinant();
	return Vector2r(sxx / volume, syy / volume);
}

void PeriStressController2D::action()
{
	if (drivenIter == scene->iter) return; // a CohPowderEngine2D drove it in this step, with the stress of its own contacts
	drive(diagonalStress());
}

void PeriStressController2D::drive(const Vector2r& currentStress)
{
	drivenIter = scene->iter;
	if (!scene->isPeriodic) throw std::runtime_error("PeriStressController2D: the scene is not periodic");
	if (!(mass > 0)) throw std::runtime_error("PeriStressController2D: mass must be set (> 0)");
	const Vector3r cellSize = scene->cell->getSize();
	if (!spanMeasured) { // once (bodies without bounds, as under CohPowderEngine2D, leave it zero)
		spanMeasured = true;
		for (const auto& b : *scene->bodies) {
			if (!b || !b->bound) continue;
			for (int i = 0; i < 3; i++)
				if ((b->bound->max[i] - b->bound->min[i]) < cellSize[i]) maxBodySpan[i] = math::max(maxBodySpan[i], b->bound->max[i] - b->bound->min[i]);
		}
	}
	for (int i = 0; i < 3; i++)
		if (2.1 * maxBodySpan[i] > cellSize[i])
			throw std::runtime_error("PeriStressController2D: the cell is smaller than 2.1 times the largest body span (it collapsed)");
	stress = currentStress;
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
