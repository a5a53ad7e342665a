"""The plugin's planar integrator (NewtonIntegrator2D) against YADE's NewtonIntegrator: the same bits for positions,
velocities and spins, in a periodic cell that the controller shrinks (the homothetic and convective terms act),
with frictional, rolling and adhesive contacts, with and without Cundall's damping; and YADE's integrator for what
the planar one does not handle."""
import numpy as np
import pytest
from yade import O
from yade.wrapper import ForceResetter, InsertionSortCollider, InteractionLoop, InteractionLoop2D, NewtonIntegrator, NewtonIntegrator2D

import compression
import preparation
from params import ContactLaw, Loading, Preparation

#: these tests are of the engines on YADE's containers (conftest.yade_engines)
pytestmark = pytest.mark.usefixtures("yade_engines")


def compress(yade_newton: bool, steps: int = 20000, damping: float = 0.0):
    """The cell-controller test's scene: a 120-disk fluid compressed to P* = 0.1 from rest, with the integrator's
    Cundall damping `damping`."""
    law, loading = ContactLaw(mur_over_a=0.005), Loading(i_a=0.5, cell_mass=1e-3, engine="yade")
    preparation.fluid_scene(law, Preparation(kind="type1", n=120, seed=11), loading)
    compression.set_pressure(0.1, loading)
    assert isinstance(O.engines[-1], NewtonIntegrator2D)
    if yade_newton:
        engines = list(O.engines)
        engines[-1] = NewtonIntegrator(damping=0.0, gravity=(0, 0, 0), label="newton")
        O.engines = engines
    compression.set_local_damping(damping)
    trace = []
    for _ in range(steps // 500):
        compression.advance(500)
        trace.append((O.cell.hSize[0, 0], O.cell.hSize[1, 1], sum(1 for i in O.interactions if i.isReal)))
    bodies = [b.state for b in O.bodies]
    return (np.array(trace), np.array([tuple(s.pos) for s in bodies]), np.array([tuple(s.vel) for s in bodies]),
            np.array([tuple(s.angVel) for s in bodies]), np.array([tuple(s.ori) for s in bodies]))


def test_the_planar_integrator_gives_yades_trajectory_bit_for_bit_without_turning_the_disks():
    trace, pos, vel, spin, ori = compress(yade_newton=False)
    O.reset()
    trace_ref, pos_ref, vel_ref, spin_ref, ori_ref = compress(yade_newton=True)
    assert trace[-1, 2] > 100 and trace[-1, 0] < 0.9 * trace[0, 0]  # compressed into contact
    assert np.abs(spin_ref[:, 2]).max() > 0  # the disks spin
    for ours, yades in ((trace, trace_ref), (pos, pos_ref), (vel, vel_ref), (spin, spin_ref)):
        assert np.array_equal(ours, yades)
    assert np.array_equal(ori, np.tile(ori[0], (len(ori), 1)))  # orientations untouched (all the initial one)
    assert not np.array_equal(ori_ref, ori)  # where YADE's integrator turns them


@pytest.mark.parametrize("damping", [0.7, 0.1])
def test_with_cundalls_damping_the_planar_integrator_still_gives_yades_trajectory(damping):
    """The quench's local damping (Loading.quench_local_damping) on the planar path: the same bits as YADE's, which
    applies it to the velocity relative to the cell's affine field, while the cell shrinks."""
    trace, pos, vel, spin, ori = compress(yade_newton=False, steps=10000, damping=damping)
    O.reset()
    trace_ref, pos_ref, vel_ref, spin_ref, _ = compress(yade_newton=True, steps=10000, damping=damping)
    O.reset()
    undamped = compress(yade_newton=False, steps=10000)
    assert trace[-1, 2] > 50 and not np.array_equal(pos, undamped[1])  # in contact, and the damping acted
    for ours, yades in ((trace, trace_ref), (pos, pos_ref), (vel, vel_ref), (spin, spin_ref)):
        assert np.array_equal(ours, yades)
    assert np.array_equal(ori, np.tile(ori[0], (len(ori), 1)))  # the planar path ran (YADE's turns the disks)


def test_what_the_planar_integrator_does_not_handle_goes_to_yades():
    """With gravity the step is YADE's own: a free disk falling, slowed by Cundall's damping, moves as under NewtonIntegrator."""
    from yade import utils

    runs = []
    for kind in (NewtonIntegrator2D, NewtonIntegrator):
        O.reset()
        b = utils.sphere((0, 0, 0), 0.5)
        b.state.blockedDOFs = "zXY"
        O.bodies.append(b)
        O.engines = [ForceResetter(), kind(damping=0.3, gravity=(0, -1, 0))]
        O.dt = 1e-3
        O.run(100, True)
        runs.append((tuple(b.state.pos), tuple(b.state.vel)))
    assert runs[0] == runs[1] and runs[0][1][1] < 0



def test_a_checkpoint_with_yades_engines_carries_on_the_same_under_the_plugins(tmp_path):
    """Checkpoints of older revisions hold YADE's InteractionLoop without DiagonalStressCb and its NewtonIntegrator:
    scene.upgrade_engines swaps the plugin's in."""
    import scene

    compress(yade_newton=True, steps=10000)
    O.engines = [scene.loop_like(e, InteractionLoop) if isinstance(e, InteractionLoop) else e for e in O.engines]
    next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks = []
    O.save(str(tmp_path / "old.yade.gz"))
    O.load(str(tmp_path / "old.yade.gz"))  # both from the checkpoint: a loaded scene re-sorts its interactions
    compression.advance(5000)
    under_yade = np.array([tuple(b.state.pos) for b in O.bodies]), O.cell.hSize[0, 0]
    O.load(str(tmp_path / "old.yade.gz"))
    assert scene.upgrade_engines() == ["DiagonalStressCb added", "InteractionLoop replaced by InteractionLoop2D",
                                       "NewtonIntegrator replaced by NewtonIntegrator2D"]
    assert scene.upgrade_engines() == [] and isinstance(O.engines[-1], NewtonIntegrator2D)
    compression.advance(5000)
    assert next(e for e in O.engines if isinstance(e, InteractionLoop2D)).onePassSteps == 5000
    assert np.array_equal(np.array([tuple(b.state.pos) for b in O.bodies]), under_yade[0]) and O.cell.hSize[0, 0] == under_yade[1]
    # the collider follows the new integrator (it keeps a reference to the one that tells it when to run)
    collider = next(e for e in O.engines if isinstance(e, InsertionSortCollider))
    assert collider.newton is not None and isinstance(collider.newton, NewtonIntegrator2D)


def test_after_the_upgrade_the_collider_still_finds_new_contacts(tmp_path):
    """A packing compressed further after the upgrade makes new contacts, and the trajectory stays YADE's: the
    collider must run again (it did not when it kept the replaced integrator: disks passed through each other)."""
    import scene
    from params import Loading

    compress(yade_newton=True, steps=4000)  # still loose: the next compression makes many contacts
    next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks = []
    O.save(str(tmp_path / "old.yade.gz"))
    runs = []
    for upgrade in (False, True):
        O.load(str(tmp_path / "old.yade.gz"))
        if upgrade:
            scene.upgrade_engines()
        collider = next(e for e in O.engines if isinstance(e, InsertionSortCollider))
        runs_before = collider.numAction
        compression.set_pressure(1.0, Loading(i_a=0.5, cell_mass=1e-3, engine="yade"))
        compression.advance(16000)
        runs.append((np.array([tuple(b.state.pos) for b in O.bodies]), sum(1 for i in O.interactions if i.isReal), collider.numAction - runs_before))
    assert runs[0][2] > 1000 and abs(runs[1][2] - runs[0][2]) <= 1  # the collider ran as often (once more or less: it looks for the integrator again)
    assert runs[1][1] == runs[0][1] and np.array_equal(runs[1][0], runs[0][0])
