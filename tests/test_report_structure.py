"""The report's structure sections on a hand-built sample whose contact changes are known."""
import dataclasses
import json
import re

import numpy as np
import pandas as pd

import report
import report_cases as cases
import report_compression_rate
import report_elastic as elastic
import report_geometry
import report_statements
import report_structure as structure
from params import ContactLaw, Loading, Preparation
from samples import load_samples
from state import State
from synthetic import lattice_state, save


def summary_row(stage, p, phi, branch="load", f0=1.0):
    return dict(stage=stage, parent="", branch=branch, pressure=p, p_star=p if f0 else np.nan, p_over_kn=p / 1e5, f0=f0, phi=phi, z=4.0,
                z_contacts=4.0, n_distant=0, res_force=0, res_moment=0, res_stress=0, res_kinetic=0, f1=max(f0, p), equilibrated=True,
                steps=1, sim_time=1.0, wall_time_s=1.0, iter=1, cell_l1=6.0, cell_l2=6.0, git="abc", yade="2025.2.0", threads=1)


def write_sample(folder, law, prep, rows, states, loading=Loading()):
    (folder / "states").mkdir(parents=True)
    params = dict(description=folder.name, law=dataclasses.asdict(law), preparation=dataclasses.asdict(prep), loading=dataclasses.asdict(loading))
    (folder / "parameters.json").write_text(json.dumps(params))
    pd.DataFrame(rows).to_csv(folder / "summary.csv", index=False)
    for name, s in states.items():
        save(s, folder / "states" / f"{name}.npz")


def malformed_table_rows(text: str) -> list[str]:
    """The rows of the Markdown tables of text whose cell count is not their header's (a stray "|" in a cell)."""
    bad, header = [], None
    for line in text.splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = len(re.findall(r"(?<!\\)\|", line))
        if header is None:
            header = cells
        elif cells != header:
            bad.append(line)
    return bad


def test_table_iv_the_displacement_field_and_the_contact_history_come_from_the_states(tmp_path):
    a = lattice_state(n_side=6)
    m = len(a.ids)
    b = State(dict(a.arrays, contact=np.arange(m) >= 4, cell=a.cell * 0.99, pos=(a.pos * 0.99) % (a.cell * 0.99)), {})  # 4 of 72 lost
    stages = {"04-load-p0.03162": a, "05-load-p0.04217": b, "10-load-p0.1778": a, "11-load-p0.2371": b, "20-load-p1": b, "21-unload-p0.2371": a}
    rows = [summary_row(k, float(k.split("-p")[1]), 0.785, branch=k.split("-")[1]) for k in stages]
    folder = tmp_path / "series" / "t2RR"
    write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2"), rows, stages)
    np.savez(folder / "states" / "11-load-p0.2371.history.npz", event_record=np.array([0, 0, 1]), event_ids=np.array([[0, 1], [1, 2], [0, 1]]),
             event_created=np.array([True, True, False]), n_contacts=np.array([2, 1]), t=np.array([0.0, 0.16]), phi=np.array([0.5, 0.501]))
    out = tmp_path / "report"
    text = report.build(tmp_path, out).read_text()
    assert f"| t2RR (N = 1400) | 0.005 | 2.0 | {100 * (68 / 72 - 1):.2f} | 68 (94.4 %) | 4 (5.6 %) | 0 (0.0 %) |" in text
    assert "| difference (this - paper) | | -1.2 |" in text  # 2.0 % against the paper's 3.2 %
    # the glance: the one type 2 sample's changes beside the paper's, destroyed as a share of the initial contacts
    d_phi = 100 * (0.99**-2 - 1) - 3.2  # the cell shrunk by 1 % each way, against the paper's 3.2 %
    assert f"| dPhi (%) from P* = 0.177 to 0.237, type 2, mu_R/a = 0.005 | 3.2 | 2.0 | - | 1 | {d_phi:+.3f} (no combined error bar) | Table IV |" in text
    destroyed = 100 * 4 / 72 - 100 * 112 / (2084 + 112)
    assert f"| contacts destroyed (% of the initial) from P* = 0.177 to 0.237, type 2, mu_R/a = 0.005 | 5.1 | 5.6 | - | 1 | {destroyed:+.3f} (no" in text
    assert (out / "displacement_t2RR.png").is_file() and (out / "contact_history.png").is_file()
    assert "rms non-affine 0.0000 a; contacts maintained 94.4 %" in text  # a homogeneous compression is all affine
    stages = (out / report.STAGES_FILE).read_text()  # the appendix: each sample's stages and microstructure
    assert "| 04-load-p0.03162 | 4.000 | 0.000 | 0.000 | 0.000 | 4.000 | 0.000 | 1.000 |" in stages  # square lattice, equal forces: Z2 = 1
    # the square lattice's moduli (normal and tangential springs along the axes): B = G = K_N / 2
    assert "| 04-load-p0.03162 | P* = 0.03162 | 0.0001 | 5.000e-01 | 5.000e-01 |" in stages  # in t2RR's section of the appendix
    assert (out / "moduli.png").is_file() and (out / "eq7_elastic_prediction.png").is_file() and (out / "force_pdf_scaled.png").is_file()
    assert (folder / "moduli.csv").is_file()
    assert malformed_table_rows(text) == [] and malformed_table_rows(stages) == []


def test_error_against_run_time_compares_each_setting_with_the_most_accurate_one(tmp_path):
    """Synthetic summaries: the time-step settings differ by known shifts of Phi."""
    p = 0.01 * 10 ** (np.arange(18) / 8)
    for name, shift, wall, done in (("ref-s21", 0.002, 1.0, 18), ("dt0.05-s21", 0.0, 2.0, 18), ("dt0.05-s22", 0.0, 2.0, 18),
                                    ("ref-s22", 0.05, 1.0, 5)):  # the last one still running: not counted
        folder = tmp_path / "error-vs-time" / name
        rows = [dict(summary_row(f"{k:02d}-load-p{q:.4g}", q, 0.5 + 0.1 * np.log10(q / 0.01) + shift), wall_time_s=wall * 3600 / len(p),
                     steps=wall * 1e6 / len(p)) for k, q in enumerate(p)]
        write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400, seed=21), rows[:done], {})
        (folder / "stages.json").write_text(json.dumps([dict(stage=r["stage"]) for r in rows]))
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "Rows of `yade-scripts/tables/error-vs-time.table` finished: 3 of 33; unfinished: ref-s22; not started: ref-s23," in text
    line = next(l for l in text.splitlines() if l.startswith("| time step c | ref |"))
    cells = [c.strip() for c in line.split("|")]
    # disk-steps (1e6 steps x 400 disks), wall time, Phi(0.01), Phi(0.1), Phi(1) against dt0.05 (each with its size in
    # floors: none here, the two dt0.05 seeds being equal)
    assert cells[4] == "0.40" and cells[5] == "1.00" and [c.split()[0] for c in cells[6:9]] == ["+0.0020"] * 3
    assert "| time step c | dt0.2 | missing |" in text
    assert "| kappa | missing (its most accurate setting kappa1e6 has not run) |" in text
    # steps against N: the three samples loaded to P* = 1.334 (their parameters.json: the default numerics), 1, 2, 2 M steps
    assert "| 400 | 3 | 1.67 +- 0.58 |" in text


