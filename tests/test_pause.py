"""Pauses inside a stage (pause.py): a run stopped at a pause and resumed follows the trajectory of one that went on."""
import json
import subprocess

import numpy as np
import pytest
from yade import O

import pause
from conftest import ROOT, YADE_EXECUTABLE
from params import ContactLaw, Loading, ParameterError, Preparation
from study import Study, StudyError
from table import Row
from test_study import arrays, assert_same_states

#: the tiny type 1 study of test_study with a pause every 3 inertial times (T = T0): its first stage, compressed
#: from the fluid, takes some 40 T0
PAUSED = Loading(p_max=0.0134, pause_interval=3.0)


def paused_row(kind="type1", n=40, loading=PAUSED):
    return Row(ContactLaw(mur_over_a=0.005), Preparation(kind=kind, n=n, seed=3), loading, "tiny")


@pytest.fixture(scope="module")
def went_on(tmp_path_factory):
    """The study run in one go, pausing (and reloading) as it goes."""
    out = tmp_path_factory.mktemp("went-on")
    log = []
    study = Study(paused_row(), out, log=log.append)
    study.run()
    O.reset()
    return out, [s.name for s in study.stages], log


def test_a_stage_pauses_and_leaves_no_pause_behind(went_on):
    out, names, log = went_on
    counts = [int(line.split(", ")[-1].split()[0]) for line in log if line.endswith(" pauses")]
    assert len(counts) == len(names) and all(c >= 2 for c in counts), log
    assert not list((out / "checkpoints").glob("*.pause.*")) and not (out / "progress.json").exists()
    O.load(str(out / "checkpoints" / f"{names[-1]}.yade.gz"))
    assert O.tags[pause.TAG] == ""  # a stage's own checkpoint carries no pause record


def test_a_run_stopped_at_each_pause_resumes_on_the_same_trajectory(went_on, tmp_path):
    """Stopped at every pause (the wall-time budget spent at once) and rerun until done: the same bits,
    the same steps, simulated times and records in the summary, and the same pauses."""
    out, names, _ = went_on
    log, stops = [], 0
    while True:
        try:
            Study(paused_row(), tmp_path, log=log.append).run(deadline=0.0)
            break
        except pause.Paused as e:
            stops += 1
            assert "rerun to resume" in str(e) or "stopped after stage" in str(e)
            O.reset()  # as a new process
        assert stops < 200
    assert sum("resumed from its pause" in line for line in log) >= 2 * len(names)
    assert_same_states(out, tmp_path, names)
    import csv
    a, b = (list(csv.DictReader(open(f / "summary.csv"))) for f in (out, tmp_path))
    for x, y in zip(a, b):
        for k in ("stage", "phi", "steps", "sim_time", "iter", "max_rate_over_limit", "res_force", "equilibrated", "start"):
            assert x[k] == y[k], (x["stage"], k)


def test_a_paused_type2_aggregation_resumes_on_the_same_trajectory(tmp_path):
    """The aggregation of a type 2 sample, stopped at its first pause and resumed: the same aggregate."""
    loading = Loading(program="preparation", pause_interval=2.0, p0_time=5.0)
    row = paused_row("type2", 30, loading)
    Study(row, tmp_path / "a", log=lambda *a: None).run(until="prep-aggregated")
    O.reset()
    with pytest.raises(pause.Paused, match="prep-aggregated paused at iteration"):
        Study(row, tmp_path / "b", log=lambda *a: None).run(until="prep-aggregated", deadline=0.0)
    assert (tmp_path / "b" / "checkpoints" / "prep-aggregated.pause.yade.gz").is_file()
    progress = json.loads((tmp_path / "b" / "progress.json").read_text())  # what the report says of a stage under way
    assert progress["stage"] == "prep-aggregated" and progress["loop"] == "aggregation into a single cluster"
    assert progress["steps"] == progress["iter"] > 0 and progress["sim_time"] >= 2.0
    import report
    line = (f"- {tmp_path.name} / b: stage prep-aggregated (aggregation into a single cluster), {progress['steps'] / 1e6:.2f} M steps, "
            f"{progress['sim_time']:.0f} T0, {progress['wall_time_s'] / 3600:.2f} h so far, Phi = 0.3600 "
            f"(last pause {progress['date']}, git {progress['git']})")
    assert line in report.in_progress(tmp_path.parent)
    O.reset()
    Study(row, tmp_path / "b", log=lambda *a: None).run(until="prep-aggregated")
    assert_same_states(tmp_path / "a", tmp_path / "b", ["prep-aggregated"])
    assert arrays(tmp_path / "a", "prep-aggregated")["pos"].shape[0] == 30


