// The contact law of Gilabert, Roux & Castellanos, Phys. Rev. E 78, 031305 (2008),
// section II B, as small functions on plain values.  They know nothing of YADE's
// scene, bodies or interactions: Law2_ScGeom_CohPowderPhys_Planar (on YADE's
// interactions) and CohPowderEngine2D (on its flat arrays) call them for each
// contact, so that the law has one definition whichever engine runs it; they are
// exposed to Python (CohPowderLaw.*) so that each one can be tested on its own.
//
// Sign conventions: h is the gap between disk perimeters (h < 0: overlap);
// a normal force is positive when repulsive (compression positive, as in the
// paper); tangential force and rolling moment are signed scalars in the plane.
#pragma once

#include <lib/base/Math.hpp>
#include <lib/high-precision/Constants.hpp>

namespace yade {
namespace cohpowder {

	//! The three parts of the normal force; total() is what the disks feel.
	struct NormalForce {
		Real elastic  = 0; //!< F_N^e = -K_N h for h < 0, else 0            [F]
		Real adhesive = 0; //!< F_N^a = -F0 for h < 0, -F0 (1 - h/D0) up to D0 [F]
		Real viscous  = 0; //!< -c_N dh/dt, only while h < 0                  [F]
		Real total() const { return elastic + adhesive + viscous; }
	};

	/*! Normal force at gap h [L], gap rate hDot [L/T]: kn [F/L], f0 [F], d0 [L], cn [F T/L].
	    F_N = -K_N h - F0 - c_N dh/dt             for h < 0,
	    F_N = -F0 (1 - h/D0)                      for 0 <= h < D0,
	    F_N = 0                                   for h >= D0.              */
	inline NormalForce normalForce(Real h, Real hDot, Real kn, Real f0, Real d0, Real cn)
	{
		NormalForce f;
		if (h < 0) {
			f.elastic  = -kn * h;
			f.adhesive = -f0;
			f.viscous  = -cn * hDot;
		} else if (h < d0) {
			f.adhesive = -f0 * (1 - h / d0);
		}
		return f;
	}

	/*! Gap rate at the time t of the forces, from the relative normal velocities
	    of the last two half steps of YADE's leapfrog integrator, u(t - dt/2) and
	    u(t - 3dt/2): dh/dt(t) = 1.5 u(t - dt/2) - 0.5 u(t - 3dt/2) + O(dt^2), the
	    value a predictor gives.  The half-step value alone lags by dt/2, which
	    at the default time step cuts the restitution of an e_N = 0.015 collision
	    several times; the extrapolation keeps it within a few percent.        */
	inline Real gapRateAtStep(Real uHalf, Real uHalfBefore) { return 1.5 * uHalf - 0.5 * uHalfBefore; }

	//! Result of an elastic-plastic (spring and slider) update.
	struct SpringSlider {
		Real value   = 0;     //!< force or moment after the update
		bool yielded = false; //!< the elastic trial value exceeded the bound
	};

	/*! Incremental spring with a symmetric threshold: trial = x - k du, then
	    |x| <= bound (bound >= 0), keeping the sign of the trial value.  The
	    tangential force (k = K_T, du = tangential displacement increment,
	    bound = mu F_N^e) and the rolling moment (k = K_R, du = relative rotation
	    increment, bound = mu_R F_N^e) both follow this rule.                  */
	inline SpringSlider springSlider(Real x, Real k, Real du, Real bound)
	{
		SpringSlider s;
		const Real trial = x - k * du;
		if (math::abs(trial) > bound) {
			s.value   = trial > 0 ? bound : -bound;
			s.yielded = true;
		} else {
			s.value = trial;
		}
		return s;
	}

	//! Tangential force: Coulomb bound on the ELASTIC normal force only, |T| <= mu F_N^e.
	inline SpringSlider tangentialForce(Real t, Real kt, Real dut, Real mu, Real fnElastic) { return springSlider(t, kt, dut, mu * fnElastic); }

	//! Rolling moment (Tordesillas & Stuart): |Gamma_R| <= mu_R F_N^e, Gamma_R = -K_R (relative rotation).
	inline SpringSlider rollingMoment(Real g, Real kr, Real dtheta, Real muR, Real fnElastic) { return springSlider(g, kr, dtheta, muR * fnElastic); }

	/*! Damping ratio zeta of a linear oscillator whose half period gives restitution e:
	    e = exp(-pi zeta / sqrt(1 - zeta^2)), so zeta = -ln(e) / sqrt(pi^2 + ln^2 e) (0 for e = 1). */
	inline Real dampingRatio(Real e)
	{
		const Real lnE = log(e);
		return -lnE / sqrt(Mathr::PI * Mathr::PI + lnE * lnE);
	}

