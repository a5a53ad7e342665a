"""CohPowderGuard: scenes that break the law's assumptions are refused, divergent runs stopped."""
import math

import pytest
from yade import O, Vector3
from yade.wrapper import Bo1_Sphere_Aabb, Ig2_Sphere_Sphere_ScGeom

import twodisks as td
from params import ContactLaw

#: every test on both engines (conftest.each_engine)
pytestmark = pytest.mark.usefixtures("each_engine")


def run_expecting(message):
    with pytest.raises(RuntimeError, match=message):
        td.steps(1)


def test_a_disk_free_to_leave_the_plane_is_refused():
    td.pair(ContactLaw(), -1e-5)
    O.bodies[1].state.blockedDOFs = "XY"
    run_expecting("not constrained to the xy plane")


def test_a_disk_off_the_plane_is_refused():
    td.pair(ContactLaw(), -1e-5)
    O.bodies[1].state.pos = O.bodies[1].state.pos + Vector3(0, 0, 1e-3)
    run_expecting("off the plane")


def test_sphere_inertia_is_refused():
    td.pair(ContactLaw(), -1e-5)
    s = O.bodies[1].state
    s.inertia = Vector3(1, 1, 0.4 * s.mass * 0.25)  # 2/5 m r^2 of a sphere
    run_expecting("not the disk inertia")


def test_sphere_mass_is_refused():
    td.pair(ContactLaw(), -1e-5)
    s = O.bodies[1].state
    s.mass = s.mass * 4 / 3 * 0.5  # a sphere's 4/3 pi r^3 rho instead of pi r^2 rho
    run_expecting("not the disk mass")


def test_a_time_step_above_the_rule_is_refused_before_any_step():
    law = ContactLaw.with_rolling_length(1.0)
    td.pair(law, -1e-5)
    O.dt = law.time_step(0.5, 0.5)
    run_expecting("breaks the rule")
    assert O.iter == 0


@pytest.mark.parametrize("each_engine", ["yade"], indirect=True)  # CohPowderEngine2D detects by the law's range itself
def test_detection_shorter_than_the_adhesion_range_is_refused(each_engine):
    law = ContactLaw()
    td.pair(law, 5e-4)
    for e in O.engines:
        if e.__class__.__name__ == "InsertionSortCollider":
            e.boundDispatcher.functors = [Bo1_Sphere_Aabb()]
    run_expecting("aabbEnlargeFactor")
    O.reset()
    td.pair(law, 5e-4)
    O.engines[2].geomDispatcher.functors = [Ig2_Sphere_Sphere_ScGeom()]
    run_expecting("interactionDetectionFactor")


def test_a_non_finite_velocity_stops_the_run():
    td.pair(ContactLaw(), -1e-5)
    O.bodies[1].state.vel = Vector3(math.nan, 0, 0)
    run_expecting("non-finite")


def test_runaway_kinetic_energy_stops_the_run():
    td.pair(ContactLaw(), 1e-2, max_kinetic_energy=1.0)
    O.bodies[1].state.vel = Vector3(3, 0, 0)  # 4.5 per grain on average
    run_expecting("exceeds maxKineticEnergy")
