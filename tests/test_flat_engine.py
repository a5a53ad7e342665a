"""CohPowderEngine2D (the whole step on flat arrays) against the plugin's engines on YADE's containers, which match
YADE's stock engines bit for bit (test_interaction_loop_2d.py, test_newton_2d.py): small compressed scenes that part
by rounding alone, two-disk collisions to rounding, the same bits whatever the list's skin and however a run is cut
(steps, checkpoints), a deterministic result for a given thread count, the scenes it cannot take refused by name,
and what a scene does not need left out.

The two engines sum each disk's contact forces in another order, so their trajectories part by rounding, which a
compressed packing amplifies (its rearrangements are chaotic): the reference is how fast YADE's own trajectory parts
from itself when every position is moved by one ulp."""
import math

import numpy as np
import pytest
from yade import O, Vector3, utils
from yade.wrapper import ForceEngine, FrictMat

import compression
import preparation
import scene
import twodisks as td
from params import ContactLaw, Loading, Preparation

#: the laws of the small scenes: cohesive and cohesionless, with and without rolling resistance
LAWS = {"cohesive": ContactLaw(), "cohesive-RR": ContactLaw(mur_over_a=0.005),
        "cohesionless": ContactLaw(cohesive=False), "cohesionless-RR": ContactLaw(cohesive=False, mur_over_a=0.005)}

#: how much sooner (in checkpoints of 500 steps) than YADE's engines kicked by one ulp CohPowderEngine2D may part from
#: them by 1e-9 a; measured 2026-12-25 on these scenes: the same checkpoint to one sooner (the kicks themselves differ by
#: up to four), the differences growing alike from 1e-15 a to 1e-9 (cohesive) or 1e-3 a (cohesionless, whose
#: collisions are chaotic) over 10^4 steps
SOONER = 2


def compress(name: str, engine: str, steps: int = 10000, n: int = 100, skin: float | None = None, threads: int = 0, cut=None,
             kick: str = ""):
    """A fluid of n disks compressed by the cell controller (P* = 0.1, or P / K_N = 1e-5 without adhesion) from
    rest, on `engine`; returns the cell's trace and the positions every 500 steps, the final positions, velocities,
    spins and the real interactions.  cut: a function (steps done) -> how to take the next 500 steps, for the pieces
    tests; kick "x" or "y": every position moved by one ulp along x (up) or y (down) before the first step."""
    law = LAWS[name]
    kind = "type1" if law.cohesive else "cohesionless"
    loading = Loading(i_a=0.5, cell_mass=1e-3, engine=engine)
    preparation.fluid_scene(law, Preparation(kind=kind, n=n, seed=11), loading)
    compression.set_pressure(0.1 if law.cohesive else 1e-5 * law.kappa, loading)
    for b in O.bodies if kick else ():
        x, y, z = b.state.pos
        b.state.pos = Vector3(math.nextafter(x, math.inf), y, z) if kick == "x" else Vector3(x, math.nextafter(y, -math.inf), z)
    flat = scene.flat_engine()
    assert (flat is not None) == (engine == "flat")
    if flat is not None:
        if skin is not None:
            flat.skin = skin
        flat.threads = threads
    trace, path = [], []
    for done in range(0, steps, 500):
        (cut(done) if cut else scene.steps)(500)
        trace.append((O.cell.hSize[0, 0], O.cell.hSize[1, 1], sum(1 for i in O.interactions if i.isReal)))
        path.append([tuple(b.state.pos) for b in O.bodies])
    states = [b.state for b in O.bodies]
    rows = sorted((i.id1, i.id2, i.phys.ft, i.phys.rollingMoment, i.phys.gapRate, i.phys.fn, i.geom.penetrationDepth)
                  for i in O.interactions if i.isReal)
    return dict(trace=np.array(trace), path=np.array(path), pos=np.array([tuple(s.pos) for s in states]),
                vel=np.array([tuple(s.vel) for s in states]), spin=np.array([s.angVel[2] for s in states]), contacts=np.array(rows),
                engine=flat)


