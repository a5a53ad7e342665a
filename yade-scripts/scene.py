"""Building YADE scenes of disks with the CohPowder contact law (run inside yade).

Only what a scene needs is put in it: distant detection only with adhesion (the
law skips the rolling spring by itself when mu_R = 0), no numerical damping in
the integrator (the contact viscosity is the only dissipation), and always the
CohPowderGuard, which refuses a non-planar scene or a time step that breaks
the rule, and stops a run that diverges.
"""
from __future__ import annotations

import math

from yade import O, utils
from yade.wrapper import (
    Bo1_Sphere_Aabb,
    CohPowderGuard,
    CohPowderMat,
    ForceResetter,
    Ig2_Sphere_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    Ip2_CohPowderMat_CohPowderMat_CohPowderPhys,
    Law2_ScGeom_CohPowderPhys_Planar,
    NewtonIntegrator,
)

from params import DENSITY, ContactLaw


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


def engines(law: ContactLaw, r_min: float, extra=(), check_period: int = 100, max_kinetic_energy: float = math.inf) -> list:
    """The engine list of a CohPowder scene; extra engines run after the guard, before the integrator."""
    f = law.detection_factor(r_min)
    bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=f) if law.cohesive else Bo1_Sphere_Aabb()
    ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=f) if law.cohesive else Ig2_Sphere_Sphere_ScGeom()
    return [
        ForceResetter(),
        InsertionSortCollider([bo1]),
        InteractionLoop([ig2], [Ip2_CohPowderMat_CohPowderMat_CohPowderPhys()], [Law2_ScGeom_CohPowderPhys_Planar()]),
        CohPowderGuard(label="guard", checkPeriod=check_period, maxKineticEnergy=max_kinetic_energy),
        *extra,
        NewtonIntegrator(damping=0.0, gravity=(0, 0, 0), label="newton"),
    ]


def disk_mass(radius: float) -> float:
    return DENSITY * math.pi * radius**2
