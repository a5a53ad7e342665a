// The time step of a planar CohPowder scene on flat arrays: the work of ForceResetter, a collider,
// InteractionLoop (Ig2_Sphere_Sphere_ScGeom, Ip2_CohPowderMat_CohPowderMat_CohPowderPhys,
// Law2_ScGeom_CohPowderPhys_Planar, DiagonalStressCb) and NewtonIntegrator2D in one engine that keeps
// the disks in flat arrays (what the force loop reads of a disk in one cache line) and the pairs in a
// Verlet list of its own.
//
// The physics is CohPowderLaw.hpp's: the same pairConstants, pairStep and planar leapfrog; the cell is
// driven through PeriStressController2D::drive and the checks of CohPowderGuard are the guard's.
// YADE stays the scene: the engine reads ("pulls") the bodies, the cell, the materials and the contact
// memory of the real interactions at its first step after Python had the scene, and writes them back
// ("publishes") at its last step before Python has it again, creating and erasing interactions as
// YADE's loop would.  Between the two, YADE's containers are not touched (see the class doc).
#pragma once

#include "CohPowderLaw.hpp"
#include "PlanarPairs.hpp"
#include <core/GlobalEngine.hpp>
#include <core/Interaction.hpp>
#include <array>
#include <chrono>

namespace yade {

class CohPowderGuard;
class PeriStressController2D;

class CohPowderEngine2D : public GlobalEngine {
public:
	//! The disks, in body-id order: what the force loop reads of each in one cache line, the rest as flat arrays
	struct Disks {
		struct alignas(64) Hot {
			Real x, y, vx, vy, w, r;  //!< position [L] (YADE's: not wrapped), velocity [L/T], spin [1/T], radius [L]
			Real invMass, invInertia; //!< 1/m [1/M], 1/I about z [1/(M L^2)]
		};
		struct Load {
			Real fx, fy, tz; //!< the step's contact force [F] and torque [F L]
		};
		std::vector<Hot>        hot;
		std::vector<Load>       load;
		std::vector<Real>       mass, inertia; //!< [M], [M L^2]
		std::vector<Real>       x0, y0;        //!< positions at the last list build [L]
		std::vector<Real>       z;             //!< YADE's z, kept [L]
		std::vector<uint8_t>    dofs;          //!< blocked: 1 x, 2 y, 4 rotation about z, 8 all of YADE's six; 16 Cundall-damped
		std::vector<uint16_t>   material;      //!< index into the engine's materials
		std::vector<Body::id_t> id;            //!< YADE body id
		long                    size() const { return long(hot.size()); }
		void                    resize(long n);
	};
	//! One pair of the list: what the force loop reads and writes
	struct Pair {
		int32_t  i = 0, j = 0;   //!< disk indices, i < j
		int32_t  cx = 0, cy = 0; //!< image of j (YADE's cellDist)
		uint8_t  flags = 0;      //!< ACTIVE: the pair interacts (an interaction of YADE's); CONTACT: it overlapped at the last step
		uint16_t param = 0;      //!< index of its constants in params (ACTIVE)
		Real     ft = 0, gapRate = 0, cn = 0; //!< the law's memory T [F], dh/dt [L/T], and c_N [F T/L]
	};
	enum : uint8_t { ACTIVE = 1, CONTACT = 2 };
	//! Disks::dofs: the degrees of freedom a disk has blocked, and whether Cundall's damping acts on it
	enum : uint8_t { BLOCK_X = 1, BLOCK_Y = 2, BLOCK_RZ = 4, BLOCK_ALL = 8, DAMPED = 16 };
	//! A pair's branch from i to j's image [L], its length d [L] and 1/d, for the law's loop
	struct Geometry {
		Real dx, dy, d, inv;
	};
	//! What the last step of a run gives each pair, for publishing
	struct Record {
		Real h = 0, nx = 0, ny = 0, dut = 0, cpx = 0, cpy = 0;
		Real fnElastic = 0, fnAdhesive = 0, fnViscous = 0, ftViscous = 0, rollingViscous = 0;
		bool sliding = false, rolling = false;
	};
	//! A pair with everything the engine keeps of it, to carry it over a list build or from YADE's interactions
	struct Carried {
		Pair                    pair;
		Real                    rolling = 0, ct = 0, cr = 0;
		long                    born    = -1;
		shared_ptr<Interaction> yade;
	};

private:
	Disks                                 disks;
	std::vector<Pair>                     pairs;        //!< the Verlet list, sorted by (i, j)
	std::vector<Real>                     rolling, ct, cr; //!< per pair: Gamma_R [F L], c_T [F T/L], c_R [F L T]
	std::vector<long>                     born;         //!< per pair: the step it became active
	std::vector<shared_ptr<Interaction>>  yade;         //!< per pair: its interaction in YADE's container, if published
	std::vector<shared_ptr<Interaction>>  toErase;      //!< published interactions of pairs no longer in the list
	std::vector<Record>                   records;      //!< per pair, in a step that publishes
	std::vector<Geometry>                 geometry;     //!< per pair, this step's (scratch)
	std::vector<cohpowder::PairConstants> params;       //!< the distinct constants of the pairs (cn, ct, cr per pair)
	std::vector<cohpowder::MaterialValues> materials;   //!< the CohPowderMat of the scene, by index
	std::vector<uint16_t>                 materialPair; //!< params index of each pair of materials (a * nMaterials + b)
	std::vector<std::vector<Disks::Load>> buffers;      //!< per thread but the first: its sums of the disks' loads
	std::vector<long>                     threadStart;  //!< the pairs of thread k: [threadStart[k], threadStart[k + 1])
	std::vector<Real>                     partial;      //!< per thread: its stress sums
	planar::Cell2                         cell0;        //!< the cell at the last list build
	Real  rangeMax = 0;       //!< the largest range of the law over the constants of params [L]
	Real  rCut     = 0;       //!< the largest cut-off of a pair, 2 max r + rangeMax [L]
	Real  maxMove  = 0;       //!< the largest distance of a disk from where the cell's map takes its position at the build [L]
	bool  rollingOn = false;  //!< some constants have a rolling spring (K_R > 0)
	bool  viscousOn = false;  //!< some pair may have c_T or c_R > 0
	bool  ready     = false;  //!< the arrays hold the scene (false: pull at the next step)
	bool  published = true;   //!< YADE's containers hold what the arrays hold
	bool  needRebuild = false; //!< the list must be built anew at the next step (the skin changed)
	long  lastStep  = -1;     //!< the iteration of the last step
	long  runUntil  = -1;     //!< advance(n): the iteration it stops at
	CohPowderGuard*         guard      = nullptr;
	PeriStressController2D* controller = nullptr;
	// this step's cell: shift of image c is (s00 cx + s01 cy, s10 cx + s11 cy), its velocity likewise with g
	planar::Cell2 cellNow;
	Real          g00 = 0, g01 = 0, g10 = 0, g11 = 0;

