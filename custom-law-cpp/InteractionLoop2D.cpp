#include "InteractionLoop2D.hpp"
#include "CohPowder.hpp"
#include "PeriStressController2D.hpp"
#include <lib/base/Math.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Collider.hpp>
#include <pkg/common/ForceResetter.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/Ig2_Sphere_Sphere_ScGeom.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <typeinfo>

namespace yade {

using math::min;

YADE_PLUGIN((InteractionLoop2D));

bool InteractionLoop2D::sphereGeometry(
        Interaction& I, Real detectionFactor, const Disk& d1, const Disk& d2, const Vector3r& shift2, const Cell* cell, Real dt, Real* reach)
{
	// Ig2_Sphere_Sphere_ScGeom::go
	const Real r1 = d1.radius, r2 = d2.radius;
	Vector3r   normal = (d2.pos + shift2) - d1.pos;
	if (!I.isReal()) {
		const Real range              = detectionFactor * (r1 + r2);
		Real       penetrationDepthSq = pow(range, 2) - normal.squaredNorm();
		if (penetrationDepthSq < 0) {
			// a distance 1e-9 of the range beyond it is out of range whatever the rounding of the test above
			if (reach) *reach = normal.norm() - (1 + 1e-9) * range;
			return false;
		}
	}
	if (!I.geom) I.geom = shared_ptr<ScGeom>(new ScGeom());
	ScGeom& g    = static_cast<ScGeom&>(*I.geom);
	Real    norm = normal.norm();
	normal /= norm;
	Real penetrationDepth = r1 + r2 - norm;
	g.contactPoint        = d1.pos + (r1 - 0.5 * penetrationDepth) * normal;
	g.penetrationDepth    = penetrationDepth;
	g.radius1             = r1;
	g.radius2             = r2;
	// ScGeom::precompute, but for the rotation of the last step (its private twist_axis and orthonormal_axis), which
	// only ScGeom::rotate reads: no functor of this loop turns a shear vector
	g.normal                = normal;
	const Vector3r shiftVel = cell ? cell->intrShiftVel(I.cellDist) : Vector3r::Zero();
	// ScGeom::getIncidentVel, avoidGranularRatcheting
	Real     alpha            = (g.radius1 + g.radius2) / (g.radius1 + g.radius2 - g.penetrationDepth);
	Vector3r relativeVelocity = (d2.vel - d1.vel) * alpha + d2.angVel.cross(-g.radius2 * g.normal) - d1.angVel.cross(g.radius1 * g.normal);
	relativeVelocity += alpha * shiftVel;
	// back in ScGeom::precompute: the shear part only
	relativeVelocity = relativeVelocity - g.normal.dot(relativeVelocity) * g.normal;
	g.shearInc       = relativeVelocity * dt;
	return true;
}

bool InteractionLoop2D::planarStep(Functors& f)
{
	if (loopOnSortedInteractions) return false;
	if (scene->interactions->iterColliderLastRun >= 0 && scene->interactions->iterColliderLastRun == scene->iter) return false;
	if (geomDispatcher->functors.size() != 1 || physDispatcher->functors.size() != 1 || lawDispatcher->functors.size() != 1 || callbacks.size() > 1)
		return false;
	auto* geom = geomDispatcher->functors[0].get();
	auto* phys = physDispatcher->functors[0].get();
	auto* law  = lawDispatcher->functors[0].get();
	if (typeid(*geom) != typeid(Ig2_Sphere_Sphere_ScGeom) || typeid(*phys) != typeid(Ip2_CohPowderMat_CohPowderMat_CohPowderPhys)
	    || typeid(*law) != typeid(Law2_ScGeom_CohPowderPhys_Planar))
		return false;
	f.geom = static_cast<Ig2_Sphere_Sphere_ScGeom*>(geom);
	f.phys = static_cast<Ip2_CohPowderMat_CohPowderMat_CohPowderPhys*>(phys);
	f.law  = static_cast<Law2_ScGeom_CohPowderPhys_Planar*>(law);
	if (!f.geom->avoidGranularRatcheting) return false;
#ifdef YADE_OPENMP
	const bool oneThread = (ompThreads > 0 ? min(ompThreads, omp_get_max_threads()) : omp_get_max_threads()) == 1;
#else
	const bool oneThread = true;
#endif
	f.sumInTable = oneThread && forcesAreReset();
	if (!callbacks.empty()) {
		if (typeid(*callbacks[0]) != typeid(DiagonalStressCb)) return false;
		auto* stress  = static_cast<DiagonalStressCb*>(callbacks[0].get());
		stress->scene = scene;
		f.stress      = stress->stepInit() ? stress : nullptr;
	}
	return true;
}

bool InteractionLoop2D::forcesAreReset() const
{
	bool reset = false;
	for (const auto& e : scene->engines) {
		if (e.get() == this) return reset;
		if (dynamic_cast<const ForceResetter*>(e.get())) reset = true;
		else if (!dynamic_cast<const Collider*>(e.get()))
			return false;
	}
	return false;
}

void InteractionLoop2D::addLoad(Body::id_t id1, Body::id_t id2, const Law2_ScGeom_CohPowderPhys_Planar::Load& load, bool sumInTable)
{
	if (!sumInTable) { // as Law2_ScGeom_CohPowderPhys_Planar::go
		load.addTo(scene->forces, id1, id2);
		return;
	}
	disks[id1].force += -load.force;
	disks[id2].force += load.force;
	disks[id1].torque += load.torque1;
	disks[id2].torque += load.torque2;
}

void InteractionLoop2D::addTableSums()
{
	for (long id = 0; id < long(disks.size()); id++) {
		const Disk& d = disks[id];
		if (d.force != Vector3r::Zero()) scene->forces.addForce(id, d.force);
		if (d.torque != 0) scene->forces.addTorque(id, Vector3r(0, 0, d.torque));
	}
}

bool InteractionLoop2D::copyDisks(bool track)
{
	const auto& bodies = *scene->bodies;
	const long  n      = bodies.size();
	bool        same   = track && long(disks.size()) == n;
	disks.resize(n);
	const int sphereIndex = Sphere::getClassIndexStatic();
	Real      maxMoveSq   = 0;
	for (long id = 0; id < n; id++) {
		if (id + prefetchFar < n) __builtin_prefetch(bodies[id + prefetchFar].get());
		if (id + prefetchNear < n)
			if (const Body* next = bodies[id + prefetchNear].get()) {
				__builtin_prefetch(next->state.get());
				__builtin_prefetch(next->shape.get());
			}
		const shared_ptr<Body>& b = bodies[id];
		Disk&                   d = disks[id];
		if (!b) {
			same     = same && !d.exists;
			d.exists = false;
			continue;
		}
		const bool clump  = b->isClump();
		const bool shaped = bool(b->shape);
		const bool sphere = shaped && b->shape->getClassIndex() == sphereIndex;
		const Real radius = sphere ? static_cast<const Sphere&>(*b->shape).radius : 0;
		same              = same && d.exists && d.clump == clump && d.shaped == shaped && d.sphere == sphere && d.radius == radius;
		if (same) maxMoveSq = math::max(maxMoveSq, (b->state->pos - d.pos).squaredNorm());
		d.exists = true;
		d.clump  = clump;
		d.shaped = shaped;
		d.sphere = sphere;
		d.radius = radius;
		d.pos    = b->state->pos;
		d.vel    = b->state->vel;
		d.angVel = b->state->angVel;
		d.force  = Vector3r::Zero();
		d.torque = 0;
	}
	if (same) moved += 2 * sqrt(maxMoveSq);
	return same;
}

void InteractionLoop2D::trackFarPairs(bool sameDisks, Real detectionFactor, long size)
{
	bool same = sameDisks && detectionFactor == lastDetection && scene->isPeriodic == lastPeriodic && size == lastInteractions;
	if (scene->isPeriodic) {
		const Matrix3r& h = scene->cell->hSize;
		if (same) strained += (h - lastHSize).norm();
		lastHSize = h;
	}
	lastDetection    = detectionFactor;
	lastPeriodic     = scene->isPeriodic;
	lastInteractions = size;
	if (same) return;
	farPairs.assign(size, FarPair());
	moved = strained = 0;
}

void InteractionLoop2D::visit(long i, const shared_ptr<Interaction>& I, const Functors& f, const Matrix3r& cellHsize)
{
	// InteractionLoop::action's loop body with a collider that keeps unseen interactions, unsorted, and the functors f;
	// bodies are fetched only where a functor other than f's needs them, or to dispatch
	const Disk& d1_ = disks[I->getId1()];
	const Disk& d2_ = disks[I->getId2()];
	if (!d1_.exists || !d2_.exists) {
		scene->interactions->requestErase(I);
		return;
	}
	if (d1_.clump || d2_.clump) return;
	if (!I->functorCache.geomExists) return;
	if (!d1_.shaped || !d2_.shaped) return;
	bool swap = false;
	if (!I->functorCache.geom) {
		I->functorCache.geom = geomDispatcher->getFunctor2D(Body::byId(I->getId1(), scene)->shape, Body::byId(I->getId2(), scene)->shape, swap);
		if (!I->functorCache.geom) {
			I->functorCache.geomExists = false;
			return;
		}
	}
	if (swap) I->swapOrder();
	const Disk& d1 = swap ? d2_ : d1_;
	const Disk& d2 = swap ? d1_ : d2_;
	auto        body = [this](Body::id_t id) -> Body& { return *Body::byId(id, scene); };

	const bool     wasReal = I->isReal();
	const Vector3r shift2  = scene->isPeriodic ? Vector3r(cellHsize * I->cellDist.cast<Real>()) : Vector3r::Zero();
	bool           geomCreated;
	if (I->functorCache.geom.get() == f.geom && d1.sphere && d2.sphere) {
		Real reach  = 0;
		geomCreated = sphereGeometry(
		        *I, f.geom->interactionDetectionFactor, d1, d2, shift2, scene->isPeriodic ? scene->cell.get() : nullptr, scene->dt, &reach);
		if (!geomCreated && reach > 0) farPairs[i] = FarPair { I.get(), reach, moved, strained, I->cellDist.cast<Real>().norm() };
	} else {
		Body &b1 = body(I->getId1()), &b2 = body(I->getId2());
		geomCreated = I->functorCache.geom->go(b1.shape, b2.shape, *b1.state, *b2.state, shift2, /*force*/ false, I);
	}
	if (!geomCreated) {
		if (wasReal) scene->interactions->requestErase(I);
		return;
	}

	if (!I->functorCache.phys) I->functorCache.phys = physDispatcher->getFunctor2D(body(I->getId1()).material, body(I->getId2()).material, swap);
	if (!I->functorCache.phys)
		throw std::runtime_error(
		        "InteractionLoop2D: undefined or ambiguous IPhys dispatch for types " + body(I->getId1()).material->getClassName() + " and "
		        + body(I->getId2()).material->getClassName() + ".");
	if (!I->phys || I->functorCache.phys.get() != f.phys) // f's Ip2 does nothing once the interaction has its physics
		I->functorCache.phys->go(body(I->getId1()).material, body(I->getId2()).material, I);
	if (!wasReal) I->iterMadeReal = scene->iter;

	if (!I->functorCache.constLaw) {
		I->functorCache.constLaw = lawDispatcher->getFunctor2D(I->geom, I->phys, swap);
		if (!I->functorCache.constLaw)
			throw std::runtime_error(
			        "InteractionLoop2D: no Law2 functor for interaction #" + std::to_string(I->getId1()) + "+" + std::to_string(I->getId2())
			        + " (geometry " + I->geom->getClassName() + ", physics " + I->phys->getClassName() + ")");
	}
	bool kept;
	if (I->functorCache.constLaw.get() == f.law) {
		Law2_ScGeom_CohPowderPhys_Planar::Load load;
		kept = f.law->apply(
		        static_cast<const ScGeom&>(*I->geom), static_cast<CohPowderPhys&>(*I->phys), *I, d1.vel, d2.vel, d1.angVel[2], d2.angVel[2], load);
		if (kept) addLoad(I->getId1(), I->getId2(), load, f.sumInTable);
	} else // a law functor cached before the dispatcher was changed adds its forces itself (in another order than
	       // YADE's loop when the others go to the table)
		kept = I->functorCache.constLaw->go(I->geom, I->phys, I.get());
	if (!kept) scene->interactions->requestErase(I);

	if (!I->isReal() || !f.stress) return;
	// DiagonalStressCb::go on the positions at hand
	const auto& phys   = static_cast<const NormShearPhys&>(*I->phys);
	Vector3r    branch = d1.pos - d2.pos;
	branch -= shift2;
	f.stress->add(DiagonalStressCb::terms(phys.normalForce + phys.shearForce, branch));
}

void InteractionLoop2D::action()
{
	Functors f;
	if (!planarStep(f)) {
		tracked = false; // this step's motion goes unmeasured
		InteractionLoop::action();
		return;
	}
	lawDispatcher->scene  = scene;
	physDispatcher->scene = scene;
	geomDispatcher->scene = scene;
	geomDispatcher->updateScenePtr();
	physDispatcher->updateScenePtr();
	lawDispatcher->updateScenePtr();
	onePassSteps++;
	const long size = scene->interactions->size();
	trackFarPairs(copyDisks(tracked), f.geom->interactionDetectionFactor, size);
	tracked                  = true;
	const Matrix3r cellHsize = scene->isPeriodic ? scene->cell->hSize : Matrix3r::Zero();
	const auto&    container = *scene->interactions;
	long           skips     = 0;
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(guided) reduction(+ : skips) num_threads(ompThreads > 0 ? min(ompThreads, omp_get_max_threads()) : omp_get_max_threads())
#endif
	for (long i = 0; i < size; i++) {
		const shared_ptr<Interaction>& I = container[i];
		if (skipFarPairs && farAway(i, I.get())) {
			skips++;
			continue;
		}
		prefetch(i, size);
		visit(i, I, f, cellHsize);
	}
	farSkips += skips;
	if (f.sumInTable) addTableSums();
}

void InteractionLoop2D::prefetch(long i, long size) const
{
	// the interactions are read in order, but each lives in its own allocations (Interaction, ScGeom, IPhys) and
	// refers to two rows of the table: ask for the Interaction some visits ahead, and for what it refers to once it
	// has had time to arrive. Changes no result.
	// Far pairs that will be skipped are not asked for.
	const auto& container = *scene->interactions;
	auto        visited   = [&](long j) { return j < size && !(skipFarPairs && farAway(j, container[j].get())); };
	if (visited(i + prefetchFar)) __builtin_prefetch(container[i + prefetchFar].get());
	if (visited(i + prefetchNear)) {
		const Interaction& J = *container[i + prefetchNear];
		__builtin_prefetch(J.geom.get());
		__builtin_prefetch(J.phys.get());
		__builtin_prefetch(&disks[J.getId1()]);
		__builtin_prefetch(&disks[J.getId2()]);
	}
}

} // namespace yade