def test_branches_are_read_with_their_source_and_kept_out_of_the_pooled_sections(tmp_path):
    """Loading.branch_of: a moist tamping and an unloading path (Fig. 13) take their loading from their source sample,
    show in their own sections, and are not pooled (the moduli, the consolidation figure, Table II's sample count)."""
    law, prep = ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400, seed=1)
    a = lattice_state(n_side=4)
    load = [summary_row(f"{k:02d}-load-p{p:.4g}", p, phi) for k, (p, phi) in enumerate([(0.01, 0.50), (0.1, 0.60), (1.0, 0.70), (10, 0.78)])]
    write_sample(tmp_path / "series" / "src", law, prep, load, {"01-load-p0.1": a, "03-load-p10": a})
    tamp = [dict(summary_row("04-tamp-f0off", 1e-4, 0.7801, branch="tamp", f0=0.0), parent="03-load-p10"),
            dict(summary_row("05-tamp-p1e-05", 1e-5, 0.7795, branch="tamp", f0=0.0), p_over_kn=1e-5)]
    write_sample(tmp_path / "series" / "tamp", law, prep, tamp, {"04-tamp-f0off": a},
                 loading=Loading(program="moist_tamping", branch_of="src"))
    path = [dict(summary_row("u0-00-p0.01", 0.01, 0.6003, branch="u0"), parent="01-load-p0.1"),
            summary_row("u0-01-p0.1", 0.1, 0.6004, branch="u0"), summary_row("u0-02-p1", 1.0, 0.6990, branch="u0")]
    write_sample(tmp_path / "other" / "reload", law, prep, path, {}, loading=Loading(program="reload", unload_from=(0.1,), branch_of="../series/src"))
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert ("- tamp (a branch of series/src):\n  - Phi 0.7800 at P* = 10 (Phi_max 0.7800), 0.7801 once F0 = 0, 0.7795 at P / K_N = 1e-05 "
            "(05-tamp-p1e-05); cohesionless samples compressed directly: 0.805 (paper, Table II)\n"
            "  - when F0 goes to zero: of 32 contacts 32 kept, 0 lost, 0 created; rms displacement, affine part removed, 0 a (the paper") in text
    # Eq. 7 about the state at P_c* (the lattice's B = K_N / 2): Phi_c (P - P_c) / B = 0.6 (1e-7 - 1e-6) / 0.5
    assert ("- reload, path u0: unloaded from P_c* = 0.1 (Phi 0.6000) to 0.01: Phi 0.6003 (+3.0e-04; Eq. 7 about P_c*, B = 0.5 K_N: "
            "-1.1e-06); reloaded to P_c*: 0.6004 "
            "(+4.0e-04); at P* = 1: 0.6990 against 0.7000 on the direct curve") in text
    assert (tmp_path / "report" / "unloading_paths.png").is_file()
    assert "![unbearable without adhesion](unbearable_without_adhesion.png)" in text  # the source's two loading states
    assert "| type 2 (P* = 0.01) | yes | 400 | 1 | 0.500 (one sample) |" in text  # the branches have no 00-load row anyway
    # the appendix's moduli and geometry tables list the source's states, not the branch's (which exists: F0 off)
    appendix = {part.split("\n", 1)[0]: part for part in (tmp_path / "report" / report.STAGES_FILE).read_text().split("\n## ")[1:]}
    assert "Elastic moduli of its states" in appendix["series / src"] and "| 03-load-p10 | P* = 10 |" in appendix["series / src"]
    assert "Elastic moduli of its states" not in appendix["series / tamp"] and "Geometry of its" not in appendix["series / tamp"]


def test_a_failed_stage_is_listed_with_its_message(tmp_path):
    import json as json_

    folder = tmp_path / "extremes" / "kappa1e7"
    folder.mkdir(parents=True)
    (folder / "failure.json").write_text(json_.dumps(dict(stage="00-load-p0.01", message="equilibrium at p = 0.01: not reached after 5 steps", git="abc")))
    a = lattice_state(n_side=4)
    write_sample(tmp_path / "series" / "ok", ContactLaw(), Preparation(kind="type1"), [summary_row("00-load-p0.01", 0.01, 0.785)], {"00-load-p0.01": a})
    write_sample(tmp_path / "extremes" / "kappa1e3", ContactLaw(kappa=1e3), Preparation(kind="type1", n=200), [summary_row("00-load-p0.01", 0.01, 0.6)],
                 {"00-load-p0.01": a})
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "- extremes / kappa1e7: stage 00-load-p0.01 failed" in text and "not reached after 5 steps" in text
    # the numerical studies stay out of the comparison with the paper
    assert "| type 1 (P* = 0.01) | no | 1400 | 1 | 0.785 (one sample) |" in text and "| type 1 (P* = 0.01) | no | 200 |" not in text
    assert "| extremes | kappa1e3 |" in text  # but not out of the provenance
    assert "- extremes (2 of 7 started): eN0.9, " in text  # the table's rows that have not run (kappa1e7 did, and failed)
    assert "stopped at 00-load-p0.01" in text  # the extreme cases' table says what happened


def test_a_superseded_sample_stays_out_of_the_comparison_with_the_paper(tmp_path):
    """Two type 1 samples at P* = 0.01, Phi 0.785 and 0.6, the second replaced by the first (its superseded.txt): Table
    II counts one sample, at 0.785; the provenance still lists the second, marked."""
    a = lattice_state(n_side=4)
    for name, phi, seed in (("new", 0.785, 1), ("old", 0.6, 2)):
        write_sample(tmp_path / "series" / name, ContactLaw(), Preparation(kind="type1", seed=seed), [summary_row("00-load-p0.01", 0.01, phi)],
                     {"00-load-p0.01": a})
    (tmp_path / "series" / "old" / "superseded.txt").write_text("by new\n")
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "| type 1 (P* = 0.01) | no | 1400 | 1 | 0.785 (one sample) |" in text
    assert "| series | old (superseded: see Work left) |" in text and "| series | new |" in text


def test_a_stage_started_from_a_rebuilt_state_file_says_so(tmp_path):
    a = lattice_state(n_side=4)
    rows = [summary_row("00-load-p0.01", 0.01, 0.785), dict(summary_row("01-load-p0.01334", 0.01334, 0.786), parent="00-load-p0.01", start="state file"),
            dict(summary_row("02-load-p0.01778", 0.01778, 0.787), parent="01-load-p0.01334", start="checkpoint"),
            dict(summary_row("03-load-p0.02371", 0.02371, 0.788), parent="02-load-p0.01778", start="pause state file")]
    write_sample(tmp_path / "series" / "t1", ContactLaw(), Preparation(kind="type1"), rows, {"00-load-p0.01": a})
    (tmp_path / "report").mkdir()
    (tmp_path / "report" / "network_gone_00-load-p0.01.png").write_bytes(b"an earlier build's figure")
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert not (tmp_path / "report" / "network_gone_00-load-p0.01.png").exists() and (tmp_path / "report" / "phi_vs_pressure.png").is_file()
    stages = (tmp_path / "report" / report.STAGES_FILE).read_text()
    lines = [l for l in stages.splitlines() if l.startswith("| 0") and l.endswith("|")]
    assert any(l.startswith("| 00-load-p0.01 |") and l.endswith("| the fluid |") for l in lines)
    assert any(l.startswith("| 01-load-p0.01334 |") and l.endswith("| 00-load-p0.01, rebuilt from its state file |") for l in lines)
    assert any(l.startswith("| 02-load-p0.01778 |") and l.endswith("| 01-load-p0.01334 |") for l in lines)
    assert any(l.startswith("| 03-load-p0.02371 |") and l.endswith("| 02-load-p0.01778, resumed from a pause rebuilt from its state file |")
               for l in lines)


