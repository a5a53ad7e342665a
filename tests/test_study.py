"""Studies as stage lists: deterministic, resumable after a kill, refused on bad input before running."""
import os
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest
from yade import O

import state as state_file
from conftest import ROOT, YADE_EXECUTABLE
from params import ContactLaw, Loading, Preparation
from study import Study, StudyError
from table import Row

SCRIPT = ROOT / "yade-scripts" / "run_sample.py"

#: a tiny type 1 study: 40 disks, three pressures (0.01, 0.0133, 0.0178) and back
TABLE = """description kind n seed mur_over_a program p_max
tiny 'type1' 40 3 0.005 'consolidation' 0.018
"""


def tiny_row():
    return Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3), Loading(p_max=0.018), "tiny")


def arrays(folder, stage):
    with np.load(folder / "states" / f"{stage}.npz") as z:
        return {k: z[k] for k in z.files if k != "meta"}


def assert_same_states(a, b, stages):
    for s in stages:
        x, y = arrays(a, s), arrays(b, s)
        assert x.keys() == y.keys()
        for k in x:
            assert np.array_equal(x[k], y[k]), f"{s}: {k} differs"


def run_script(table, out, timeout=600):
    return subprocess.run([str(YADE_EXECUTABLE), "-n", "-j1", "-x", str(SCRIPT), str(table), "2", "--out", str(out)],
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The tiny study run once, uninterrupted, in this process."""
    out = tmp_path_factory.mktemp("reference")
    study = Study(tiny_row(), out, log=lambda *a: None)
    study.run()
    O.reset()
    return out, [s.name for s in study.stages]


def test_every_stage_is_saved_equilibrated_with_its_residuals(reference):
    import csv
    out, names = reference
    rows = list(csv.DictReader(open(out / "summary.csv")))
    assert [r["stage"] for r in rows] == names == ["00-load-p0.01", "01-load-p0.01334", "02-load-p0.01778", "03-unload-p0.01334", "04-unload-p0.01"]
    for r in rows:
        assert r["equilibrated"] == "True"
        f1 = float(r["f1"])
        assert float(r["res_force"]) < 1e-5 * f1 and float(r["res_moment"]) < 1e-5 * f1
        assert float(r["res_stress"]) < 1e-5 * f1 and float(r["res_kinetic"]) < 5e-8 * f1
        assert abs(float(r["p_star"]) - float(r["stage"].split("-p")[1])) < 1e-3 * float(r["p_star"])
        assert (out / "checkpoints" / f"{r['stage']}.yade.gz").is_file()
        # the cell moved, never faster than the strain-rate limit of Eqs. 4-5 (sampled at the checks)
        assert 0 < float(r["max_rate_over_limit"]) <= 1 + 1e-12
    phi = [float(r["phi"]) for r in rows]
    assert phi[2] >= phi[0] and phi[4] >= phi[0]  # denser under load; unloading does not undo it


def test_the_same_seed_gives_identical_state_files(reference, tmp_path):
    out, names = reference
    Study(tiny_row(), tmp_path, log=lambda *a: None).run()
    assert_same_states(out, tmp_path, names)


def test_a_killed_study_resumes_to_the_same_states(reference, tmp_path):
    """Killed in the middle of a stage, rerun with the same command: bitwise the same states on one thread."""
    out, names = reference
    table = tmp_path / "tiny.table"
    table.write_text(TABLE)
    run = tmp_path / "run"
    proc = subprocess.Popen([str(YADE_EXECUTABLE), "-n", "-j1", "-x", str(SCRIPT), str(table), "2", "--out", str(run)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    summary = run / "summary.csv"
    deadline = time.time() + 300
    while time.time() < deadline and not (summary.is_file() and len(summary.read_text().splitlines()) >= 3):
        time.sleep(0.05)  # two stages done: the third is under way
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = len(summary.read_text().splitlines()) - 1
    assert 2 <= done < len(names), "the kill should land before the end of the study"
    second = run_script(table, run)
    assert second.returncode == 0, second.stderr[-2000:]
    assert "all 5 stages done" in second.stdout
    assert_same_states(out, run, names)


def test_a_folder_with_other_parameters_is_refused(reference):
    out, _ = reference
    other = Row(ContactLaw(), Preparation(kind="type1", n=40, seed=4), Loading(p_max=0.018), "tiny")
    with pytest.raises(StudyError, match="other parameters"):
        Study(other, out).run()


def test_a_bad_row_is_refused_before_anything_runs(tmp_path):
    table = tmp_path / "bad.table"
    table.write_text("description kind n mur_over_a\nok 'type1' 40 0.005\nbad 'type1' 40 -0.1\n")
    result = run_script(table, tmp_path / "out", timeout=60)
    assert result.returncode != 0
    assert "bad.table:3, column 'mur_over_a': mur_over_a must be in [0, 1]" in result.stderr + result.stdout
    assert not (tmp_path / "out").exists()  # the good row did not start either


def test_a_branch_row_with_other_parameters_than_its_source_stops_every_job_of_the_table(reference, tmp_path):
    """The tiny sample as the source of a branch row whose seed differs: the table's other row is refused too, before
    anything runs (a branch whose source does not exist yet is its own job's to refuse)."""
    out, _ = reference
    table = tmp_path / "branches.table"
    table.write_text("description kind n seed mur_over_a program p_max unload_from branch_of\n"
                     "ok 'type1' 40 3 0.005 'consolidation' 0.018 () ''\n"
                     f"b 'type1' 40 4 0.005 'reload' 0.018 (0.01334,) '{out}'\n"
                     "later 'type1' 40 3 0.005 'reload' 0.018 (0.01334,) 'not/run/yet'\n")
    result = run_script(table, tmp_path / "out", timeout=60)
    assert result.returncode != 0
    assert (f"branches.table: row 'b': branch_of '{out}' ({out}) has other parameters than this row (preparation.seed)"
            in result.stderr + result.stdout)
    assert not (tmp_path / "out").exists()


def test_moist_tamping_removes_adhesion_and_unloads_without_cohesion(tmp_path):
    """Section III E at toy size: F0 set to zero under P* = 1, then unloaded one step, to P / K_N = 7.5e-6."""
    import csv

    p_end = 1e-5 / 10 ** (1 / 8)
    row = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3, first_pressure=1.0),
              Loading(program="moist_tamping", p_max=1.0, tamped_pressure=p_end), "tamp")
    Study(row, tmp_path, log=lambda *a: None).run()
    rows = list(csv.DictReader(open(tmp_path / "summary.csv")))
    assert [r["stage"] for r in rows] == ["00-load-p1", "01-tamp-f0off", "02-tamp-p7.499e-06"]
    assert all(r["equilibrated"] == "True" for r in rows)
    off, last = rows[1], rows[2]
    assert float(off["f0"]) == 0 and float(off["f1"]) == pytest.approx(1.0, rel=1e-9)  # F1 = P a without adhesion
    assert float(last["p_over_kn"]) == pytest.approx(p_end, rel=1e-9)
    assert int(off["n_distant"]) == 0  # no attraction at a distance without adhesion
    assert float(off["phi"]) >= float(rows[0]["phi"]) - 1e-3
    assert all(i.phys.f0 == 0 for i in O.interactions if i.isReal) and O.materials[0].f0 == 0


