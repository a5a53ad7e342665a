"""What the compression program measures on the current scene (run inside yade).

The equilibrium check's measures (net loads, kinetic energy, the drift and free
spins it removes) are the plugin's PlanarMeasure, one C++ pass each: in Python
they took 11-30 ms a check at N = 1400, up to 18 % of a cohesionless stage at
its highest pressures (tests/test_planar_measure.py holds their definitions in
Python and compares).  Stresses are 2D (force per unit length), compression
positive; the kinetic energy counts velocities relative to the cell's affine
field (the part the paper's criterion is about, section II D 1).
"""
from __future__ import annotations

import math

import numpy as np
from yade import O, PlanarMeasure

import scene
from equilibrium import Residuals, from_maxima


def disks():
    return [b for b in O.bodies if b is not None]


def solid_fraction() -> float:
    """Phi = sum(pi r^2) / (L1 L2): 2D areas."""
    h = O.cell.hSize
    return sum(math.pi * b.shape.radius**2 for b in disks()) / (h[0, 0] * h[1, 1])


def kinetic_energy_per_grain() -> float:
    """(1/N) sum (m |v - L x|^2 / 2 + I omega^2 / 2), L = O.cell.velGrad (PlanarMeasure)."""
    return PlanarMeasure.kineticEnergyPerGrain()


def remove_drift() -> None:
    """Subtract the mass-weighted mean of v - L x from every velocity: a Galilean boost (PlanarMeasure).

    Nothing damps a uniform drift of a periodic packing (forces depend on relative
    motion only), and YADE adds dL x to the velocities whenever the cell's velocity
    gradient L changes, which gives the packing momentum when its centre of mass is
    not at the origin; the drift alone would break the kinetic-energy criterion.
    """
    PlanarMeasure.removeDrift()


def stop_free_spins() -> int:
    """Set to zero the spin of every disk without any interaction; returns how many (PlanarMeasure).

    Nothing damps the spin of a rattler in free flight (no contact, no force), and
    in cohesionless packings with RR it alone kept the kinetic energy at 40 times the
    tolerance (N = 1400: 254 contactless disks, their spin all of the kinetic energy).
    The spin of such a disk enters no force until it touches a neighbour.
    """
    return PlanarMeasure.stopFreeSpins()


def net_loads(ids) -> tuple[np.ndarray, np.ndarray]:
    """The net in-plane forces (N, 2) and moments about z (N,) of the last step on the bodies `ids`."""
    container = O.forces  # a new wrapper at every access of O.forces: once, not twice per disk
    forces = np.array([(f[0], f[1]) for f in map(container.f, ids)]).reshape(-1, 2)
    return forces, np.array([container.t(i)[2] for i in ids])


def current_residuals(pressure: float, f0: float) -> Residuals:
    """The four equilibrium residuals of section II D 1 at the 2D pressure `pressure`."""
    force, moment = PlanarMeasure.netLoadMaxima()
    s = scene.stress_2d()
    return from_maxima(force, moment, (s[0][0], s[1][1]), pressure, kinetic_energy_per_grain(), f0)


def coordination() -> dict:
    """Interaction counts per disk: z (contacts and distant attractions), contacts only, distant pairs."""
    n = len(disks())
    contacts = distant = 0
    for i in O.interactions:
        if i.isReal:
            if i.phys.isContact:
                contacts += 1
            else:
                distant += 1
    return dict(z=2.0 * (contacts + distant) / n, z_contacts=2.0 * contacts / n, n_distant=distant)


def cluster_sizes() -> list[int]:
    """Sizes of the clusters of disks connected through contacts (periodic images included), largest first."""
    parent = {b.id: b.id for b in disks()}

    def root(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for i in O.interactions:
        if i.isReal and i.phys.isContact:
            r1, r2 = root(i.id1), root(i.id2)
            if r1 != r2:
                parent[r1] = r2
    sizes = {}
    for k in parent:
        r = root(k)
        sizes[r] = sizes.get(r, 0) + 1
    return sorted(sizes.values(), reverse=True)


def cluster_count() -> int:
    """Number of clusters of disks connected through contacts (periodic images included)."""
    return len(cluster_sizes())
