// Cohesive rolling-resistance contact law of Gilabert, Roux & Castellanos,
// Phys. Rev. E 78, 031305 (2008), section II B, for disks constrained to the xy
// plane.  One family, as YADE's own laws are organised:
//   CohPowderMat                                  material parameters (Table I)
//   CohPowderPhys                                 per-contact constants and state
//   Ip2_CohPowderMat_CohPowderMat_CohPowderPhys   constants, once per interaction
//   Law2_ScGeom_CohPowderPhys_Planar              the law, every step
//   CohPowderGuard                                refuses bad scenes, stops divergent runs
// The equations themselves are plain functions in CohPowderLaw.hpp.
//
// Units: any consistent set; the study uses reduced units a = m = F0 = 1 (a the
// largest diameter, m the mass of a disk of diameter a, F0 the adhesion), so the
// defaults below are Table I of the paper in those units.  [F] force, [L] length,
// [T] time.  In 2D a "force" is what YADE computes for a disk of unit thickness.
#pragma once

#include <core/Dispatching.hpp>
#include <core/ForceContainer.hpp>
#include <core/GlobalEngine.hpp>
#include <core/Material.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <lib/high-precision/Constants.hpp>
#include "CohPowderLaw.hpp"

namespace yade {

class CohPowderMat : public Material {
public:
	virtual ~CohPowderMat() = default;
	void postLoad(CohPowderMat&);
	//! the law's values, as the plain functions of CohPowderLaw.hpp take them
	cohpowder::MaterialValues values() const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(CohPowderMat,Material,
		"Material of the cohesive powder of [Gilabert2008]_ (section II B), for disks in the xy plane. "
		"Defaults are Table I of the paper in reduced units (a = largest diameter, m = mass of a disk of diameter a, F0 = adhesion): "
		":math:`\\kappa = a K_N/F_0 = 10^5`, :math:`K_T/K_N = 1`, :math:`\\mu = 0.5`, :math:`e_N = 0.015`, :math:`D_0/a = 10^{-3}`, "
		":math:`K_R/(K_N a^2) = 10^{-4}`, :math:`\\mu_R = 0` (no rolling resistance; the paper's RR value is 0.005 a). "
		":yref:`Material.density` is a mass per unit area (disks of unit thickness); its default 4/pi gives m = 1 for a disk of diameter 1. "
		"Values are checked when set: a negative stiffness, a restitution outside (0, 1], etc. raise an error at once.",
		((Real,kn,1e5,Attr::triggerPostLoad,"Normal stiffness :math:`K_N` [F/L]."))
		((Real,kt,1e5,Attr::triggerPostLoad,"Tangential stiffness :math:`K_T` [F/L]."))
		((Real,mu,0.5,Attr::triggerPostLoad,"Coulomb friction coefficient :math:`\\mu` [-], applied to the elastic part of the normal force only."))
		((Real,f0,1.,Attr::triggerPostLoad,"Adhesion :math:`F_0` [F]: the attraction of touching disks, the largest tensile force a contact carries. 0 for a cohesionless material."))
		((Real,d0,1e-3,Attr::triggerPostLoad,"Range :math:`D_0` [L] of the adhesion, which decreases linearly from :math:`F_0` at contact to 0 at gap :math:`D_0`."))
		((Real,eN,0.015,Attr::triggerPostLoad,"Normal restitution coefficient :math:`e_N` [-] of a binary collision without adhesion, in (0, 1]; 1 means no viscous damping."))
		((Real,kr,10.,Attr::triggerPostLoad,"Rolling stiffness :math:`K_R` [F L / rad] when :yref:`muR<CohPowderMat.muR>` > 0; with muR = 0 no rolling spring, "
			"and kr only scales the optional rolling viscosity (:yref:`zetaR<CohPowderMat.zetaR>` > 0)."))
		((Real,muR,0.,Attr::triggerPostLoad,"Rolling friction length :math:`\\mu_R` [L]: :math:`|\\Gamma_R| \\le \\mu_R F_N^e`. 0 switches rolling resistance off (no rolling spring is computed)."))
		((Real,zetaT,0.,Attr::triggerPostLoad,"Damping ratio :math:`\\zeta_T` [-] of the tangential contact oscillator: a tangential viscosity "
			":math:`-c_T\\,\\dot u_t`, :math:`c_T = 2\\zeta_T\\sqrt{K_T m_{red}/3}`, NOT in the paper's law (0, the default, = none; above 1 overdamped). "
			"It vanishes at rest, so equilibrium states obey the paper's static law; "
			"the compression program uses it to damp the tangential vibrations that the normal viscosity alone leaves undamped."))
		((Real,zetaR,0.,Attr::triggerPostLoad,"Damping ratio :math:`\\zeta_R` [-] of the rolling contact oscillator: a rolling viscosity "
			":math:`-c_R(\\omega_2-\\omega_1)`, :math:`c_R = 2\\zeta_R\\sqrt{k I_1 I_2/(I_1+I_2)}`, NOT in the paper's law (0, the default, = none), "
			"for the same reason as :yref:`zetaT<CohPowderMat.zetaT>`; :math:`k = K_R`, or without rolling resistance (:math:`\\mu_R = 0`) "
			":yref:`kr<CohPowderMat.kr>` (which is then no spring, only this scale: 0 = no rolling viscosity).  Without it nothing damps rolling in a network without RR."))
		,
		density = 4 / Mathr::PI;
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(CohPowderMat, Material);
};
REGISTER_SERIALIZABLE(CohPowderMat);

class CohPowderPhys : public FrictPhys {
public:
	virtual ~CohPowderPhys() = default;
	//! the constants, as the plain functions of CohPowderLaw.hpp take them, and back
	cohpowder::PairConstants constants() const;
	void                     setConstants(const cohpowder::PairConstants& c);
	//! the memory and the readable parts of one step of the law at gap h (not normalForce and shearForce, which need n)
	void setState(Real h, const cohpowder::PairMemory& mem, const cohpowder::PairLoad& out);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(CohPowderPhys,FrictPhys,
		"Interaction of :yref:`Law2_ScGeom_CohPowderPhys_Planar`. The constants come from :yref:`Ip2_CohPowderMat_CohPowderMat_CohPowderPhys`: "
		":yref:`NormPhys.kn` = :math:`K_N`, :yref:`NormShearPhys.ks` = :math:`K_T`, :yref:`FrictPhys.tangensOfFrictionAngle` = :math:`\\mu`. "
		"The total force on body 2 is stored, as YADE's stress routines (``getStress``, :yref:`PeriTriaxController`) expect, in "
		":yref:`NormPhys.normalForce` (= fn n) and :yref:`NormShearPhys.shearForce` (= ft t), with n from body 1 to body 2 and t = e_z x n. "
		"The other attributes are signed scalars: normal forces positive when repulsive (compression positive, as in the paper), "
		"ft along t, rollingMoment about z on body 2.",
		((Real,f0,0.,,"Adhesion :math:`F_0` [F]."))
		((Real,d0,0.,,"Adhesion range :math:`D_0` [L]."))
		((Real,cn,0.,,"Normal viscous coefficient :math:`c_N` [F T/L], from :math:`e_N` and the pair's reduced mass (see ``CohPowderLaw.dampingCoefficient``)."))
		((Real,ct,0.,,"Tangential viscous coefficient :math:`c_T` [F T/L], from :math:`\\zeta_T`, :math:`K_T` and the tangential mass :math:`m_{red}/3` of two disks; 0 = none (the paper's law)."))
		((Real,cr,0.,,"Rolling viscous coefficient :math:`c_R` [F L T], from :math:`\\zeta_R`, :math:`K_R` and the reduced inertia :math:`I_1 I_2/(I_1+I_2)`; 0 = none (the paper's law)."))
		((Real,kr,0.,,"Rolling stiffness :math:`K_R` [F L/rad]; 0 when rolling resistance is off."))
		((Real,muR,0.,,"Rolling friction length :math:`\\mu_R` [L]; 0 when rolling resistance is off."))
		((Real,gap,0.,Attr::readonly,"Gap :math:`h` [L] between the disk perimeters; negative when they overlap."))
		((Real,fnElastic,0.,Attr::readonly,"Elastic normal force :math:`F_N^e = -K_N h` for h < 0, else 0 [F]."))
		((Real,fnAdhesive,0.,Attr::readonly,"Adhesive normal force :math:`F_N^a` [F], in [-F0, 0]."))
		((Real,fnViscous,0.,Attr::readonly,"Viscous normal force :math:`-c_N\\,dh/dt` [F], only while h < 0."))
		((Real,fn,0.,Attr::readonly,"Total normal force :math:`N = F_N^e + F_N^a + F_N^v` [F], positive in compression."))
		((Real,ft,0.,,"Tangential force :math:`T` [F] on body 2 along t = e_z x n (the spring-slider part; the viscous part is ftViscous). Writable, like rollingMoment and gapRate, the memory of the contact: a state rebuilt from its state file (yade-scripts/restore.py) sets them."))
		((Real,ftViscous,0.,Attr::readonly,"Tangential viscous force :math:`-c_T\\,\\dot u_t` [F] on body 2 along t; 0 when ct = 0."))
		((Real,rollingViscous,0.,Attr::readonly,"Rolling viscous moment :math:`-c_R(\\omega_2-\\omega_1)` [F L] on body 2 about z; 0 when cr = 0."))
		((Real,rollingMoment,0.,,"Rolling moment :math:`\\Gamma_R` [F L] on body 2 about z (the opposite on body 1)."))
		((bool,isContact,false,Attr::readonly,"The disks overlap (h < 0); otherwise a distant attraction (0 <= h < D0)."))
		((Real,gapRate,0.,,"Relative normal velocity :math:`\\dot h` at the last half step [L/T] (kept to extrapolate the gap rate to the time of the forces, see ``CohPowderLaw.gapRateAtStep``)."))
		((bool,isSliding,false,Attr::readonly,"The Coulomb bound :math:`|T| \\le \\mu F_N^e` was reached in the last step."))
		((bool,isRolling,false,Attr::readonly,"The rolling bound :math:`|\\Gamma_R| \\le \\mu_R F_N^e` was reached in the last step."))
		,
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(CohPowderPhys, FrictPhys);
};
REGISTER_SERIALIZABLE(CohPowderPhys);

class Ip2_CohPowderMat_CohPowderMat_CohPowderPhys : public IPhysFunctor {
public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I) override;
	FUNCTOR2D(CohPowderMat, CohPowderMat);
	// clang-format off
	YADE_CLASS_BASE_DOC(Ip2_CohPowderMat_CohPowderMat_CohPowderPhys,IPhysFunctor,
		"Creates a :yref:`CohPowderPhys` from two :yref:`CohPowderMat`. Each constant is the arithmetic mean of the two materials' values "
		"(the material's own value when both are the same). The viscous coefficient is "
		":math:`c_N = 2\\zeta\\sqrt{m_{red} K_N}`, :math:`\\zeta = -\\ln e_N/\\sqrt{\\pi^2+\\ln^2 e_N}`, with the reduced mass "
		":math:`m_{red} = m_1 m_2/(m_1+m_2)` of the two bodies, so that a binary collision without adhesion restitutes exactly :math:`e_N`. "
		"With :math:`\\mu_R = 0` the rolling constants are 0 and no rolling spring is computed. "
		"The optional tangential and rolling viscosities (not in the paper, off by default) use the same rule on their own oscillators: "
		":math:`c_T = 2\\zeta(e_T)\\sqrt{K_T m_{red}/3}` (a sliding contact between two disks moves the mass :math:`m_{red}/3`, "
		"since :math:`1/m + r^2/I = 3/m`), :math:`c_R = 2\\zeta(e_R)\\sqrt{k I_{red}}`, k = :math:`K_R`, or :yref:`CohPowderMat.kr` "
		"without rolling resistance (a scale, no spring)."
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Ip2_CohPowderMat_CohPowderMat_CohPowderPhys);

class Law2_ScGeom_CohPowderPhys_Planar : public LawFunctor {
public:
	bool go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) override;
	//! What the contact exerts: force on body 2 (body 1 takes its opposite), torques about z on bodies 1 and 2
	struct Load {
		Vector3r force   = Vector3r::Zero();
		Real     torque1 = 0, torque2 = 0;
		//! Add it to the bodies id1, id2 in forces
		void addTo(ForceContainer& forces, Body::id_t id1, Body::id_t id2) const;
	};
	//! The law on the interaction I of disks moving at v1, v2 and spinning at w1, w2 about z (go() takes them from the
	//! bodies' states, InteractionLoop2D from its copies). Updates phys and sets load; false when the interaction is
	//! out of range (to be erased; load is then zero).
	bool apply(const ScGeom& geom, CohPowderPhys& phys, const Interaction& I, const Vector3r& v1, const Vector3r& v2, Real w1, Real w2, Load& load);
	FUNCTOR2D(ScGeom, CohPowderPhys);
	// clang-format off
	YADE_CLASS_BASE_DOC(Law2_ScGeom_CohPowderPhys_Planar,LawFunctor,
		"Contact law of [Gilabert2008]_ (section II B) for disks moving in the xy plane and turning about z only. "
		"With h the gap between the perimeters (h < 0: overlap), n the unit normal from disk 1 to disk 2, t = e_z x n, "
		"forces on disk 2 positive when repulsive:\n\n"
		"* normal: :math:`N = F_N^e + F_N^a + F_N^v`, with :math:`F_N^e = -K_N h` and :math:`F_N^a = -F_0` for h < 0, "
		":math:`F_N^a = -F_0(1-h/D_0)` for :math:`0 \\le h < D_0`, nothing beyond :math:`D_0`; the viscous part "
		":math:`F_N^v = -c_N\\,\\dot h` acts only while h < 0, with :math:`\\dot h` at the time of the forces extrapolated "
		"from the last two half-step velocities (:math:`1.5 u_{n-1/2} - 0.5 u_{n-3/2}`, second order; the first step of a contact uses :math:`u_{n-1/2}`);\n"
		"* tangential: :math:`T \\leftarrow T - K_T\\,\\Delta u_t` with :math:`\\Delta u_t` the increment of relative tangential displacement "
		"at the contact point (centre velocities and rotations, :yref:`ScGeom.shearIncrement`), stored as a scalar along t so that it follows "
		"the contact as it rotates; Coulomb bound :math:`|T| \\le \\mu F_N^e` on the ELASTIC part only, so a contact at zero total normal "
		"force holds up to :math:`\\mu F_0`; T = 0 when h >= 0;\n"
		"* rolling (Tordesillas & Stuart), only if :math:`\\mu_R > 0`: :math:`\\Gamma_R \\leftarrow \\Gamma_R - K_R(\\omega_2-\\omega_1)\\Delta t`, "
		":math:`|\\Gamma_R| \\le \\mu_R F_N^e`; a pure moment (+ on disk 2, - on disk 1); 0 when h >= 0;\n"
		"* optional viscosities, not in the paper (off unless :yref:`CohPowderMat.zetaT` or :yref:`CohPowderMat.zetaR` > 0), while h < 0: "
		":math:`T^v = -c_T\\,\\Delta u_t/\\Delta t` and :math:`\\Gamma_R^v = -c_R(\\omega_2-\\omega_1)`, added to T and "
		":math:`\\Gamma_R` outside the Coulomb and rolling bounds (which apply to the spring parts), zero at rest.\n\n"
		"Disk 2 receives :math:`N\\,n + T\\,t` and the torque :math:`-(r_2 + h/2)\\,T + \\Gamma_R`, disk 1 the opposite force and "
		":math:`-(r_1 + h/2)\\,T - \\Gamma_R` (branch vectors to the middle of the overlap). An interaction is erased once h >= D0 "
		"(h >= 0 without adhesion). The plane is checked by :yref:`CohPowderGuard`, "
		"which every scene using this law must run. The equations are available one by one as ``CohPowderLaw.*`` static methods."
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Law2_ScGeom_CohPowderPhys_Planar);

/*! Python access to the plain equations of CohPowderLaw.hpp, for tests and scripts. */
class CohPowderLaw : public Serializable {
public:
	static py::tuple normalForce(Real h, Real hDot, Real kn, Real f0, Real d0, Real cn);
	static py::tuple tangentialForce(Real t, Real kt, Real dut, Real mu, Real fnElastic);
	static py::tuple rollingMoment(Real g, Real kr, Real dtheta, Real muR, Real fnElastic);
	static Real      dampingCoefficient(Real eN, Real reducedMass, Real kn);
	static Real      dampingRatio(Real e);
	static Real      viscousCoefficient(Real zeta, Real mass, Real k);
	static Real      maxStiffness(Real kn, Real kt, Real kr, Real rMin);
	static Real      timeStep(Real safety, Real mMin, Real rMin, Real kn, Real kt, Real kr);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(CohPowderLaw,Serializable,
		"The equations of :yref:`Law2_ScGeom_CohPowderPhys_Planar`, as static functions on plain values (for tests and scripts).",
		/*attrs*/,
		/*ctor*/,
		.def("normalForce",&CohPowderLaw::normalForce,(py::arg("h"),py::arg("hDot"),py::arg("kn"),py::arg("f0"),py::arg("d0"),py::arg("cn")),
			"(elastic, adhesive, viscous) parts of the normal force at gap h and gap rate hDot.").staticmethod("normalForce")
		.def("tangentialForce",&CohPowderLaw::tangentialForce,(py::arg("t"),py::arg("kt"),py::arg("dut"),py::arg("mu"),py::arg("fnElastic")),
			"(T, sliding) after a tangential displacement increment dut from T = t.").staticmethod("tangentialForce")
		.def("rollingMoment",&CohPowderLaw::rollingMoment,(py::arg("g"),py::arg("kr"),py::arg("dtheta"),py::arg("muR"),py::arg("fnElastic")),
			"(Gamma_R, rolling) after a relative rotation increment dtheta from Gamma_R = g.").staticmethod("rollingMoment")
		.def("dampingCoefficient",&CohPowderLaw::dampingCoefficient,(py::arg("eN"),py::arg("reducedMass"),py::arg("kn")),
			"Viscous coefficient c_N giving restitution eN.").staticmethod("dampingCoefficient")
		.def("dampingRatio",&CohPowderLaw::dampingRatio,(py::arg("e")),
			"Damping ratio zeta of the oscillator of restitution e.").staticmethod("dampingRatio")
		.def("viscousCoefficient",&CohPowderLaw::viscousCoefficient,(py::arg("zeta"),py::arg("mass"),py::arg("k")),
			"c = 2 zeta sqrt(mass k).").staticmethod("viscousCoefficient")
		.def("maxStiffness",&CohPowderLaw::maxStiffness,(py::arg("kn"),py::arg("kt"),py::arg("kr"),py::arg("rMin")),
			"K_max = max(K_N, 3 K_T, 2 K_R / rMin^2) (kr = 0 without rolling resistance).").staticmethod("maxStiffness")
		.def("timeStep",&CohPowderLaw::timeStep,(py::arg("safety"),py::arg("mMin"),py::arg("rMin"),py::arg("kn"),py::arg("kt"),py::arg("kr")),
			"The time-step rule dt = safety * sqrt(mMin / K_max).").staticmethod("timeStep")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(CohPowderLaw);

class CohPowderGuard : public GlobalEngine {
	void checkMotion() const;

public:
	void action() override;
	//! The scene checks (planar disks of a CohPowderMat, the time-step rule, the detection factors); throws
	void checkScene();
	//! The verdict of the motion checks on what was measured: cellOk (finite, positive volume), the first body whose
	//! state is not finite (-1: none), the kinetic energy of the n disks (velocities relative to the cell's affine field).
	void motionVerdict(bool cellOk, Body::id_t nonFinite, Real kinetic, long n) const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(CohPowderGuard,GlobalEngine,
		"Guard of a scene using :yref:`Law2_ScGeom_CohPowderPhys_Planar`; put it after the :yref:`InteractionLoop` "
		"(or after a :yref:`CohPowderEngine2D`, which then runs these checks itself on its own arrays, at its first step after "
		"Python had the scene and every checkPeriod steps). "
		"At its first run and then every :yref:`checkPeriod<CohPowderGuard.checkPeriod>` steps it stops the simulation with a clear error "
		"(a Python RuntimeError from O.run/O.wait) when:\n\n"
		"* the scene is not planar: a body with a :yref:`CohPowderMat` is not a :yref:`Sphere`, does not block the DOFs 'zXY', "
		"lies off the plane z = z of the first one, or has not the mass :math:`\\rho\\pi r^2` and inertia :math:`m r^2/2` of a disk;\n"
		"* the time step breaks the rule :math:`\\Delta t \\le c_{max}\\sqrt{m_{min}/K_{max}}`, "
		":math:`K_{max} = \\max(K_N, 3K_T, 2K_R/r_{min}^2)` (``CohPowderLaw.timeStep``), with :math:`c_{max}` = "
		":yref:`maxSafety<CohPowderGuard.maxSafety>`;\n"
		"* adhesion is on and the detection factors of :yref:`Bo1_Sphere_Aabb` and :yref:`Ig2_Sphere_Sphere_ScGeom` are below "
		":math:`1 + D_0/(2 r_{min})`, so that pairs closer than :math:`D_0` could be missed;\n"
		"* a position, velocity or the cell is not finite, or the kinetic energy per grain exceeds "
		":yref:`maxKineticEnergy<CohPowderGuard.maxKineticEnergy>` (the run diverges).",
		((int,checkPeriod,100,,"Steps between two checks (the first run always checks)."))
		((Real,maxSafety,0.3,,"Largest safety factor c allowed in the time-step rule dt = c sqrt(m_min/K_max) [-]."))
		((Real,maxKineticEnergy,std::numeric_limits<Real>::infinity(),,"Largest kinetic energy per grain (translation and rotation, velocities relative to the cell's homogeneous deformation) before the run is declared divergent [F L]."))
		((Real,timeStepRule,NaN,Attr::readonly,"sqrt(m_min/K_max) of the scene at the last check [T]; the rule allows maxSafety times this."))
		((long,lastCheck,-1,Attr::readonly,"Iteration of the last check."))
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(CohPowderGuard);

} // namespace yade