def test_the_force_distributions_show_one_case_the_papers_without_rr_never_pooled():
    """Figs. 18-19 are of samples without RR: type 2 at the paper's N first (its unloading states too, for the
    overconsolidated state of Fig. 18); other kinds, RR levels, sizes and preparations (V0/V* = 95) left out."""
    rows = pd.DataFrame([dict(sample=s, kind=k, rr=rr, mur_over_a=mur, n=n, branch=b, main_prep=s != "t2-v95")
                         for s, k, rr, mur, n, b in (
        ("t2-1400", "type2", False, 0.0, 1400, "load"), ("t2-300", "type2", False, 0.0, 300, "load"),
        ("t2RR-1400", "type2", True, 0.005, 1400, "load"), ("t1-1400", "type1", False, 0.0, 1400, "load"),
        ("t2-1400", "type2", False, 0.0, 1400, "unload"), ("free", "cohesionless", False, 0.0, 1400, "load"),
        ("t2-v95", "type2", False, 0.0, 1400, "load"))])
    sel, case = report.force_case(rows)
    assert list(sel["sample"]) == ["t2-1400", "t2-1400"] and list(sel.branch) == ["load", "unload"] and case == "type 2, no RR, N = 1400"
    sel, case = report.force_case(rows[rows["sample"] != "t2-1400"])
    assert list(sel["sample"]) == ["t2-300"] and case == "type 2, no RR, N = 300"  # the only size there is of that case
    sel, case = report.force_case(rows[(rows.kind != "type1") & ~rows["sample"].str.startswith("t2-")])
    assert list(sel["sample"]) == ["t2RR-1400"] and case == "type 2 with RR, N = 1400"
    assert report.force_case(rows[rows.kind == "cohesionless"])[0].empty


def test_the_cell_dynamics_study_sets_each_settings_phi_beside_the_papers(tmp_path):
    """Two seeds of the default setting with known Phi: mean, spread and deviation from the paper's 0.811; the other
    settings of the table missing."""
    for seed, phi, rate in ((1, 0.801, 0.9), (2, 0.799, 0.8)):
        folder = tmp_path / "cell-dynamics" / f"base-s{seed}"
        row = dict(summary_row("00-load-p1e-05", 1.0, phi, f0=0.0), sim_time=50.0, max_rate_over_limit=rate)
        write_sample(folder, ContactLaw(cohesive=False, mur_over_a=0), Preparation(kind="cohesionless", n=400, seed=seed), [row], {})
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "| cohesionless | defaults: cell_mass 1, cell_damping 0.25, I_a 0.05 | 2 / 4 | 0.8000 +- 0.0014 | -0.0110 | 4.000 | 0.85 | 50 | 1 |" in text
    assert "| cohesionless | cell_mass 10 | 0 / 4 | missing |" in text and "| type1 | cell_mass 10 | 0 / 4 | missing | paper 0.723 +- 0.001 |" in text
    assert "| type2 | cell_damping 0 | 0 / 4 | missing | paper 0.472 +- 0.008 |" in text  # type 2 against its own Table II row
    # a type 2 sample has two preparation stages before its compression: only the compression's Phi counts
    folder = tmp_path / "cell-dynamics" / "t2-base-s1"
    rows = [dict(summary_row(st, p, phi, branch=branch, f0=1.0), sim_time=100.0, max_rate_over_limit=0.05)
            for st, branch, p, phi in (("prep-aggregated", "prep", 0.0, 0.36), ("prep-p0", "prep", 0.0, 0.3602),
                                       ("00-load-p0.01", "load", 0.01, 0.4951))]
    write_sample(folder, ContactLaw(mur_over_a=0), Preparation(kind="type2", n=400, seed=1), rows, {})
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "| type2 | defaults: cell_mass 1, cell_damping 0.25, I_a 0.05 | 1 / 4 | 0.4951 | +0.0231 |" in text
    stages = (tmp_path / "report" / report.STAGES_FILE).read_text()  # the appendix, linked from the report
    assert f"]({report.STAGES_FILE})" in text and "## cell-dynamics / base-s1" in stages and "| 00-load-p1e-05 |" not in text
    assert "| 00-load-p1e-05 | P/K_N = 1e-05 |" in stages and "| 0.90 | the fluid |" in stages  # the stage table's rate column
    assert "No sample outside the numerical studies" in text  # a numerical study stays out of the paper's tables


def test_the_one_step_experiment_lists_each_value_with_its_collapse_and_draws_its_traces(tmp_path):
    """A hand-made one-step folder (two cell masses and a replica of the default): Delta Phi, the change from the
    default's (cell_mass 1), the stress range, the replicas' spread and the figure, values in order."""
    folder = tmp_path / "one-step" / "t2RR-n300-09-load-p0.1334-cell_mass"
    folder.mkdir(parents=True)
    base = dict(state="results/default/t2RR-n300/states/09-load-p0.1334.npz", stage="09-load-p0.1334", p_from=0.1334, p_to=0.1778,
                setting="cell_mass", phi_start=0.6189, steps=1000, max_rate_over_limit=0.1, equilibrated=True, wall_time_s=30.0)
    rows = [dict(base, value=1.0, phi=0.6524, duration=45.0, lowest_stress_over_p=0.36, peak_stress_over_p=1.77, max_kinetic=1e-4),
            dict(base, value=0.01, phi=0.6885, duration=21.8, lowest_stress_over_p=0.39, peak_stress_over_p=1.87, max_kinetic=2e-3),
            dict(base, value=1.000001, phi=0.6624, duration=40.0, lowest_stress_over_p=0.36, peak_stress_over_p=1.77, max_kinetic=1e-4)]
    pd.DataFrame(rows).to_csv(folder / "runs.csv", index=False)
    t = np.arange(0, 20, 0.05)
    for v in ("1", "0.01", "1.000001"):
        pd.DataFrame(dict(t=t, sigma1=0.1778 * np.ones_like(t), sigma2=0.1778 * np.ones_like(t), phi=0.62 + 0 * t, kinetic=0 * t,
                          rate1=0 * t, rate2=0 * t)).to_csv(folder / f"trace-{v}.csv", index=False)
    text = report.build(tmp_path, tmp_path / "report").read_text()
    lines = [l for l in text.splitlines() if l.startswith("| results/default/t2RR-n300/states/09-load-p0.1334.npz")]
    assert len(lines) == 3 and "| cell_mass | 0.01 | 0.61890 | 0.68850 | +6.96e-02 | +3.61e-02 | 21.8 | 0.39, 1.87 |" in lines[0]
    assert "| cell_mass | 1 | 0.61890 | 0.65240 | +3.35e-02 | +0.00e+00 | 45.0 | 0.36, 1.77 |" in lines[1]
    assert "| cell_mass | 1.000001 | 0.61890 | 0.66240 | +4.35e-02 | +1.00e-02 |" in lines[2]
    # the default and its replica: their spread, the step's chaos (std of 0.6524 and 0.6624: 0.0071)
    assert "2 replicas of cell_mass = 1, Phi after 0.65740 +- 7.1e-03 (range 0.65240-0.66240)" in text
    assert (tmp_path / "report" / "one_step_t2RR-n300-09-load-p0.1334-cell_mass.png").is_file()


def test_figs_8_9_take_the_type_2_samples_of_the_papers_size_by_case(tmp_path):
    """The main series and special samples of N = 1400 are labelled by V0/V*, mu_R/a and K_R; another size, a type 1
    sample and a sample loaded from a lower first pressure (Fig. 12's) are not drawn."""
    rows = [summary_row("00-load-p0.01", 0.01, 0.5), summary_row("01-load-p0.01334", 0.01334, 0.51)]
    samples = {"main": (ContactLaw(mur_over_a=0.005), Preparation(kind="type2")),
               "norr": (ContactLaw(mur_over_a=0.0), Preparation(kind="type2", seed=2)),
               "agitated": (ContactLaw(mur_over_a=0.0), Preparation(kind="type2", v0_over_vstar=95, seed=3)),
               "small": (ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400)),
               "typeone": (ContactLaw(mur_over_a=0.005), Preparation(kind="type1")),
               "low": (ContactLaw(mur_over_a=0.005), Preparation(kind="type2", first_pressure=0.002, seed=4))}
    for name, (law, prep) in samples.items():
        write_sample(tmp_path / "special" / name, law, prep, rows, {})
    df = load_samples(tmp_path)
    picked = [(case, sample) for case, sample, _ in cases.samples_by_case(df)]
    assert picked == [("V0/V* = 9.5, mu_R/a = 0", "norr"), ("V0/V* = 9.5, mu_R/a = 0.005, K_R/(K_N a^2) = 0.0001", "main"),
                      ("V0/V* = 95, mu_R/a = 0", "agitated")]
    assert cases.figure_cases(df, tmp_path) == "consolidation_cases.png" and (tmp_path / "consolidation_cases.png").is_file()
    assert cases.figure_cases(df[df["sample"] == "small"], tmp_path) is None


