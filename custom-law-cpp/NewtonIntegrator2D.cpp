#include "NewtonIntegrator2D.hpp"
#include <core/Body.hpp>
#include <core/BodyContainer.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>

namespace yade {

YADE_PLUGIN((NewtonIntegrator2D));

bool NewtonIntegrator2D::planarStep()
{
	if (gravity != Vector3r::Zero() || scene->trackEnergy || densityScaling || mask > 0 || scene->selectedBody >= 0) return false;
	if (warnNoForceReset && scene->forces.lastReset < scene->iter) return false; // NewtonIntegrator warns of the missing ForceResetter
	const long n = scene->bodies->size();
	if (n == clumpsCheckedFor) return true; // clumps and aspherical shapes come with new bodies
	for (const auto& b : *scene->bodies)
		if (b
		    && (b->isClump() || b->isClumpMember()
		        || (exactAsphericalRot && b->isAspherical() && (b->state->blockedDOFs & State::DOF_RXRYRZ) == State::DOF_NONE)))
			return false; // NewtonIntegrator's aspherical integrator would turn this body
	clumpsCheckedFor = n;
	return true;
}

// NewtonIntegrator::cundallDamp2nd (inline in its own translation unit): each component of the acceleration a of a
// body of velocity v shrinks by the factor 1 - d sign(a (v + dt a / 2))
static inline void cundallDamp(const Real& d, const Real& dt, const Vector3r& vel, Vector3r& accel)
{
	for (int i = 0; i < 3; i++)
		accel[i] *= 1 - d * math::sign(accel[i] * (vel[i] + 0.5 * dt * accel[i]));
}

void NewtonIntegrator2D::integrate(const shared_ptr<Body>& b, bool homoDeformOn, bool convective, bool damped)
{
	State*         state = b->state.get();
	const Real&    dt    = scene->dt;
	const Vector3r f     = scene->forces.getForce(b->getId());
	const Vector3r m     = scene->forces.getTorque(b->getId());
	const int      dofs  = state->blockedDOFs;
	if (dofs != State::DOF_ALL) {
		// NewtonIntegrator::computeAccel and computeAngAccel (zero gravity), then the convective term
		Vector3r linAccel, angAccel;
		if (dofs == 0) {
			linAccel = f / state->mass + gravity;
			angAccel = m.cwiseQuotient(state->inertia);
		} else {
			linAccel = angAccel = Vector3r::Zero();
			for (int i = 0; i < 3; i++) {
				if (!(dofs & State::axisDOF(i, false))) linAccel[i] += f[i] / state->mass + gravity[i];
				if (!(dofs & State::axisDOF(i, true))) angAccel[i] += m[i] / state->inertia[i];
			}
		}
		if (damped && state->isDamped) { // on the velocity relative to the cell's affine field, as NewtonIntegrator
			const Vector3r fluctVel = scene->isPeriodic ? scene->cell->bodyFluctuationVel(state->pos, state->vel, prevVelGrad) : state->vel;
			cundallDamp(damping, dt, fluctVel, linAccel);
			cundallDamp(damping, dt, state->angVel, angAccel);
		}
		if (convective) linAccel += prevVelGrad * state->vel;
		state->vel += dt * linAccel;
		state->angVel += dt * angAccel;
	} else if (convective)
		state->vel += dt * prevVelGrad * state->vel;
	// NewtonIntegrator::leapfrogTranslate, and the spin part of leapfrogSphericalRotate
	if (homoDeformOn) {
		const Vector3r dVel = dVelGrad2D * state->pos;
		state->vel += dVel;
	}
	state->pos += state->vel * dt;
	if (homoDeformOn) state->angVel += dSpin2D;
	saveMaximaDisplacement(b);
}

void NewtonIntegrator2D::action()
{
	if (!planarStep()) {
		NewtonIntegrator::action();
		return;
	}
	scene->forces.sync();
	const Real& dt = scene->dt;
	if (scene->cell->velGradChanged || scene->cell->nextVelGrad != Matrix3r::Zero()) { // as NewtonIntegrator: a requested velGrad
		scene->cell->velGrad        = scene->cell->nextVelGrad;
		scene->cell->velGradChanged = 0;
		scene->cell->nextVelGrad    = Matrix3r::Zero();
	}
	const int homoDeform = scene->cell->homoDeform;
	dVelGrad2D           = scene->cell->velGrad - prevVelGrad;
	const Matrix3r R     = .5 * (dVelGrad2D - dVelGrad2D.transpose());
	dSpin2D              = Vector3r(-R(1, 2), R(0, 2), -R(0, 1));
	const bool periodic  = scene->isPeriodic;
	if (periodic && ((prevCellSize != scene->cell->getSize())) && !math::isnan(prevCellSize[0]))
		maxVelocitySq = (prevCellSize - scene->cell->getSize()).squaredNorm() / pow(dt, 2);
	else
		maxVelocitySq = 0;
#ifdef YADE_OPENMP
	for (Real& thrMaxVSq : threadMaxVelocitySq)
		thrMaxVSq = 0;
#endif
	const bool homoDeformOn = periodic && homoDeform, convective = periodic && homoDeform > 1, damped = damping != 0;
	// YADE_PARALLEL_FOREACH_BODY_BEGIN, with the Body, State and Bound objects of the next bodies asked for ahead
	// (each lives in its own allocation)
	BodyContainer& bodies = *scene->bodies;
	bodies.updateRealBodies();
	const bool redirect = bodies.useRedirection;
	const long size     = redirect ? bodies.realBodies.size() : bodies.size();
	auto       body     = [&](long k) -> const shared_ptr<Body>& { return bodies[redirect ? bodies.realBodies[k] : k]; };
	constexpr long far = 8, near = 4;
#ifdef YADE_OPENMP
#pragma omp parallel for
#endif
	for (long k = 0; k < size; k++) {
		if (k + far < size) __builtin_prefetch(body(k + far).get());
		if (k + near < size)
			if (const Body* next = body(k + near).get()) {
				__builtin_prefetch(next->state.get());
				__builtin_prefetch(next->bound.get());
			}
		if (const shared_ptr<Body>& b = body(k)) integrate(b, homoDeformOn, convective, damped);
	}
#ifdef YADE_OPENMP
	for (const Real& thrMaxVSq : threadMaxVelocitySq)
		maxVelocitySq = math::max(maxVelocitySq, thrMaxVSq);
#endif
	if (periodic) {
		prevCellSize = scene->cell->getSize();
		prevVelGrad = scene->cell->prevVelGrad = scene->cell->velGrad;
	}
}

} // namespace yade
