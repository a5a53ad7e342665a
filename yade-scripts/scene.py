"""Building YADE scenes of disks with the CohPowder contact law (run inside yade).

Only what a scene needs is put in it: distant detection only with adhesion (the
law skips the rolling spring by itself when mu_R = 0), no numerical damping in
the integrator (the contact viscosity is the only dissipation), and always the
CohPowderGuard, which refuses a non-planar scene or a time step that breaks
the rule, and stops a run that diverges.  Two sets of engines run the same law
(ENGINES): CohPowderEngine2D, the default, on flat arrays of its own, and the
plugin's engines on YADE's containers.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

from yade import Matrix3, O, utils
from yade.wrapper import (
    Bo1_Sphere_Aabb,
    CohPowderEngine2D,
    CohPowderGuard,
    CohPowderMat,
    DiagonalStressCb,
    ForceResetter,
    Ig2_Sphere_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    InteractionLoop2D,
    Ip2_CohPowderMat_CohPowderMat_CohPowderPhys,
    Law2_ScGeom_CohPowderPhys_Planar,
    NewtonIntegrator,
    NewtonIntegrator2D,
    PeriStressController2D,
    PeriTriaxController,
)

from params import ENGINES, ContactLaw


def material(law: ContactLaw) -> CohPowderMat:
    """The CohPowderMat of a ContactLaw, added to O.materials."""
    mat = CohPowderMat(label="powder", **law.material_values())
    O.materials.append(mat)
    return mat


def add_disk(x: float, y: float, radius: float, mat: CohPowderMat, fixed_dofs: str = "") -> int:
    """A disk in the plane z = 0, with the mass and inertia of a disk (unit thickness).

    fixed_dofs: further degrees of freedom to block (e.g. "xyZ" to drive the disk
    kinematically); z translation and x, y rotations are always blocked.
    """
    b = utils.sphere((x, y, 0.0), radius, material=mat)
    mass = mat.density * math.pi * radius**2
    b.state.mass = mass
    b.state.inertia = (mass * radius**2 / 4, mass * radius**2 / 4, mass * radius**2 / 2)
    b.state.blockedDOFs = "zXY" + fixed_dofs
    return O.bodies.append(b)


#: the engine of a scene built without naming one (tests set it to run a suite on either)
DEFAULT_ENGINE = "flat"

#: Verlet skin of CohPowderEngine2D [a]: its list holds the pairs whose perimeters are closer than the law's range plus this
SKIN = 0.05


def engines(law: ContactLaw, r_min: float, extra=(), check_period: int = 100, max_kinetic_energy: float = math.inf,
            engine: str | None = None) -> list:
    """The engine list of a CohPowder scene; extra engines (the cell controller) run after the guard, before the
    integrator.  engine (Loading.engine; DEFAULT_ENGINE if None): "flat", CohPowderEngine2D, the whole step on flat
    arrays of its own; "yade", the plugin's engines on YADE's containers (InsertionSortCollider, InteractionLoop2D,
    NewtonIntegrator2D)."""
    engine = DEFAULT_ENGINE if engine is None else engine
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    guard = CohPowderGuard(label="guard", checkPeriod=check_period, maxKineticEnergy=max_kinetic_energy)
    if engine == "flat":
        return [CohPowderEngine2D(label="engine", skin=SKIN), guard, *extra]
    f = law.detection_factor(r_min)
    bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=f) if law.cohesive else Bo1_Sphere_Aabb()
    ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=f) if law.cohesive else Ig2_Sphere_Sphere_ScGeom()
    return [
        ForceResetter(),
        InsertionSortCollider([bo1], verletDist=VERLET_DISTANCE),
        InteractionLoop2D([ig2], [Ip2_CohPowderMat_CohPowderMat_CohPowderPhys()], [Law2_ScGeom_CohPowderPhys_Planar()],
                          callbacks=[DiagonalStressCb()]),
        guard,
        *extra,
        NewtonIntegrator2D(damping=0.0, gravity=(0, 0, 0), label="newton"),
    ]


def integrator():
    """The engine that moves the disks: CohPowderEngine2D, or a NewtonIntegrator (its damping and prevVelGrad)."""
    return next(e for e in O.engines if isinstance(e, (CohPowderEngine2D, NewtonIntegrator)))


def flat_engine():
    """The scene's live CohPowderEngine2D, or None."""
    return next((e for e in O.engines if isinstance(e, CohPowderEngine2D) and not e.dead), None)