def test_the_agitation_table_counts_each_gel_once_at_its_own_size_with_the_default_numerics(tmp_path):
    """Section III C 3 in numbers: two seeds of the main case pool (Phi 0.53, 0.55: 0.540 +- 0.014), a rerun of the
    first seed's gel in another study counts once, V0/V* = 0.095 at N = 400 has its own row; a sample with another
    time step, one loaded from a lower first pressure and a type 1 sample are left out."""
    def rows(z0, phi, z, first=0.01):
        return [dict(summary_row("prep-p0", 0.0, 0.36, branch="prep"), z=z0),
                dict(summary_row(f"00-load-p{first:g}", first, phi), z=z)]
    rr = ContactLaw(mur_over_a=0.005)
    samples = {("series", "main"): (Preparation(kind="type2"), Loading(), rows(2.6, 0.53, 2.9)),
               ("series", "main2"): (Preparation(kind="type2", seed=2), Loading(), rows(2.5, 0.55, 3.0)),
               ("zrerun", "again"): (Preparation(kind="type2"), Loading(), rows(2.6, 0.60, 2.9)),
               ("special", "slow"): (Preparation(kind="type2", n=400, v0_over_vstar=0.095, seed=14), Loading(), rows(2.0, 0.62, 2.89)),
               ("special", "dt"): (Preparation(kind="type2", seed=3), Loading(dt_safety=0.05), rows(2.6, 0.70, 2.9)),
               ("special", "low"): (Preparation(kind="type2", first_pressure=0.002, seed=4), Loading(), rows(2.6, 0.45, 2.9, 0.002)),
               ("special", "one"): (Preparation(kind="type1", seed=5), Loading(), rows(2.6, 0.69, 2.9))}
    for (study, name), (prep, loading, stage_rows) in samples.items():
        write_sample(tmp_path / study / name, rr, prep, stage_rows, {}, loading)
    df = load_samples(tmp_path)
    lines = [l for l in cases.agitation(df) if l.startswith("| 0.005")]
    assert lines == ["| 0.005 | 0.0001 | 400 | 0.095 | 1 | 2.000 | 0.620 | 2.890 |",
                     "| 0.005 | 0.0001 | 1400 | 9.5 | 2 | 2.550 +- 0.071 | 0.540 +- 0.014 | 2.950 +- 0.071 |"]
    assert cases.agitation(df[df["sample"] == "one"])[0].startswith("missing")


def test_the_first_compressions_against_i_a_name_each_gels_agitation_and_size(tmp_path):
    """Two gels' first compressions rerun with I_a 0.05 and 0.002 (runs.csv of one_step.py): one row per run, I_a in
    decreasing order, each with its gel's V0/V* and N read from the sample's parameters.json, and what its runs held
    (one_step.py --with) if anything; a cell_mass rerun of the same state and an I_a rerun of a later stage are other
    experiments, left out."""
    rr = ContactLaw(mur_over_a=0.005)
    for name, prep in (("slow", Preparation(kind="type2", n=400, v0_over_vstar=0.095)), ("main", Preparation(kind="type2", n=300))):
        write_sample(tmp_path / "special" / name, rr, prep, [summary_row("prep-p0", 0.0, 0.36, branch="prep")], {})

    def runs(case, sample, stage, setting, values, held=""):
        folder = tmp_path / "one-step" / case
        folder.mkdir(parents=True)
        pd.DataFrame([dict(state=f"results/special/{sample}/states/{stage}.npz", stage=stage, setting=setting, held=held, value=v, phi=phi,
                           duration=d, max_rate_over_limit=rate, peak_stress_over_p=peak, wall_time_s=100.0)
                      for v, phi, d, rate, peak in values]).to_csv(folder / "runs.csv", index=False)

    runs("slow-prep-p0-i_a", "slow", "prep-p0", "i_a", [(0.002, 0.6016, 224.3, 1.0, 7.1), (0.05, 0.6206, 196.3, 0.063, 12.5)])
    runs("main-prep-p0-i_a", "main", "prep-p0", "i_a", [(0.05, 0.5706, 150.0, 0.05, 9.0), (0.002, 0.5424, 209.8, 1.0, 5.2)])
    runs("main-prep-p0-cell_mass", "main", "prep-p0", "cell_mass", [(10.0, 0.55, 500.0, 0.02, 4.0)])
    runs("main-09-load-i_a", "main", "09-load-p0.1334", "i_a", [(0.01, 0.7, 10.0, 0.1, 1.1)])
    runs("main-prep-p0-i_a-quench_time5000", "main", "prep-p0", "i_a", [(0.0001, 0.51, 1840.0, 1.0, 3.0)], held="quench_time=5000")
    lines = cases.first_compression_rate(tmp_path, tmp_path)
    assert "| main, quench_time=5000 | 9.5 | 0.005 | 300 | 0.0001 | 0.5100 | 1840 | 1.00 | 0.0001 | 3.0 | 100 |" in lines
    rows = [l for l in lines if l.startswith("| main |") or l.startswith("| slow |")]
    assert rows == ["| main | 9.5 | 0.005 | 300 | 0.05 | 0.5706 | 150 | 0.05 | 0.0025 | 9.0 | 100 |",
                    "| main | 9.5 | 0.005 | 300 | 0.002 | 0.5424 | 210 | 1.00 | 0.002 | 5.2 | 100 |",
                    "| slow | 0.095 | 0.005 | 400 | 0.05 | 0.6206 | 196 | 0.06 | 0.0032 | 12.5 | 100 |",
                    "| slow | 0.095 | 0.005 | 400 | 0.002 | 0.6016 | 224 | 1.00 | 0.002 | 7.1 | 100 |"]
    assert (tmp_path / "first_compression_rate.png").is_file()
    assert cases.first_compression_rate(tmp_path / "none")[0].startswith("missing")


def test_fig_12_measures_a_low_first_pressure_sample_against_eq9_extrapolated(tmp_path):
    """A sample loaded from P* = 0.002 on Eq. 9 (Table III's RR parameters) but 0.004 above it at 0.00475, and one
    state beyond P0* far from it (not counted): its largest distance is 0.004, over the states up to P0*."""
    fit = report.eq11_of("mu_R/a=0.005")
    p = [0.002 * 10 ** (k / 8) for k in range(11)]  # 0.002 ... 0.0267 (10 states), then 0.0356 beyond P0* = 0.0316
    phi = [1 / cons_eq9(q, fit) for q in p]
    phi[3] += 0.004
    phi[-1] = 0.9
    rows = [summary_row(f"{k:02d}-load-p{q:.4g}", q, f) for k, (q, f) in enumerate(zip(p, phi))]
    write_sample(tmp_path / "special" / "low", ContactLaw(mur_over_a=0.005), Preparation(kind="type2", first_pressure=0.002), rows, {})
    write_sample(tmp_path / "series" / "main", ContactLaw(mur_over_a=0.005), Preparation(kind="type2"),
                 [summary_row("00-load-p0.01", 0.01, 0.52)], {})
    lines = cases.low_first_pressure(load_samples(tmp_path), fit, tmp_path)
    assert f"- low: Phi {phi[0]:.4f} at P* = 0.002; from there to P0* = 0.0316, at most 0.004 from Eq. 9 extrapolated (10 states)" in lines
    assert (tmp_path / "low_first_pressure.png").is_file()


