"""Engine-free state files: written in YADE, read without it, consistent with the scene."""
import sys
from pathlib import Path

import numpy as np
import pytest
from yade import O, Vector3

import export
import measure
import scene
import twodisks as td
from params import ContactLaw
from test_packings import dense_packing

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "analysis"))
import balance  # noqa: E402
import state  # noqa: E402


def frozen_packing(law):
    dense_packing(law)
    td.steps(300)
    for b in O.bodies:  # held still: the last step's forces and the positions are of the same instant
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = b.state.vel * 0
        b.state.angVel = b.state.angVel * 0
    td.steps(1)


@pytest.mark.parametrize("law", [ContactLaw(mur_over_a=0.005), ContactLaw(cohesive=False)])
def test_state_file_round_trip_and_force_balance(law, tmp_path):
    frozen_packing(law)
    path = tmp_path / "s.npz"
    export.write(path, meta=dict(pressure=0.01, law="test"))
    s = state.load(path)
    assert s.meta == dict(pressure=0.01, law="test")
    assert len(s.radius) == len(O.bodies) and len(s.gap) == sum(i.isReal for i in O.interactions)
    assert (s.pos >= 0).all() and (s.pos[:, 0] < s.cell[0]).all() and (s.pos[:, 1] < s.cell[1]).all()
    # every disk's net force is the sum of its interactions' forces (a complete, correctly signed export)
    assert s.net_forces() == pytest.approx(s.force, abs=1e-9 * np.abs(s.force).max())
    # branch vectors: length = r1 + r2 + gap, along the normal
    length = np.linalg.norm(s.branch, axis=1)
    assert length == pytest.approx(s.radius[s.ids[:, 0]] + s.radius[s.ids[:, 1]] + s.gap, rel=1e-12)
    assert s.branch / length[:, None] == pytest.approx(s.normal, abs=1e-12)
    assert (s.contact == (s.gap < 0)).all()


def test_missing_state_file_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no state file"):
        state.load(tmp_path / "nothing.npz")


def test_the_state_file_alone_gives_yades_moments_stress_and_kinetic_energy(tmp_path):
    """balance.py recomputes from a state file what YADE measured in the scene: each disk's net moment (the plugin's
    torques in the ForceContainer), the stress of Eq. 2 (YADE's getStress, converted), the kinetic energy per grain
    (PlanarMeasure, from the bodies' masses and inertias).  And the moments obey the balance of angular momentum:
    their sum is minus the sum of the branch vectors' cross products with the pair forces, the antisymmetric part of
    the stress times the area (the contact point, the same for both disks, halfway across the gap)."""
    law = ContactLaw(mur_over_a=0.005)
    frozen_packing(law)
    rng = np.random.default_rng(3)
    for b in O.bodies:  # motion after the step: only the kinetic energy reads it
        b.state.vel = Vector3(*rng.normal(0, 0.01, 2), 0)
        b.state.angVel = Vector3(0, 0, rng.normal(0, 0.02))
    path = tmp_path / "s.npz"
    export.write(path)
    s = state.load(path)
    moments = balance.net_moments(s)
    assert np.abs(s.moment).max() > 1e-3 * np.abs(s.fn).max()  # friction and RR at work: the test can tell arms apart
    assert moments == pytest.approx(s.moment, abs=1e-9 * np.abs(s.moment).max())
    sigma = balance.stress_tensor(s)
    assert sigma == pytest.approx(np.array(scene.stress_2d()), rel=1e-9, abs=1e-12 * np.abs(sigma).max())
    area = s.cell[0] * s.cell[1]
    f = s.pair_forces()
    lever = s.branch[:, 0] * f[:, 1] - s.branch[:, 1] * f[:, 0]  # (l x F)_z of each pair
    assert s.moment.sum() == pytest.approx(-lever.sum(), abs=1e-12 * np.abs(lever).sum())
    assert -lever.sum() == pytest.approx(-area * (sigma[1, 0] - sigma[0, 1]), abs=1e-12 * np.abs(lever).sum())
    assert balance.kinetic_energy_per_grain(s) == pytest.approx(measure.kinetic_energy_per_grain(), rel=1e-12)
    assert balance.kinetic_energy_per_grain(s) > 0
