// YADE's NewtonIntegrator for disks in the plane, without the one thing disks do not need:
// the update of the orientation quaternion (sine, cosine and normalisation for every
// rotating body at every step), which no functor of a disk scene reads.  Positions,
// velocities and angular velocities follow NewtonIntegrator's equations (Cundall's
// non-viscous damping included) in its floating-point order: tests/test_newton_2d.py runs both on the same scene, same bits.
// The loop over the bodies asks for the next bodies' Body, State and Bound objects ahead.
#pragma once

#include <pkg/dem/NewtonIntegrator.hpp>

namespace yade {

class NewtonIntegrator2D : public NewtonIntegrator {
	Matrix3r dVelGrad2D = Matrix3r::Zero(); //!< change of the cell's velocity gradient over the last step
	Vector3r dSpin2D    = Vector3r::Zero(); //!< the spin of that change (zero for a diagonal velGrad)
	long clumpsCheckedFor = -1;    //!< number of bodies when the scene was last found free of clumps and aspherical bodies
	//! whether this step can take the planar path: no gravity, energy tracking, density scaling, mask, clumps or aspherical bodies
	bool planarStep();
	void integrate(const shared_ptr<Body>& b, bool homoDeformOn, bool convective, bool damped);

public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC(NewtonIntegrator2D,NewtonIntegrator,
		"The leapfrog integrator of :yref:`NewtonIntegrator` for scenes of spheres (disks) whose orientation nothing reads: "
		"each step, for every body, with :math:`\\mathbf{f}`, :math:`\\mathbf{m}` its force and torque (blocked degrees of freedom "
		"zeroed), :math:`L` the cell's velocity gradient and :math:`L^-` its value at the previous step,\n\n"
		":math:`\\mathbf{v} \\mathrel{+}= \\Delta t\\,(\\mathbf{f}/m + L^- \\mathbf{v})`, "
		":math:`\\boldsymbol{\\omega} \\mathrel{+}= \\Delta t\\,\\mathbf{m}/I`, "
		":math:`\\mathbf{v} \\mathrel{+}= (L - L^-)\\,\\mathbf{x}`, :math:`\\mathbf{x} \\mathrel{+}= \\Delta t\\,\\mathbf{v}`, "
		":math:`\\boldsymbol{\\omega} \\mathrel{+}= \\mathrm{spin}(L - L^-)`\n\n"
		"(the convective and homothetic terms as NewtonIntegrator with its default ``Cell.homoDeform``), in NewtonIntegrator's "
		"floating-point order, but the orientation :yref:`State.ori` is left as it is. With :yref:`damping<NewtonIntegrator.damping>` "
		":math:`d \\neq 0`, Cundall's non-viscous damping acts as in NewtonIntegrator: each component :math:`a_i` of "
		":math:`\\mathbf{f}/m` and of :math:`\\mathbf{m}/I` (of a body with ``State.isDamped``) is multiplied by "
		":math:`1 - d\\,\\mathrm{sign}(a_i (u_i + \\Delta t\\,a_i/2))`, :math:`\\mathbf{u}` the velocity relative to the cell's "
		"affine field, :math:`\\mathbf{v} - L^- \\mathbf{x}` (the angular velocity for the spin). A step with anything else NewtonIntegrator "
		"handles (gravity, energy tracking, density scaling, a mask, a selected body, clumps, aspherical bodies, "
		"its warning of a missing ForceResetter) is passed to NewtonIntegrator itself.");
	// clang-format on
};
REGISTER_SERIALIZABLE(NewtonIntegrator2D);

} // namespace yade