def test_a_gradual_moist_tamping_equilibrates_at_each_fraction_of_f0(tmp_path):
    """Loading.tamp_fractions: F0 halved, equilibrated under P* = 1, then set to zero; the same stages after it."""
    import csv

    p_end = 1e-5 / 10 ** (1 / 8)
    row = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3, first_pressure=1.0),
              Loading(program="moist_tamping", p_max=1.0, tamped_pressure=p_end, tamp_fractions=(0.5,)), "gradual")
    Study(row, tmp_path, log=lambda *a: None).run()
    rows = list(csv.DictReader(open(tmp_path / "summary.csv")))
    assert [r["stage"] for r in rows] == ["00-load-p1", "01-tamp-f0x0.5", "02-tamp-f0off", "03-tamp-p7.499e-06"]
    assert [float(r["f0"]) for r in rows] == [1.0, 0.5, 0.0, 0.0] and all(r["equilibrated"] == "True" for r in rows)
    assert float(rows[1]["f1"]) == pytest.approx(1.0, rel=1e-9)  # F1 = max(F0, P a) = P a at P* = 1


def reload_row(description, **loading):
    """The tiny sample unloaded from P* = 0.0133 to 0.01 and reloaded to 0.0178 (Fig. 13's path 5, at toy size)."""
    return Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3),
               Loading(p_max=0.018, program="reload", unload_from=(0.01334,), **loading), description)


