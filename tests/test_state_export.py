"""Engine-free state files: written in YADE, read without it, consistent with the scene."""
import sys
from pathlib import Path

import numpy as np
import pytest
from yade import O

import export
import twodisks as td
from params import ContactLaw
from test_packings import dense_packing

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "analysis"))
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
