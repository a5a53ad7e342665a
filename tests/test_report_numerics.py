"""The report's numerics sections on hand-built samples whose deviations, scatter and residuals are known."""
import dataclasses
import json
import math

import numpy as np
import pandas as pd

import report_numerics as numerics
from params import ContactLaw, Loading, Preparation
from samples import load_samples
from synthetic import lattice_state, save
from test_report_structure import summary_row, write_sample

LADDER = [0.01 * 10 ** (k / 8) for k in range(18)]  # P* = 0.01 to 1.334, as the error-vs-time rows load


def test_a_deviation_is_resolved_only_beyond_twice_the_noise_floor_of_a_difference(tmp_path):
    """Three seeds per setting scattered by -s, 0, +s about a consolidation curve: the floor of a difference of means is
    s sqrt(2/3); a setting shifted by 10 s is resolved, one shifted by s / 4 is within noise."""
    s = 0.002
    shifts = {"dt0.05": 0.0, "ref": s / 4, "dt0.2": 10 * s}
    for setting, shift in shifts.items():
        for seed, offset in zip((21, 22, 23), (-s, 0.0, s)):
            phi = [1 / (2.0 - 0.1 * math.log(p / 0.01)) + offset + shift for p in LADDER]
            stages = [f"{k:02d}-load-p{p:.4g}" for k, p in enumerate(LADDER)]
            folder = tmp_path / "error-vs-time" / f"{setting}-s{seed}"
            write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400, seed=seed),
                         [dict(summary_row(st, p, f), steps=1000) for st, p, f in zip(stages, LADDER, phi)], {})
            (folder / "stages.json").write_text(json.dumps([dict(stage=st) for st in stages]))
    lines = numerics.error_vs_time(load_samples(tmp_path), tmp_path)
    rows = {l.split(" | ")[1]: l for l in lines if l.startswith("| time step c |")}
    floor = s * math.sqrt(2 / 3)
    for setting, verdict in (("dt0.2", "resolved"), ("ref", "within noise"), ("dt0.05", "-")):
        cells = [c.strip() for c in rows[setting].strip("|").split("|")]
        deviation, floors = cells[7].split()  # Phi(P* = 1) - best, and its size in floors
        assert float(deviation) == np.round(shifts[setting], 4)
        assert float(floors.strip("()")) == np.round(shifts[setting] / floor, 1)
        assert ("Phi(1)" in cells[9]) == (verdict == "resolved")
    # paired by seed the offsets cancel: the shift, with no error
    assert "dt0.2 costs 1.00 times dt0.05's disk-steps (3 seeds); resolved: Phi(0.01) +0.0200 (12.2 floors)" in "\n".join(lines)
    assert "Phi(1) +0.0200 +- 0.0000" in "\n".join(lines)
    assert (tmp_path / "error_vs_time.png").is_file()


