"""The plugin's cell controller (PeriStressController2D) against YADE's PeriTriaxController."""
import numpy as np
import pytest
from yade import O
from yade.wrapper import DiagonalStressCb, InteractionLoop

import compression
import preparation
import scene
from params import ContactLaw, Loading, Preparation

#: these tests are of the engines on YADE's containers (conftest.yade_engines)
pytestmark = pytest.mark.usefixtures("yade_engines")


def compress(reference: bool, steps: int = 20000, callback: bool = True):
    """A 120-disk fluid (Phi 0.36) under P* = 0.1 from rest: the cell shrinks at its strain-rate
    limit (I_a = 0.5, ten times the study's, and a light cell, to be quick), contacts form, the stress passes the
    goal (the cell's equation of motion acts)."""
    law, loading = ContactLaw(mur_over_a=0.005), Loading(i_a=0.5, cell_mass=1e-3, engine="yade")
    preparation.fluid_scene(law, Preparation(kind="type1", n=120, seed=11), loading)
    compression.set_pressure(0.1, loading)
    if not callback:  # the controller sums its stress in a second pass over the interactions
        next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks = []
    if reference:
        k = next(j for j, e in enumerate(O.engines) if e.label == "triax")
        engines = list(O.engines)
        engines[k] = compression.reference_controller(engines[k])
        O.engines = engines
    cell, contacts = [], []
    for _ in range(steps // 100):
        compression.advance(100)
        cell.append((O.cell.hSize[0, 0], O.cell.hSize[1, 1], O.cell.velGrad[0, 0], O.cell.velGrad[1, 1]))
        contacts.append(sum(1 for i in O.interactions if i.isReal))
    pos = np.array([tuple(b.state.pos) for b in O.bodies])
    return np.array(cell), np.array(contacts), pos


def test_the_plugin_cell_follows_the_trajectory_of_yades_periTriaxController_bit_for_bit():
    cell, contacts, pos = compress(reference=False)
    O.reset()
    cell_ref, contacts_ref, pos_ref = compress(reference=True)
    assert contacts[-1] > 100 and cell[-1, 0] < 0.9 * cell[0, 0]  # the packing was compressed into contact
    assert np.array_equal(cell, cell_ref) and np.array_equal(contacts, contacts_ref) and np.array_equal(pos, pos_ref)


def test_the_stress_summed_during_the_interaction_loop_gives_the_second_passs_trajectory_bit_for_bit():
    cell, contacts, pos = compress(reference=False)
    cb = next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks[0]
    assert isinstance(cb, DiagonalStressCb) and cb.iter == O.iter - 1  # it ran in the last step
    O.reset()
    cell_2, contacts_2, pos_2 = compress(reference=False, callback=False)
    assert np.array_equal(cell, cell_2) and np.array_equal(contacts, contacts_2) and np.array_equal(pos, pos_2)


def test_the_stress_callback_is_idle_while_the_cell_is_fixed():
    law, loading = ContactLaw(mur_over_a=0.005), Loading(i_a=0.5, cell_mass=1e-3, engine="yade")
    preparation.fluid_scene(law, Preparation(kind="type1", n=120, seed=11), loading)  # the controller idle (dead)
    cb = next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks[0]
    compression.advance(10)
    assert cb.iter == -1  # nothing summed in a fixed cell
    compression.set_pressure(0.1, loading)
    compression.advance(10)
    assert cb.iter == O.iter - 1


def test_the_plugin_cell_stress_is_yades_stress_and_a_collapsing_cell_is_stopped():
    from yade import utils

    compress(reference=False, steps=20000)
    c = compression.the_controller()
    newton = next(e for e in O.engines if e.label == "newton")
    newton.dead = True
    O.step()  # forces, and the controller's stress, at the positions getStress sees
    newton.dead = False
    O.forces.f(0, True)  # what Newton would have done: sync the force container (restore.py says why)
    s = utils.getStress()
    assert s[0, 0] < 0 and s[1, 1] < 0  # compressive contacts
    assert c.stress[0] == pytest.approx(s[0, 0], rel=1e-12, abs=0) and c.stress[1] == pytest.approx(s[1, 1], rel=1e-12, abs=0)
    c.goal = (-1e9, -1e9)  # an absurd pressure, at a strain rate the disks cannot resist: the cell shrinks through them
    c.maxStrainRate = (50.0, 50.0)
    with pytest.raises(RuntimeError, match="smaller than 2.1 times the largest body span|CohPowderGuard"):
        compression.advance(100000)


def test_a_checkpoint_with_yades_controller_carries_on_the_same_under_the_plugins(tmp_path):
    """Checkpoints of older revisions hold PeriTriaxController: scene.upgrade_engines swaps it."""
    compress(reference=True, steps=10000)
    O.save(str(tmp_path / "old.yade.gz"))
    O.load(str(tmp_path / "old.yade.gz"))  # both from the checkpoint: a loaded scene re-sorts its interactions
    compression.advance(5000)
    under_yade = np.array([tuple(b.state.pos) for b in O.bodies]), O.cell.hSize[0, 0]
    O.load(str(tmp_path / "old.yade.gz"))
    assert scene.upgrade_engines() == ["PeriTriaxController replaced by PeriStressController2D"] and scene.upgrade_engines() == []
    compression.advance(5000)
    assert np.array_equal(np.array([tuple(b.state.pos) for b in O.bodies]), under_yade[0]) and O.cell.hSize[0, 0] == under_yade[1]


def test_disks_passing_through_each_other_stop_the_stage_with_a_clear_message():
    """With no contact ever detected (the collider switched off) the fluid is compressed through itself: the stage
    stops once Phi exceeds what any packing of these disks reaches, instead of going on with overlapping disks."""
    from yade.wrapper import InsertionSortCollider

    law, loading = ContactLaw(mur_over_a=0.005), Loading(i_a=0.5, cell_mass=1e-3, engine="yade")
    preparation.fluid_scene(law, Preparation(kind="type1", n=120, seed=11), loading)
    compression.advance(10)
    next(e for e in O.engines if isinstance(e, InsertionSortCollider)).dead = True
    for i in O.interactions:  # nothing holds the disks apart any more
        O.interactions.erase(i.id1, i.id2)
    with pytest.raises(RuntimeError, match="solid fraction [0-9.]+ above 0.95 .* the disks pass through each other"):
        compression.equilibrate(0.1, loading, label="test", max_time=5000)