@pytest.mark.parametrize("name", LAWS)
def test_small_scenes_part_from_the_engines_on_yades_containers_by_rounding_alone(name):
    """100 disks compressed from a fluid for 10^4 steps: CohPowderEngine2D and the engines on YADE's containers agree to
    rounding at first and part as the packing's chaos amplifies it, no faster than YADE's engines part from themselves
    when every position is moved by one ulp."""
    flat = compress(name, "flat")
    O.reset()
    yade = compress(name, "yade")
    kicked = []
    for kick in ("x", "y"):
        O.reset()
        kicked.append(compress(name, "yade", kick=kick))
    assert flat["trace"][-1, 2] > 10 and flat["trace"][-1, 0] < 0.85 * flat["trace"][0, 0]  # compressed into contact
    apart = lambda run: np.abs(run["path"] - yade["path"]).max(axis=(1, 2))  # noqa: E731
    parted = lambda d: int(np.argmax(d > 1e-9)) if (d > 1e-9).any() else len(d)  # noqa: E731
    engines, rounding = apart(flat), [apart(k) for k in kicked]
    print(f"{name}: engines apart by " + " ".join(f"{d:.0e}" for d in engines)
          + "".join("\n  one ulp kicked: " + " ".join(f"{d:.0e}" for d in r) for r in rounding))
    assert engines[:3].max() < 1e-12  # rounding at first
    assert parted(engines) >= min(map(parted, rounding)) - SOONER
    close = engines < 1e-9  # while the trajectories are that close, the same interactions made and broken
    assert np.array_equal(flat["trace"][close, 2], yade["trace"][close, 2])


def test_two_disk_collisions_agree_to_rounding():
    """Adhesive, frictional and rolling contact made and broken by a glancing collision: the same numbers on both engines."""
    runs = {}
    for engine in scene.ENGINES:
        i1, i2 = td.pair(ContactLaw(mur_over_a=0.005, e_n=0.5), 0.01, engine=engine)
        O.bodies[i1].state.vel, O.bodies[i2].state.vel = Vector3(0.05, 0.004, 0), Vector3(-0.05, 0, 0)
        O.bodies[i2].state.angVel = Vector3(0, 0, 0.3)
        trace = []
        for _ in range(200):
            td.steps(100)
            p = td.phys(i1, i2)
            trace.append([*O.bodies[i1].state.pos, *O.bodies[i2].state.vel, O.bodies[i2].state.angVel[2],
                          *((p.fn, p.ft, p.rollingMoment) if p else (0, 0, 0))])
        runs[engine] = np.array(trace)
    assert np.abs(runs["flat"][:, 6:]).max() > 1e-3  # the contact carried loads
    assert np.allclose(runs["flat"], runs["yade"], rtol=1e-9, atol=1e-12)


def test_a_run_cut_into_pieces_or_saved_and_loaded_gives_the_same_bits(tmp_path):
    whole = compress("cohesive-RR", "flat", steps=3000)
    O.reset()
    stepwise = compress("cohesive-RR", "flat", steps=3000, cut=lambda done: (lambda n: [O.step() for _ in range(n)]) if done == 1000 else scene.steps)
    O.reset()

    def saved_and_loaded(done):
        if done == 1500:
            O.save(str(tmp_path / "mid.yade.gz"))
            O.load(str(tmp_path / "mid.yade.gz"))
        return scene.steps

    reloaded = compress("cohesive-RR", "flat", steps=3000, cut=saved_and_loaded)
    for key in ("trace", "pos", "vel", "spin", "contacts"):
        assert np.array_equal(whole[key], stepwise[key]), key
        assert np.array_equal(whole[key], reloaded[key]), key


