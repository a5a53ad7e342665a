// The contact law of Gilabert, Roux & Castellanos, Phys. Rev. E 78, 031305 (2008),
// section II B, as small functions on plain values.  They know nothing of YADE's
// scene, bodies or interactions: Law2_ScGeom_CohPowderPhys_Planar calls them for
// each contact, and they are exposed to Python (CohPowderLaw.*) so that each one
// can be tested on its own.
//
// Sign conventions: h is the gap between disk perimeters (h < 0: overlap);
// a normal force is positive when repulsive (compression positive, as in the
// paper); tangential force and rolling moment are signed scalars in the plane.
#pragma once

#include <lib/base/Math.hpp>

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

} // namespace cohpowder
} // namespace yade