def steps(n: int) -> None:
    """n time steps in this thread: CohPowderEngine2D.advance (YADE's containers written after the last step only),
    or n calls of O.step."""
    engine = flat_engine()
    if engine is not None:
        engine.advance(n)
        return
    for _ in range(n):
        O.step()


def upgrade_engines() -> list[str]:
    """Give a scene saved by an older revision (a checkpoint) the plugin's engines, which keep its trajectory
    (each tested): PeriStressController2D in place of YADE's PeriTriaxController (set alike: the same
    equations), a DiagonalStressCb in the InteractionLoop (the cell's stress summed during the loop),
    InteractionLoop2D in place of YADE's InteractionLoop (the same functors: one pass per interaction), and
    NewtonIntegrator2D in place of YADE's NewtonIntegrator (its state carried over; the collider's cue, the
    largest displacement, is the same).  Returns what was changed."""
    changed = []
    engines = list(O.engines)
    for k, e in enumerate(engines):
        if isinstance(e, PeriTriaxController):
            engines[k] = PeriStressController2D(label=e.label, goal=(e.goal[0], e.goal[1]), maxStrainRate=(e.maxStrainRate[0], e.maxStrainRate[1]),
                                                mass=e.mass, growDamping=e.growDamping, dead=e.dead)
            O.engines = engines
            changed.append("PeriTriaxController replaced by PeriStressController2D")
    loop = next(e for e in O.engines if isinstance(e, InteractionLoop))
    if not any(isinstance(c, DiagonalStressCb) for c in loop.callbacks):
        loop.callbacks = list(loop.callbacks) + [DiagonalStressCb()]
        changed.append("DiagonalStressCb added")
    engines = list(O.engines)
    for k, e in enumerate(engines):
        if type(e) is InteractionLoop:
            engines[k] = loop_like(e)
            O.engines = engines
            changed.append("InteractionLoop replaced by InteractionLoop2D")
        if type(e) is NewtonIntegrator:
            engines[k] = integrator_like(e, NewtonIntegrator2D)
            O.engines = engines
            changed.append("NewtonIntegrator replaced by NewtonIntegrator2D")
    # The collider keeps (and saves in checkpoints) a reference to the integrator whose largest displacement tells it
    # when to run: left on a replaced one, it would never run again and new contacts would go undetected (a scene
    # upgraded by revision e462767 saved such a reference).  Reset, it finds the scene's integrator at its next run.
    for c in O.engines:
        if isinstance(c, InsertionSortCollider):
            c.newton = None
    return changed


def use_engines(law: ContactLaw, engine: str, r_min: float) -> list[str]:
    """Give the current scene (a loaded checkpoint) the engines of `engine` (one of ENGINES).  "yade": upgrade_engines
    (the same trajectory bit for bit).  "flat": CohPowderEngine2D in place of the resetter, collider, loop and
    integrator, keeping the cell controller (upgraded), the guard and the integrator's state (damping, the previous
    velocity gradient): the same physics, summed in another order.  Returns what was changed ([] if nothing)."""
    if engine == "yade":
        if flat_engine() is not None:
            raise ValueError("use_engines: this scene runs on CohPowderEngine2D; build it anew (restore.py) for YADE's containers")
        return upgrade_engines()
    if flat_engine() is not None:
        return []
    changed = upgrade_engines()
    old = list(O.engines)
    control = [e for e in old if isinstance(e, PeriStressController2D)]
    new = engines(law, r_min, extra=control, engine="flat")
    new[1] = next(e for e in old if isinstance(e, CohPowderGuard))  # the same object, its settings and its last check
    newton = next(e for e in old if isinstance(e, NewtonIntegrator))
    new[0].damping, new[0].prevVelGrad = newton.damping, newton.prevVelGrad
    O.engines = new
    return changed + [f"{', '.join(type(e).__name__ for e in old)} replaced by {', '.join(type(e).__name__ for e in new)}"]