def test_the_list_misses_no_pair_whatever_its_skin():
    """The sums follow the list's order over the interacting pairs only: a list rebuilt far more often (a skin ten times
    thinner) gives the same bits if it misses no pair; and after a pull the list is every pair within range + skin."""
    thin = compress("cohesive", "flat", steps=4000, skin=0.005)
    thin_rebuilds = thin["engine"].rebuilds
    O.reset()
    thick = compress("cohesive", "flat", steps=4000, skin=0.5)
    assert thin_rebuilds > 4 * thick["engine"].rebuilds
    for key in ("trace", "pos", "vel", "spin", "contacts"):
        assert np.array_equal(thin[key], thick[key]), key
    # the list of a pull against every pair in numpy: nearest images in the rectangular cell
    e = thick["engine"]
    e.skin = 0.3
    scene.steps(1)
    x = np.array([tuple(b.state.pos)[:2] for b in O.bodies])
    r = np.array([b.shape.radius for b in O.bodies])
    cell = np.array([O.cell.hSize[0, 0], O.cell.hSize[1, 1]])
    d = x[None, :, :] - x[:, None, :]
    d -= np.round(d / cell) * cell
    gap = np.sqrt((d**2).sum(axis=2)) - (r[:, None] + r[None, :])
    within = np.triu(gap < LAWS["cohesive"].d0_over_a + 0.3, k=1)
    # positions moved one step since the list's build: count those clearly inside or outside
    margin = 1e-3
    assert np.triu(gap < LAWS["cohesive"].d0_over_a + 0.3 - margin, k=1).sum() <= e.listPairs <= within.sum() + np.triu(
        np.abs(gap - LAWS["cohesive"].d0_over_a - 0.3) < margin, k=1).sum()


def test_threads_give_a_deterministic_result_close_to_one_threads():
    one = compress("cohesive-RR", "flat", steps=3000, threads=1)
    O.reset()
    two = compress("cohesive-RR", "flat", steps=3000, threads=2)
    O.reset()
    again = compress("cohesive-RR", "flat", steps=3000, threads=2)
    for key in ("trace", "pos", "vel", "spin", "contacts"):
        assert np.array_equal(two[key], again[key]), key
    assert np.abs(one["pos"] - two["pos"]).max() < 1e-9  # rounding, after 3000 steps (the kick of a ulp: 1e-14 a)


def flat_pair():
    return td.pair(ContactLaw(), -1e-5, engine="flat")


@pytest.mark.parametrize("spoil, message", [
    (lambda: O.bodies.append(utils.box((3, 0, 0), (0.5, 0.5, 0.5))), "body 2 has the shape Box, not a Sphere"),
    (lambda: setattr(O.bodies[1], "material", FrictMat()), "body 1 has the material FrictMat, not a CohPowderMat"),
    (lambda: setattr(O.bodies[1].state, "blockedDOFs", "XY"), "body 1 is not constrained to the xy plane"),
    (lambda: setattr(O.bodies[1].state, "vel", Vector3(0, 0, 1e-3)), "body 1 moves out of the plane"),
    (lambda: O.bodies.appendClumped([utils.sphere((5, 0, 0), 0.5), utils.sphere((5.8, 0, 0), 0.5)]), "is a clump"),
    (lambda: setattr(O, "engines", O.engines + [ForceEngine(ids=[0], force=(1, 0, 0))]), "a live ForceEngine"),
])
def test_scenes_it_cannot_take_are_refused_by_name(spoil, message):
    flat_pair()
    spoil()
    with pytest.raises(RuntimeError, match=message):
        scene.steps(1)
    assert O.iter == 0


def test_what_a_scene_does_not_need_is_left_out():
    """No rolling storage without rolling resistance, no search beyond contact without adhesion."""
    hot = {}
    for name in ("cohesive", "cohesive-RR"):
        td.pair(LAWS[name], -1e-5, engine="flat")
        scene.steps(1)
        hot[name] = scene.flat_engine().memory()["pairHot"]
    assert hot["cohesive-RR"] == hot["cohesive"] + 8  # one more number per pair: the rolling spring
    # without adhesion a pair at a gap below D0 neither interacts nor is in the list once the skin is gone
    i1, i2 = td.pair(LAWS["cohesionless"], 0.5e-3, engine="flat")
    scene.flat_engine().skin = 1e-4
    scene.steps(1)
    assert td.phys(i1, i2) is None and scene.flat_engine().listPairs == 0
    i1, i2 = td.pair(LAWS["cohesive"], 0.5e-3, engine="flat")
    scene.flat_engine().skin = 1e-4
    scene.steps(1)
    assert td.phys(i1, i2) is not None and scene.flat_engine().listPairs == 1