def test_a_branch_reads_the_shared_stages_from_its_sample_and_runs_the_same_others(reference, tmp_path):
    """Loading.branch_of: the reload program's loading is the tiny consolidation's, read from its folder; the branch's
    own stages are bitwise those of the whole reload program run in one folder (each stage starts from its parent's
    checkpoint, wherever it is)."""
    import csv
    import json

    out, names = reference
    whole, branch = tmp_path / "whole", tmp_path / "branch"
    Study(reload_row("whole"), whole, log=lambda *a: None).run()
    O.reset()
    Study(reload_row("branch", branch_of=str(out)), branch, log=lambda *a: None).run()
    O.reset()
    own = ["u0-00-p0.01", "u0-01-p0.01334", "u0-02-p0.01778"]
    assert [r["stage"] for r in csv.DictReader(open(whole / "summary.csv"))] == names[:3] + own
    rows = list(csv.DictReader(open(branch / "summary.csv")))
    assert [r["stage"] for r in rows] == own and rows[0]["parent"] == "01-load-p0.01334"
    plan = json.loads((branch / "stages.json").read_text())
    assert [p["stage"] for p in plan] == own and plan[0]["parent_from"] == str(out) and "parent_from" not in plan[1]
    assert sorted(p.name for p in (branch / "states").glob("*.npz")) == sorted(f"{s}.npz" for s in own)
    assert_same_states(whole, branch, own)
    # Fig. 13: unloaded below its consolidation pressure, the sample keeps its density; reloaded past it, it compacts
    phi = {r["stage"]: float(r["phi"]) for r in csv.DictReader(open(whole / "summary.csv"))}
    assert phi["u0-00-p0.01"] >= phi["01-load-p0.01334"] - 2e-3 and phi["u0-02-p0.01778"] >= phi["u0-01-p0.01334"]


def test_a_branch_of_no_sample_other_parameters_or_unfinished_stages_is_refused_before_running(reference, tmp_path):
    import shutil

    out, _ = reference
    with pytest.raises(StudyError, match="no sample there"):
        Study(reload_row("b", branch_of="nowhere"), tmp_path / "b1").run()
    other = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=4),
                Loading(p_max=0.018, program="reload", unload_from=(0.01334,), branch_of=str(out)), "b")
    with pytest.raises(StudyError, match=r"other parameters than this row \(preparation.seed\)"):
        Study(other, tmp_path / "b2").run()
    short = tmp_path / "short"  # the consolidation stopped before the end of its loading
    short.mkdir()
    for f in ("parameters.json", "stages.json"):
        shutil.copy(out / f, short / f)
    lines = (out / "summary.csv").read_text().splitlines(keepends=True)
    (short / "summary.csv").write_text("".join(lines[:3]))  # 00 and 01 done, 02 not
    with pytest.raises(StudyError, match=r"not all done there \(1 missing, from 02-load-p0.01778\): run that sample up to 02"):
        Study(reload_row("b", branch_of=str(short)), tmp_path / "b3").run()
    with pytest.raises(StudyError, match="read from the sample this one branches from"):
        Study(reload_row("b", branch_of=str(out)), tmp_path / "b4").run(until="01-load-p0.01334")
    assert not any((tmp_path / f"b{k}").exists() for k in range(1, 5))


def test_equilibrated_states_satisfy_the_virial_and_eq13(reference):
    """Eq. 2: the pressure computed from the saved contact forces is the imposed one; Eq. 13 within 15%."""
    import forces
    from state import load
    from coordination import split

    out, names = reference
    for name in names:
        s = load(out / "states" / f"{name}.npz")
        row = s.meta["stage"]
        p = row["pressure"]
        assert forces.virial_pressure(s) == pytest.approx(p, abs=2e-5 * row["f1"])
        phi = np.pi * (s.radius**2).sum() / (s.cell[0] * s.cell[1])
        predicted = forces.eq13_mean_force(p, split(s, row["f1"])["z"], phi, 2 * s.radius)
        assert forces.mean_normal_force(s) == pytest.approx(predicted, rel=0.15)


