"""Strain jumps of a stepwise compression (section VI).

The paper expects plastic compaction to come in rearrangements whose "frequency of occurrence ... increase[s],
and the corresponding strain jumps ... decrease, as the size of samples grows, and thus the consolidation curve
should be smooth in the thermodynamic limit" (section VI, after Fig. 26).  A loading step k -> k+1 of the pressure
ladder compacts the packing by the 2D volumetric (area) strain

    d eps_k = -ln(A_{k+1} / A_k) = ln(Phi_{k+1} / Phi_k)        (the disks' area is fixed),

and a jerky curve puts most of its compaction into few steps.  Two measures of it over a range of steps:
the largest step's share of the compaction, max_k d eps_k / sum_k d eps_k, and the steps' coefficient of variation,
std(d eps) / mean(d eps) (population std).  A smooth curve is not at zero on either: Eq. 11's own steps vary
along the ladder, and `smooth_steps` gives them for the comparison.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import consolidation


def step_strains(p_star, phi, lo: float, hi: float) -> np.ndarray:
    """d eps_k = ln(Phi_{k+1}/Phi_k) between consecutive loading states with lo <= P* <= hi (P* increasing,
    relative slack 1e-3 at both ends)."""
    p, phi = np.asarray(p_star, dtype=float), np.asarray(phi, dtype=float)
    if np.any(np.diff(p) <= 0):
        raise ValueError("step_strains: the pressures of a loading branch must increase")
    keep = (p >= lo * (1 - 1e-3)) & (p <= hi * (1 + 1e-3))
    return np.diff(np.log(phi[keep]))


@dataclass(frozen=True)
class Jerkiness:
    steps: int           #: number of steps
    strain: float        #: total area strain over them, sum d eps
    largest_share: float  #: max d eps / sum d eps
    cv: float            #: std(d eps) / mean(d eps)


def jerkiness(d_eps) -> Jerkiness:
    """The two measures of a set of step strains (at least two steps, a positive total)."""
    e = np.asarray(d_eps, dtype=float)
    if len(e) < 2 or not e.sum() > 0:
        raise ValueError(f"jerkiness: needs two steps or more with a positive total strain (got {len(e)} steps, total {e.sum():g})")
    return Jerkiness(len(e), float(e.sum()), float(e.max() / e.sum()), float(e.std() / e.mean()))


def smooth_steps(p_star, phi0: float, lam: float, alpha: float, p1: float, p0: float) -> np.ndarray:
    """The step strains Eq. 11's curve (Table III's parameters) gives between consecutive pressures p_star."""
    return np.diff(np.log(1.0 / consolidation.eq11(np.asarray(p_star, dtype=float), phi0, lam, alpha, p1, p0)))