	//! wall time of each phase of the steps [s] while O.timingEnabled: pull, list builds, forces, guard and cell, leapfrog, publish
	enum Phase { PULL, BUILD, FORCES, CELL, LEAPFROG, PUBLISH, PHASES };
	std::array<double, PHASES> phaseSeconds {};
	struct PhaseTimer {
		double* into;
		std::chrono::steady_clock::time_point start;
		explicit PhaseTimer(double* s) : into(s), start(s ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point()) {}
		~PhaseTimer() { if (into) *into += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
	};
	double* phase(Phase p);

	int  threadCount() const;
	//! YADE's scene into the arrays (the engine list, materials, bodies, cell, interactions); refuses what it cannot take
	void pull();
	void pullEngines();
	void pullBodies(); // with their materials
	std::vector<Carried> pullInteractions();
	//! the list anew from the current positions, carrying over the active pairs of the current list, or (fromYade)
	//! those of YADE's interactions
	void rebuild(std::vector<Carried> fromYade = {}, bool pulled = false);
	//! the index in params of these constants (cn, ct, cr aside), added if new
	uint16_t paramIndex(const cohpowder::PairConstants& c);
	//! the record of pair p from the current positions: the geometry, the static normal force (no viscous parts)
	Record staticRecord(long p) const;
	void setThreadRanges();
	//! whether the list must be rebuilt before this step's forces
	bool listExpired() const;
	void readCell();
	//! the forces of pairs [p0, p1) into load; the stress sums into sxx, syy [F L]
	template <bool Roll, bool Visc, bool Rec> void pairLoop(long p0, long p1, Disks::Load* load, Real& sxx, Real& syy);
	void forces(bool record, Real& sxx, Real& syy);
	//! d <- sqrt(d) (d holding dx^2 + dy^2), inv <- 1/d, for n pairs
	static void distances(Geometry* geo, long n);
	//! make pair p active at gap h if the law has it in range: its constants and a fresh memory; false if not
	bool activate(Pair& p, long k, Real h);
	void guardCheck();
	void integrate();
	//! the leapfrog of disks [k0, k1), with the coefficients integrate() sets; the largest squared displacement from
	//! the build's positions mapped by F (f00..f11)
	struct Leapfrog {
		Real dt, damping, dSpin, L00, L01, L10, L11, dL00, dL01, dL10, dL11, f00, f01, f10, f11;
		bool periodic, homo, convective, damped;
	};
	Real leapfrog(long k0, long k1, const Leapfrog& c);
	//! the arrays into YADE's containers (with the record of this step, or without: recomputed geometry)
	void publish(bool withRecord);
	void publishInteraction(long p, const Record& rec);
	//! take interaction I out of YADE's container
	void unpublish(const shared_ptr<Interaction>& I);
	//! whether this step is the last before Python may read the scene
	bool lastBeforePython() const;

public:
	void action() override;
	//! advance(n): n steps in the calling thread, publishing after the last only
	void advance(long n);
	//! O.save: YADE's containers must hold the state
	void preSave(CohPowderEngine2D&);
	//! how many bytes the arrays take per disk and per pair of the list (excluding the records of a publishing step)
	py::dict memory() const;
	//! the wall time of each phase of the steps since the last call, while O.timingEnabled [s]; resets them
	py::dict timing();
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(CohPowderEngine2D,GlobalEngine,
		"The whole time step of a planar scene of :yref:`CohPowderMat` disks (:yref:`Sphere` bodies blocked in 'zXY', no clumps), "
		"in place of :yref:`ForceResetter`, a collider, the :yref:`InteractionLoop` of the CohPowder functors and "
		":yref:`NewtonIntegrator2D`; :yref:`CohPowderGuard` and :yref:`PeriStressController2D` may run beside it, and nothing else "
		"(any other live engine is refused by name). Each step: the contact forces of the law of [Gilabert2008]_ "
		"(``CohPowderLaw.pairStep``, the constants of ``CohPowderLaw.pairConstants``, the shear increment of ScGeom in the plane) "
		"over a Verlet list of the pairs closer than the law's range plus :yref:`skin<CohPowderEngine2D.skin>`, summed per disk "
		"in the order of the list; the guard's checks; the cell controller driven with the stress of those forces; the leapfrog of "
		":yref:`NewtonIntegrator2D` (Cundall's damping, the cell's homothetic and convective terms). The list is built by a cell "
		"list in the (deforming, periodic) cell, again whenever the disks' displacements from the cell's affine map and the map's "
		"shortening since the build could have brought a pair from outside it into range (``planar::listHolds``).\n\n"
		"The engine keeps the scene in its own arrays between its first step after Python had the scene and its last step before "
		"Python has it again: under :yref:`advance<CohPowderEngine2D.advance>` (n steps, publishing after the last), ``O.run(n)`` "
		"(publishing at the step that reaches ``O.stopAtIter``), or ``O.step()`` (every step). Publishing writes the disks' "
		"positions, velocities and spins into their :yref:`State`, their last forces into the :yref:`ForceContainer`, and each "
		"active pair into a real :yref:`Interaction` with a :yref:`ScGeom` and a :yref:`CohPowderPhys` (created or erased as "
		"needed, the non-real interactions of a former collider erased); the next step reads the scene again, so that whatever "
		"Python changed (velocities, materials, contact memory or constants, the cell) is taken. ``O.save`` publishes first. "
		"With one thread the sums follow the list's order (i, j), whatever the history of list builds: a run cut into pieces gives "
		"the same bits as one that was not. With T threads, thread k takes the pairs whose first disk is in the k-th of T equal "
		"ranges, into a buffer of its own, and the buffers are added in thread order: deterministic for a given T.",
		((Real,damping,0.,,"Cundall's non-viscous damping [-], as :yref:`NewtonIntegrator.damping`."))
		((Matrix3r,prevVelGrad,Matrix3r::Zero(),,"The cell's velocity gradient at the previous step [1/T], as :yref:`NewtonIntegrator.prevVelGrad`."))
		((Real,skin,0.05,Attr::triggerPostLoad,"Verlet skin [L]: the list holds the pairs whose perimeters are closer than the law's range plus this."))
		((int,threads,0,,"OpenMP threads (0: OpenMP's default, which ``yade -j`` sets; more than that is allowed) [-]."))
		((long,rebuilds,0,Attr::readonly | Attr::noSave,"Number of list builds since the engine was made or loaded [-]."))
		((long,pulls,0,Attr::readonly | Attr::noSave,"Number of times the engine read YADE's scene since it was made or loaded [-]."))
		((long,listPairs,0,Attr::readonly | Attr::noSave,"Number of pairs in the list [-]."))
		((long,activePairs,0,Attr::readonly | Attr::noSave,"Number of interacting pairs at the last step [-]."))
		,
		/*ctor*/,
		.def("advance",&CohPowderEngine2D::advance,(py::arg("n")),"Take n steps of the scene in the calling thread (as n calls of O.step), "
			"YADE's containers being written only after the last.")
		.def("memory",&CohPowderEngine2D::memory,"Bytes of the engine's arrays: per disk, per pair of the list, and in all.")
		.def("timing",&CohPowderEngine2D::timing,"Wall time [s] of each phase of the steps (pull, build, forces, cell, leapfrog, publish) since the last call, "
			"measured while O.timingEnabled; resets them.")
	);
	// clang-format on
	void postLoad(CohPowderEngine2D&);
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(CohPowderEngine2D);

} // namespace yade