	//! Viscous coefficient of damping ratio zeta for the spring k and the mass m: c = 2 zeta sqrt(m k).
	inline Real viscousCoefficient(Real zeta, Real mass, Real k) { return 2 * zeta * sqrt(mass * k); }

	/*! Viscous coefficient c_N [F T/L] giving restitution e_N in a binary collision
	    without adhesion, for the linear spring K_N and the pair's reduced mass:
	    c_N = 2 zeta sqrt(m_red K_N), zeta = dampingRatio(e_N), for the half period
	    of the damped oscillator during which h < 0.                           */
	inline Real dampingCoefficient(Real eN, Real reducedMass, Real kn) { return viscousCoefficient(dampingRatio(eN), reducedMass, kn); }

	/*! The largest stiffness per unit mass of a contact, written as a stiffness
	    on the smallest disk's mass (rMin its radius, inertia m rMin^2 / 2):
	    K_max = max(K_N, 3 K_T, 2 K_R / rMin^2).  3 K_T is the coupled
	    sliding-rolling mode of a disk (1/m + r^2/I = 3/m); 2 K_R / rMin^2 is the
	    rotational spring on the inertia m rMin^2 / 2.  kr = 0 without RR.      */
	inline Real maxStiffness(Real kn, Real kt, Real kr, Real rMin) { return math::max(math::max(kn, 3 * kt), 2 * kr / (rMin * rMin)); }

	//! Time-step rule dt = c sqrt(m_min / K_max) [T], c the safety factor.
	inline Real timeStep(Real safety, Real mMin, Real rMin, Real kn, Real kt, Real kr) { return safety * sqrt(mMin / maxStiffness(kn, kt, kr, rMin)); }

	//! What a CohPowderMat says of the law, as plain values (units as CohPowderMat's attributes).
	struct MaterialValues {
		Real kn = 0, kt = 0, mu = 0, f0 = 0, d0 = 0, eN = 1, kr = 0, muR = 0, zetaT = 0, zetaR = 0;
	};

	//! The constants of one pair (CohPowderPhys's): stiffnesses, bounds, adhesion, viscous coefficients.
	struct PairConstants {
		Real kn = 0, kt = 0, mu = 0, f0 = 0, d0 = 0; //!< K_N [F/L], K_T [F/L], mu [-], F0 [F], D0 [L]
		Real cn = 0, ct = 0, cr = 0;                 //!< c_N [F T/L], c_T [F T/L], c_R [F L T]
		Real kr = 0, muR = 0;                        //!< K_R [F L/rad], mu_R [L]; both 0 without rolling resistance
		//! the gap below which the pair interacts: D0 with adhesion, 0 (contact) without [L]
		Real range() const { return f0 > 0 ? d0 : 0; }
	};

	/*! The constants of a pair of disks of materials a, b, masses m1, m2 [M] and inertias i1, i2 [M L^2] about z
	    (Ip2_CohPowderMat_CohPowderMat_CohPowderPhys, and CohPowderEngine2D for the pairs it makes): each material
	    value the mean of the two; c_N = dampingCoefficient(e_N, m_red, K_N), m_red = m1 m2/(m1 + m2); the
	    optional viscosities c_T = 2 zeta_T sqrt(K_T m_red/3) (a sliding contact of two disks moves m_red/3) and
	    c_R = 2 zeta_R sqrt(k I_red), I_red = i1 i2/(i1 + i2), k = K_R, or the material's kr as a mere scale
	    without rolling resistance.                                                                          */
	inline PairConstants pairConstants(const MaterialValues& a, const MaterialValues& b, Real m1, Real m2, Real i1, Real i2)
	{
		auto          mean = [](Real x, Real y) { return (x + y) / 2; };
		PairConstants c;
		c.kn  = mean(a.kn, b.kn);
		c.kt  = mean(a.kt, b.kt);
		c.mu  = mean(a.mu, b.mu);
		c.f0  = mean(a.f0, b.f0);
		c.d0  = mean(a.d0, b.d0);
		c.muR = mean(a.muR, b.muR);
		c.kr  = c.muR > 0 ? mean(a.kr, b.kr) : 0;
		if (c.kr == 0) c.muR = 0;
		const Real reducedMass = m1 * m2 / (m1 + m2);
		c.cn                   = dampingCoefficient(mean(a.eN, b.eN), reducedMass, c.kn);
		const Real zetaT = mean(a.zetaT, b.zetaT), zetaR = mean(a.zetaR, b.zetaR);
		c.ct               = zetaT > 0 ? viscousCoefficient(zetaT, reducedMass / 3, c.kt) : 0;
		const Real krScale = c.kr > 0 ? c.kr : mean(a.kr, b.kr); // the rolling viscosity's stiffness scale (no spring without RR)
		if (zetaR > 0 && krScale > 0) c.cr = viscousCoefficient(zetaR, i1 * i2 / (i1 + i2), krScale);
		return c;
	}

