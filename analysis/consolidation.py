"""The consolidation curve in regimes II and III (section III D, Eqs. 9-11, Table III).

Eq. 9:   1/Phi = 1/Phi0 - lambda ln(P*/P0*)
Eq. 11:  1/Phi = 1/Phi0 - lambda ln{ (P*/P0*) [1 - exp(-(P1*/P*)^alpha)]^(1/alpha) },
         the exponent 1/alpha applying to the bracket only; it crosses over from
         Eq. 9 (P* << P1*) to Eq. 10, 1/Phi = 1/Phi_max + A / P*^alpha (P* >> P1*), with
         A = lambda P1*^alpha / (2 alpha) and 1/Phi_max = 1/Phi0 - lambda ln(P1*/P0*).
The paper's text misprints both (A = lambda/(2 alpha), ln(P1*/P0*) = 1/Phi0 - 1/Phi_max);
Table III follows the forms above (no RR: 1/0.469 - 0.349 ln(0.271/0.0237) gives
Phi_max = 0.7802, the table 0.7808).  P0* and Phi0 enter only through
c = 1/Phi0 + lambda ln P0*, so the fit takes P0* as given and returns Phi0 and Phi_max.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit


def eq9(p, phi0, lam, p0):
    """1/Phi of Eq. 9."""
    return 1.0 / phi0 - lam * np.log(np.asarray(p) / p0)


def eq11(p, phi0, lam, alpha, p1, p0):
    """1/Phi of Eq. 11."""
    p = np.asarray(p, dtype=float)
    return 1.0 / phi0 - lam * (np.log(p / p0) + np.log(-np.expm1(-((p1 / p) ** alpha))) / alpha)


def phi_max(phi0, lam, p1, p0):
    """Phi_max = 1 / (1/Phi0 - lambda ln(P1*/P0*))."""
    return 1.0 / (1.0 / phi0 - lam * np.log(p1 / p0))


def amplitude(lam, alpha, p1):
    """A of Eq. 10 as Eq. 11 gives it: lambda P1*^alpha / (2 alpha)."""
    return lam * p1**alpha / (2 * alpha)


@dataclass(frozen=True)
class Eq11Fit:
    p0: float
    phi0: float
    lam: float
    alpha: float
    p1: float
    phi_max: float
    errors: dict  # one standard error of lam, alpha, p1, phi0 from the fit's covariance

    @property
    def determined(self) -> bool:
        """Whether the points constrain every parameter of Eq. 11: finite errors, and P1* known to better than
        itself.  A loading branch that stops in regime II (a straight line in 1/Phi against ln P*) leaves the
        crossover P1* to regime III, hence alpha and Phi_max, free."""
        return all(np.isfinite(v) for v in self.errors.values()) and self.errors["p1"] < self.p1


def fit_eq11(p, phi, p0: float, guess=(0.3, 1.0, 0.5)) -> Eq11Fit:
    """Least squares on 1/Phi of Eq. 11 over the given points (loading branch, P* >= P0*)."""
    p, y = np.asarray(p, dtype=float), 1.0 / np.asarray(phi, dtype=float)
    lam0, alpha0, p10 = guess
    c0 = y[0] + lam0 * np.log(p[0])

    def model(q, c, lam, alpha, log_p1):
        return c - lam * (np.log(q) + np.log(-np.expm1(-((np.exp(log_p1) / q) ** alpha))) / alpha)

    popt, pcov = curve_fit(model, p, y, p0=(c0, lam0, alpha0, np.log(p10)), maxfev=20000)
    c, lam, alpha, log_p1 = popt
    err = np.sqrt(np.diag(pcov))
    phi0 = 1.0 / (c - lam * np.log(p0))
    p1 = float(np.exp(log_p1))
    return Eq11Fit(p0, float(phi0), float(lam), float(alpha), p1, float(phi_max(phi0, lam, p1, p0)),
                   dict(lam=float(err[1]), alpha=float(err[2]), p1=float(p1 * err[3]), c=float(err[0])))


def eq7(p, phi_r: float, p_r: float, b_r: float):
    """Phi = Phi_r + Phi_r (P - P_r) / B_r: linear elasticity about a reference state (Eq. 7);
    P and B_r in the same unit (2D stresses)."""
    return phi_r + phi_r * (np.asarray(p, dtype=float) - p_r) / b_r


def recovered_share(phi_start: float, phi_top: float, phi_end: float) -> float:
    """Share of the increase Phi_1 - Phi_0 recovered on decompression (section III A: > 90%
    for the cohesionless cycle, a reversible elastic one)."""
    return (phi_top - phi_end) / (phi_top - phi_start)


def bootstrap_eq11(curves, p0: float, n_resamples: int = 200, seed: int = 0, guess=(0.3, 1.0, 0.5)) -> dict:
    """Eq. 11 fitted to the sample-averaged curve, with bootstrap errors over samples.

    curves: one (p, phi) pair of arrays per sample, on the same pressures.  Each resample
    draws len(curves) samples with replacement and refits their mean 1/Phi; the errors are
    the standard deviations of the refitted parameters (needs at least two samples).
    """
    if len(curves) < 2:
        raise ValueError("a bootstrap over samples needs at least two samples")
    p = np.asarray(curves[0][0], dtype=float)
    inv = np.array([1.0 / np.asarray(phi, dtype=float) for _, phi in curves])
    if any(len(c[0]) != len(p) or not np.allclose(c[0], p, rtol=1e-6) for c in curves):
        raise ValueError("the samples' curves must share their pressures")

    def fit(rows):
        return fit_eq11(p, 1.0 / inv[rows].mean(axis=0), p0, guess)

    best = fit(np.arange(len(curves)))
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n_resamples):
        try:
            draws.append(fit(rng.integers(0, len(curves), len(curves))))
        except RuntimeError:  # a resample the fit does not converge on
            continue
    keys = ("lam", "alpha", "p1", "phi0", "phi_max")
    spread = {k: float(np.std([getattr(d, k) for d in draws], ddof=1)) for k in keys}
    return dict(fit=best, errors=spread, resamples=len(draws))


def fit_eq9(p, phi, p0: float) -> dict:
    """Eq. 9 (regime II) by least squares of 1/Phi on ln(P*/P0*): lambda and Phi0 with one standard error."""
    x = np.log(np.asarray(p, dtype=float) / p0)
    y = 1.0 / np.asarray(phi, dtype=float)
    if len(x) < 3:
        raise ValueError("Eq. 9 needs at least three points")
    (slope, intercept), cov = np.polyfit(x, y, 1, cov=True)
    err = np.sqrt(np.diag(cov))
    return dict(lam=float(-slope), phi0=float(1 / intercept), lam_err=float(err[0]), phi0_err=float(err[1] / intercept**2))