def cons_eq9(p, fit):
    """1/Phi of Eq. 9 by hand: 1/Phi0 - lambda ln(P*/P0*)."""
    return 1 / fit["phi0"] - fit["lam"] * np.log(p / fit["p0"])


def test_fig_6_compares_type_1_with_the_mean_type_2_of_the_same_rr(tmp_path):
    """Type 1 0.2 above type 2 at P* = 0.01 and on it at 1; two type 2 samples of the same RR (their mean and spread),
    one of another RR level (mu_R/a = 0.05, left out)."""
    def rows(phis):
        return [summary_row(f"{k:02d}-load-p{p:g}", p, f) for k, (p, f) in enumerate(zip((0.01, 0.1, 1.0), phis))]
    law = ContactLaw(mur_over_a=0.005)
    write_sample(tmp_path / "series" / "t1", law, Preparation(kind="type1"), rows((0.70, 0.70, 0.74)), {})
    write_sample(tmp_path / "series" / "t2a", law, Preparation(kind="type2", seed=1), rows((0.49, 0.60, 0.73)), {})
    write_sample(tmp_path / "series" / "t2b", law, Preparation(kind="type2", seed=2), rows((0.51, 0.62, 0.75)), {})
    write_sample(tmp_path / "special" / "t2big", ContactLaw(mur_over_a=0.05, kr_over_kn_a2=1e-2), Preparation(kind="type2", seed=3),
                 rows((0.30, 0.30, 0.30)), {})
    lines = cases.types(load_samples(tmp_path), tmp_path)
    spread = np.std([0.49, 0.51], ddof=1)
    assert (f"| t1 | 0.005 | 2 | +0.200 (type 2 spread {spread:.3f}) | +0.090 (type 2 spread {spread:.3f}) | "
            f"+0.000 (type 2 spread {spread:.3f}) | missing |") in lines
    assert (tmp_path / "types.png").is_file()


def test_samples_of_two_studies_with_the_same_name_stay_apart(tmp_path):
    """Two type 1 samples named t1 in two studies (Phi1 - Phi2 = +0.2 and +0.1 at P* = 0.01): two rows, each named with
    its study; a name of one study alone keeps its plain name."""
    def rows(phis):
        return [summary_row(f"{k:02d}-load-p{p:g}", p, f) for k, (p, f) in enumerate(zip((0.01, 0.1), phis))]
    law = ContactLaw(mur_over_a=0.005)
    write_sample(tmp_path / "series" / "t1", law, Preparation(kind="type1"), rows((0.70, 0.72)), {})
    write_sample(tmp_path / "sweep" / "t1", law, Preparation(kind="type1", seed=2), rows((0.60, 0.71)), {})
    write_sample(tmp_path / "series" / "t2", law, Preparation(kind="type2"), rows((0.50, 0.62)), {})
    df = load_samples(tmp_path)
    assert sorted(df["sample"].unique()) == ["series/t1", "sweep/t1", "t2"]
    lines = cases.types(df, tmp_path)
    assert "| series/t1 | 0.005 | 1 | +0.200 | +0.100 | missing | missing |" in lines
    assert "| sweep/t1 | 0.005 | 1 | +0.100 | +0.090 | missing | missing |" in lines


def test_a_gradual_moist_tamping_lists_each_fraction_with_its_contact_changes(tmp_path):
    """Loading.tamp_fractions: F0 halved (no contact lost), then zero (4 of the 32 lost): each state against the one
    before, and the whole removal against the loading's top; the unloading after it compacts the packing by 0.0019."""
    law, prep = ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400, seed=1)
    a = lattice_state(n_side=4)
    b = State(dict(a.arrays, contact=np.arange(len(a.ids)) >= 4), {})
    rows = [summary_row("00-load-p10", 10, 0.78),
            summary_row("01-tamp-f0x0.5", 10, 0.7805, branch="tamp", f0=0.5),
            dict(summary_row("02-tamp-f0off", 1e-4, 0.7811, branch="tamp", f0=0.0), p_over_kn=1e-4),
            dict(summary_row("03-tamp-p1e-05", 1e-5, 0.7830, branch="tamp", f0=0.0), p_over_kn=1e-5)]
    write_sample(tmp_path / "series" / "gradual", law, prep, rows, {"00-load-p10": a, "01-tamp-f0x0.5": a, "02-tamp-f0off": b},
                 loading=Loading(program="moist_tamping", p_max=10, tamp_fractions=(0.5,)))
    lines = structure.moist_tamping(load_samples(tmp_path), report.paper)
    assert "  - Phi 0.7800 at P* = 10 (Phi_max 0.7800), 0.7811 once F0 = 0, 0.7830 at P / K_N = 1e-05 (03-tamp-p1e-05); " \
           "cohesionless samples compressed directly: 0.805 (paper, Table II)" in lines
    assert any(l.startswith("  - when F0 goes to zero: of 32 contacts 28 kept, 4 lost, 0 created") for l in lines)
    assert ("  - F0 removed in 2 steps at P* = 10 (units of the initial F0): F0 = 0.5: Phi 0.7805, 0 lost, 0 created; "
            "F0 = 0: Phi 0.7811, 4 lost, 0 created") in lines
    assert "  - unloaded without adhesion: Phi 0.7811 -> 0.7830; its largest compaction, P / K_N = 0.0001 -> 1e-05: +0.0019" in lines


def test_a_folder_with_copied_stages_but_not_run_yet_is_left_out_with_a_warning(tmp_path, capsys):
    """A quench-zeta row's folder holds its copied summary rows before its run writes parameters.json."""
    write_sample(tmp_path / "series" / "t2", ContactLaw(), Preparation(kind="type2"), [summary_row("00-load-p0.01", 0.01, 0.5)], {})
    copied = tmp_path / "series" / "t2-copy"
    copied.mkdir()
    (copied / "summary.csv").write_text((tmp_path / "series" / "t2" / "summary.csv").read_text())
    df = load_samples(tmp_path)
    assert list(df["sample"].unique()) == ["t2"]
    assert "t2-copy: a summary.csv without parameters.json (not run yet): left out" in capsys.readouterr().err


def test_where_the_study_stands_counts_each_samples_stages_against_its_plan(tmp_path):
    """Four samples of one study, each planning two stages: one with both done, one with one done, one with none done
    but a stage under way (progress.json), one replaced by another (superseded.txt); a fifth with a failed stage. The
    status table sorts each into its column, with its stages done over planned."""
    a = lattice_state(n_side=4)
    plan = [dict(stage="00-load-p0.01", parent=None, branch="load"), dict(stage="01-load-p0.01334", parent="00-load-p0.01", branch="load")]
    rows = [summary_row("00-load-p0.01", 0.01, 0.785), summary_row("01-load-p0.01334", 0.01334, 0.79)]
    for name, done in (("full", 2), ("half", 1), ("old", 1), ("broken", 1)):
        write_sample(tmp_path / "series" / name, ContactLaw(), Preparation(kind="type1"), rows[:done],
                     {r["stage"]: a for r in rows[:done]})
    going = tmp_path / "series" / "going"
    going.mkdir(parents=True)
    (going / "parameters.json").write_text((tmp_path / "series" / "half" / "parameters.json").read_text())
    (going / "progress.json").write_text(json.dumps(dict(stage="00-load-p0.01", loop="equilibrium", steps=10, sim_time=1.0, wall_time_s=1.0,
                                                         phi=0.5, date="today", git="abc")))
    for name in ("full", "half", "old", "broken", "going"):
        (tmp_path / "series" / name / "stages.json").write_text(json.dumps(plan))
    (tmp_path / "series" / "old" / "superseded.txt").write_text("by full\n")
    (tmp_path / "series" / "broken" / "failure.json").write_text(json.dumps(dict(stage="01-load-p0.01334", message="diverged")))
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "| series | 1: full | broken (1 / 2, failed), going (0 / 2), half (1 / 2) | old | - |" in text
    assert text.index("## Where the study stands") < text.index("## Samples and provenance")


