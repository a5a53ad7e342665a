// A stress-controlled dynamic periodic cell for planar packings: the part of
// YADE's PeriTriaxController (dynCell=True) that the study uses, without what it
// does not (the contact stiffness it sums at every step for the static cell, which
// dynCell never reads; the shared_ptr copies of Shop::getStress).
// DiagonalStressCb gathers its stress sum during the InteractionLoop (no second pass).
// tests/test_cell_controller.py runs both on the same scene: identical trajectories.
#pragma once

#include <core/Callbacks.hpp>
#include <core/GlobalEngine.hpp>
#include <lib/base/openmp-accu.hpp>

namespace yade {

class Interaction;

//! The sum of PeriStressController2D::diagonalStress, gathered while InteractionLoop visits the interactions.
class DiagonalStressCb : public IntrCallback {
public:
	OpenMPAccumulator<Real> sxx, syy; //!< sums of F_x b_x and F_y b_y over this step's real interactions [F L]
	FuncPtr                 stepInit() override;
	static void             go(IntrCallback*, Interaction*);
	//! Shop::getStress's terms F_x b_x, F_y b_y of a force F on body 2 with branch b = x1 - x2 (periodic shift included)
	static Vector2r terms(const Vector3r& f, const Vector3r& branch) { return Vector2r(f[0] * branch[0], f[1] * branch[1]); }
	void            add(const Vector2r& t)
	{
		sxx += t[0];
		syy += t[1];
	}
	//! The diagonal stress [F/L^2] of the current step of `current`, if the sums belong to it
	bool     stressNow(const Scene& current, Vector2r& stress) const;
	Vector2r pySums() const { return Vector2r(sxx.get(), syy.get()); }
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(DiagonalStressCb,IntrCallback,
		"Callback of :yref:`InteractionLoop` (append it to :yref:`InteractionLoop.callbacks`) that sums, for each real "
		"interaction right after its law, the terms of :yref:`PeriStressController2D`'s stress, :math:`F_x b_x` and :math:`F_y b_y` "
		"(:math:`F` = normalForce + shearForce on body 2, :math:`b = x_1 - x_2` with the periodic shift). The controller then "
		"reads the sums instead of visiting every interaction again. With one thread the terms are added in the controller's "
		"order (bit-for-bit the same stress); with several, each thread's partial sum is added at the end. Idle in a step "
		"without a live PeriStressController2D (a fixed cell).",
		((long,iter,-1,Attr::readonly | Attr::noSave,"The step whose interactions the sums hold (-1: none yet)."))
		, /* init */, /* ctor */,
		/* py */ .add_property("sums",&DiagonalStressCb::pySums,"Sums of :math:`F_x b_x` and :math:`F_y b_y` over the real interactions of step :yref:`iter<DiagonalStressCb.iter>` [F L].")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(DiagonalStressCb);

class PeriStressController2D : public GlobalEngine {
public:
	void action() override;
	//! YADE's 3D stress (sum over interactions of F2 (x) (x1 - x2), divided by the cell volume), x and y components
	Vector2r diagonalStress() const;
	//! One step of the cell's equations of motion under the stress `currentStress` [F/L^2] (YADE's convention): what
	//! action() does with diagonalStress(); CohPowderEngine2D calls it with the stress of its own contacts, and
	//! action() then does nothing in that step.
	void drive(const Vector2r& currentStress);
	long drivenIter   = -1;    //!< the step of the last drive (not saved)
	bool spanMeasured = false; //!< maxBodySpan was measured (not saved: measured again after a load)
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(PeriStressController2D,GlobalEngine,
		"Stress control of the two in-plane lengths of a periodic cell (dynamic cell), the out-of-plane length fixed; "
		"put it after the :yref:`InteractionLoop`. Each step, for :math:`\\alpha` = x, y, with :math:`\\sigma_\\alpha` YADE's stress "
		"(the virial :math:`\\sum F_2 \\otimes (x_1 - x_2)` over the interactions divided by the cell volume "
		":math:`L_1 L_2 L_z`, tension positive, as ``Shop::getStress``), "
		"the strain rate :math:`\\dot\\varepsilon_\\alpha` = ``cell.velGrad[alpha,alpha]`` obeys\n\n"
		":math:`\\dot\\varepsilon_\\alpha \\mathrel{+}= (1 - d\\,\\mathrm{sign}(\\dot\\varepsilon_\\alpha (g_\\alpha-\\sigma_\\alpha)))\\,\\Delta t\\,(g_\\alpha - \\sigma_\\alpha)/M`,\n\n"
		"with :math:`g` = :yref:`goal<PeriStressController2D.goal>`, :math:`M` = :yref:`mass<PeriStressController2D.mass>`, "
		":math:`d` = :yref:`growDamping<PeriStressController2D.growDamping>`, then :math:`|\\dot\\varepsilon_\\alpha|` is limited to "
		":yref:`maxStrainRate<PeriStressController2D.maxStrainRate>` and the cell never shrinks below 2.1 times the largest body span "
		"(the periodic collider's limit; a cell already smaller is an error). These are the equations of :yref:`PeriTriaxController` "
		"with ``dynCell=True``, ``stressMask=0b011`` and a zero strain goal along z, in the same floating-point order. "
		"The stress sum is taken from a :yref:`DiagonalStressCb` of the InteractionLoop when there is one (it saves a second "
		"pass over the interactions), otherwise computed here; a :yref:`CohPowderEngine2D` drives the controller itself in "
		"the middle of its step, with the stress of its own contacts (this engine's action then does nothing).",
		((Vector2r,goal,Vector2r::Zero(),,"Stress goal :math:`g` of the x and y axes, YADE's convention (force per area of the 3D cell, tension positive) [F/L^2]."))
		((Vector2r,maxStrainRate,Vector2r::Zero(),,"Largest absolute strain rate of each axis [1/T]."))
		((Real,mass,NaN,,"Cell mass :math:`M` of the equation of motion [F T^2/L^3 per unit strain rate, as PeriTriaxController.mass]; must be set, > 0."))
		((Real,growDamping,.25,,"Damping :math:`d` of the cell's motion (PeriTriaxController.growDamping) [-]."))
		((Vector2r,stress,Vector2r::Zero(),Attr::readonly,"Diagonal stress :math:`\\sigma_x, \\sigma_y` at the last step [F/L^2], YADE's convention."))
		((Vector3r,maxBodySpan,Vector3r::Zero(),Attr::readonly,"Largest body span (bounding box) along each axis, measured at the first run [L]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(PeriStressController2D);

} // namespace yade
