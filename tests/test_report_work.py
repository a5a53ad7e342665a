"""The report's work left, on hand-built samples whose stages' steps and wall times are known."""
import json

import report
import report_work as work
from params import ContactLaw, Loading, Preparation
from samples import load_samples
from test_report_structure import summary_row, write_sample


def test_the_work_left_is_the_reference_samples_stages_scaled_to_the_samples_size(tmp_path):
    """A finished reference of N = 100 (three stages), one with another time step (left out), a sample of N = 400 with
    its first stage done, half the reference's time step, twice as fast a step of a disk, and one stage no reference
    has, a type 1 sample not started, and a sample that another replaces (superseded.txt: not counted): the steps left are the reference's two stages times 2 4^STEPS_EXPONENT, their
    wall time times 2 4^(1 + STEPS_EXPONENT) / 2 (the type 1 sample: no stage done, so its speed counts as 1).  Of a
    table's rows not started, one is big but for its seed (not a-old's, whom a sample replaces, though it sorts first): big's four stages, at
    the reference's time step and speed (none done); another has no twin and is listed as not counted."""
    law, names = ContactLaw(mur_over_a=0.005), ["prep-p0", "00-load-p0.01", "01-load-p0.01334"]
    cost = {"prep-p0": (1e5, 100.0), "00-load-p0.01": (1e6, 1000.0), "01-load-p0.01334": (2e6, 2000.0)}

    def sample(name, prep, planned, done, loading=Loading(), k=1.0, k_wall=1.0, dt=1e-4):
        rows = [dict(summary_row(st, 0.0 if st == "prep-p0" else float(st.split("-p")[1]), 0.5), steps=k * cost[st][0],
                     wall_time_s=k * k_wall * cost[st][1], sim_time=k * cost[st][0] * dt) for st in done]
        folder = tmp_path / "series" / name
        write_sample(folder, law, prep, rows, {}, loading=loading)
        (folder / "stages.json").write_text(json.dumps([dict(stage=st) for st in planned]))
        if not done:
            (folder / "summary.csv").unlink()

    sample("ref", Preparation(kind="type2", n=100), names, names)
    sample("dt", Preparation(kind="type2", n=100, seed=2), names, names, Loading(dt_safety=0.05), k=10.0)
    sample("big", Preparation(kind="type2", n=400, seed=3), names + ["02-load-p0.01778"], names[:1], k=2, k_wall=2, dt=0.5e-4)
    # (twice the steps, of half the time step, each of 4 times the disks, in 4 times the wall time: speed 2)
    sample("t1", Preparation(kind="type1", n=400, seed=4), names[1:], [])
    sample("a-old", Preparation(kind="type2", n=400, seed=5), names, names[:1], k=2, k_wall=2, dt=0.5e-4)
    (tmp_path / "series" / "a-old" / "superseded.txt").write_text("by big (local damping)\n")
    tables = tmp_path / "tables"
    tables.mkdir()
    (tables / "series.table").write_text("description kind n seed mur_over_a\nbig 'type2' 400 3 0.005\nbig2 'type2' 400 6 0.005\n"
                                         "t1-800 'type1' 800 4 0.005\n")
    lines = work.work_left(load_samples(tmp_path), tmp_path, tables)
    big = next(l for l in lines if l.startswith("| series | big |")).split(" | ")
    assert big[2:6] == ["400", "3 of 4", "ref", "2.00 (1)"] and big[8].rstrip(" |") == "1"
    assert float(big[6]) == round(2 * 3e6 * 4 ** work.STEPS_EXPONENT / 1e6, 1) == 12.9
    assert float(big[7]) == round(2 * 3000 * 4 ** (1 + work.STEPS_EXPONENT) / 2 / 3600, 1) == 7.1
    assert "| series | t1 | 400 | 2 of 2 | none | none done: 1 | 0.0 | 0.0 | 2 |" in lines
    assert not any(l.startswith(("| series | ref |", "| series | dt |")) for l in lines)  # finished
    assert not any(l.startswith("| series | a-old |") for l in lines)  # superseded: listed apart, not counted
    assert "- series / a-old (2 of 3 stages left): superseded, by big (local damping)" in lines
    big2 = next(l for l in lines if l.startswith("| series | big2 (not started; the program of big) |")).split(" | ")
    assert big2[2:6] == ["400", "4 of 4", "ref", "none done: 1"] and big2[8].rstrip(" |") == "1"
    assert float(big2[6]) == round((1e5 + 3e6) * 4 ** work.STEPS_EXPONENT / 1e6, 1)
    assert float(big2[7]) == round(3100 * 4 ** (1 + work.STEPS_EXPONENT) / 3600, 1)
    assert "Not counted (not started, and no sample has their parameters but for the seed): series / t1-800." in lines
    total = next(l for l in lines if l.startswith("In all about")).split()
    hours = 2 * 3000 * 4 ** (1 + work.STEPS_EXPONENT) / 2 + 3100 * 4 ** (1 + work.STEPS_EXPONENT)  # t1: no reference
    assert total[2:11] == ["about", f"{hours / 3600:.0f}", "hours", "of", "one", "core,",
                           f"{3100 * 4 ** (1 + work.STEPS_EXPONENT) / 3600:.0f}", "of", "them"]