def yade_engines() -> list[str]:
    """YADE's stock InteractionLoop (the same functors, without DiagonalStressCb: the cell's controller then sums its
    stress in a second pass, as YADE's PeriTriaxController does) and NewtonIntegrator in place of the plugin's, for
    benchmarks and tests: the same trajectory.  The controller stays the plugin's, which the stage functions of
    compression.py drive.  Returns what was changed."""
    changed = []
    engines = list(O.engines)
    for k, e in enumerate(engines):
        if isinstance(e, InteractionLoop) and (type(e) is not InteractionLoop or any(isinstance(c, DiagonalStressCb) for c in e.callbacks)):
            engines[k] = loop_like(e, InteractionLoop)
            engines[k].callbacks = [c for c in e.callbacks if not isinstance(c, DiagonalStressCb)]
            changed.append(f"{type(e).__name__} replaced by InteractionLoop without DiagonalStressCb")
        if type(e) is NewtonIntegrator2D:
            engines[k] = integrator_like(e, NewtonIntegrator)
            changed.append("NewtonIntegrator2D replaced by NewtonIntegrator")
    O.engines = engines
    for c in O.engines:  # the collider finds the new integrator at its next run
        if isinstance(c, InsertionSortCollider):
            c.newton = None
    return changed


def integrator_like(e, kind):
    """An integrator of the given kind (NewtonIntegrator2D or YADE's NewtonIntegrator) carrying on from e: its settings and
    the state it keeps between steps (the previous velocity gradient, the largest velocity the collider reads)."""
    return kind(damping=e.damping, gravity=e.gravity, label=e.label, dead=e.dead, prevVelGrad=e.prevVelGrad, maxVelocitySq=e.maxVelocitySq,
                warnNoForceReset=e.warnNoForceReset)


def loop_like(loop, kind=InteractionLoop2D):
    """An interaction loop of the given kind (the plugin's one-pass loop, or YADE's) with the functors and
    callbacks of `loop` (the same objects)."""
    return kind(loop.geomDispatcher.functors, loop.physDispatcher.functors, loop.lawDispatcher.functors, callbacks=loop.callbacks,
                label=loop.label, dead=loop.dead, ompThreads=loop.ompThreads)


#: the collider's Verlet distance [a] (YADE's default, half the smallest radius of the
#: study, but fixed so that a disk of diameter a always spans 1.25 a with it)
VERLET_DISTANCE = 0.125

#: out-of-plane cell length [a].  YADE's periodic collider and the cell controllers
#: refuse a cell shorter than 2.1 times the largest bounding-box span in any
#: direction, z included: a disk of diameter a with the collider's default Verlet
#: distance (half the smallest radius on each side) spans 1.25 a, so 2.1 x 1.25 =
#: 2.625 a at least.  Lz only enters the stress conversions.
OUT_OF_PLANE = 3.0


def periodic_cell(l1: float, l2: float, lz: float = OUT_OF_PLANE) -> None:
    """A rectangular periodic cell L1 x L2 in the plane (and lz along z)."""
    O.periodic = True
    O.cell.hSize = Matrix3(l1, 0, 0, 0, l2, 0, 0, 0, lz)


def stress_2d():
    """The 2D stress tensor (force per unit length), compression positive, as a 2x2 list.

    YADE's getStress divides sum(F2 (x) (x1 - x2)) by the cell volume L1 L2 Lz and
    counts tension positive; Eq. 2 of the paper divides sum(F_ij (x) r_ij) by the
    area L1 L2, compression positive: sigma_2D = -Lz sigma_YADE.
    """
    s = utils.getStress()
    lz = O.cell.hSize[2, 2]
    return [[-lz * s[i, j] for j in range(2)] for i in range(2)]


def yade_stress(p_2d: float) -> float:
    """The YADE (3D, tension positive) stress that stands for the 2D pressure p_2d."""
    return -p_2d / O.cell.hSize[2, 2]


def save(path: Path) -> None:
    """O.save to path, replaced whole: a kill while saving leaves the previous file."""
    tmp = Path(path).with_suffix(".part.gz")
    O.save(str(tmp))
    os.replace(tmp, path)