def test_first_compressions_are_grouped_by_n_and_cell_and_the_reruns_paired_by_state(tmp_path):
    """Hand-built first compressions: two N = 400 samples with the default cell, the same seed again in another study
    (counted once), a sample with other numerics (left out), one with a light cell, and reruns from one sample's P = 0
    state with a light and the default cell: the groups' means and spreads against the paper's 0.524, and the
    differences paired by seed (light against default, stage against stage and rerun against rerun; the default's
    rerun against its stage)."""
    def sample(study, name, seed, phi, kappa=1e5, cell_mass=1.0):
        folder = tmp_path / study / name
        write_sample(folder, ContactLaw(mur_over_a=0.005, kappa=kappa), Preparation(kind="type2", n=400, seed=seed),
                     [dict(summary_row("prep-p0", 0.0, 0.36, branch="prep")),
                      dict(summary_row("00-load-p0.01", 0.01, phi), sim_time=190.0 * cell_mass ** 0.1, max_rate_over_limit=0.06)], {})
        params = json.loads((folder / "parameters.json").read_text())
        params["loading"]["cell_mass"] = cell_mass
        (folder / "parameters.json").write_text(json.dumps(params))
        return folder

    a = sample("error-vs-time", "ref-s21", 21, 0.55)
    sample("error-vs-time", "ref-s22", 22, 0.56)
    sample("quench-zeta", "z0.59", 21, 0.551)  # seed 21 again: the same sample
    sample("error-vs-time", "kappa1e4-s21", 21, 0.40, kappa=1e4)
    sample("error-vs-time", "cellmass0.01-s22", 22, 0.54, cell_mass=0.01)
    folder = tmp_path / "one-step" / "ref-s21-prep-p0-cell_mass"
    folder.mkdir(parents=True)
    base = dict(state=str(a / "states" / "prep-p0.npz"), stage="prep-p0", p_from=0.0, p_to=0.01, setting="cell_mass", phi_start=0.36)
    pd.DataFrame([dict(base, value=0.01, phi=0.530, duration=80.0, max_rate_over_limit=0.3, peak_stress_over_p=4.0),
                  dict(base, value=1.0, phi=0.548, duration=200.0, max_rate_over_limit=0.05, peak_stress_over_p=21.0)]).to_csv(
        folder / "runs.csv", index=False)
    # their stress traces, sampled every T0 / 20: the light cell holds 4 P for 2 T0 (its mean over 1 T0 peaks at 4 too);
    # the default's one sample at 21 P, among samples at P, peaks at (19 + 21) / 20 = 2 over 1 T0
    t = np.arange(200) * 0.05
    for value, stress in ((0.01, np.where(t < 2.0, 4.0, 1.0)), (1, np.where(np.arange(200) == 100, 21.0, 1.0))):
        pd.DataFrame(dict(t=t, sigma1=0.01 * stress, sigma2=0.01 * stress, phi=0.5)).to_csv(folder / f"trace-{value}.csv", index=False)
    lines = numerics.first_compression_against_n(load_samples(tmp_path), tmp_path, (0.524, 0.008), tmp_path)
    rows = [l for l in lines if l.startswith("| 400 |") and (" | stage | " in l or " | rerun | " in l)]
    assert rows == ["| 400 | 0.01 | rerun | 1 | 0.5300 | +0.0060 | 80 | 0.30 | 4.0 | 4.0 |",
                    "| 400 | 0.01 | stage | 1 | 0.5400 | +0.0160 | 120 | 0.06 | - | - |",
                    "| 400 | 1 | rerun | 1 | 0.5480 | +0.0240 | 200 | 0.05 | 21.0 | 2.0 |",
                    f"| 400 | 1 | stage | 2 | 0.5550 +- {np.std([0.55, 0.56], ddof=1):.4f} | +0.0310 | 190 | 0.06 | - | - |"]
    assert "- N = 400: cell mass 0.01 against 1, the samples' own stages (the same seed and gel): -0.0200 (1 sample)" in lines
    assert "- N = 400: cell mass 0.01 against 1, both rerun from the same P = 0 state: -0.0180 (1 sample)" in lines
    assert "- N = 400: cell mass 0.01, rerun from the P = 0 state, against the default's own stage: -0.0200 (1 sample)" in lines
    assert ("- N = 400: the default cell's rerun against the sample's own stage (the compression's chaos, and any change of the "
            "code since the stage ran): -0.0020 (1 sample)") in lines
    # the gel rerun with both cells, its row: each cell's Phi and peaks, and the light cell's Phi less the default's
    assert lines[-3] == "| 400 | 21 | 0.5300 | 4.0 / 4.0 | 0.5480 | 21.0 / 2.0 | -0.0180 |"
    assert lines[-1] == "![Phi(0.01) against N](first_compression_vs_n.png)" and (tmp_path / "first_compression_vs_n.png").is_file()


def test_the_steps_to_equilibrium_against_n_are_tabulated_and_fitted_by_a_power_law(tmp_path):
    """Hand-built loadings whose steps grow as N^0.5 and whose simulated time as N^0.25, two seeds a size 10 % apart
    (the same at every size): the table's means, and the fitted exponents, exact, with the standard error of a slope
    whose residuals are +- ln(1.1) / 2 about it."""
    for n in (200, 400, 800):
        for seed, scale in ((1, 1.0), (2, 1.1)):
            steps, time = scale * 1e4 * math.sqrt(n), scale * 10 * n ** 0.25
            rows = [summary_row("prep-p0", 0.0, 0.36, branch="prep")]
            rows += [dict(summary_row(f"{k:02d}-load-p{p:.4g}", p, 0.5), steps=steps / len(LADDER), sim_time=time / len(LADDER))
                     for k, p in enumerate(LADDER)]
            write_sample(tmp_path / "series" / f"n{n}-s{seed}", ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=n, seed=seed), rows, {})
    write_sample(tmp_path / "series" / "short", ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=1400, seed=3),
                 [summary_row("00-load-p0.01", 0.01, 0.5)], {})  # not loaded to P* = 1.334 yet: left out
    lines = numerics.steps_against_n(load_samples(tmp_path))
    row = next(l for l in lines if l.startswith("| 400 |"))
    assert row.split(" | ")[1:3] == ["2", f"{1.05e4 * 20 / 1e6:.3g} +- {0.1e4 * 20 / math.sqrt(2) / 1e6:.2g}"]
    assert not any(l.startswith("| 1400 |") for l in lines)
    lx = np.log([200, 200, 400, 400, 800, 800])
    error = math.sqrt(6 * (math.log(1.1) / 2) ** 2 / (6 - 2) / ((lx - lx.mean()) ** 2).sum())
    assert f"the loading's steps grow as N^0.50 (+- {error:.2f}) and its simulated time as N^0.25 (+- {error:.2f})" in lines[-1]
    assert "a loading's work grows as N^1.50" in lines[-1]


