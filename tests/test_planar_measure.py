"""The equilibrium check's measures in C++ (PlanarMeasure) against their definitions (section II D 1), written
here in Python as measure.py had them, on a sheared periodic packing, and against hand values on two disks."""
import math
import random

import pytest
from yade import O, Matrix3, PlanarMeasure, Vector3

import scene
from params import ContactLaw


def sheared_packing():
    """64 disks on a jittered grid, touching, with random velocities and spins, in a cell deformed at a constant
    velocity gradient, after 30 steps of the study's engines."""
    law = ContactLaw(mur_over_a=0.005)
    rng = random.Random(5)
    scene.periodic_cell(8.0, 8.0)
    mat = scene.material(law)
    for i in range(8):
        for j in range(8):
            d = scene.add_disk(i + 0.5 + rng.uniform(-0.02, 0.02), j + 0.5 + rng.uniform(-0.02, 0.02), rng.uniform(0.45, 0.52), mat)
            O.bodies[d].state.vel = Vector3(rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2), 0)
            O.bodies[d].state.angVel = Vector3(0, 0, rng.uniform(-1e-2, 1e-2))
    O.engines = scene.engines(law, 0.45)
    O.dt = law.time_step(0.1, 0.45)
    O.cell.velGrad = Matrix3(-1e-3, 2e-4, 0, 0, -5e-4, 0, 0, 0, 0)
    O.run(30, True)


def python_kinetic_energy():
    grad = O.cell.velGrad
    e = 0.0
    for b in O.bodies:
        s = b.state
        u = s.vel - grad * s.pos
        e += 0.5 * s.mass * (u[0] ** 2 + u[1] ** 2) + 0.5 * s.inertia[2] * s.angVel[2] ** 2
    return e / len(O.bodies)


def python_drift():
    grad = O.cell.velGrad
    states = [b.state for b in O.bodies]
    m = sum(s.mass for s in states)
    drift = sum(((s.vel - grad * s.pos) * s.mass for s in states), Vector3()) / m
    drift[2] = 0.0
    return drift


def test_the_measures_are_their_definitions_on_a_sheared_packing():
    sheared_packing()
    forces = [O.forces.f(b.id) for b in O.bodies]
    moments = [O.forces.t(b.id)[2] for b in O.bodies]
    force, moment = PlanarMeasure.netLoadMaxima()
    assert force == max(math.sqrt(f[0] ** 2 + f[1] ** 2) for f in forces) and force > 0
    assert moment == max(abs(m) for m in moments) and moment > 0
    assert PlanarMeasure.kineticEnergyPerGrain() == pytest.approx(python_kinetic_energy(), rel=1e-14)
    expected_drift = python_drift()
    expected = [b.state.vel - expected_drift for b in O.bodies]
    drift = PlanarMeasure.removeDrift()
    assert drift == expected_drift and abs(drift[0]) > 0  # the same floating-point operations: the same bits
    assert [b.state.vel for b in O.bodies] == expected
    assert python_drift().norm() < 1e-16  # no momentum left relative to the cell's deformation


def test_two_disks_by_hand():
    """Masses m and 2m at rest in the cell's frame but for their own velocities: KE and drift in closed form."""
    law = ContactLaw()
    scene.periodic_cell(8.0, 8.0)
    mat = scene.material(law)
    a, b = scene.add_disk(2.0, 2.0, 0.5, mat), scene.add_disk(6.0, 6.0, 0.5 * math.sqrt(2), mat)
    O.cell.velGrad = Matrix3.Zero
    sa, sb = O.bodies[a].state, O.bodies[b].state
    assert sb.mass == pytest.approx(2 * sa.mass, rel=1e-12)
    sa.vel, sb.vel = Vector3(0.3, 0, 0), Vector3(0, -0.6, 0)
    sa.angVel, sb.angVel = Vector3(0, 0, 2.0), Vector3(0, 0, 0)
    m, i = sa.mass, sa.inertia[2]
    assert PlanarMeasure.kineticEnergyPerGrain() == pytest.approx((0.5 * m * 0.09 + 0.5 * i * 4 + 0.5 * 2 * m * 0.36) / 2, rel=1e-12)
    drift = PlanarMeasure.removeDrift()
    assert (drift[0], drift[1], drift[2]) == pytest.approx((0.3 / 3, -1.2 / 3, 0), abs=1e-15)
    assert sa.vel[0] * m + sb.vel[0] * 2 * m == pytest.approx(0, abs=1e-15) and sa.vel[1] + 2 * sb.vel[1] == pytest.approx(0, abs=1e-15)
    assert PlanarMeasure.stopFreeSpins() == 1 and sa.angVel[2] == 0  # no interaction: a's spin goes, b had none