def test_the_recorded_stage_keeps_its_contact_list_and_leaves_the_trajectory_alone(reference, tmp_path):
    """Fig. 28's record: replaying its events gives the contact list of the final state file;
    records are history_interval apart; recording changes no state (bitwise)."""
    from state import load

    out, _ = reference
    loading = Loading(p_max=0.0134, history_at=0.01334)
    row = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3), loading, "tiny")
    study = Study(row, tmp_path, log=lambda *a: None)
    assert [s.name for s in study.stages] == ["00-load-p0.01", "01-load-p0.01334", "02-unload-p0.01"]
    study.run(until="01-load-p0.01334")
    assert_same_states(out, tmp_path, ["00-load-p0.01", "01-load-p0.01334"])
    with np.load(tmp_path / "states" / "01-load-p0.01334.history.npz") as h:
        rec, ids, created, n = h["event_record"], h["event_ids"], h["event_created"], h["n_contacts"]
        steps, t, every = h["iter"], h["t"], int(h["interval_steps"])
    contacts = set()
    for k in range(len(n)):
        for (i, j), c in zip(ids[rec == k], created[rec == k]):
            if c:
                assert (i, j) not in contacts
                contacts.add((i, j))
            else:
                contacts.remove((i, j))
        assert len(contacts) == n[k]
    final = load(tmp_path / "states" / "01-load-p0.01334.npz")
    assert contacts == {tuple(p) for p in final.ids[final.contact]}
    assert np.all(steps[1:-1] % every == 0) and np.all(np.diff(steps) <= every) and len(n) > 3
    assert every * O.dt == pytest.approx(0.16, rel=0.01)  # T = T0 with adhesion
    assert np.diff(t[1:-1]) == pytest.approx(every * O.dt, rel=1e-6)


def test_a_parameter_added_since_a_run_started_is_accepted_at_its_default_only(reference, tmp_path):
    import json
    import shutil

    out, _ = reference
    folder = tmp_path / "old"
    shutil.copytree(out, folder)
    params = json.loads((folder / "parameters.json").read_text())
    del params["loading"]["history_interval"]  # as written by a version without it
    (folder / "parameters.json").write_text(json.dumps(params))
    log = []
    Study(tiny_row(), folder, log=log.append).run()  # all stages done: nothing runs
    assert any("loading.history_interval" in line for line in log)
    assert "history_interval" in json.loads((folder / "parameters.json").read_text())["loading"]
    (folder / "parameters.json").write_text(json.dumps(params))  # the old file again
    changed = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3), Loading(p_max=0.018, history_interval=0.2), "tiny")
    with pytest.raises(StudyError, match="other parameters"):
        Study(changed, folder).run()


def test_a_small_unloading_in_yade_gives_the_strain_of_the_stiffness_matrix(reference):
    """Independent of the matrix: unload an equilibrated state by 5% in YADE; Delta ln A = -Delta P / B (2D)."""
    import compression
    import moduli
    from state import load

    out, _ = reference
    stage = "02-load-p0.01778"
    s = load(out / "states" / f"{stage}.npz")
    law = ContactLaw(mur_over_a=0.005)
    b = moduli.of_state(s, law.kn, law.kt_over_kn * law.kn, law.kr_over_kn_a2 * law.kn, 1.0, law.d0_over_a)
    O.load(str(out / "checkpoints" / f"{stage}.yade.gz"))
    p = s.meta["stage"]["pressure"]
    area = O.cell.hSize[0, 0] * O.cell.hSize[1, 1]
    dp = -0.05 * p
    compression.equilibrate(p + dp, Loading())
    strain = np.log(O.cell.hSize[0, 0] * O.cell.hSize[1, 1] / area)
    O.reset()
    # 0.3% found; the stress tolerance 1e-5 F1 is 1.1% of Delta P
    assert strain == pytest.approx(-dp / b.bulk, rel=0.02)


def test_a_stage_that_cannot_equilibrate_stops_the_study_with_its_reason_on_record(tmp_path):
    import json

    row = Row(ContactLaw(mur_over_a=0.005), Preparation(kind="type1", n=40, seed=3), Loading(p_max=0.018, max_stage_time=0.5), "short")
    (tmp_path / "progress.json").write_text('{"stage": "00-load-p0.01"}')  # of an earlier attempt whose pause is lost
    with pytest.raises(StudyError, match="00-load-p0.01.*not reached after"):
        Study(row, tmp_path, log=lambda *a: None).run()
    assert not (tmp_path / "progress.json").exists()  # the report does not show that attempt as under way
    failure = json.loads((tmp_path / "failure.json").read_text())
    assert failure["stage"] == "00-load-p0.01" and "not reached" in failure["message"]
    assert "the last saved state is none (the study's first stage" in failure["message"]  # type 1 starts from the fluid
    assert not (tmp_path / "summary.csv").exists()  # nothing counted as done
    O.reset()