def test_the_strain_jumps_against_n_come_from_the_steps_above_p0(tmp_path):
    """Hand-built loadings whose 13 steps from P0* = 0.0316 to 1.334 put the strain into m equal jumps (m = 1, 4, 12 at
    N = 200, 800, 3200): the largest share is 1/m and the coefficient of variation sqrt(13/m - 1); a jump below P0*
    is left out, and so is a sample loaded on another ladder. The smooth row is Eq. 11 far below P1* (Eq. 9), in closed
    form."""
    k0 = 4  # LADDER[4] = 0.0316
    for n, m in ((200, 1), (800, 4), (3200, 12)):
        jump = 0.26 / m
        eps = [0.0] * k0 + [0.1]  # below P0*: the first compression's and a jump at P* 0.0237 -> 0.0316, both left out
        eps += [jump if k < m else 0.0 for k in range(13)]
        phi = 0.4 * np.exp(np.cumsum(eps))
        rows = [summary_row(f"{k:02d}-load-p{p:.4g}", p, f) for k, (p, f) in enumerate(zip(LADDER, phi[:len(LADDER)]))]
        write_sample(tmp_path / "series" / f"n{n}", ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=n, seed=1), rows, {})
    write_sample(tmp_path / "series" / "sparse", ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=800, seed=2),
                 [summary_row(f"{k:02d}-load-p{p:.4g}", p, f) for k, (p, f) in enumerate(((0.01, 0.4), (LADDER[k0], 0.5), (1.334, 0.7)))], {})
    eq9 = dict(phi0=0.5, lam=0.2, alpha=1.0, p1=1e9, p0=LADDER[k0])
    lines = numerics.strain_jumps(load_samples(tmp_path), eq9, tmp_path)
    for n, m in ((200, 1), (800, 4), (3200, 12)):
        row = next(l for l in lines if l.startswith(f"| {n} |"))
        assert cells(row)[1:5] == ["1", "0.26", f"{1 / m:.2f}", f"{math.sqrt(13 / m - 1):.2f}"]
    inv = 1 / eq9["phi0"] - eq9["lam"] * np.log(np.array(LADDER[k0:]) / eq9["p0"])
    smooth = np.log(inv[:-1] / inv[1:])
    row = next(l for l in lines if l.startswith("| paper's Eq. 11 fit"))
    assert cells(row)[2:5] == [f"{smooth.sum():.2f}", f"{smooth.max() / smooth.sum():.2f}", f"{smooth.std() / smooth.mean():.2f}"]
    assert "Left out (other pressures, or no compaction, between P0* and 1.334): sparse." in lines
    assert (tmp_path / "strain_jumps.png").is_file()


def cells(row: str) -> list[str]:
    """The cells of a Markdown table row."""
    return [c.strip() for c in row.split("|")[1:-1]]


def test_the_quench_table_pairs_the_runs_of_a_sample_and_counts_only_the_stages_they_do_not_share(tmp_path):
    """Three runs of one sample share its first stage (copied: the same iteration, steps and Phi); on the next two the
    damped one (b) takes 2000 and 3000 steps, the default a 1000 and 1000, and its rerun a2 (the last default row: the
    reference) 1000 and 3000; c and d have not started.  The shared stage is shown once and left out of the totals;
    the ratios are taken against a2 on the stages both ran."""
    table = tmp_path / "zeta.table"
    table.write_text("description kind n seed quench_zeta quench_local_damping\n"
                     "a 'type2' 400 7 None 0\nb 'type2' 400 7 2.0 0\nc 'type2' 400 7 0.2 0\nd 'type2' 400 7 None 0.7\n"
                     "a2 'type2' 400 7 None 0\nother 'type2' 400 8 None 0\n")
    steps = {"a": (500, 1000, 1000), "b": (500, 2000, 3000), "a2": (500, 1000, 3000)}
    for name, (k0, k1, k2) in steps.items():
        folder = tmp_path / "zeta" / name
        rows = [dict(summary_row("prep-p0", 0.0, 0.36, branch="prep"), steps=k0, iter=k0, sim_time=5.0),
                dict(summary_row("00-load-p0.01", 0.01, 0.55), steps=k1, iter=k0 + k1, sim_time=k1 / 100),
                dict(summary_row("01-load-p0.01334", 0.01334, 0.56), steps=k2, iter=k0 + k1 + k2, sim_time=k2 / 100)]
        write_sample(folder, ContactLaw(), Preparation(kind="type2", n=400, seed=7), rows, {},
                     Loading(quench_zeta=2.0 if name == "b" else None))
    lines = numerics.quench_zeta(load_samples(tmp_path), table)
    text = "\n".join(lines)
    z = f"{Loading().quench_damping()[0]:.2g}"
    assert f"| a (zeta = {z}) | b (zeta = 2) | c (zeta = 0.2) | d (zeta = {z}, local damping 0.7) | a2 (zeta = {z}) |" in text
    assert "| prep-p0 | shared: 5, 0.00, 0.3600 | | | | |" in text
    assert "| 00-load-p0.01 | 10, 0.00, 0.5500 | 20, 0.00, 0.5500 | missing | missing | 10, 0.00, 0.5500 |" in text
    assert ("| not shared, in all | 20, 0.00 (0.50 of the default's steps on the 2 stages both ran) | "
            "50, 0.01 (1.25 of the default's steps on the 2 stages both ran) | missing | missing | 40, 0.00 |") in text
    assert text.count("not shared, in all") == 2  # one table per sample: seed 8 is another