def _paused(folder, row, pauses=1):
    """The study stopped at its pauses-th pause (the wall-time budget spent at once), as a new process would find it."""
    for _ in range(pauses):
        with pytest.raises(pause.Paused, match="paused at iteration"):
            Study(row, folder, log=lambda *a: None).run(deadline=0.0)
        O.reset()
    return folder


def _motion(steps):
    """The cell lengths, the disks' positions and velocity fluctuations after `steps` more steps."""
    import export
    for _ in range(steps):
        O.step()
    a = export.collect()
    return a["cell"], a["pos"], a["vel_fluctuation"]


def test_a_pause_rebuilt_from_its_state_file_goes_on_as_its_checkpoint(tmp_path):
    """From the pause's state file (another machine), the rebuilt scene moves as the one from the pause's checkpoint:
    the cell with its strain rate, the controller and the viscosities as the stage set them, the contacts with their
    memory; the same motion to within the rounding of sums taken in another order."""
    import restore
    row = paused_row()
    folder = _paused(tmp_path, row, pauses=8)  # 24 T0 into the compression from the fluid: a network has formed
    record = pause.load(folder / "checkpoints" / "00-load-p0.01.pause.yade.gz")
    real = [i for i in O.interactions if i.isReal]
    assert len(real) > 10 and min(max(abs(getattr(i.phys, k)) for i in real) for k in ("ft", "rollingMoment")) > 1e-3
    rate, dt = O.cell.velGrad[0, 0], O.dt
    settings = restore.scene_settings()
    steps = 200
    cell_a, pos_a, vel_a = _motion(steps)
    meta = restore.scene_from_state(folder / "pauses" / "00-load-p0.01.npz", row.law, row.loading)
    assert meta["pause"]["loop"] == record["loop"] and meta["restored"]["new"] == meta["restored"]["gone"] == 0
    rebuilt = restore.scene_settings()
    assert {k: rebuilt[k] for k in ("vel_grad", "controller", "material")} == {k: settings[k] for k in ("vel_grad", "controller", "material")}
    assert settings["material"]["zetaT"] == 0 and not settings["controller"]["dead"]  # the paper's law, the cell moving
    cell_b, pos_b, vel_b = _motion(steps)
    d = pos_b - pos_a
    d -= cell_a * np.round(d / cell_a)
    # the compression under way: a cell restarted at rest would be off by its strain over these steps, 1e-5
    tol = 1e-9
    assert abs(rate) * steps * dt > 1e3 * tol
    assert np.abs(cell_b / cell_a - 1).max() < tol
    assert np.abs(d).max() < tol * cell_a.max()
    assert np.abs(vel_b - vel_a).max() < 1e-6 * np.abs(vel_a).max()


def test_a_rebuilt_moving_cell_keeps_each_disk_in_its_periodic_image(tmp_path):
    """YADE does not wrap centres into the cell.  A pair that is across the boundary in the rebuilt scene and not
    in the original would see the images' shift one step further on (strain rate x L x dt) in a moving cell: the
    state file keeps each disk's image, and the rebuild with it follows the original to rounding; without it not."""
    import export
    import preparation
    import restore
    from yade import Matrix3, Vector3
    row = paused_row()
    L = 12.0
    preparation.disk_scene(row.law, row.loading, (L, L), [(11.6, 6.0), (0.36, 6.0), (6.0, 6.0)], [0.5, 0.5, 0.5])
    O.bodies[1].state.pos += Vector3(L, 0, 0)  # touching disk 0 inside the cell's image next door, as YADE leaves it
    grad = Matrix3(-0.02, 0, 0, 0, -0.01, 0, 0, 0, 0)
    O.cell.velGrad = grad
    for b in O.bodies:
        b.state.vel = grad * b.state.pos
    for _ in range(3):
        O.step()
    export.write(tmp_path / "s.npz", meta=dict(scene=restore.scene_settings()))
    arrays = dict(np.load(tmp_path / "s.npz"))
    assert arrays["image"].tolist() == [[0, 0], [1, 0], [0, 0]]
    np.savez(tmp_path / "no-image.npz", **{k: v for k, v in arrays.items() if k != "image"})  # an older file
    steps = 50
    cell_a, pos_a, vel_a = _motion(steps)
    for path, agree in (("s.npz", True), ("no-image.npz", False)):
        restore.scene_from_state(tmp_path / path, row.law, row.loading)
        cell_b, pos_b, vel_b = _motion(steps)
        assert np.abs(cell_b / cell_a - 1).max() < 1e-14
        d = pos_b - pos_a
        d -= cell_a * np.round(d / cell_a)
        off = np.abs(d).max()
        assert off < 1e-12 if agree else off > 0.01 * 0.02 * L * O.dt, (path, off)  # 7.6e-6 without the images


