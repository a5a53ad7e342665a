// YADE's InteractionLoop for the study's functors, without YADE's dispatch in the
// middle of the loop: for an interaction of two disks, the geometry of
// Ig2_Sphere_Sphere_ScGeom (with ScGeom::precompute), the constants of
// Ip2_CohPowderMat_CohPowderMat_CohPowderPhys, the law of
// Law2_ScGeom_CohPowderPhys_Planar and the stress terms of DiagonalStressCb are
// computed in one pass, on a table of the disks copied once per step, in YADE's
// floating-point order: tests/test_interaction_loop_2d.py runs both loops on the same
// scenes, same bits.
// Each disk's contact forces are summed in the table and added to the ForceContainer once
// per disk after the pass (one thread, a container just reset: YADE's sums to the bit);
// the next interactions' objects are prefetched as the pass goes.
// Left out: ScGeom's rotation of the last step, which only ScGeom::rotate reads (the
// planar law keeps its tangential force as a scalar along t and never rotates it).
#pragma once

#include "CohPowder.hpp"
#include <core/InteractionLoop.hpp>

namespace yade {

class Ig2_Sphere_Sphere_ScGeom;
class DiagonalStressCb;
class Cell;

class InteractionLoop2D : public InteractionLoop {
public:
	//! What the loop reads of a body, copied from it once per step into a contiguous table (the pass over the
	//! interactions then touches neither Body, State nor Shape objects, only this table)
	struct Disk {
		Vector3r pos, vel, angVel;       //!< the state's (at t, t - dt/2, t - dt/2)
		Real     radius  = 0;            //!< the Sphere's radius, if sphere
		bool     exists  = false;        //!< the body exists
		bool     clump   = false;        //!< the body is a clump (InteractionLoop skips its interactions)
		bool     shaped  = false;        //!< the body has a shape
		bool     sphere  = false;        //!< its shape is a Sphere
		Vector3r force   = Vector3r::Zero(); //!< this step's sum of the contact forces on it, when the loop sums them here
		Real     torque  = 0;            //!< the same for the torques about z
	};
	//! Ig2_Sphere_Sphere_ScGeom::go with ScGeom::precompute (avoidGranularRatcheting) for disks d1, d2, disk 2 shifted by
	//! shift2 in the periodic cell (null: not periodic): false if a new interaction is out of range.
	static bool sphereGeometry(Interaction& I, Real detectionFactor, const Disk& d1, const Disk& d2, const Vector3r& shift2, const Cell* cell, Real dt);

private:
	//! The functors of the one-pass loop, set by planarStep() when the dispatchers hold exactly them.
	struct Functors {
		Ig2_Sphere_Sphere_ScGeom*                    geom   = nullptr;
		Ip2_CohPowderMat_CohPowderMat_CohPowderPhys* phys   = nullptr;
		Law2_ScGeom_CohPowderPhys_Planar*            law    = nullptr;
		DiagonalStressCb*                            stress = nullptr; //!< null when the callback is idle this step
		//! sum each body's contact forces in the table and add the sums to the ForceContainer after the loop: one
		//! thread, and nothing but a ForceResetter and a collider before this loop (the container holds zeros, so
		//! the sums are the container's to the bit)
		bool sumInTable = false;
	};
	std::vector<Disk> disks; //!< this step's table, indexed by body id
	//! Whether this step can take the one-pass loop: one functor of each kind, exactly the study's; no callback but
	//! a DiagonalStressCb; no sorted loop; no collider that asks the loop to remove the interactions it did not see.
	bool planarStep(Functors& f);
	void copyDisks();
	//! Whether the engines before this one leave the ForceContainer as ForceResetter does (zero)
	bool forcesAreReset() const;
	//! The load of the contact of id1 and id2, in the table or the ForceContainer
	void addLoad(Body::id_t id1, Body::id_t id2, const Law2_ScGeom_CohPowderPhys_Planar::Load& load, bool sumInTable);
	//! The table's sums to the ForceContainer
	void addTableSums();
	//! How far ahead the passes over interactions and bodies ask for an object, and for what it points to (16 and 8
	//! were measured no faster, 2026-12-14)
	static constexpr long prefetchFar = 8, prefetchNear = 4;
	//! Ask the memory for what visiting interaction i + a few will read
	void prefetch(long i, long size) const;
	//! One interaction, as InteractionLoop::action does it with those functors
	void visit(const shared_ptr<Interaction>& I, const Functors& f, const Matrix3r& cellHsize);

public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(InteractionLoop2D,InteractionLoop,
		":yref:`InteractionLoop` for the CohPowder scenes, constructed the same way (three lists of functors, "
		":yref:`callbacks<InteractionLoop.callbacks>`). When its dispatchers hold exactly one :yref:`Ig2_Sphere_Sphere_ScGeom` "
		"(with ``avoidGranularRatcheting``), one :yref:`Ip2_CohPowderMat_CohPowderMat_CohPowderPhys` and one "
		":yref:`Law2_ScGeom_CohPowderPhys_Planar`, and its only callback (if any) is a :yref:`DiagonalStressCb`, each interaction "
		"of two spheres is handled in one pass: the geometry, the constants (once), the law and the stress terms, in YADE's "
		"floating-point order, with the same results to the bit (one thread). Left out: ScGeom's "
		"record of how the contact frame turned over the step (private; only ScGeom::rotate reads it, and the planar law, "
		"which keeps its tangential force as a scalar along t, never calls it). Bodies are read from a table of their positions, "
		"velocities, spins and radii copied once per step; on one thread, after nothing but a :yref:`ForceResetter` and a "
		":yref:`Collider`, each body's contact forces and torques are summed in that table and added to the :yref:`ForceContainer` "
		"once after the pass (the same sums, in the same order, as the container's). Any other step is InteractionLoop's own.",
		((long,onePassSteps,0,Attr::readonly,"Number of steps this loop took in one pass (the others went to InteractionLoop) [-]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(InteractionLoop2D);

} // namespace yade