def test_stages_rerun_with_a_setting_changed_show_their_ratios_differences_and_totals(tmp_path):
    """Two stages of a stage_speed.py --variant run: 300 and 100 steps with the row's setting, 100 and 100 with the
    variant; the table shows each ratio (3.00, 1.00), the difference of the states and the totals (400 / 200: 2.00).
    A stage_speed.py file of the engines comparison (no variant) is not shown."""
    bench = tmp_path / "benchmark"
    bench.mkdir()
    run = lambda steps, cpu, phi, z, worst: dict(steps=steps, wall_s=cpu, cpu_s=cpu, phi=phi, z=z, worst_residual=worst, n=1400)  # noqa: E731
    res = dict(table="yade-scripts/tables/special-n1400.table", line=12, sample="t2RR-p0.002", git="abc", plugin="abc", yade="2025.2.0",
               threads=1, date="2026-12-17 04:20", load_average=2.1, variant="quench_local_damping=0.7",
               stages={"01-load-p0.002667": dict(row=run(300, 30.0, 0.45, 2.72, 0.9), variant=run(100, 12.0, 0.4501, 2.73, 0.5)),
                       "40-unload-p0.6325": dict(row=run(100, 10.0, 0.7764, 3.25, 0.4), variant=run(100, 11.0, 0.7764, 3.25, 0.6))})
    (bench / "stages-quench_local_damping-0.7.json").write_text(json.dumps(res))
    (bench / "stages-old.json").write_text(json.dumps(dict(res, variant=None)))
    text = "\n".join(numerics.stage_variants(tmp_path))
    assert "with the row's quench_local_damping and with quench_local_damping = 0.7" in text
    assert "| 01-load-p0.002667 | 1400 | 300 / 100 | 3.00 | 30 / 12 | 2.50 | 0.45000 | +1.0e-04 | +0.010 | 0.90 / 0.50 |" in text
    assert "| 40-unload-p0.6325 | 1400 | 100 / 100 | 1.00 | 10 / 11 | 0.91 |" in text
    assert "| all 2 | | 400 / 200 | 2.00 | 40 / 23 | 1.74 |" in text
    assert text.count("Sample t2RR-p0.002") == 1
    assert numerics.stage_variants(tmp_path / "none") == ["No stage rerun with a setting changed yet (yade-scripts/stage_speed.py --variant)."]


def test_the_saved_states_equilibrium_is_recomputed_from_their_files(tmp_path):
    """Three stages of a sample whose lattice state has sigma = 1 (unit normal forces, unit spacing): at P* = 1 it is
    equilibrated as recorded; at P* = 1.334 the run's record says equilibrated but the file shows a stress residual of
    0.334 (0.334 / (1e-5 F1), F1 = 1.334, over the tolerance): counted as reaching 1, with its difference from the
    record; prep-p0, not equilibrated, is listed by name."""
    loading = dataclasses.asdict(Loading())
    rows = [dict(summary_row("prep-p0", 0.0, 0.5), equilibrated=False), summary_row("00-load-p1", 1.0, 0.785),
            summary_row("01-load-p1.334", 1.334, 0.785)]
    folder = tmp_path / "series" / "t2RR"
    write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2"), rows, {})
    for r in rows:
        save(lattice_state(), folder / "states" / f"{r['stage']}.npz", dict(stage=dict(pressure=r["pressure"], f0=1.0), loading=loading))
    lines = numerics.saved_equilibrium(load_samples(tmp_path))
    row = cells(next(l for l in lines if l.startswith("| series |")))
    stress = 0.334 / (1e-5 * 1.334)
    assert row[1:4] == ["3", "2", f"0, 0, {stress:.3g}, 0"]
    assert row[4:] == ["1", f"{stress:.1e}", "0, 0", "prep-p0 (1)"]
    assert numerics.saved_equilibrium(pd.DataFrame()) == ["missing (no state file yet)"]
