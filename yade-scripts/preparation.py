"""The initial states of section II C (run inside yade).

  fluid_scene     the hard-disk fluid at Phi_I in a fixed periodic cell, velocities zero;
  maxwellian      type 2: Maxwellian velocities of mean quadratic velocity V0 (Eq. 3),
                  zero total momentum (nothing would damp a drift of the centre of mass);
  aggregate       type 2: free evolution in the fixed cell until all disks form one
                  cluster (connectivity through contacts, across the periodic boundaries).
Type 1 and cohesionless samples then go straight to pressure control
(compression.equilibrate at the first pressure), type 2 ones first through P = 0.
"""
from __future__ import annotations

import math

import numpy as np
from yade import O, Vector3

import compression
import fluid
import measure
import pause
import scene
from params import ContactLaw, Loading, Preparation

#: smallest disk radius of diameters uniform in [a/2, a]: sets the time step and the
#: detection range, whatever the radii drawn (so that seeds share the numerics)
R_MIN = 0.25


def fluid_scene(law: ContactLaw, prep: Preparation, loading: Loading) -> np.random.Generator:
    """Build the scene: fluid, material, engines (cell controller idle), time step. Returns the rng for what follows."""
    rng = np.random.default_rng(prep.seed)
    f = fluid.hard_disk_fluid(prep.n, prep.phi_i, rng, d_min=2 * R_MIN, d_max=1.0)
    disk_scene(law, loading, f.box, f.positions, f.radii)
    return rng


def disk_scene(law: ContactLaw, loading: Loading, box, positions, radii):
    """A new scene: disks at rest in the periodic cell box (L1, L2 or L1, L2, Lz), the study's
    engines (cell controller idle) and time step.  Returns the material."""
    O.reset()
    scene.periodic_cell(*(float(v) for v in box))
    mat = scene.material(law)
    for (x, y), r in zip(positions, radii):
        scene.add_disk(float(x), float(y), float(r), mat)
    O.engines = scene.engines(law, R_MIN, extra=[compression.controller(loading)], engine=loading.engine)
    O.dt = law.time_step(loading.dt_safety, R_MIN)
    return mat


def maxwellian(v0: float, rng: np.random.Generator) -> None:
    """Velocity components Gaussian, total momentum zero, then scaled so that <|v|^2> = V0^2 exactly."""
    bodies = measure.disks()
    v = rng.normal(size=(len(bodies), 2))
    m = np.array([b.state.mass for b in bodies])
    v -= (m[:, None] * v).sum(axis=0) / m.sum()
    v *= v0 / math.sqrt((v**2).sum(axis=1).mean())
    for b, (vx, vy) in zip(bodies, v):
        b.state.vel = Vector3(float(vx), float(vy), 0)


def clusters_text(sizes: list[int]) -> str:
    """The aggregation's progress: the number of clusters and, when few are left, their sizes (a small cluster far
    from the rest can take thousands of T0 to drift into it)."""
    if len(sizes) == 1:
        return "1 cluster"
    return f"{len(sizes)} clusters" + (f" ({' + '.join(map(str, sizes))} disks)" if len(sizes) <= 4 else f" (the largest {sizes[0]} disks)")


def aggregate(loading: Loading, label: str = "aggregation", pauses: pause.Pauses = pause.NONE) -> None:
    """Run in the fixed cell until one cluster remains; pauses: see compression.equilibrate."""
    what = "aggregation into a single cluster"
    state = compression.resumed(pauses, what)
    if state is None:
        compression.fix_cell()
        compression.quench(loading, False)  # the paper's law: normal viscosity only
    interval = max(1, round(loading.check_interval / O.dt))
    progress = compression.Progress(label)
    counts = {}

    def one_cluster():
        counts["sizes"] = measure.cluster_sizes()
        return len(counts["sizes"]) == 1, len(counts["sizes"])

    compression.run_checking(one_cluster, interval, round(loading.aggregation_time / O.dt), what,
                             lambda: progress(clusters_text(counts["sizes"])), pauses=pauses,
                             pause_steps=round(loading.pause_interval / O.dt), state=state)