def test_a_tiled_packing_has_the_moduli_of_the_packing(reference):
    """Invariant of the stiffness matrix: the 2 x 2 tiling of a periodic equilibrium state has the same B and G."""
    import moduli
    import stiffness
    from state import load

    out, _ = reference
    s = load(out / "states" / "02-load-p0.01778.npz")
    b = stiffness.bonds_of(s, 1e5, 1e5, 10.0)
    one = moduli.solve(b, len(s.radius), s.cell)
    big, n, cell = stiffness.tiled(b, s.pos, s.cell, 2, 2)
    four = moduli.solve(big, n, cell)
    assert (four.bulk, four.shear) == pytest.approx((one.bulk, one.shear), rel=1e-8)
    assert four.n_kept == 4 * one.n_kept


def _copy_done_to(reference, folder, stages_done=2):
    import shutil

    out, _ = reference
    shutil.copytree(out, folder)
    summary = folder / "summary.csv"
    summary.write_text("".join(summary.read_text().splitlines(keepends=True)[:stages_done + 1]))
    return folder


def test_an_unreadable_checkpoint_without_state_file_stops_the_study_with_a_clear_message(reference, tmp_path):
    folder = _copy_done_to(reference, tmp_path / "copy")  # stages 00 and 01 done
    (folder / "checkpoints" / "01-load-p0.01334.yade.gz").write_bytes(b"not a YADE archive")
    (folder / "states" / "01-load-p0.01334.npz").unlink()
    with pytest.raises(StudyError, match="cannot load the checkpoint of 01-load-p0.01334.*no state file"):
        Study(tiny_row(), folder, log=lambda *a: None).run()
    assert (folder / "failure.json").is_file()


def test_a_state_file_rebuilds_the_same_equilibrium(reference):
    """The rebuilt scene has the saved interactions with the saved forces, and at the stage's
    pressure it is at once back in equilibrium, at the same Phi."""
    import compression
    import export
    import measure
    import restore
    from state import load

    out, _ = reference
    path = out / "states" / "02-load-p0.01778.npz"
    saved = load(path)
    row = tiny_row()
    meta = restore.scene_from_state(path, row.law, row.loading)
    m = int(len(saved.ids))
    assert meta["restored"] == dict(restored=m, new=0, gone=0)
    p = float(meta["stage"]["pressure"])
    compression.set_pressure(p, row.loading)
    O.step()
    now = export.collect()
    order = {tuple(k): j for j, k in enumerate(now["ids"].tolist())}
    j = np.array([order[tuple(k)] for k in saved.ids.tolist()])
    # a step of an equilibrated packing changes its contact forces by less than the tolerance 1e-5 F1 (F1 = F0 = 1
    # here); tangential forces and rolling moments that restarted from zero would be off by their size, 1e-2 to 1
    assert np.abs(saved.ft).max() > 1e-2 and np.abs(saved.rolling_moment).max() > 1e-3
    for key in ("fn_elastic", "fn_adhesive", "ft", "rolling_moment"):
        assert np.abs(now[key][j] - saved.arrays[key]).max() < 1e-5, key
    # the cell restarts at rest: the dashpots miss its last affine strain rate (about 1e-7 / T0), a few tolerances
    tol = compression.tolerances(row.loading)
    assert max(measure.current_residuals(p, row.law.f0).ratios(tol).values()) < 5
    # ... which the packing settles at once, where it was
    phi = float(meta["stage"]["phi"])
    start = O.time
    assert compression.equilibrate(p, row.loading, "rebuilt", max_time=20.0).equilibrated(tol)
    assert O.time - start < 20.0 and measure.solid_fraction() == pytest.approx(phi, abs=1e-6)