	//! What a pair remembers from one step to the next.
	struct PairMemory {
		Real ft      = 0;     //!< tangential spring force T along t = e_z x n [F]
		Real rolling = 0;     //!< rolling spring moment Gamma_R on disk 2 about z [F L]
		Real gapRate = 0;     //!< relative normal velocity of the last half step [L/T] (the dashpot's extrapolation)
		bool contact = false; //!< the disks overlapped at the last step
	};

	//! What one step of the law gives a pair.
	struct PairLoad {
		NormalForce  fN;                            //!< the normal force and its parts [F]
		SpringSlider tang, roll;                    //!< the tangential force and the rolling moment, and whether they yielded
		Real         ftViscous = 0, rollingViscous = 0; //!< the optional viscous parts [F], [F L]
		Real         torque1 = 0, torque2 = 0;      //!< torques about z on disks 1 and 2 [F L]
		Real         tangentialTotal() const { return tang.value + ftViscous; } //!< T + T^v [F], on disk 2 along t
	};

	/*! One step of the law (section II B) for a pair of disks of radii r1, r2 at gap h [L], whose relative normal
	    velocity at the last half step is u = n.(v2 - v1) [L/T], whose contact points moved apart by dut [L] along
	    t = e_z x n and whose spins differ by dtheta = (w2 - w1) dt [rad] over the step dt [T].  Updates the memory
	    and sets the load (force on disk 2: fN.total() n + tangentialTotal() t; disk 1 takes the opposite), or returns
	    false, the memory untouched, when the pair is out of range (h >= D0, or h >= 0 without adhesion).
	    The lever arms are r + h/2, from each centre to the middle of the overlap.                            */
	inline bool pairStep(const PairConstants& c, Real h, Real u, Real dut, Real dtheta, Real dt, Real r1, Real r2, PairMemory& mem, PairLoad& out)
	{
		const bool contact = h < 0;
		if (!contact && !(h < c.d0 && c.f0 > 0)) return false;
		Real hDot = 0;
		if (contact && c.cn > 0) {
			hDot        = mem.contact ? gapRateAtStep(u, mem.gapRate) : u;
			mem.gapRate = u;
		}
		out.fN = normalForce(h, hDot, c.kn, c.f0, c.d0, c.cn);
		if (contact) {
			out.tang = tangentialForce(mem.ft, c.kt, dut, c.mu, out.fN.elastic);
			if (c.kr > 0) out.roll = rollingMoment(mem.rolling, c.kr, dtheta, c.muR, out.fN.elastic);
			if (c.ct != 0) out.ftViscous = -c.ct * dut / dt; // the optional viscosities, not in the paper (0 unless set)
			if (c.cr != 0) out.rollingViscous = -c.cr * dtheta / dt;
		}
		mem.contact          = contact;
		mem.ft               = out.tang.value;
		mem.rolling          = out.roll.value;
		const Real tTotal    = out.tang.value + out.ftViscous, gTotal = out.roll.value + out.rollingViscous;
		const Real arm1      = r1 + h / 2, arm2 = r2 + h / 2;
		out.torque1          = -arm1 * tTotal - gTotal;
		out.torque2          = -arm2 * tTotal + gTotal;
		return true;
	}

	/*! The shear increment along t = e_z x n [L] of YADE's ScGeom (avoidGranularRatcheting) for disks in the plane:
	    dt (alpha (v2 - v1 + shift velocity).t - r1 w1 - r2 w2), alpha = (r1 + r2)/d the ratio of the radii's sum to
	    the centres' distance d, dvt the relative centre velocity along t [L/T], w1, w2 the spins about z [1/T]. */
	inline Real planarShearIncrement(Real alpha, Real dvt, Real r1, Real r2, Real w1, Real w2, Real dt)
	{
		return (alpha * dvt - r2 * w2 - r1 * w1) * dt;
	}

} // namespace cohpowder
} // namespace yade
