#include "PlanarMeasure.hpp"
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>

namespace yade {

YADE_PLUGIN((PlanarMeasure));

namespace {
	Scene& scene() { return *Omega::instance().getScene(); }
	//! L of u = v - L x: the cell's velocity gradient, or zero
	Matrix3r velGrad(const Scene& s) { return s.isPeriodic ? s.cell->velGrad : Matrix3r::Zero(); }
}

py::tuple PlanarMeasure::netLoadMaxima()
{
	Scene& s     = scene();
	Real   force = 0, moment = 0;
	for (const auto& b : *s.bodies) {
		if (!b) continue;
		const Vector3r& f = s.forces.getForce(b->getId());
		force             = math::max(force, sqrt(f[0] * f[0] + f[1] * f[1]));
		moment            = math::max(moment, math::abs(s.forces.getTorque(b->getId())[2]));
	}
	return py::make_tuple(force, moment);
}

Real PlanarMeasure::kineticEnergyPerGrain()
{
	const Scene&   s    = scene();
	const Matrix3r grad = velGrad(s);
	Real           e    = 0;
	long           n    = 0;
	for (const auto& b : *s.bodies) {
		if (!b) continue;
		const State&   st = *b->state;
		const Vector3r u  = st.vel - grad * st.pos;
		e += 0.5 * st.mass * (u[0] * u[0] + u[1] * u[1]) + 0.5 * st.inertia[2] * (st.angVel[2] * st.angVel[2]);
		++n;
	}
	return n ? e / n : 0;
}

Vector3r PlanarMeasure::removeDrift()
{
	Scene&         s    = scene();
	const Matrix3r grad = velGrad(s);
	Vector3r       momentum = Vector3r::Zero();
	Real           mass     = 0;
	for (const auto& b : *s.bodies) {
		if (!b) continue;
		const State& st = *b->state;
		momentum += (st.vel - grad * st.pos) * st.mass;
		mass += st.mass;
	}
	if (!(mass > 0)) return Vector3r::Zero();
	Vector3r drift = momentum / mass;
	drift[2]       = 0;
	for (const auto& b : *s.bodies)
		if (b) b->state->vel = b->state->vel - drift;
	return drift;
}

long PlanarMeasure::stopFreeSpins()
{
	Scene&            s = scene();
	std::vector<bool> engaged(s.bodies->size(), false);
	for (const auto& i : *s.interactions)
		if (i->isReal()) engaged[i->getId1()] = engaged[i->getId2()] = true;
	long stopped = 0;
	for (const auto& b : *s.bodies) {
		if (!b || engaged[b->getId()] || b->state->angVel[2] == 0) continue;
		b->state->angVel = Vector3r::Zero();
		++stopped;
	}
	return stopped;
}

} // namespace yade