def test_a_study_without_its_checkpoints_carries_on_from_its_state_files(reference, tmp_path):
    """On another machine (no checkpoints) or another build (unreadable ones), the last state
    file starts the next stage: not bitwise the same run (say so in the summary), the same physics."""
    import csv
    import shutil

    out, names = reference
    folder = _copy_done_to(reference, tmp_path / "copy", stages_done=3)
    shutil.rmtree(folder / "checkpoints")
    Study(tiny_row(), folder, log=lambda *a: None).run()
    rows = {r["stage"]: r for r in csv.DictReader(open(folder / "summary.csv"))}
    ref = {r["stage"]: r for r in csv.DictReader(open(out / "summary.csv"))}
    assert list(rows) == names
    assert rows["03-unload-p0.01334"]["start"] == "state file" and rows["04-unload-p0.01"]["start"] == "checkpoint"
    for s in ("03-unload-p0.01334", "04-unload-p0.01"):
        assert rows[s]["equilibrated"] == "True"
        # unloading from the same equilibrium: elastic, nearly reversible (Eq. 7), the same Phi to well within
        # the density change of one pressure step
        assert float(rows[s]["phi"]) == pytest.approx(float(ref[s]["phi"]), abs=2e-4)


def test_a_state_file_of_another_scene_is_refused(reference, tmp_path):
    import restore

    out, _ = reference
    with np.load(out / "states" / "02-load-p0.01778.npz") as z:
        arrays = {k: z[k] for k in z.files}
    arrays["ids"] = (arrays["ids"] + 7) % len(arrays["radius"])  # the contacts of other disks
    bad = tmp_path / "other.npz"
    np.savez(bad, **arrays)
    row = tiny_row()
    with pytest.raises(restore.RestoreError, match="not a state of this study"):
        restore.scene_from_state(bad, row.law, row.loading)
    with pytest.raises(restore.RestoreError, match="cannot read"):
        restore.scene_from_state(tmp_path / "missing.npz", row.law, row.loading)


ONE_STEP = ROOT / "yade-scripts" / "one_step.py"