def test_a_stage_the_samples_of_its_own_rr_lack_is_estimated_from_the_samples_of_any_rr(tmp_path):
    """A finished large-RR sample with its first stage only (a short numerics study) and a finished one of the main
    series' RR with both: a large-RR sample with none done takes its first stage from the first, its second from the
    other, and lists both."""
    cost = {"00-load-p0.01": 1e6, "01-load-p0.01334": 3e6}

    def sample(name, mur, planned, done, seed):
        rows = [dict(summary_row(st, float(st.split("-p")[1]), 0.5), steps=cost[st], wall_time_s=cost[st] / 1e4, sim_time=cost[st] * 1e-4)
                for st in done]
        folder = tmp_path / "series" / name
        write_sample(folder, ContactLaw(mur_over_a=mur, kr_over_kn_a2=1.0 if mur == 0.5 else 1e-4),
                     Preparation(kind="type2", n=100, seed=seed), rows, {})
        (folder / "stages.json").write_text(json.dumps([dict(stage=st) for st in planned]))
        if not done:
            (folder / "summary.csv").unlink()

    both = list(cost)
    sample("short-large", 0.5, both[:1], both[:1], 1)
    sample("main", 0.005, both, both, 2)
    sample("large", 0.5, both, [], 3)
    (tmp_path / "tables").mkdir()
    lines = work.work_left(load_samples(tmp_path), tmp_path, tmp_path / "tables")
    large = next(l for l in lines if l.startswith("| series | large |")).split(" | ")
    assert large[4] == "main, short-large" and float(large[6]) == 4.0 and large[8].rstrip(" |") == "0"


def test_the_steps_of_a_stage_under_way_give_the_samples_speed(tmp_path):
    """A sample with no stage done, paused a fifth into its first stage at half the reference's speed (progress.json):
    its speed is 0.5, measured on that stage, and its two stages left cost the reference's steps less those made, at
    twice the reference's wall time a step; the time step is the pause's (the reference's here). Paused after more
    steps than the reference's first stage took, that stage has none left."""
    names, cost = ["00-load-p0.01", "01-load-p0.01334"], {"00-load-p0.01": (1e6, 1000.0), "01-load-p0.01334": (2e6, 2000.0)}
    for name, done in (("ref", names), ("paused", [])):
        rows = [dict(summary_row(st, float(st.split("-p")[1]), 0.5), steps=cost[st][0], wall_time_s=cost[st][1], sim_time=cost[st][0] * 1e-4)
                for st in done]
        folder = tmp_path / "series" / name
        write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=100, seed=len(done)), rows, {})
        (folder / "stages.json").write_text(json.dumps([dict(stage=st) for st in names]))
        if not done:
            (folder / "summary.csv").unlink()
    progress = dict(stage="00-load-p0.01", steps=2e5, sim_time=2e5 * 1e-4, wall_time_s=400.0)  # 500 steps/s against 1000
    (tmp_path / "series" / "paused" / "progress.json").write_text(json.dumps(progress))
    (tmp_path / "tables").mkdir()
    lines = work.work_left(load_samples(tmp_path), tmp_path, tmp_path / "tables")
    row = next(l for l in lines if l.startswith("| series | paused |")).split(" | ")
    assert row[4:8] == ["ref", "0.50 (1)", "2.8", f"{2 * 2800 / 3600:.1f}"]
    progress.update(steps=1.5e6, sim_time=1.5e6 * 1e-4, wall_time_s=3000.0)
    (tmp_path / "series" / "paused" / "progress.json").write_text(json.dumps(progress))
    row = next(l for l in work.work_left(load_samples(tmp_path), tmp_path, tmp_path / "tables") if l.startswith("| series | paused |")).split(" | ")
    assert row[4:8] == ["ref", "0.50 (1)", "2.0", f"{2 * 2000 / 3600:.1f}"]
    (tmp_path / "series" / "paused" / "progress.json").unlink()  # without it: the reference's speed
    lines = work.work_left(load_samples(tmp_path), tmp_path, tmp_path / "tables")
    row = next(l for l in lines if l.startswith("| series | paused |")).split(" | ")
    assert row[4:8] == ["ref", "none done: 1", "3.0", f"{3000 / 3600:.1f}"]


def test_a_row_another_replaces_before_any_stage_is_neither_started_nor_left(tmp_path):
    """Of two rows with no stage done, the one whose folder holds superseded.txt (its aggregation lost, another row
    reruns it) is not listed as not started, and the study's line of the report lists it as superseded."""
    tables = tmp_path / "tables"
    tables.mkdir()
    (tables / "series.table").write_text("description kind n seed mur_over_a\nlost 'type2' 400 3 0.005\nnew 'type2' 400 4 0.005\n")
    (tmp_path / "series" / "lost").mkdir(parents=True)
    (tmp_path / "series" / "lost" / "superseded.txt").write_text("by new\n")
    n, missing = work.unstarted_rows(tmp_path, tables)["series"]
    assert n == 2 and [r.description for r in missing] == ["new"]
    # (the standing's not-started column comes from the project's own tables, which have no study "series")
    assert "| series | 0 | - | lost | - |" in report.standing(load_samples(tmp_path), tmp_path)