def test_the_papers_network_figures_show_the_complete_sample_nearest_fig_2_and_the_large_rr_one(tmp_path):
    """Figs. 2-4 and 20 come from one sample: of the complete type 2 samples with RR at N = 1400, the one whose Phi
    at P* = 0.01 is nearest Fig. 2's 0.5132 (not one under way, however near; not one of another N); Fig. 25 from the
    large-RR sample.  Each row is the state at the figure's pressure and branch, and each is drawn."""
    def cycle(phi01):
        return [summary_row("00-load-p0.01", 0.01, phi01), summary_row("10-load-p0.1778", 0.1778279410038922, 0.63),
                summary_row("25-load-p13.34", 13.335214321633239, 0.7778), summary_row("50-unload-p0.01", 0.01, 0.7776, branch="unload")]
    samples = {"far": (0.005, 1400, cycle(0.530)), "near": (0.005, 1400, cycle(0.515)), "underway": (0.005, 1400, cycle(0.5132)[:2]),
               "small": (0.005, 400, cycle(0.5132)), "large": (0.5, 1400, cycle(0.38))}
    lattice = lattice_state(n_side=4)
    for name, (mur, n, rows) in samples.items():
        write_sample(tmp_path / "series" / name, ContactLaw(mur_over_a=mur), Preparation(kind="type2", n=n), rows, {r["stage"]: lattice for r in rows})
    df = load_samples(tmp_path)
    picked = [(figure[0], r["sample"], r.stage) for figure, r in report.paper_network_rows(df)]
    assert picked == [("Fig. 2", "near", "00-load-p0.01"), ("Fig. 3", "near", "10-load-p0.1778"), ("Fig. 4", "near", "25-load-p13.34"),
                      ("Fig. 20", "near", "50-unload-p0.01"), ("Fig. 25", "large", "00-load-p0.01")]
    lines = report.paper_networks(df, tmp_path)
    assert "| Fig. 2 | a 1400-disk sample with RR in its initial state | 0.5132 | near / 00-load-p0.01 | 0.5150 |" in lines
    assert all((tmp_path / f"network_{s}_{stage}.png").is_file() for _, s, stage in picked)
    without = report.paper_networks(df[df["sample"] != "large"], tmp_path)
    assert any(l.startswith("| Fig. 25 |") and "missing" in l for l in without)


def test_the_geometry_summary_averages_each_pressure_over_the_main_series_and_counts_its_fractal_states():
    """Two states with a fractal range and one without at P* = 0 (with RR): d_F and xi are the two's mean +- spread,
    xi' the three's; a sample of another N and a type 1 one stay out; the paper's section IV values stand beside."""
    def row(sample, p, d_f, xi, xi_prime, note="", n=1400, kind="type2", mur=0.005):
        return dict(study="series", sample=sample, n=n, kind=kind, rr=mur > 0, mur_over_a=mur, main_prep=True, stage="s", p_star=p, phi=0.36,
                    d_f_slope=d_f, d_f_fit=d_f + 0.2, xi=xi, xi_err=0.1, note=note, xi_prime=xi_prime, pores=1, spanning=0)
    g = pd.DataFrame([row("a", 0.0, 1.5, 10.0, 4.0), row("b", 0.0, 1.7, 12.0, 5.0), row("c", 0.0, np.nan, np.nan, 6.0, note="no fractal range"),
                      row("small", 0.0, 1.0, 1.0, 1.0, n=400), row("one", 0.0, 1.0, 1.0, 1.0, kind="type1"), row("a", 0.01, 1.4, 5.0, 2.0)])
    lines = report_geometry.summary(g, report.paper)
    assert "| 0.005 | 0 | 3 | 0.360 +- 0.000 | 2 | 1.60 +- 0.14 | 1.80 +- 0.14 | 11.0 +- 1.4 | 5.00 +- 1.00 | 1.52 | 9.3 +- 0.4 |" in lines
    assert "| 0.005 | 0.01 | 1 | 0.360 | 1 | 1.40 | 1.60 | 5.0 | 2.00 | 1.52 | 5.1 +- 0.2 |" in lines
    assert "| 0 | 0 | 0 | missing | | | | | | 1.9 | - |" in lines
    glance = report.glance_geometry(g)
    assert glance[0].startswith("| d_F at P* = 0, type 2 with RR | 1.52 | 1.60 +- 0.14 | spread over samples | 2 | ")
    assert glance[2].startswith("| d_F at P* = 0, type 2 without RR | 1.90 | missing | - | 0 | missing |")


def test_the_moduli_summary_averages_each_state_of_the_cycle_over_the_main_series_at_the_samples_own_k_r(tmp_path):
    """Two type 2 RR samples at N = 1400, their moduli at P* = 0.01 and 13.34 (and, for one, at a K_R other than its
    own, as Fig. 26's evaluations): the means and spreads are over the two at their own K_R; a floppy state is
    counted apart and out of the means; a sample of another N stays out."""
    rows = [summary_row("00-load-p0.01", 0.01, 0.5), summary_row("25-load-p13.34", 13.34, 0.78)]
    for name, n in (("a", 1400), ("b", 1400), ("small", 400)):
        write_sample(tmp_path / "series" / name, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=n), rows, {})
    df = load_samples(tmp_path)
    kr = ContactLaw().kr_over_kn_a2

    def table(bulk, extra_kr=False, floppy=False):
        t = pd.DataFrame([dict(stage=r["stage"], branch="load", p_star=r["p_star"], p_over_kn=r["p_over_kn"], kr_over_kn_a2=kr, phi=r["phi"],
                               bulk=b, shear=b / 2, b_voigt=2 * b, b_reuss=b / 2, z2=4.0, mechanism="") for r, b in zip(rows, bulk)])
        if floppy:
            t.loc[0, "mechanism"] = "a mechanism"
        if extra_kr:
            t = pd.concat([t, t.assign(kr_over_kn_a2=kr / 10, bulk=99.0)])
        return t.assign(kind="type2", rr=True, mur_over_a=0.005)
    tabs = {"a": table([0.01, 0.3], extra_kr=True), "b": table([0.03, 0.5]), "small": table([9.0, 9.0])}
    lines = elastic.summary(tabs, df)
    assert "| type 2, mu_R/a = 0.005 | load | P* = 0.01 | 2 | 0 | 0.5000 +- 0.0000 | 0.02 +- 0.014 | 0.01 +- 0.0071 | 0.04 +- 0.028 | 0.01 +- 0.0071 | 4 +- 0 |" in lines
    assert "| type 2, mu_R/a = 0.005 | load | P* = 13.34 | 2 | 0 | 0.7800 +- 0.0000 | 0.4 +- 0.14 | 0.2 +- 0.071 | 0.8 +- 0.28 | 0.2 +- 0.071 | 4 +- 0 |" in lines
    # section V B 3's estimates: B^V / B = 2 and, with K_T = K_N, G^V / G = B^V / G = 4 in both samples; no cohesionless one
    checks = elastic.paper_checks(tabs, df, report.paper)
    assert len(checks) == 1 and checks[0].startswith("- Loose states, type 2 with mu_R/a = 0.005 at P* = 0.01 (2 samples): B^V / B = 2 "
                                                     "(from 2 to 2), G^V / G = 4 (from 4 to 4), Z2 from 4 to 4; the paper: B^V and G^V both 30 to 50")
    tabs["b"] = table([0.03, 0.5], floppy=True)
    assert "| type 2, mu_R/a = 0.005 | load | P* = 0.01 | 2 | 1 | 0.5000 | 0.01 | 0.005 | 0.02 | 0.005 | 4 |" in elastic.summary(tabs, df)


