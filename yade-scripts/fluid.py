"""The initial hard-disk fluid of section II C (plain numpy; no YADE).

N disks with diameters uniform in [d_min, d_max] (the paper: [a/2, a]) in a
square periodic box sized for the solid fraction Phi_I (0.36 in the paper),
without overlap.  Disks are first placed by random sequential addition (largest
first, uniform random positions: no lattice), then moved by hard-disk Monte
Carlo sweeps, which relax the RSA's memory of the insertion order towards an
equilibrium fluid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Fluid:
    positions: np.ndarray  # (N, 2), in [0, L)
    radii: np.ndarray  # (N,)
    box: tuple  # (L1, L2)
    acceptance: float  # share of accepted Monte Carlo moves

    @property
    def solid_fraction(self) -> float:
        """Phi = sum(pi r^2) / (L1 L2): 2D areas."""
        return float(np.pi * (self.radii**2).sum() / (self.box[0] * self.box[1]))


def _overlaps(p, r, positions, radii, box, skip=None) -> bool:
    d = positions - p
    d -= np.round(d / box) * box  # nearest periodic image
    gap2 = (d**2).sum(axis=1) - (radii + r) ** 2
    if skip is not None:
        gap2[skip] = 1.0
    return bool((gap2 < 0).any())


def hard_disk_fluid(n, phi, rng, d_min=0.5, d_max=1.0, sweeps=20, max_tries=10000) -> Fluid:
    """A non-overlapping random disk fluid at solid fraction phi (periodic, square box)."""
    if n < 2:
        raise ValueError(f"need at least 2 disks, got {n}")
    if not 0 < phi < 0.5:
        raise ValueError(f"a random sequential fluid needs 0 < phi < 0.5, got {phi}")
    if not 0 < d_min <= d_max:
        raise ValueError(f"need 0 < d_min <= d_max, got {d_min}, {d_max}")
    radii = np.sort(rng.uniform(d_min, d_max, n) / 2)[::-1]
    side = float(np.sqrt(np.pi * (radii**2).sum() / phi))
    box = np.array([side, side])
    pos = np.empty((n, 2))
    for i, r in enumerate(radii):
        for _ in range(max_tries):
            p = rng.uniform(0, side, 2)
            if not _overlaps(p, r, pos[:i], radii[:i], box):
                pos[i] = p
                break
        else:
            raise RuntimeError(f"random sequential addition failed at disk {i} of {n} (phi = {phi})")
    step = 0.5 * d_max
    accepted = 0
    for _ in range(sweeps):
        for i in rng.permutation(n):
            p = (pos[i] + rng.uniform(-step, step, 2)) % side
            if not _overlaps(p, radii[i], pos, radii, box, skip=i):
                pos[i] = p
                accepted += 1
    order = rng.permutation(n)  # body ids carry no memory of the sizes
    return Fluid(pos[order], radii[order], (side, side), accepted / max(1, n * sweeps))