def test_the_stress_that_drives_the_cell_is_that_of_the_published_forces():
    """After a step, the controller's stress (the engine's sums) is YADE's getStress of the published interactions
    at the positions of that step's forces (their contact points' disks, before the step moved them)."""
    compress("cohesive-RR", "flat", steps=2000)
    c = compression.the_controller()
    pos = {b.id: b.state.pos - b.state.vel * O.dt for b in O.bodies}  # undo the last drift of the positions
    sxx = syy = 0.0
    for i in O.interactions:
        f = i.phys.normalForce + i.phys.shearForce
        b = pos[i.id1] - pos[i.id2] - O.cell.hSize * i.cellDist
        sxx, syy = sxx + f[0] * b[0], syy + f[1] * b[1]
    volume = O.cell.hSize.determinant()  # the cell of that step: YADE moves it at the start of the next
    assert (sxx / volume, syy / volume) == pytest.approx(tuple(c.stress), rel=1e-6)


def test_a_checkpoint_of_the_engines_on_yades_containers_carries_on_under_cohpowderengine2d(tmp_path):
    """scene.use_engines (what the study does with a loaded checkpoint): the contact memory goes over, and the run
    goes on as it would have on YADE's containers, to rounding."""
    compress("cohesive-RR", "yade", steps=4000)
    O.save(str(tmp_path / "yade.yade.gz"))
    scene.steps(1000)
    under_yade = np.array([tuple(b.state.pos) for b in O.bodies])
    O.load(str(tmp_path / "yade.yade.gz"))
    changed = scene.use_engines(LAWS["cohesive-RR"], "flat", preparation.R_MIN)
    assert changed and [type(e).__name__ for e in O.engines] == ["CohPowderEngine2D", "CohPowderGuard", "PeriStressController2D"]
    assert scene.use_engines(LAWS["cohesive-RR"], "flat", preparation.R_MIN) == []
    scene.steps(1000)
    assert sum(1 for i in O.interactions if i.isReal) > 20
    assert np.abs(np.array([tuple(b.state.pos) for b in O.bodies]) - under_yade).max() < 1e-11


def test_a_stage_rerun_on_both_engines_ends_within_the_spread_of_its_reruns():
    """The default sample's loading step P* = 0.1334 -> 0.1778 (stage 10) rerun from its committed state file on each
    engine: both equilibrated (section II D 1: the stress at its goal), their Phi and z apart by no more than the
    spread of the same step rerun with time steps changed by 1e-6 (make one-step: chaos alone moves the result)."""
    import pandas as pd

    import measure
    import restore
    from conftest import ROOT
    from table import law_and_loading

    runs = pd.read_csv(ROOT / "results" / "one-step" / "t2RR-n300-09-load-p0.1334-dt_safety" / "runs.csv")
    replicas = runs[(runs.value - 0.1).abs() <= 2.5e-7]
    assert len(replicas) >= 4
    state = ROOT / runs.state.iloc[0]
    meta = restore.read(state)[1]
    ends = {}
    for engine in scene.ENGINES:
        O.reset()
        law, loading = law_and_loading(meta, engine=engine)
        restore.scene_from_state(state, law, loading)
        res = compression.equilibrate(float(runs.p_to.iloc[0]), loading, f"on {engine}")
        assert res.equilibrated(compression.tolerances(loading))
        ends[engine] = (measure.solid_fraction(), measure.coordination()["z"])
    (phi_flat, z_flat), (phi_yade, z_yade) = ends["flat"], ends["yade"]
    print(f"Phi {phi_flat:.4f} (flat), {phi_yade:.4f} (yade); z {z_flat:.3f}, {z_yade:.3f}; the reruns' Phi "
          f"{replicas.phi.min():.4f}-{replicas.phi.max():.4f}, z {replicas.z.min():.3f}-{replicas.z.max():.3f}")
    assert abs(phi_flat - phi_yade) <= replicas.phi.max() - replicas.phi.min()
    assert abs(z_flat - z_yade) <= replicas.z.max() - replicas.z.min()
