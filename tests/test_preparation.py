"""Preparations (section II C) and the in-scene measurements of the compression program."""
import math

import numpy as np
import pytest
from yade import O, Vector3

import compression
import measure
import preparation
import scene
import twodisks as td
from equilibrium import Tolerances
from params import ContactLaw, Loading, Preparation


def test_maxwellian_velocities_have_the_mean_quadratic_velocity_and_no_momentum():
    law = ContactLaw()
    rng = preparation.fluid_scene(law, Preparation(kind="type2", n=300, seed=5), Loading())
    v0 = 9.5 * law.velocity_scale()
    preparation.maxwellian(v0, rng)
    v = np.array([[b.state.vel[0], b.state.vel[1]] for b in O.bodies])
    m = np.array([b.state.mass for b in O.bodies])
    assert math.sqrt((v**2).sum(axis=1).mean()) == pytest.approx(v0, rel=1e-12)  # Eq. 3: V0 = 9.5 V*
    assert np.abs((m[:, None] * v).sum(axis=0)).max() < 1e-12 * m.sum() * v0
    # components Gaussian with variance V0^2 / 2: the kurtosis of a Gaussian is 3
    k = ((v - v.mean(axis=0)) ** 4).mean(axis=0) / v.var(axis=0) ** 2
    assert np.all(np.abs(k - 3) < 0.8)


def test_the_fluid_scene_has_disk_masses_and_the_time_step_rule():
    law = ContactLaw(mur_over_a=0.005)
    preparation.fluid_scene(law, Preparation(kind="type1", n=50, seed=2), Loading(dt_safety=0.1))
    assert len(O.bodies) == 50 and measure.solid_fraction() == pytest.approx(0.36, rel=1e-9)
    assert O.dt == pytest.approx(law.time_step(0.1, 0.25))
    td.steps(1)  # the guard accepts the scene (planar, disk masses, dt)


def two_disks_across_the_boundary(gap):
    """Disks of radius 0.5 at x = 0.2 and x = L - 0.3 - gap, touching through the periodic boundary when gap < 0."""
    law = ContactLaw()
    scene.periodic_cell(6.0, 6.0)
    mat = scene.material(law)
    scene.add_disk(0.2, 3.0, 0.5, mat)
    scene.add_disk(6.0 - 0.8 - gap, 3.0, 0.5, mat)
    scene.add_disk(3.0, 3.0, 0.5, mat)  # a third one, alone
    O.engines = scene.engines(law, 0.5, extra=[compression.controller(Loading())])
    O.dt = law.time_step(0.1, 0.5)
    td.steps(1)


@pytest.mark.parametrize("gap,clusters", [(-1e-6, 2), (5e-4, 3)])
def test_clusters_are_counted_through_contacts_across_the_periodic_boundary(gap, clusters):
    two_disks_across_the_boundary(gap)
    assert measure.cluster_count() == clusters  # a distant attraction (gap < D0) does not connect


def test_aggregation_stops_at_one_cluster():
    law = ContactLaw()
    lo = Loading(aggregation_time=3000)
    rng = preparation.fluid_scene(law, Preparation(kind="type2", n=30, seed=1), lo)
    preparation.maxwellian(9.5 * law.velocity_scale(), rng)
    assert measure.cluster_count() == 30
    preparation.aggregate(lo)
    assert measure.cluster_count() == 1
    assert all(O.cell.velGrad[i, i] == 0 for i in range(3))  # the cell stayed fixed


def equilibrated_pair():
    """Two disks bonded at the equilibrium overlap F0 / K_N, at rest, in a large cell at P = 0."""
    law = ContactLaw()
    scene.periodic_cell(8.0, 8.0)
    mat = scene.material(law)
    h0 = 1.0 / law.kappa
    scene.add_disk(3.0, 4.0, 0.5, mat)
    scene.add_disk(4.0 - h0, 4.0, 0.5, mat)
    O.engines = scene.engines(law, 0.5, extra=[compression.controller(Loading())])
    O.dt = law.time_step(0.1, 0.5)
    td.steps(1)


