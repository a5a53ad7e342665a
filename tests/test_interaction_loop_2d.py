"""The plugin's one-pass interaction loop (InteractionLoop2D) against YADE's InteractionLoop with the same functors:
the same bits for the trajectory and every contact's memory, in a periodic cell that the controller shrinks
(adhesive, frictional and rolling contacts made and broken), in two-disk collisions without a periodic cell, and
with functors it does not know (it hands the step to InteractionLoop); with and without its skipping of the
far pairs (non-real interactions that cannot have come in range since a visit found them out of range)."""
import numpy as np
import pytest
from yade import O
from yade.wrapper import ForceEngine, InteractionLoop, InteractionLoop2D

import compression
import preparation
import scene
import twodisks
from params import ContactLaw, Loading, Preparation

#: these tests are of the engines on YADE's containers (conftest.yade_engines)
pytestmark = pytest.mark.usefixtures("yade_engines")


def use_yades_loop() -> None:
    O.engines = [scene.loop_like(e, InteractionLoop) if isinstance(e, InteractionLoop) else e for e in O.engines]
    assert any(type(e) is InteractionLoop for e in O.engines)


def contacts() -> np.ndarray:
    """Every real interaction's ids and memory: normal, gap, shear increment, tangential force and rolling moment."""
    rows = []
    for i in O.interactions:
        if i.isReal:
            g, p = i.geom, i.phys
            rows.append((i.id1, i.id2, *g.normal, g.penetrationDepth, *g.shearInc, *g.contactPoint, p.ft, p.rollingMoment, p.gapRate, p.fn))
    return np.array(sorted(rows))