def test_the_cohesionless_z2_check_splits_eq15_into_its_terms_from_the_state_files(tmp_path):
    """A cohesionless RR sample at N = 1400 whose one state is a square lattice with normal forces 1 and 3, tangential
    forces 0.5 and rolling moments 0.01 (K_T = K_N, K_R = 1e-4 K_N a^2): over <F_N>^2 = 4 the terms of Eq. 15 are
    5/4, 0.25/4 and 1/4; a second state without its file counts in Z2's range only."""
    m = len(lattice_state(n_side=4).ids)
    s = lattice_state(n_side=4, fn=np.where(np.arange(m) % 2 == 0, 1.0, 3.0), ft=np.full(m, 0.5), gamma=np.full(m, 0.01))
    rows = [summary_row("00-load-p1e-05", 1.0, 0.80, f0=0.0), summary_row("01-load-p1.334e-05", 1.334, 0.80, f0=0.0)]
    law = ContactLaw(cohesive=False, mur_over_a=0.005)
    write_sample(tmp_path / "series" / "freeRR", law, Preparation(kind="cohesionless", n=1400), rows, {"00-load-p1e-05": s})
    df = load_samples(tmp_path)
    t = pd.DataFrame([dict(stage=r["stage"], branch="load", p_star=np.nan, p_over_kn=r["p_over_kn"], kr_over_kn_a2=law.kr_over_kn_a2,
                           phi=0.8, bulk=0.2, shear=0.05, b_voigt=0.3, b_reuss=0.2, z2=z2, z_star=z_star, mechanism="")
                      for r, z2, z_star in zip(rows, (1.5625, 1.4), (3.1, 3.2))])
    checks = elastic.paper_checks({"freeRR": t.assign(kind="cohesionless", rr=True, mur_over_a=0.005)}, df, report.paper)
    assert checks == ["- Cohesionless cycles (2 states of 1 samples): Z2 from 1.40 to 1.56; the paper: below 1.35 (section V B 2). "
                      "Its terms (Eq. 15, each over <F_N>^2): normal from 1.25 to 1.25, tangential from 0.06 to 0.06, rolling from "
                      "0.25 to 0.25 (with RR). Z2 against the backbone coordination z*: correlation -1.00 (z* from 3.10 to 3.20)."]