def test_each_equilibrium_criterion_flags_its_own_violation():
    tol = Tolerances()
    equilibrated_pair()
    r = measure.current_residuals(0.0, 1.0)
    assert r.equilibrated(tol), r
    # (4) kinetic energy: a common velocity costs no force, only kinetic energy (per grain)
    for b in O.bodies:
        b.state.vel = Vector3(1e-3, 0, 0)
    td.steps(1)
    ratios = measure.current_residuals(0.0, 1.0).ratios(tol)
    assert ratios["kinetic"] > 1 and ratios["force"] < 1 and ratios["moment"] < 1
    # (1) force: an overlap of 1.1 h0 leaves 0.1 F0 unbalanced on each disk
    O.reset(); equilibrated_pair()
    O.bodies[1].state.pos = O.bodies[1].state.pos - Vector3(1e-6, 0, 0)
    td.steps(1)
    ratios = measure.current_residuals(0.0, 1.0).ratios(tol)
    assert ratios["force"] > 1
    # (2) moment: a rolling spring turned by 1e-3 rad
    O.reset()
    law = ContactLaw(mur_over_a=0.005)
    scene.periodic_cell(8.0, 8.0)
    mat = scene.material(law)
    scene.add_disk(3.0, 4.0, 0.5, mat)
    scene.add_disk(4.0 - 1e-5, 4.0, 0.5, mat)
    O.engines = scene.engines(law, 0.5, extra=[compression.controller(Loading())])
    O.dt = law.time_step(0.1, 0.5)
    O.bodies[1].state.angVel = Vector3(0, 0, 1e-3 / O.dt)
    td.steps(1)
    O.bodies[1].state.angVel = Vector3(0, 0, 0)
    td.steps(1)
    ratios = measure.current_residuals(0.0, 1.0).ratios(tol)
    assert ratios["moment"] > 1
    # (3) stress: the same bonded pair carries no stress, so P* = 0.01 is not met
    O.reset(); equilibrated_pair()
    ratios = measure.current_residuals(0.01, 1.0).ratios(tol)
    assert ratios["stress"] > 1 and ratios["force"] < 1


def test_the_strain_rate_never_exceeds_the_inertia_parameter_limit():
    law = ContactLaw()
    lo = Loading(i_a=0.05)
    preparation.fluid_scene(law, Preparation(kind="type1", n=40, seed=1), lo)
    compression.set_pressure(1.0, lo)  # P* = 1: the cell (as heavy as the disks) reaches the limit within 1.5 T0
    rates = []
    for _ in range(500):
        td.steps(50)
        rates.append(max(abs(O.cell.velGrad[0, 0]), abs(O.cell.velGrad[1, 1])))
    assert max(rates) == pytest.approx(0.05, rel=1e-9)  # eps_dot_max T0 = I_a, reached, never passed
    assert O.cell.velGrad[2, 2] == 0 and O.cell.hSize[2, 2] == scene.OUT_OF_PLANE


@pytest.mark.parametrize("gap,sizes", [(-1e-6, [2, 1]), (5e-4, [1, 1, 1])])
def test_cluster_sizes_count_the_disks_of_each_cluster_largest_first(gap, sizes):
    two_disks_across_the_boundary(gap)
    assert measure.cluster_sizes() == sizes
    assert preparation.clusters_text(sizes) == f"{len(sizes)} clusters ({' + '.join(map(str, sizes))} disks)"


def test_the_aggregations_progress_names_the_sizes_of_the_last_clusters_only():
    assert preparation.clusters_text([1389, 11]) == "2 clusters (1389 + 11 disks)"
    assert preparation.clusters_text([1000, 300, 50, 30, 20]) == "5 clusters (the largest 1000 disks)"
    assert preparation.clusters_text([1400]) == "1 cluster"
