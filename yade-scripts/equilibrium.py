"""Equilibrium criteria of section II D 1 (plain numpy; no YADE).

With F1 = max(F0, P a), a state is equilibrated when
  (1) every disk's net force       < 1e-5 F1,
  (2) every disk's net moment      < 1e-5 F1 a,
  (3) |sigma_alpha - P|            < 1e-5 F1 / a   for alpha = 1, 2,
  (4) kinetic energy per grain     < 5e-8 F1 a.
Stresses are 2D (force per unit length), compression positive.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class Tolerances:
    """The paper's tolerances, in units of F1 (force), F1 a (moment), F1/a (stress), F1 a (energy)."""

    force: float = 1e-5
    moment: float = 1e-5
    stress: float = 1e-5
    kinetic: float = 5e-8


@dataclass(frozen=True)
class Residuals:
    """The four actual maxima, in absolute reduced units."""

    force: float
    moment: float
    stress: float
    kinetic: float
    f1: float

    def ratios(self, tol: Tolerances = Tolerances()) -> dict:
        """Each residual over its tolerance: all below 1 means equilibrated."""
        return dict(
            force=self.force / (tol.force * self.f1),
            moment=self.moment / (tol.moment * self.f1),
            stress=self.stress / (tol.stress * self.f1),
            kinetic=self.kinetic / (tol.kinetic * self.f1),
        )

    def equilibrated(self, tol: Tolerances = Tolerances()) -> bool:
        return all(r < 1 for r in self.ratios(tol).values())

    def as_dict(self) -> dict:
        return asdict(self)


def force_scale(f0: float, pressure: float, a: float = 1.0) -> float:
    """F1 = max(F0, P a)."""
    return max(f0, pressure * a)


def residuals(forces, moments, stress_diagonal, pressure, kinetic_per_grain, f0, a=1.0) -> Residuals:
    """forces (N, 2), moments (N,), stress_diagonal (sigma_1, sigma_2), all 2D, compression positive."""
    forces = np.asarray(forces, dtype=float)
    return from_maxima(float(np.sqrt((forces**2).sum(axis=1)).max()) if len(forces) else 0.0,
                       float(np.abs(moments).max()) if len(moments) else 0.0, stress_diagonal, pressure, kinetic_per_grain, f0, a)


def from_maxima(force, moment, stress_diagonal, pressure, kinetic_per_grain, f0, a=1.0) -> Residuals:
    """The residuals from the largest net force |(F_x, F_y)| and moment |M_z| over the disks (residuals' first two)."""
    return Residuals(
        force=float(force),
        moment=float(moment),
        stress=float(np.abs(np.asarray(stress_diagonal, dtype=float) - pressure).max()),
        kinetic=float(kinetic_per_grain),
        f1=force_scale(f0, pressure, a),
    )
