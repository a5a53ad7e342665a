// What the study's equilibrium check measures on a planar scene (section II D 1), in one C++ pass
// each instead of a Python loop over the bodies or interactions: yade-scripts/measure.py calls these,
// and tests/test_planar_measure.py compares them with the same definitions written in Python.
// Every body counts (the study's scenes hold only disks); velocities are taken relative to the cell's
// homogeneous deformation, u = v - L x (L = Cell.velGrad), as the paper's kinetic criterion means.
#pragma once

#include <lib/serialization/Serializable.hpp>

namespace yade {

class PlanarMeasure : public Serializable {
public:
	//! (max over bodies of |(F_x, F_y)|, max of |M_z|) of the last step's net loads [F], [F L]
	static py::tuple netLoadMaxima();
	//! (1/N) sum (m |u|^2 / 2 + I_z omega_z^2 / 2), u = v - L x, in-plane components [F L]
	static Real kineticEnergyPerGrain();
	//! Subtract the mass-weighted mean of u = v - L x (its in-plane part) from every velocity; returns that mean
	static Vector3r removeDrift();
	//! Set to zero the spin of every body without a real interaction; returns how many were spinning
	static long stopFreeSpins();
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(PlanarMeasure,Serializable,
		"The equilibrium check's measures of a planar scene (section II D 1 of [Gilabert2008]_), as static functions on "
		"the current scene, each one pass over its bodies or interactions. Every body counts; :math:`u = v - L x` is a "
		"body's velocity relative to the cell's homogeneous deformation (:math:`L` = :yref:`Cell.velGrad`, zero without a "
		"periodic cell):\n\n"
		"* ``netLoadMaxima()``: :math:`(\\max_i |(F_x, F_y)_i|, \\max_i |M_{z,i}|)` of the net loads of the last step;\n"
		"* ``kineticEnergyPerGrain()``: :math:`\\frac1N\\sum_i (m_i (u_x^2 + u_y^2)/2 + I_{z,i}\\omega_{z,i}^2/2)`;\n"
		"* ``removeDrift()``: subtracts :math:`\\bar u = \\sum_i m_i u_i / \\sum_i m_i` (in-plane part) from every velocity, "
		"a Galilean boost (nothing damps a uniform drift of a periodic packing), and returns it;\n"
		"* ``stopFreeSpins()``: sets to zero the spin of every body without a real interaction (nothing damps a rattler's "
		"spin in free flight, and it enters no force until the body touches a neighbour), and returns how many were spinning.",
		/*attrs*/,
		/*ctor*/,
		.def("netLoadMaxima",&PlanarMeasure::netLoadMaxima,"(max |(F_x, F_y)|, max |M_z|) over the bodies, last step.").staticmethod("netLoadMaxima")
		.def("kineticEnergyPerGrain",&PlanarMeasure::kineticEnergyPerGrain,"Kinetic energy per body, velocities relative to the cell's deformation.").staticmethod("kineticEnergyPerGrain")
		.def("removeDrift",&PlanarMeasure::removeDrift,"Subtract the mass-weighted mean relative velocity (in-plane) from every velocity; returns it.").staticmethod("removeDrift")
		.def("stopFreeSpins",&PlanarMeasure::stopFreeSpins,"Zero the spin of bodies without real interactions; returns how many were spinning.").staticmethod("stopFreeSpins")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(PlanarMeasure);

} // namespace yade
