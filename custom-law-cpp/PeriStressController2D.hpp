// A stress-controlled dynamic periodic cell for planar packings: the part of
// YADE's PeriTriaxController (dynCell=True) that the study uses, without what it
// does not (the contact stiffness it sums at every step for the static cell, which
// dynCell never reads; the shared_ptr copies of Shop::getStress).
// tests/test_cell_controller.py runs both on the same scene: identical trajectories.
#pragma once

#include <core/GlobalEngine.hpp>

namespace yade {

class PeriStressController2D : public GlobalEngine {
public:
	void action() override;
	//! YADE's 3D stress (sum over interactions of F2 (x) (x1 - x2), divided by the cell volume), x and y components
	Vector2r diagonalStress() const;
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
		"with ``dynCell=True``, ``stressMask=0b011`` and a zero strain goal along z, in the same floating-point order.",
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
