"""Normal force statistics of equilibrated states (section V A, Eqs. 2 and 13, Figs. 18-19).

Forces in units of F0, compression positive; N = F_N^e + F_N^a + F_N^v.
"""
from __future__ import annotations

import numpy as np


def virial_pressure(state) -> float:
    """P = (1 / 2A) sum_ij F_ij . r_ij (Eq. 2, trace / 2), with r_ij the branch vector, A = L1 L2.

    Tangential forces are normal to the branch vector of a disk pair and drop out.
    """
    f = state.pair_forces()
    return float((f * state.branch).sum() / (2.0 * state.cell[0] * state.cell[1]))


def eq13_mean_force(pressure: float, z: float, phi: float, diameters) -> float:
    """<F_N> = pi <d^2> P / (z Phi <d>) (Eq. 13); 7 pi a P / (9 z Phi) for diameters uniform in [a/2, a]."""
    d = np.asarray(diameters, dtype=float)
    return float(np.pi * (d**2).mean() * pressure / (z * phi * d.mean()))


def mean_normal_force(state) -> float:
    """<N> over all interactions (contacts and distant attractions)."""
    return float(state.fn.mean())


def unbearable_without_adhesion(state, mu: float, mu_r: float) -> dict:
    """Shares of the contacts (h < 0) whose forces a cohesionless contact could not bear (section III E, moist tamping).

    The Coulomb and rolling bounds apply to the elastic part of the normal force only (section II B):
    |T| <= mu F_N^e, |Gamma_R| <= mu_R F_N^e.  With F0 set to zero at fixed total forces, the whole
    normal force N is elastic; a contact then stays in equilibrium only if N >= 0 (`tensile`: not),
    |T| <= mu N (`sliding`: not, N >= 0) and |Gamma_R| <= mu_R N (`rolling`: not, N >= 0); `any`: one
    of the three.  mu_R a length, in the state's unit (a)."""
    c = state.contact.astype(bool)
    n, t, g = state.fn[c], np.abs(state.ft_total[c]), np.abs(state.rolling_moment[c])
    tensile = n < 0
    sliding = ~tensile & (t > mu * n)
    rolling = ~tensile & (g > mu_r * n)
    share = (lambda m: float(m.mean())) if c.any() else (lambda m: float("nan"))
    return dict(contacts=int(c.sum()), tensile=share(tensile), sliding=share(sliding), rolling=share(rolling),
                any=share(tensile | sliding | rolling))


def pdf(values, bins):
    """Probability density of `values` on `bins` (edges): (centres, density)."""
    h, edges = np.histogram(values, bins=bins, density=True)
    return 0.5 * (edges[1:] + edges[:-1]), h


def z2_parts(state, kt_over_kn: float, kr_over_kn_a2: float) -> dict:
    """The three terms of Eq. 15 over the contacts, each divided by <F_N>^2: `normal` <F_N^2>, `tangential`
    (K_N/K_T) <F_T^2> and `rolling` (K_N/K_R) <Gamma^2> (0 when K_R = 0; with a = 1, K_N / K_R = 1 / kr_over_kn_a2).

    F_N is the total normal force N (what balances the stress; Eq. 16's B^R assumes the force increments of a
    pressure step proportional to these forces)."""
    c = state.contact
    n, t = state.fn[c], state.ft_total[c]
    scale = n.mean() ** 2
    return dict(normal=float((n**2).mean() / scale),
                tangential=float((t**2).mean() / kt_over_kn / scale) if kt_over_kn > 0 else 0.0,
                rolling=float((state.rolling_moment[c] ** 2).mean() / kr_over_kn_a2 / scale) if kr_over_kn_a2 > 0 else 0.0)


def z2_tilde(state, kt_over_kn: float, kr_over_kn_a2: float) -> float:
    """Z2 = <F_N^2 + (K_N/K_T) F_T^2 + (K_N/K_R) Gamma^2> / <F_N>^2 over the contacts (Eq. 15): the sum of z2_parts."""
    return sum(z2_parts(state, kt_over_kn, kr_over_kn_a2).values())
