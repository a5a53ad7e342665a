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
// A non-real interaction found out of range is not visited again until its disks could
// have come within range: the loop sums, step by step, twice the largest displacement of
// a disk and the change of the cell (a bound on how much nearer any two disks came), and
// visits the pair once that sum reaches the distance it lacked (same bits: such a visit
// changes nothing; tests/test_interaction_loop_2d.py).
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
	//! shift2 in the periodic cell (null: not periodic): false if a new interaction is out of range, and then, if reach is
	//! not null, *reach is how much nearer the two disks must come before it can be in range, less a margin for rounding [L]
	//! (<= 0: none to spare).
	static bool sphereGeometry(
	        Interaction& I, Real detectionFactor, const Disk& d1, const Disk& d2, const Vector3r& shift2, const Cell* cell, Real dt, Real* reach = nullptr);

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
	//! A non-real interaction that its last visit found out of range, and what the loop's motion sums were then
	struct FarPair {
		const Interaction* I        = nullptr; //!< the interaction at this place of the container then (null: visit it)
		Real               reach    = 0;       //!< how much nearer its disks had to come to be in range [L]
		Real               moved    = 0;       //!< the sum `moved` then [L]
		Real               strained = 0;       //!< the sum `strained` then [L]
		Real               images   = 0;       //!< |cellDist|: how many cell periods part the disks' images [-]
	};
	std::vector<FarPair> farPairs;         //!< by place in the interaction container
	bool                 tracked  = false; //!< the table, farPairs and the sums are those of the last step (false: start anew)
	Real                 moved    = 0;     //!< sum over the steps of twice the largest displacement of a disk [L]
	Real                 strained = 0;     //!< sum over the steps of the change of the cell's hSize (Frobenius norm) [L]
	// what the last step had, to tell motion from any other change
	Matrix3r lastHSize        = Matrix3r::Zero(); //!< the cell's hSize [L]
	Real     lastDetection    = 0;                //!< Ig2_Sphere_Sphere_ScGeom.interactionDetectionFactor [-]
	bool     lastPeriodic     = false;            //!< Scene.isPeriodic
	long     lastInteractions = -1;               //!< the size of the interaction container [-]
	//! Start the step's far-pair bookkeeping: carry it on if nothing but motion changed since the last step (bodies, radii,
	//! detection factor, periodicity, number of interactions: else every interaction is visited)
	void trackFarPairs(bool sameDisks, Real detectionFactor, long size);
	//! Whether interaction I, at place i of the container, is still a far pair that cannot be in range this step
	bool farAway(long i, const Interaction* I) const
	{
		const FarPair& p = farPairs[i];
		return p.I == I && (moved - p.moved) + p.images * (strained - p.strained) < p.reach;
	}
	//! Whether this step can take the one-pass loop: one functor of each kind, exactly the study's; no callback but
	//! a DiagonalStressCb; no sorted loop; no collider that asks the loop to remove the interactions it did not see.
	bool planarStep(Functors& f);
	//! Copy the bodies into the table; if track, add the largest displacement since the last copy to `moved`, and
	//! return whether the bodies are those of the last copy (the same ids, existence, shapes and radii).
	bool copyDisks(bool track);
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
	//! One interaction, at place i of the container, as InteractionLoop::action does it with those functors
	void visit(long i, const shared_ptr<Interaction>& I, const Functors& f, const Matrix3r& cellHsize);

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
		"once after the pass (the same sums, in the same order, as the container's). With :yref:`skipFarPairs<InteractionLoop2D.skipFarPairs>`, "
		"a non-real interaction that a visit found out of range (distance d > interactionDetectionFactor (r1 + r2)) is not visited "
		"again while :math:`\\sum_\\text{steps} (2 \\max_i |\\Delta x_i| + |c| \\, \\|\\Delta h\\|_F)` since then stays below the distance "
		"it lacked (x_i the disks' positions, h the cell's hSize, c the pair's cellDist): its disks cannot have come within range, "
		"and a visit would have changed nothing. Any change but motion (bodies, radii, the detection factor, the number of "
		"interactions, a step that goes to InteractionLoop, such as a collider's) makes the next step visit every interaction. "
		"Any other step is InteractionLoop's own.",
		((bool,skipFarPairs,true,Attr::noSave,"Skip the visits of the non-real interactions that cannot have come in range since a visit found them out of range (same results; false: visit every interaction every step). Not saved, so that the checkpoints of builds without it still load: true after a load [-]."))
		((long,onePassSteps,0,Attr::readonly,"Number of steps this loop took in one pass (the others went to InteractionLoop) [-]."))
		((long,farSkips,0,Attr::readonly | Attr::noSave,"Number of visits of far interactions skipped (skipFarPairs) since the scene was built or loaded (not saved) [-]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(InteractionLoop2D);

} // namespace yade