def test_a_study_without_its_pause_checkpoint_resumes_from_the_pause_state_file(went_on, tmp_path):
    """Stopped at a pause and moved to another machine (no checkpoints): the stage goes on from its pause's state
    file, counting its steps and time on, and the study ends as the one that went on, equilibrated; the summary says
    where the stage went on from."""
    import csv
    import shutil

    out, names, _ = went_on
    folder = _paused(tmp_path / "moved", paused_row())
    paused = json.loads((folder / "progress.json").read_text())
    shutil.rmtree(folder / "checkpoints")
    log = []
    Study(paused_row(), folder, log=log.append).run()
    assert any("no checkpoint" in line and "the pause rebuilt from its state file 00-load-p0.01.npz" in line for line in log), log
    rows = {r["stage"]: r for r in csv.DictReader(open(folder / "summary.csv"))}
    ref = {r["stage"]: r for r in csv.DictReader(open(out / "summary.csv"))}
    assert list(rows) == names and all(r["equilibrated"] == "True" for r in rows.values())
    first = rows[names[0]]
    assert first["start"] == "pause state file" and rows[names[1]]["start"] == "checkpoint"
    assert int(first["steps"]) > paused["steps"] and float(first["sim_time"]) > paused["sim_time"]
    # another trajectory from the same state: the same stage, to well within a pressure step's density change
    assert float(first["phi"]) == pytest.approx(float(ref[names[0]]["phi"]), abs=5e-3)
    assert not list((folder / "pauses").glob("*.npz")) and not (folder / "progress.json").exists()


def test_an_unreadable_pause_checkpoint_is_rebuilt_from_the_pause_state_file(tmp_path):
    """A build that cannot read the pause's checkpoint (other plugin classes) goes on from its state file."""
    row = paused_row("type2", 30, Loading(program="preparation", pause_interval=2.0, p0_time=5.0))
    folder = _paused(tmp_path, row)
    (folder / "checkpoints" / "prep-aggregated.pause.yade.gz").write_bytes(b"not a checkpoint")
    log = []
    Study(row, folder, log=log.append).run(until="prep-aggregated")
    assert any("cannot resume from its pause" in line and "the pause rebuilt from its state file" in line for line in log), log
    import measure
    assert measure.cluster_count() == 1 and arrays(folder, "prep-aggregated")["pos"].shape[0] == 30


def test_without_pauses_the_deadline_stops_between_stages(tmp_path):
    row = paused_row(loading=Loading(p_max=0.0134))
    Study(row, tmp_path, log=lambda *a: None).run(until="00-load-p0.01")
    with pytest.raises(pause.Paused, match="stopped after stage 01-load"):
        Study(row, tmp_path, log=lambda *a: None).run(deadline=0.0)
    assert len(Study(row, tmp_path).done()) == 2


def test_an_unreadable_pause_without_state_file_is_a_clear_error(tmp_path):
    row = paused_row()
    (tmp_path / "checkpoints").mkdir()
    (tmp_path / "checkpoints" / "00-load-p0.01.pause.yade.gz").write_bytes(b"not a checkpoint")
    with pytest.raises(StudyError, match="cannot resume from its pause .* no state file .* remove it to run the stage again"):
        Study(row, tmp_path, log=lambda *a: None).run()


def test_a_pause_resumed_in_another_loop_is_refused():
    p = pause.Pauses(ROOT / "x.pause.yade.gz", resume=dict(what="aggregation into a single cluster"))
    with pytest.raises(RuntimeError, match="saved in the loop 'aggregation"):
        p.resumed("equilibrium at p = 0.01")


def test_a_negative_pause_interval_is_refused():
    with pytest.raises(ParameterError, match="pause_interval must be >= 0"):
        Loading(pause_interval=-1)


def test_run_sample_stops_with_exit_status_75_and_resumes(tmp_path):
    table = tmp_path / "tiny.table"
    table.write_text("description kind n seed mur_over_a program p_max pause_interval\n"
                     "tiny 'type1' 40 3 0.005 'consolidation' 0.0134 3.0\n")
    run = lambda *extra: subprocess.run([str(YADE_EXECUTABLE), "-n", "-j1", "-x", str(ROOT / "yade-scripts" / "run_sample.py"),  # noqa: E731
                                         str(table), "2", "--out", str(tmp_path / "out"), *extra],
                                        capture_output=True, text=True, timeout=600)
    first = run("--hours", "0")
    assert first.returncode == 75, first.stdout[-2000:] + first.stderr[-2000:]
    assert "00-load-p0.01 paused at iteration" in first.stdout
    second = run()
    assert second.returncode == 0, second.stderr[-2000:]
    assert "resumed from its pause" in second.stdout and "all 3 stages done" in second.stdout
    bad = run("--hours", "-1")
    assert bad.returncode != 0 and "--hours must be >= 0" in bad.stderr