def compress(yade_loop: bool, steps: int = 20000, yade_engines: bool = False, push: bool = False, skip_far: bool = True,
             stats: dict | None = None):
    """The cell-controller test's scene: a 120-disk fluid compressed to P* = 0.1 from rest, with rolling resistance;
    with YADE's loop (same functors and callback), or with scene.yade_engines (YADE's loop and integrator);
    push: a ForceEngine pushes ten disks before the loop runs; skip_far: InteractionLoop2D.skipFarPairs;
    stats: filled with the loop's far_skips and the steps the collider ran (InteractionLoop's steps)."""
    law, loading = ContactLaw(mur_over_a=0.005), Loading(i_a=0.5, cell_mass=1e-3, engine="yade")
    preparation.fluid_scene(law, Preparation(kind="type1", n=120, seed=11), loading)
    compression.set_pressure(0.1, loading)
    assert any(type(e) is InteractionLoop2D for e in O.engines)
    if push:
        O.engines = O.engines[:1] + [ForceEngine(ids=list(range(10)), force=(0.05, -0.02, 0))] + O.engines[1:]
    if yade_loop:
        use_yades_loop()
    if yade_engines:
        assert scene.yade_engines() == ["InteractionLoop2D replaced by InteractionLoop without DiagonalStressCb",
                                        "NewtonIntegrator2D replaced by NewtonIntegrator"]
        assert scene.yade_engines() == []
    loop = next(e for e in O.engines if isinstance(e, InteractionLoop))
    if isinstance(loop, InteractionLoop2D):
        loop.skipFarPairs = skip_far
    trace = []
    for _ in range(steps // 500):
        compression.advance(500)
        trace.append((O.cell.hSize[0, 0], O.cell.hSize[1, 1], O.cell.velGrad[0, 0], sum(1 for i in O.interactions if i.isReal)))
    states = [b.state for b in O.bodies]
    assert getattr(loop, "onePassSteps", 0) == (0 if yade_loop or yade_engines else steps)  # ours took every step in one pass
    if stats is not None:
        stats.update(far_skips=getattr(loop, "farSkips", 0))
    return dict(trace=np.array(trace), pos=np.array([tuple(s.pos) for s in states]), vel=np.array([tuple(s.vel) for s in states]),
                spin=np.array([tuple(s.angVel) for s in states]), contacts=contacts())


def test_the_one_pass_loop_gives_yades_trajectory_and_contacts_bit_for_bit():
    stats, unskipped = {}, {}
    ours = compress(yade_loop=False, stats=stats)
    O.reset()
    yades = compress(yade_loop=True)
    O.reset()
    every_visit = compress(yade_loop=False, skip_far=False, stats=unskipped)
    assert ours["trace"][-1, 3] > 100 and ours["trace"][-1, 0] < 0.9 * ours["trace"][0, 0]  # compressed into contact
    c = ours["contacts"]
    assert np.abs(c[:, -4]).max() > 0 and np.abs(c[:, -3]).max() > 0  # tangential forces and rolling moments at work
    assert stats["far_skips"] > 20000 and unskipped["far_skips"] == 0  # far pairs skipped, on many steps
    for key in ours:
        assert np.array_equal(ours[key], yades[key]), key
        assert np.array_equal(ours[key], every_visit[key]), key


def test_with_forces_added_before_the_loop_it_is_still_yades_bit_for_bit():
    """The loop sums each disk's contact forces in its table and adds the sums to the ForceContainer, which gives
    YADE's bits only on a container that holds zeros; after another engine's forces it adds each contact's load
    itself."""
    ours = compress(yade_loop=False, steps=10000, push=True)
    O.reset()
    yades = compress(yade_loop=True, steps=10000, push=True)
    O.reset()
    unpushed = compress(yade_loop=False, steps=10000)
    assert not np.array_equal(ours["pos"], unpushed["pos"])  # the push acted
    for key in ours:
        assert np.array_equal(ours[key], yades[key]), key


def test_yades_loop_and_integrator_swapped_back_give_the_same_trajectory():
    """scene.yade_engines, the benchmarks' reference (make bench, make bench-stages): YADE's loop without the stress
    callback (the controller sums in a second pass) and YADE's integrator."""
    ours = compress(yade_loop=False, steps=10000)
    O.reset()
    yades = compress(yade_loop=False, steps=10000, yade_engines=True)
    for key in ours:
        assert np.array_equal(ours[key], yades[key]), key


def test_a_two_disk_collision_without_periodic_cell_is_yades():
    """Two adhesive disks thrown at each other, outside a periodic cell: they stick (kinetic energy below the
    adhesion's work), so the contact is made, loaded and held."""
    runs = []
    for yade_loop in (False, True):
        O.reset()
        law = ContactLaw(mur_over_a=0.005)
        i1, i2 = twodisks.pair(law, gap=5e-4)
        O.bodies[i1].state.vel, O.bodies[i2].state.vel = (1e-3, 2e-4, 0), (-1e-3, 0, 0)
        O.bodies[i2].state.angVel = (0, 0, 1e-3)
        assert not O.periodic
        if yade_loop:
            use_yades_loop()
        twodisks.steps(20000)
        assert yade_loop or O.engines[2].onePassSteps == 20000
        runs.append((np.array([tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]), contacts()))
    assert len(runs[0][1]) == 1 and runs[0][1][0, 5] > 0  # one contact, overlapping
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def test_a_far_pair_skipped_until_its_disks_meet_is_yades_collision():
    """Two disks 0.2 a apart close in on each other: the collider pairs them (their bounding boxes, enlarged by the
    Verlet distance, overlap), the loop finds them out of range and skips the pair until their motion could have
    brought them within range; the contact is then made and lost on the same steps, with the same bits, as YADE's
    loop does it, and as the loop does it when it visits every interaction."""
    runs = []
    for kind in ("skip", "visit", "yade"):
        O.reset()
        law = ContactLaw(mur_over_a=0.005)
        i1, i2 = twodisks.pair(law, gap=0.2)
        O.bodies[i1].state.vel, O.bodies[i2].state.vel = (0.2, 4e-3, 0), (-0.2, 0, 0)  # they meet after about 14000 steps
        if kind == "yade":
            use_yades_loop()
        loop = O.engines[2]
        if kind != "yade":
            loop.skipFarPairs = kind == "skip"
        made = []
        for _ in range(40):
            twodisks.steps(500)
            made.append(sum(1 for i in O.interactions if i.isReal))
        assert len(O.interactions.all()) == 1  # the pair was in the collider's list from the start
        runs.append((np.array([tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]), contacts(), made,
                     getattr(loop, "farSkips", 0)))
    skip, visit, yade = runs
    assert skip[2][0] == 0 and max(skip[2]) == 1  # apart at first, then in contact
    assert skip[3] > 10000 and visit[3] == 0  # skipped until they nearly met
    for other in (visit, yade):
        assert skip[2] == other[2] and np.array_equal(skip[0], other[0]) and np.array_equal(skip[1], other[1])


def test_a_step_with_other_functors_is_interactionloops_own():
    """With YADE's linear law the one-pass loop does not apply: the step is InteractionLoop's, the same as its own."""
    from yade import utils
    from yade.wrapper import FrictMat, Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack

    runs = []
    for kind in (InteractionLoop2D, InteractionLoop):
        O.reset()
        mat = O.materials.append(FrictMat(young=1e5, frictionAngle=0.4, density=1.0))
        for x in (0.0, 1.01):
            b = utils.sphere((x, 0, 0), 0.5, material=mat)
            b.state.blockedDOFs = "zXY"
            O.bodies.append(b)
        O.bodies[0].state.vel = (0.1, 0.02, 0)  # hits disk 1 after 1000 steps, off-centre
        loop = kind([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])
        O.engines = [e for e in scene.engines(ContactLaw(cohesive=False), 0.5, engine="yade") if not isinstance(e, InteractionLoop) and e.label != "guard"]
        O.engines = O.engines[:2] + [loop] + O.engines[2:]
        O.dt = 1e-4
        O.run(3000, True)
        assert getattr(loop, "onePassSteps", 0) == 0
        runs.append(np.array([tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]))
    assert runs[0][1, 3] > 0.05 and abs(runs[0][0, 8]) > 0  # disk 1 was hit, and friction turned disk 0
    assert np.array_equal(runs[0], runs[1])