def run_one_step(*args, timeout=300):
    return subprocess.run([str(YADE_EXECUTABLE), "-n", "-j1", "-x", str(ONE_STEP), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def test_a_step_rerun_at_the_state_s_own_pressure_changes_nothing_whatever_the_cell(reference, tmp_path):
    folder, _ = reference
    state, p = folder / "states" / "01-load-p0.01334.npz", 0.01 * 10 ** (1 / 8)
    out = tmp_path / "one"
    result = run_one_step(state, "--to", p, "--set", "cell_mass=1,0.01", "--out", out, "--states")
    assert result.returncode == 0, result.stderr[-2000:]
    rows = pd.read_csv(out / "runs.csv")
    assert list(rows.value) == [1.0, 0.01]
    assert rows.equilibrated.all()
    # --states: each end state a state file of the study, with the run's loading and row
    end = state_file.load(out / "state-0.01.npz")
    assert np.pi * (end.radius**2).sum() / np.prod(end.cell) == pytest.approx(rows.phi.iloc[1], abs=1e-12)
    assert end.meta["loading"]["cell_mass"] == 0.01 and end.meta["one_step"]["value"] == 0.01 and end.meta["law"]["cohesive"]
    # an equilibrium under p (stress within 1e-5 F0 / a of p, i.e. 7.5e-4 p) stays one: same Phi, the stress held at p
    assert np.allclose(rows.phi, rows.phi_start, rtol=0, atol=1e-5)
    assert (rows.peak_stress_over_p < 1.01).all() and (rows.lowest_stress_over_p > 0.99).all()
    trace = pd.read_csv(out / "trace-0.01.csv")
    assert len(trace) > 0 and np.allclose(0.5 * (trace.sigma1 + trace.sigma2) / p, 1, atol=0.01)
    again = run_one_step(state, "--to", p, "--set", "cell_mass=1,0.01", "--out", out)
    assert "already" in again.stdout and len(pd.read_csv(out / "runs.csv")) == 2  # done values are not rerun


def test_a_one_step_run_holds_the_with_parameters_in_every_run(reference, tmp_path):
    """--with i_a=0.025 (half the default) on the step at the state's own pressure, where the limit does not bind: the
    same trajectory (Phi to the bit) and the largest strain rate over its limit exactly twice the default's; runs.csv
    says what was held."""
    folder, _ = reference
    state, p = folder / "states" / "01-load-p0.01334.npz", 0.01 * 10 ** (1 / 8)
    free, held = tmp_path / "free", tmp_path / "held"
    for out, extra in ((free, ()), (held, ("--with", "i_a=0.025"))):
        result = run_one_step(state, "--to", p, "--set", "cell_mass=1", *extra, "--out", out)
        assert result.returncode == 0, result.stderr[-2000:]
    a, b = pd.read_csv(free / "runs.csv").iloc[0], pd.read_csv(held / "runs.csv").iloc[0]
    assert b.phi == a.phi and b.steps == a.steps and a.max_rate_over_limit > 0
    assert b.max_rate_over_limit == pytest.approx(2 * a.max_rate_over_limit, rel=1e-12)
    assert b.held == "i_a=0.025" and pd.isna(a.held)


def test_a_one_step_run_with_bad_input_stops_before_simulating(reference, tmp_path):
    folder, _ = reference
    state = folder / "states" / "01-load-p0.01334.npz"
    bad = run_one_step(state, "--to", 0.0178, "--set", "cell_weight=1", "--out", tmp_path / "a", timeout=60)
    assert bad.returncode != 0 and "'cell_weight' is no Loading parameter" in bad.stderr
    bad = run_one_step(state, "--to", 0.0178, "--set", "cell_mass=1,-2", "--out", tmp_path / "b", timeout=60)
    assert bad.returncode != 0 and "cell_mass must be > 0" in bad.stderr
    bad = run_one_step(folder / "states" / "missing.npz", "--to", 0.0178, "--set", "cell_mass=1", "--out", tmp_path / "c", timeout=60)
    assert bad.returncode != 0 and "no state file" in bad.stderr
    bad = run_one_step(state, "--to", 0.0178, "--set", "cell_mass=1", "--with", "cell_mass=2", "--out", tmp_path / "d", timeout=60)
    assert bad.returncode != 0 and "'cell_mass' is no Loading parameter other than --set's" in bad.stderr
    bad = run_one_step(state, "--to", 0.0178, "--set", "cell_mass=1", "--with", "i_a=fast", "--out", tmp_path / "e", timeout=60)
    assert bad.returncode != 0 and "'fast' is no number" in bad.stderr
    bad = run_one_step(state, "--to", 0.0178, "--set", "cell_mass=1", "--with", "i_a=-1", "--out", tmp_path / "f", timeout=60)
    assert bad.returncode != 0 and "i_a must be" in bad.stderr
    assert not any((tmp_path / d).exists() for d in "abcdef")


def test_the_plugin_build_stamp_tells_an_install_built_from_other_sources(tmp_path):
    """build-yade.sh stamps the install with its revision and the hash of the plugin sources; the study reads the
    stamp back and marks it '+stale' once a source differs.  The hash is computed by the script's own line."""
    from study import PLUGIN_STAMP, plugin_build_of, plugin_sources_hash

    folder = tmp_path / "custom-law-cpp"
    folder.mkdir()
    for name, text in [("B.hpp", "b"), ("a.cpp", "a"), ("Z.cpp", "z")]:
        (folder / name).write_text(text)
    lines = [line for line in (ROOT / "custom-law-cpp" / "build-yade.sh").read_text().splitlines() if line.startswith(("sources=", "sha="))]
    assert len(lines) == 2
    sha = subprocess.run(["bash", "-c", "\n".join([f'here="{folder}"', *lines, 'echo "$sha"'])], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert sha == plugin_sources_hash(folder) and len(sha) == 16
    prefix = tmp_path / "install"
    assert plugin_build_of(prefix, folder) == "unstamped"
    (prefix / PLUGIN_STAMP).parent.mkdir(parents=True)
    (prefix / PLUGIN_STAMP).write_text(f"0123456789ab {sha}\n")
    assert plugin_build_of(prefix, folder) == "0123456789ab"
    (folder / "a.cpp").write_text("a changed")
    assert plugin_build_of(prefix, folder) == "0123456789ab+stale"


def test_a_row_with_a_new_column_rewrites_the_file_with_the_union_and_keeps_the_old_rows(tmp_path):
    """Summaries and one-step runs written by an older version gain a column (as 'plugin' did) without losing rows."""
    from study import append_row

    path = tmp_path / "runs.csv"
    append_row(path, dict(value=0.1, phi=0.6524442912560537), columns=("value",))
    append_row(path, dict(value=0.2, phi=0.6))
    append_row(path, dict(value=0.05, phi=0.65, plugin="abc"))
    df = pd.read_csv(path)
    assert list(df.columns) == ["value", "phi", "plugin"] and list(df.value) == [0.1, 0.2, 0.05]
    assert df.phi[0] == 0.6524442912560537 and df.plugin.isna().tolist() == [True, True, False]
