"""A state's equilibrium recomputed from its state file alone (section II D 1): what the run's check measured in YADE,
measured again in numpy from the exported contacts, positions and velocities, so that a reader can verify that a
saved state is equilibrated without YADE.

With F1 = max(F0, P a), the paper's four criteria are
  (1) every disk's net force                          < tol_force F1,
  (2) every disk's net moment                         < tol_moment F1 a,
  (3) |sigma_alpha - P| for alpha = 1, 2 (Eq. 2)      < tol_stress F1 / a,
  (4) kinetic energy per grain                        < tol_kinetic F1 a.
Forces on the second disk of a pair (state.py), 2D stresses (force per unit length), compression positive; the
reduced units of the state file (a = m = 1, F0 = 1 with adhesion).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "yade-scripts"))
import equilibrium  # noqa: E402  (plain numpy: the criteria as the run's check applies them)
from params import DENSITY  # noqa: E402  (plain Python: the disks' mass per unit area, m = 1 for a diameter a = 1)

#: the residuals, in the order of the criteria above
CRITERIA = ("force", "moment", "stress", "kinetic")


def net_moments(state) -> np.ndarray:
    """(N,) net moment about z of the contacts on each disk: a pair with tangential force T (T + T^v) and rolling moment
    Gamma (Gamma + Gamma^v) at gap h gives disk 2 -(r2 + h/2) T + Gamma and disk 1 -(r1 + h/2) T - Gamma (the contact
    point halfway across the gap, t = e_z x n)."""
    i, j = state.ids[:, 0], state.ids[:, 1]
    t = state.ft_total
    gamma = state.rolling_moment + state.rolling_viscous
    m = np.zeros(len(state.radius))
    np.add.at(m, j, -(state.radius[j] + state.gap / 2) * t + gamma)
    np.add.at(m, i, -(state.radius[i] + state.gap / 2) * t - gamma)
    return m


def stress_tensor(state) -> np.ndarray:
    """(2, 2) sigma_ab = (1 / A) sum_ij F_ij,a r_ij,b (Eq. 2), r_ij the branch vector, A = L1 L2; compression
    positive."""
    return state.pair_forces().T @ state.branch / (state.cell[0] * state.cell[1])


def kinetic_energy_per_grain(state) -> float:
    """sum_i (m_i |u_i|^2 / 2 + I_i w_i^2 / 2) / N with the disks' masses m = DENSITY pi r^2 and inertias I = m r^2 / 2,
    u the velocity relative to the cell's affine field (vel_fluctuation; vel in files that predate it)."""
    r = state.radius
    m = DENSITY * np.pi * r**2
    u = state.arrays.get("vel_fluctuation", state.vel)
    return float((0.5 * m * (u**2).sum(axis=1) + 0.25 * m * r**2 * state.spin**2).sum() / len(r)) if len(r) else 0.0


def residuals(state, pressure: float, f0: float) -> equilibrium.Residuals:
    """The four residuals (absolute, in the file's units) and F1 = max(F0, P a), as the run's check forms them
    (yade-scripts/equilibrium.py) but from the file's contacts; pressure P in the scene's units (the file's meta:
    stage.pressure)."""
    sigma = stress_tensor(state)
    return equilibrium.residuals(state.net_forces(), net_moments(state), (sigma[0, 0], sigma[1, 1]), pressure,
                                 kinetic_energy_per_grain(state), f0)


def tolerances(loading: dict) -> equilibrium.Tolerances:
    """A sample's tolerances from its loading parameters (a state file's meta: loading.tol_*)."""
    return equilibrium.Tolerances(*(loading[f"tol_{k}"] for k in CRITERIA))


def ratios(state) -> dict:
    """Each residual of a study's state file over its tolerance (the file's meta: its loading's tol_* and its stage's
    pressure and F0): all below 1 means the file shows an equilibrated state."""
    stage = state.meta["stage"]
    return residuals(state, stage["pressure"], stage["f0"]).ratios(tolerances(state.meta["loading"]))
