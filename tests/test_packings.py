"""Dense random packings on stiff and extreme parameters stay finite, planar and dissipative."""
import math

import numpy as np
import pytest
from yade import O, Vector3

import scene
import twodisks as td
from params import ContactLaw


def dense_packing(law, n_side=10, seed=1, safety=0.1, spacing=0.79):
    """n_side^2 disks of diameters uniform in [a/2, a] on a jittered triangular lattice.

    Lattice spacing 0.79 a in a periodic cell that fits it: solid fraction about 0.85,
    above jamming, with overlaps up to 0.2 a between the largest neighbours (a hard
    start, on purpose); random velocities of order V*.
    """
    rng = np.random.default_rng(seed)
    row = spacing * math.sqrt(3) / 2
    scene.periodic_cell(n_side * spacing, n_side * row)
    mat = scene.material(law)
    radii = rng.uniform(0.25, 0.5, n_side * n_side)
    for k, (i, j) in enumerate((i, j) for j in range(n_side) for i in range(n_side)):
        x = (i + 0.5 * (j % 2) + rng.uniform(-0.05, 0.05)) * spacing
        y = (j + rng.uniform(-0.05, 0.05)) * row
        scene.add_disk(x, y, radii[k], mat)
    for b in O.bodies:
        b.state.vel = Vector3(*rng.normal(0, 0.05, 2), 0)
        b.state.angVel = Vector3(0, 0, rng.normal(0, 0.1))
    O.engines = scene.engines(law, radii.min())
    O.dt = law.time_step(safety, 0.25)


def total_energy(law):
    u = sum(td.potential_energy(i.phys, law) for i in O.interactions if i.isReal)
    return td.kinetic_energy() + u


CASES = [
    pytest.param(ContactLaw(kappa=1e3), id="kappa=1e3"),
    pytest.param(ContactLaw(kappa=1e5), id="kappa=1e5"),
    pytest.param(ContactLaw(kappa=1e7), id="kappa=1e7"),
    pytest.param(ContactLaw(e_n=0.9), id="e_N=0.9"),
    pytest.param(ContactLaw(e_n=0.015, mur_over_a=0.005), id="RR"),
    pytest.param(ContactLaw.with_rolling_length(1.0), id="mu_R=0.5a,K_R=K_N a^2"),
    pytest.param(ContactLaw(cohesive=False, kappa=1e5), id="cohesionless"),
]


@pytest.mark.parametrize("law", CASES)
def test_dense_packing_stays_finite_planar_and_does_not_gain_energy(law):
    dense_packing(law)
    td.steps(1)
    e0 = total_energy(law)
    td.steps(3000)
    pos = np.array([b.state.pos for b in O.bodies])
    ang = np.array([b.state.angVel for b in O.bodies])
    assert np.isfinite(pos).all() and np.isfinite(ang).all()
    assert np.all(pos[:, 2] == 0) and np.all(ang[:, :2] == 0)
    assert sum(i.isReal for i in O.interactions) > 1.5 * len(O.bodies)  # dense (z > 3): the test is not vacuous
    e1 = total_energy(law)
    print(f"\nenergy {e0:.4e} -> {e1:.4e}")
    assert e1 <= e0 + 0.01 * abs(e0)  # dissipative law: mechanical energy can only decrease


def test_a_time_step_too_large_for_the_stiffest_case_is_caught():
    law = ContactLaw(kappa=1e7)
    dense_packing(law, safety=0.5)
    with pytest.raises(RuntimeError, match="breaks the rule"):
        td.steps(10)


def test_the_energy_check_would_see_an_unstable_time_step():
    """The invariant above can fail: with the guard relaxed, a step far beyond the rule gains energy."""
    law = ContactLaw(e_n=1.0, mu=0.0)  # no dissipation to mask the instability
    dense_packing(law, safety=2.0)
    next(e for e in O.engines if e.label == "guard").maxSafety = 10.0  # the guard would refuse this step; here we want to see why
    td.steps(1)
    e0 = total_energy(law)
    td.steps(300)
    assert not (total_energy(law) <= e0 + 0.01 * abs(e0))
