"""Coordination numbers of an equilibrated state (section II C, V A 2; Fig. 17).

With N = F_N^e + F_N^a + F_N^v the total normal force of an interaction
(compression positive) and the equilibrium tolerance eps F1 (eps = 1e-5,
F1 = max(F0, P a)):
  z+  interactions with N >  eps F1, per disk (compressive);
  z-  interactions with N < -eps F1, per disk (tensile; distant attractions included);
  z0  interactions with |N| <= eps F1, per disk;
  z = z+ + z- + z0 counts every interaction, contacts and distant attractions.
Rattlers (section III A, cohesionless packings): disks with fewer than two
force-carrying interactions (|N| > eps F1), removed recursively; x0 is their
fraction, and the backbone coordination z* = (2 M_bb) / (N - N_rattlers), M_bb
the force-carrying interactions between non-rattlers, equal to z/(1 - x0) when
z counts force-carrying interactions only (the definition used here).
Isolated disks (section II C: "absent in cohesive systems"): disks with no
interaction at all, neither contact nor distant attraction (gap below D0).
"""
from __future__ import annotations

import numpy as np


def split(state, f1: float, eps: float = 1e-5) -> dict:
    """z, z+, z-, z0 per disk, and the number of distant attractive pairs."""
    n = len(state.radius)
    fn = state.fn
    tol = eps * f1
    return dict(
        z=2.0 * len(fn) / n,
        z_plus=2.0 * int((fn > tol).sum()) / n,
        z_minus=2.0 * int((fn < -tol).sum()) / n,
        z_zero=2.0 * int((np.abs(fn) <= tol).sum()) / n,
        n_distant=int((~state.contact).sum()),
    )


def rattlers(ids: np.ndarray, carrying: np.ndarray, n: int) -> np.ndarray:
    """Boolean mask of rattlers: fewer than two force-carrying interactions, removed recursively."""
    ids = ids[carrying]
    rattler = np.zeros(n, dtype=bool)
    while True:
        keep = ~(rattler[ids[:, 0]] | rattler[ids[:, 1]])
        count = np.bincount(ids[keep].ravel(), minlength=n)
        new = (count < 2) & ~rattler
        if not new.any():
            return rattler
        rattler |= new


def isolated(state) -> dict:
    """The disks with no interaction at all (section II C), and for each: its diameter, the smallest gap between its
    perimeter and another disk's (the nearest periodic image; the same length unit as the state's positions) and its
    speed. An isolated disk with a gap above D0 feels no force; at its speed it stays isolated for gap / speed."""
    n = len(state.radius)
    ids = np.flatnonzero(np.bincount(state.ids.ravel(), minlength=n) == 0)
    pos, radius, cell = np.asarray(state.pos, float), np.asarray(state.radius, float), np.asarray(state.cell, float)
    gaps = np.empty(len(ids))
    for k, i in enumerate(ids):
        d = pos - pos[i]
        d -= cell * np.round(d / cell)
        gap = np.hypot(d[:, 0], d[:, 1]) - radius - radius[i]
        gap[i] = np.inf
        gaps[k] = gap.min()
    return dict(ids=ids, diameter=2 * radius[ids], gap=gaps, speed=np.hypot(*np.asarray(state.vel, float)[ids].T))


def backbone(state, f1: float, eps: float = 1e-5) -> dict:
    """x0 (rattler fraction) and the backbone coordination z* (section III A)."""
    n = len(state.radius)
    carrying = np.abs(state.fn) > eps * f1
    r = rattlers(state.ids, carrying, n)
    ids = state.ids[carrying]
    between = ~(r[ids[:, 0]] | r[ids[:, 1]])
    n_bb = n - int(r.sum())
    return dict(x0=float(r.mean()), z_star=2.0 * int(between.sum()) / n_bb if n_bb else float("nan"))


def eq8(p_over_kn, z0_star: float, k: float, beta: float):
    """z* = z0* + K (P / K_N)^beta (Eq. 8, cohesionless backbone coordination)."""
    return z0_star + k * np.asarray(p_over_kn, dtype=float) ** beta


def fit_eq8(p_over_kn, z_star, guess=(3.0, 4.0, 0.4)) -> dict:
    """Least squares of Eq. 8; values and one standard error from the covariance."""
    from scipy.optimize import curve_fit

    popt, pcov = curve_fit(eq8, np.asarray(p_over_kn, float), np.asarray(z_star, float), p0=guess, maxfev=20000)
    err = np.sqrt(np.diag(pcov))
    return dict(z0_star=popt[0], k=popt[1], beta=popt[2], z0_star_err=err[0], k_err=err[1], beta_err=err[2])