def test_the_numbers_of_the_papers_text_come_from_the_summaries_the_moduli_and_the_states(tmp_path):
    """Two type 2 RR samples at N = 1400 (gaining 10 % and 20 % of their contacts from P* = 0.01 to 13.34, with
    distant attractions 1 % and 3 % of the interactions at most on the loading, 4 % on the unloading), whose states
    are square lattices with only the horizontal bonds as contacts: every disk has two contacts, x22 = 1; a large-RR
    sample whose one state with Phi from 0.4 to 0.5 is the full lattice (x22 = 0, every contact on a loop), with known
    normal forces, and whose P = 0 state is a tree; a type 1 sample without distant pairs whose disk 0 has no
    interaction (a smaller disk, 200 D0 from its neighbours, caught by the next state); a cohesionless sample whose z
    goes from 2.5 to 2.9 as Phi gains 0.004; a sample at N = 400 that stays out."""
    def rows(gain, distant):
        lo, hi, un = summary_row("00-load-p0.01", 0.01, 0.45), summary_row("25-load-p13.34", 13.34, 0.78), summary_row("26-unload-p10", 10.0, 0.78, "unload")
        hi.update(z_contacts=4.0 * (1 + gain))
        lo.update(n_distant=round(distant * 2.0 * 1400))  # z = 4: 2800 interactions
        un.update(n_distant=round(0.04 * 2.0 * 1400))
        return [lo, hi, un]
    m = len(lattice_state(n_side=4).ids)
    strands = lattice_state(n_side=4, contact=np.arange(m) % 2 == 0)  # ids alternate: horizontal, vertical bond
    for name, n, gain, distant in (("a", 1400, 0.1, 0.01), ("b", 1400, 0.2, 0.03), ("small", 400, 0.5, 0.5)):
        write_sample(tmp_path / "series" / name, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=n), rows(gain, distant),
                     {"00-load-p0.01": strands, "25-load-p13.34": strands})
    # its P = 0 state a comb, a tree: the rows' bonds but their wrap-around ones, and column 0's (bond 2k: disk k to
    # its right, 2k + 1: up)
    k = np.arange(m) // 2
    comb = lattice_state(n_side=4, contact=np.where(np.arange(m) % 2 == 0, k % 4 < 3, (k % 4 == 0) & (k // 4 < 3)), fn=np.full(m, 0.5))
    write_sample(tmp_path / "series" / "large", ContactLaw(mur_over_a=0.5), Preparation(kind="type2", n=1400),
                 [summary_row("prep-p0", 0.0, 0.36, branch="prep"), summary_row("00-load-p0.01", 0.01, 0.45), summary_row("25-load-p13.34", 13.34, 0.70)],
                 {"prep-p0": comb, "00-load-p0.01": lattice_state(n_side=4, fn=np.repeat([0.25, -0.15, 0.0, 0.0], m // 4)), "25-load-p13.34": strands})
    full = lattice_state(n_side=4)
    keep = ~(full.ids == 0).any(axis=1)  # disk 0 loses its four interactions: 1 disk in 16 with none
    per_pair = ("ids", "branch", "normal", "contact", "fn_elastic", "fn_adhesive", "fn_viscous", "ft", "ft_viscous", "rolling_moment")
    lone = State({k: (v[keep] if k in per_pair else v) for k, v in full.arrays.items()}, {})
    # disk 0 shrunk to a diameter of 0.6 a, moving at 5e-6 a / T0: a gap of 0.2 a to its four neighbours, 200 D0, closed
    # in 40000 T0; the next state (the full lattice) has no isolated disk
    lone = State(dict(lone.arrays, radius=np.where(np.arange(16) == 0, 0.3, 0.5), vel=np.where(np.arange(16)[:, None] == 0, [3e-6, 4e-6], 0.0)), {})
    write_sample(tmp_path / "series" / "t1", ContactLaw(), Preparation(kind="type1", n=1400),
                 [summary_row("00-load-p0.01", 0.01, 0.7), summary_row("01-load-p0.01334", 0.01334, 0.7)], {"00-load-p0.01": lone, "01-load-p0.01334": full})
    free = [dict(summary_row(f"0{k}-load-p{p:g}", p, phi, f0=0.0), z=z) for k, (p, phi, z) in enumerate(((1.0, 0.8, 2.5), (10.0, 0.802, 2.7), (133.4, 0.804, 2.9)))]
    write_sample(tmp_path / "series" / "free", ContactLaw(cohesive=False), Preparation(kind="cohesionless", n=1400), free, {})
    df = load_samples(tmp_path)
    kr = ContactLaw().kr_over_kn_a2

    def moduli(bulk, reuss, share):
        return pd.DataFrame([dict(stage=s, branch="load", p_star=p, p_over_kn=p / 1e5, kr_over_kn_a2=kr, phi=0.5, bulk=bulk, shear=bulk / 2,
                                  b_voigt=2 * bulk, b_reuss=reuss, z2=4.0, x0=0.0, carrying_95=share, mechanism="")
                             for s, p in (("00-load-p0.01", 0.01), ("08-load-p0.1", 0.1))]).assign(kind="type2", rr=True, mur_over_a=0.005)
    tabs = {"a": moduli(0.02, 0.01, 0.4), "b": moduli(0.03, 0.01, 0.5), "small": moduli(9.0, 1.0, 0.9)}
    got = {r["statement"]: r for r in report_statements.rows(df, tabs, report.paper)}
    assert got["contacts gained from P* = 0.01 to 13.34 (%), type 2 with RR"]["ours"] == "15.0 +- 7.1 (from 10.0 to 20.0)"
    assert got["contacts gained from P* = 0.01 to 13.34 (%), type 2 without RR"]["ours"] == "missing"
    assert got["Phi gained there (%), with RR"]["ours"] == "73.3 +- 0.0 (from 73.3 to 73.3)"  # 0.45 -> 0.78
    assert got["distant attractions / all interactions, the largest over the loading, types 1 and 2"]["ours"] == "0.0133 +- 0.0153 (from 0.0000 to 0.0300)"
    assert got["the same over the unloading"]["ours"] == "0.0400 +- 0.0000 (from 0.0400 to 0.0400)"
    # 28 and 84 distant pairs among 1400 disks, 0 in t1: 112, 336 and 0 per 5600
    assert got["distant attractions in the first state (P* = 0.01), per 5600 disks, types 1 and 2"]["ours"] == "149.3 +- 171.1 (from 0.0 to 336.0)"
    assert got["disks with no interaction, first state (P* = 0.01), type 1"]["ours"] == "0.0625 (one sample)"
    assert got["disks with no interaction, first state (P* = 0.01), type 2"]["ours"] == "0.0000 +- 0.0000 (from 0.0000 to 0.0000)"
    assert got["those disks' gap to their nearest neighbour / D0, the smallest (type 1)"]["ours"] == "200.0 (one sample)"
    assert got["their diameter / a, the largest (type 1; the disks' range: 0.5 to 1)"]["ours"] == "0.60 (one sample)"
    assert got["the time their speed needs to close that gap (T0), the shortest (type 1)"]["ours"] == "4.0e+04 (one sample)"
    assert got["P* of the first loading state without any (type 1)"]["ours"] == "0.013 (one sample)"
    assert not any(k.startswith("those disks' gap") and "type 2" in k for k in got)
    assert got["B / B^R at P* = 0.1, type 2 with RR"]["ours"] == "2.50 +- 0.71 (from 2.00 to 3.00)"
    assert got["contacts holding 95 % of the energy, type 2 with RR, P* = 0.01 (Fig. 24's loose state)"]["samples"] == 2
    assert got["x22, type 2 with mu_R/a = 0.005, the mean over each sample's loading"]["ours"] == "1.000 +- 0.000 (from 1.000 to 1.000)"
    assert got["x22, type 2 with mu_R/a = 0.5, the largest over its loading states with Phi from 0.4 to 0.5"]["ours"] == "0.000 (one sample)"
    assert got["rattler fraction x0, cohesionless, P / K_N = 1e-3"]["ours"] == "missing"
    # the large-RR gel at P* = 0.01: a quarter of its contacts at N = 0.25 F0, a quarter at -0.15 F0: P(N) = 0.5 / 0.2
    tails = next(r for k, r in got.items() if k.startswith("P(N) just beyond F0/5"))
    assert tails["ours"] == "2.5000 (one sample)"
    assert got["the largest N / F0 after the cycle (P* = 0.01, unloading), type 2 without RR"]["ours"] == "missing"
    # loops: the comb has none (15 contacts, 16 disks, one part); the full periodic lattice 32 - 16 + 1, every contact on one
    assert got["independent loops of the contact graph per disk, type 2 with mu_R/a = 0.5, P = 0"]["ours"] == "0.0000 (one sample)"
    assert got["of its contacts with abs(N) > F0/5, those on loops, P = 0"]["ours"] == "0.000 (one sample)"
    assert got["independent loops of the contact graph per disk, type 2 with mu_R/a = 0.5, P* = 0.01"]["ours"] == "1.0625 (one sample)"
    assert got["its contacts on loops (not bridges), P* = 0.01"]["ours"] == "1.000 (one sample)"
    assert got["z gained over the cohesionless loading, its first state to its last (%)"]["ours"] == "16.0 (one sample)"  # 2.5 -> 2.9
    assert got["Phi gained there"]["ours"] == "0.0040 (one sample)"


def test_the_large_rr_force_figure_needs_a_state_and_draws_one(tmp_path):
    """No state at P* = 0.01 or 1: no figure; a large-RR sample with one: the figure's file."""
    write_sample(tmp_path / "series" / "large", ContactLaw(mur_over_a=0.5), Preparation(kind="type2", n=1400),
                 [summary_row("00-load-p0.01", 0.01, 0.45)], {})
    df = load_samples(tmp_path)
    assert report_statements.figure_force_shapes(report_statements.main_rows(df), df, tmp_path) is None
    m = len(lattice_state(n_side=4).ids)
    save(lattice_state(n_side=4, fn=np.linspace(-0.5, 0.5, m)), tmp_path / "series" / "large" / "states" / "00-load-p0.01.npz")
    name = report_statements.figure_force_shapes(report_statements.main_rows(df), df, tmp_path)
    assert name == "force_pdf_large_rr.png" and (tmp_path / name).is_file()


def test_the_first_compressions_rate_table_counts_the_forces_beyond_f0_over_5_and_the_loops(tmp_path):
    """A reference large-RR sample whose P* = 0.01 state is the full periodic 4 x 4 lattice with a quarter of its 32
    contacts at N = 0.25 F0 and a quarter at -0.15 F0 (8 beyond F0/5; P(N) there 16 / 32 / 0.2 = 2.5; 32 - 16 + 1
    independent loops, every contact on one), its cell at half the I_a = 0.05 limit (a strain rate of 0.025 / T0); a
    table row at I_a = 1e-4 that has run only its preparation; the other reference absent."""
    m = len(lattice_state(n_side=4).ids)
    load = dict(summary_row("00-load-p0.01", 0.01, 0.38), max_rate_over_limit=0.5, sim_time=181.2, steps=6.48e6)
    write_sample(tmp_path / "special-n1400" / "t2RR-large", ContactLaw(mur_over_a=0.5, kr_over_kn_a2=1.0), Preparation(kind="type2", n=1400),
                 [summary_row("prep-p0", 0.0, 0.36, branch="prep"), load],
                 {"00-load-p0.01": lattice_state(n_side=4, fn=np.repeat([0.25, -0.15, 0.0, 0.0], m // 4))})
    table = tmp_path / "first-compression.table"
    table.write_text("description kind n mur_over_a kr_over_kn_a2 program i_a quench_time\n"
                     "slow 'type2' 1400 0.5 1.0 'preparation' 0.0001 5000\n")
    write_sample(tmp_path / "first-compression" / "slow", ContactLaw(mur_over_a=0.5, kr_over_kn_a2=1.0), Preparation(kind="type2", n=1400),
                 [summary_row("prep-p0", 0.0, 0.36, branch="prep")], {}, loading=Loading(program="preparation", i_a=1e-4, quench_time=5000))
    df = load_samples(tmp_path)
    lines = report_compression_rate.table(df, table)
    assert not malformed_table_rows("\n".join(lines))
    rows = {tuple(c.strip() for c in line.split("|")[1:3]): [c.strip() for c in line.split("|")[3:-1]] for line in lines[2:]}
    assert rows[("special-n1400", "t2RR-large")] == ["0.05", "2.50e-02", "181", "6.48", "0.3800", "4.000", "8 of 32", "2.5000", "1.0625", "1.000", "1.000"]
    assert rows[("special-n1400", "t2RR-large-ld")][0] == "missing (first compression not started)"
    assert rows[("first-compression", "slow")][0] == "missing (first compression started, no pause saved yet)"
    (tmp_path / "first-compression" / "slow" / "progress.json").write_text(json.dumps(dict(stage="00-load-p0.01", sim_time=100.2, phi=0.3712)))
    lines = report_compression_rate.table(df, table)
    assert lines[-1].startswith("| first-compression | slow | missing (00-load-p0.01 under way: 100 T0 in, Phi = 0.3712, as of its last pause) |")
    # the figure: none without a state at P* = 0.01, one with the reference's
    assert report_compression_rate.figure(df[df.study == "first-compression"], tmp_path, table) is None
    assert report_compression_rate.figure(df, tmp_path, table) == "force_pdf_first_compression.png"
