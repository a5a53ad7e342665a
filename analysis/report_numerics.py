"""The report's sections on numerics (issue 6): the saved states' equilibrium recomputed from their files, error
against run time, the steps to equilibrium and the strain jumps against N, the first compression against N and the
cell's mass, the stiff and extreme cases, the cell's dynamics in direct compressions, the quench's damping ratio,
stages and single loading steps rerun with another value of a setting.  (The work left: report_work.)

The studies of tables (results/error-vs-time/, results/extremes/, results/cell-dynamics/, results/quench-zeta/) list the rows that have
not run as missing; the one-step experiments (results/one-step/, yade-scripts/one_step.py) show what exists.
"""
from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as ticker  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import balance  # noqa: E402
import consolidation  # noqa: E402
import jumps  # noqa: E402
import plotting  # noqa: E402
import state as state_file  # noqa: E402
from samples import TABLES, expected_stages, main_series_numerics, main_series_samples, parameters  # noqa: E402
from params import Loading  # noqa: E402  (plain Python, on the path that samples sets: the parameters and their defaults)
from equilibrium import Residuals  # noqa: E402  (plain numpy: the criteria of section II D 1)
from table import check_table  # noqa: E402  (plain Python: the rows of a table)

ROOT = Path(__file__).resolve().parents[1]

#: choice -> (settings of the error-vs-time table, the most accurate one; the default for the cell's mass, which has none)
CHOICES = {
    "time step c": (["dt0.2", "ref", "dt0.05"], "dt0.05"),
    "I_a": (["ref", "ia0.01"], "ia0.01"),
    "kappa": (["kappa1e4", "ref", "kappa1e6"], "kappa1e6"),
    "tolerances": (["tol1e-4", "ref"], "ref"),
    "N": (["n200", "ref", "n800"], "n800"),
    "cell mass (against the default)": (["cellmass0.01", "ref"], "ref"),
    "I_a with a light cell (Fig. 7)": (["cellmass0.01", "cellmass0.01-ia0.01"], "cellmass0.01-ia0.01"),
}
#: the pressures at which Phi is compared (the first compression from the gel ends at 0.01), and the range of the Eq. 9
#: fit (lambda)
COMPARE_AT = (0.01, 0.1, 1.0)
EQ9_RANGE = (0.0316, 0.3)


def setting_of(description: str) -> str:
    return description.rsplit("-s", 1)[0]


def seed_of(description: str) -> str:
    return description.rsplit("-s", 1)[1]


def per_sample(g: pd.DataFrame) -> dict:
    loads = g[g.branch == "load"]
    # the cost in disk-steps (steps x N): what a run costs whatever the build and the machine's load; the wall time
    # depends on both (the speed work of session 7 made a step 1.2-1.4 times faster midway through this study)
    out = dict(wall_h=g.wall_time_s.sum() / 3600, disk_steps=float(g.steps.sum() * g.n.iloc[0]), done=len(g))
    for p in COMPARE_AT:
        row = loads[(loads.p_star / p - 1).abs() < 0.02]
        out[f"phi_{p:g}"] = float(row.phi.iloc[0]) if len(row) else math.nan
    sel = loads[(loads.p_star >= EQ9_RANGE[0] * 0.999) & (loads.p_star <= EQ9_RANGE[1] * 1.001)]
    out["lam"] = consolidation.fit_eq9(sel.p_star.values, sel.phi.values, EQ9_RANGE[0])["lam"] if len(sel) >= 3 else math.nan
    return out


def error_vs_time(df: pd.DataFrame, out: Path) -> list[str]:
    table = TABLES / "error-vs-time.table"
    planned = [r.description for r in check_table(table)]
    sel = df[df.study == "error-vs-time"] if len(df) else df
    groups = dict(tuple(sel.groupby("sample"))) if len(sel) else {}
    # only finished samples count (a running one has not reached P* = 1 yet)
    samples = {s: per_sample(g) for s, g in groups.items() if len(g) == expected_stages(g.folder.iloc[0])}
    running = [s for s in groups if s not in samples]
    missing = [d for d in planned if d not in groups]
    lines = [f"Rows of `{table.relative_to(ROOT)}` finished: {len(samples)} of {len(planned)}"
             + (f"; unfinished: {', '.join(running)}" if running else "")
             + (f"; not started: {', '.join(missing)}" if missing else "") + ".", ""]
    if not samples:
        return lines
    seeds = {}  # setting -> {seed: values}
    for name, v in samples.items():
        seeds.setdefault(setting_of(name), {})[seed_of(name)] = v

    def stats_of(setting: str, only) -> dict:
        """(mean, seeds' std, count) of each value over the setting's samples of the seeds `only`."""
        vals = [v for seed, v in seeds[setting].items() if seed in only]
        return {k: (np.nanmean([v[k] for v in vals]), np.nanstd([v[k] for v in vals], ddof=1) if len(vals) > 1 else math.nan, len(vals))
                for k in vals[0]}
    def pooled_std(settings: list[str], key: str) -> float:
        """The sample-to-sample scatter of `key`, pooled over the settings' seeds (each setting about its own mean)."""
        ss, dof = 0.0, 0
        for st in settings:
            vals = np.array([v[key] for v in seeds.get(st, {}).values()], dtype=float)
            vals = vals[np.isfinite(vals)]
            if len(vals) > 1:
                ss, dof = ss + ((vals - vals.mean()) ** 2).sum(), dof + len(vals) - 1
        return math.sqrt(ss / dof) if dof else math.nan

    def paired(setting: str, best: str, common, key: str, name: str) -> str:
        """The mean difference seed by seed and its standard error, std of the differences / sqrt(n)."""
        d = np.array([seeds[setting][c][key] - seeds[best][c][key] for c in sorted(common)])
        return f"{name} {d.mean():+.4f} +- {d.std(ddof=1) / math.sqrt(len(d)):.4f}"

    keys = [f"phi_{p:g}" for p in COMPARE_AT] + ["lam"]
    names = [f"Phi({p:g})" for p in COMPARE_AT] + ["lambda"]
    top = len(COMPARE_AT) - 1  # the index of Phi(1), which the figure shows
    lines += ["Cost: disk-steps (steps x N) per sample, which do not depend on the build or on the machine's load; the wall "
              "time beside it does (samples run with the build of their stages' git revision, on a machine shared by 2-3 runs).", "",
              "Settings: `ref` has every choice at the study's default (time-step factor c = dt_safety 0.1, I_a 0.05, kappa 1e5, "
              "tolerances 1e-5 with kinetic 5e-8, N = 400, cell mass 1); each other setting changes one of them, as its name says. "
              "Each setting is compared with the most accurate one on the seeds both have run. A change of a setting changes "
              "the sample (the aggregation and every rearrangement are chaotic), so a difference of means over n seeds has the "
              "noise floor s sqrt(2 / n), s the sample-to-sample scatter of that quantity pooled over the choice's settings; "
              "each deviation is followed by its size in floors, and called resolved beyond 2. Tolerances and I_a change the "
              "trajectory less (the same aggregate, the same steps until a stage ends earlier or the cap binds): for them the "
              "floor is an upper bound. Phi(0.01) is the first compression from the gel, where the cell and I_a act.", "",
              "| choice | setting | seeds | disk-steps per sample [1e9] | wall time per sample [h] | "
              + " | ".join(f"{name} - best (floors)" for name in names) + " | resolved (beyond 2 floors) |",
              "|---|---|---|---|---|" + "---|" * (len(keys) + 1)]
    reading = []  # one line per setting compared: its cost against the best's and which deviations are resolved
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = False
    for choice, (settings, best) in CHOICES.items():
        if best not in seeds:
            lines.append(f"| {choice} | missing (its most accurate setting {best} has not run) |" + " |" * (len(keys) + 4))
            continue
        xs, ys = [], []
        spread = [pooled_std(settings, k) for k in keys]
        for s in settings:
            common = set(seeds.get(s, {})) & set(seeds[best])  # compared seed by seed: the same seeds on both sides
            if not common:
                lines.append(f"| {choice} | {s} | missing |" + " |" * (len(keys) + 3))
                continue
            st, b = stats_of(s, common), stats_of(best, common)
            n = st["wall_h"][2]
            devs = [st[k][0] - b[k][0] for k in keys]
            floors = [x * math.sqrt(2 / n) for x in spread]
            ratio = [d / f if math.isfinite(d) and f > 0 else math.nan for d, f in zip(devs, floors)]
            resolved = [name for name, r in zip(names, ratio) if abs(r) > 2]
            lines.append(f"| {choice} | {s} | {n} | {st['disk_steps'][0] / 1e9:.2f} | {st['wall_h'][0]:.2f} | "
                         + " | ".join(f"{d:+.4f} ({r:.1f})" for d, r in zip(devs, ratio))
                         + f" | {', '.join(resolved) if resolved else ('-' if s == best else 'none')} |")
            if s != best:
                beyond = [f"{name} {d:+.4f} ({r:.1f} floors)" for name, d, r in zip(names, devs, ratio) if abs(r) > 2]
                pairs = ", ".join(paired(s, best, common, k, name) for k, name in zip(keys, names)) if n > 1 else ""
                reading.append(f"- {choice}: {s} costs {st['disk_steps'][0] / b['disk_steps'][0]:.2f} times {best}'s disk-steps "
                               f"({n} seed{'s' if n > 1 else ''}); "
                               + (f"resolved: {', '.join(beyond)}" if beyond else "nothing resolved")
                               + f" (Phi(1) {devs[top]:+.4f}, floor {floors[top]:.4f})" + (f"; paired by seed: {pairs}" if pairs else ""))
            if math.isfinite(devs[top]):
                xs.append(st["disk_steps"][0] / 1e9)
                ys.append(abs(devs[top]))
        if xs:
            line, = ax.plot(xs, ys, "o-", label=choice)
            floor_best = spread[top] * math.sqrt(2 / len(seeds[best]))  # the floor of a difference of Phi(1)
            if math.isfinite(floor_best):
                ax.axhline(floor_best, color=line.get_color(), ls=":", lw=1)
            drawn = True
    lines += ["", "Reading: what each setting costs against the most accurate one, and whether it changes the consolidation "
              "curve beyond the samples' scatter; with the difference paired by seed, mean +- its standard error (std of the "
              "differences / sqrt(n)): where a choice keeps the aggregate (the cell's mass and I_a act only once the cell "
              "moves), the pairs are correlated and the paired error is the sharper test. The settings the study uses, and why: "
              "README, \"Error against run time: the settings of the study\".", "", *reading]
    if not drawn:  # no setting has reached P* = 1 beside its reference yet
        plt.close(fig)
        return lines
    rate = sum(v["disk_steps"] for v in samples.values()) / sum(v["wall_h"] for v in samples.values())  # disk-steps per hour
    ax.set_xlabel(f"cost per sample [1e9 disk-steps]  (1e9: {1e9 / rate:.2f} h at this study's mean rate)")
    ax.set_ylabel("|Phi(P* = 1) - most accurate|\n(dotted: noise floor s sqrt(2/n))")
    ax.set_yscale("symlog", linthresh=1e-4)
    ax.set_ylim(0, 2 * max(ax.get_ylim()[1], 1e-3))
    ax.legend(fontsize=7)
    plotting.save(fig, out / "error_vs_time.png")
    return lines + ["", "![error against run time](error_vs_time.png)"]


def mean_pm(x: pd.Series, mean: str, spread: str) -> str:
    """x's mean, and "+- its std" (ddof 1) where there are several values, in the format specs mean and spread."""
    return f"{x.mean():{mean}}" + (f" +- {x.std(ddof=1):{spread}}" if len(x) > 1 else "")


def steps_against_n(df: pd.DataFrame, p_top: float = 1.334) -> list[str]:
    """How the work to equilibrium grows with N (issue 6): type 2 samples with the main series' RR (mu_R/a = 0.005)
    and every numerical setting at its default, the steps and simulated time of their loading stages from P* = 0.01
    to p_top, and of their preparation (aggregation, P = 0); with three sizes or more, the power laws N^b of the
    loading's steps and simulated time (power_law)."""
    rows = []
    for sample, g in main_series_samples(df):
        loads = g[(g.branch == "load") & (g.p_star <= p_top * 1.001)]
        prep = g[g.branch == "prep"]
        if not len(loads) or loads.p_star.max() < p_top * 0.999:
            continue  # not loaded that far yet
        rows.append(dict(n=int(g.n.iloc[0]), sample=sample, load_steps=loads.steps.sum(), load_t=loads.sim_time.sum(), stages=len(loads),
                         prep_steps=prep.steps.sum(), prep_t=prep.sim_time.sum()))
    if not rows:
        return ["missing (no type 2 sample with the default numerics loaded to P* = 1.334 yet)"]
    t = pd.DataFrame(rows)
    lines = [f"Type 2 samples, mu_R/a = 0.005, every numerical setting at its default; loading P* = 0.01 to {p_top:g} "
             f"({t.stages.iloc[0]} stages). Steps in millions, simulated time in T0 (mean +- seeds' std where there are several).", "",
             "| N | samples | loading steps [M] | loading time [T0] | steps per stage [M] | preparation steps [M] | preparation time [T0] |",
             "|---|---|---|---|---|---|---|"]
    fmt = lambda x: mean_pm(x, ".3g", ".2g")  # noqa: E731
    for n, h in t.groupby("n"):
        lines.append(f"| {n} | {len(h)} | {fmt(h.load_steps / 1e6)} | {fmt(h.load_t)} | {fmt(h.load_steps / h.stages / 1e6)} | "
                     f"{fmt(h.prep_steps / 1e6)} | {fmt(h.prep_t)} |")
    if t.n.nunique() >= 3:
        (b, db), (c, dc) = power_law(t.n, t.load_steps), power_law(t.n, t.load_t)
        lines += ["", f"Fitted over the {len(t)} samples (least squares of the logarithms, one standard error): the loading's steps grow "
                  f"as N^{b:.2f} (+- {db:.2f}) and its simulated time as N^{c:.2f} (+- {dc:.2f}); a step costs about N (disks and "
                  f"contacts: \"Speed\" in the README), so a loading's work grows as N^{1 + b:.2f}."]
    return lines


def strain_jumps(df: pd.DataFrame, eq11: dict, out: Path | None = None, p_top: float = 1.334) -> list[str]:
    """How jerky the consolidation is against N (section VI: the strain jumps should shrink as N grows): the step strains
    (jumps.step_strains) of the loading from eq11's P0* to p_top of main_series_samples, their largest share and
    coefficient of variation (jumps.jerkiness) by N, against the same measures of the paper's smooth Eq. 11 curve
    (eq11: phi0, lam, alpha, p1, p0 of Table III) on the same ladder.  With out, also the figure out/strain_jumps.png."""
    rows, curves = [], []
    for sample, g in main_series_samples(df):
        loads = g[g.branch == "load"]
        if not len(loads) or loads.p_star.max() < p_top * 0.999:
            continue  # not loaded that far yet
        loads = loads[(loads.p_star >= eq11["p0"] * (1 - 1e-3)) & (loads.p_star <= p_top * (1 + 1e-3))]
        e = jumps.step_strains(loads.p_star, loads.phi, eq11["p0"], p_top)
        curves.append((int(g.n.iloc[0]), sample, loads.p_star.values, e))
    ladder = max((c[2] for c in curves), key=len, default=[])  # the main series' ladder: every rung from P0* to p_top
    left_out = [c[1] for c in curves if len(c[2]) < 3 or len(c[2]) != len(ladder) or not np.allclose(c[2], ladder, rtol=1e-6) or not c[3].sum() > 0]
    curves = [c for c in curves if c[1] not in left_out]
    if not curves:
        return [f"missing (no type 2 sample with the default numerics loaded to P* = {p_top:g} on the ladder of the main series yet)"]
    for n, sample, p, e in curves:
        j = jumps.jerkiness(e)
        rows.append(dict(n=n, sample=sample, strain=j.strain, share=j.largest_share, cv=j.cv, steps=j.steps))
    t = pd.DataFrame(rows)
    smooth = jumps.jerkiness(jumps.smooth_steps(ladder, **eq11))
    fmt = lambda x: mean_pm(x, ".2f", ".2f")  # noqa: E731
    lines = [f"Type 2 samples, mu_R/a = 0.005, every numerical setting at its default: the {t.steps.iloc[0]} loading steps from "
             f"P0* = {eq11['p0']:g} to {p_top:g}, each step's area strain d eps = ln(Phi_k+1 / Phi_k) (analysis/jumps.py). "
             "Mean +- seeds' std where there are several. The paper's Eq. 11 fit (Table III, with RR) on the same ladder is what "
             "a smooth curve gives; section VI expects the jumps to shrink as N grows, and the curve to be smooth for N -> infinity.", "",
             "| N | samples | strain over the steps | largest step's share | coefficient of variation of the steps |", "|---|---|---|---|---|"]
    for n, h in t.groupby("n"):
        lines.append(f"| {n} | {len(h)} | {fmt(h.strain)} | {fmt(h.share)} | {fmt(h.cv)} |")
    lines.append(f"| paper's Eq. 11 fit (smooth) | | {smooth.strain:.2f} | {smooth.largest_share:.2f} | {smooth.cv:.2f} |")
    if left_out:
        lines += ["", f"Left out (other pressures, or no compaction, between P0* and {p_top:g}): {', '.join(left_out)}."]
    if t.n.nunique() >= 3:
        b, db = power_law(t.n, t.cv)
        lines += ["", f"Fitted over the {len(t)} samples: the coefficient of variation goes as N^{b:.2f} (+- {db:.2f}); if each step's strain "
                  "were the sum of many independent rearrangements, each of a strain ~ 1/N, it would go as N^-0.5 (down to the "
                  "smooth curve's own value)."]
    if out is not None:
        strain_jumps_figure(curves, t, ladder, jumps.smooth_steps(ladder, **eq11), smooth.cv, out / "strain_jumps.png")
        lines += ["", "![strain jumps](strain_jumps.png)"]
    return lines


def strain_jumps_figure(curves, t: pd.DataFrame, ladder, smooth_steps, smooth_cv: float, path: Path) -> None:
    """Each sample's step strains against P* (a colour per N) with Eq. 11's smooth steps; the coefficient of variation
    against N."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    sizes = sorted({n for n, *_ in curves})
    colour = {n: f"C{k}" for k, n in enumerate(sizes)}
    seen = set()
    for n, sample, p, e in sorted(curves, key=lambda c: c[:2]):
        ax.plot(np.sqrt(p[1:] * p[:-1]), e, "o-", ms=3, lw=0.7, color=colour[n], alpha=0.8, label=f"N = {n}" if n not in seen else None)
        seen.add(n)
    ax.plot(np.sqrt(ladder[1:] * ladder[:-1]), smooth_steps, "k--", lw=1.2, label="paper, Eq. 11 fit (mu_R/a = 0.005)")
    ax.set_xscale("log")
    ax.set_xlabel("P* (geometric mean of the step's two pressures)")
    ax.set_ylabel("step's area strain d eps = ln(Phi_k+1 / Phi_k)")
    ax.set_title("Type 2 with RR: compaction per loading step", fontsize=10)
    ax.legend(fontsize=7)
    m = t.groupby("n").cv
    bx.plot(t.n, t.cv, "o", color="0.6", ms=3, label="each sample")
    bx.errorbar(m.mean().index, m.mean(), yerr=m.std(ddof=1).fillna(0), fmt="s-", color="C0", capsize=3, label="mean +- seeds' std")
    bx.axhline(smooth_cv, color="k", ls="--", lw=1, label="paper's Eq. 11 fit (smooth)")
    bx.set_xscale("log")
    bx.set_xticks(sizes)
    bx.xaxis.set_major_formatter(ticker.FormatStrFormatter("%d"))
    bx.xaxis.set_minor_formatter(ticker.NullFormatter())
    bx.set_ylim(bottom=0)
    bx.set_xlabel("N (disks)")
    bx.set_ylabel("coefficient of variation of the step strains")
    bx.set_title("Jerkiness against N", fontsize=10)
    bx.legend(fontsize=7)
    plotting.save(fig, path)


def power_law(x, y) -> tuple[float, float]:
    """The exponent b of y = c x^b fitted by least squares to (ln x, ln y), and its standard error (0 for an exact fit;
    three points at least)."""
    (b, _), cov = np.polyfit(np.log(np.asarray(x, dtype=float)), np.log(np.asarray(y, dtype=float)), 1, cov=True)
    return float(b), float(math.sqrt(cov[0, 0]))


def first_compressions(df: pd.DataFrame, results: Path) -> pd.DataFrame:
    """Every first compression from the gel (P* = 0 -> 0.01) of a main-series type 2 sample with RR (any N, any cell
    mass): the study's own stage 00-load-p0.01 (source "stage"), and each rerun of it from the sample's P = 0 state by
    yade-scripts/one_step.py (source "rerun", results/one-step/*/runs.csv with stage prep-p0 and setting cell_mass).
    A sample met in several studies with the same seed, N and cell (the default sample and a study that reran it) counts
    once, the first in the folders' order. Columns: sample, n, seed, cell_mass, source, phi, duration [T0], rate (largest
    strain rate over the I_a limit), peak and peak_1t (the largest mean stress over the target pressure, instantaneous
    and averaged over one inertial time: impacts, and the cell's sustained overshoot; reruns only, a stage does not record
    its stress)."""
    rows = []
    first = df[(df.stage == "00-load-p0.01") & (df.kind == "type2")] if len(df) else df
    for _, x in first.iterrows():
        params = parameters(x.folder)
        if main_series_numerics(params, free=("cell_mass",)):
            rows.append(dict(sample=f"{x.study}/{x['sample']}", n=int(x.n), seed=int(x.seed), cell_mass=params["loading"].get("cell_mass", Loading().cell_mass), source="stage",
                             phi=x.phi, duration=x.sim_time, rate=x.get("max_rate_over_limit", math.nan), peak=math.nan, peak_1t=math.nan))
    for runs in sorted(Path(results).glob("one-step/*/runs.csv")):
        r = pd.read_csv(runs)
        for _, x in r[(r.stage == "prep-p0") & (r.setting == "cell_mass")].iterrows():
            folder = ROOT / Path(x.state).parent.parent
            if not (folder / "parameters.json").is_file():
                continue
            params = parameters(folder)
            if not main_series_numerics(params, free=("cell_mass",)):
                continue
            prep = params["preparation"]
            trace = trace_of(runs, x.value)
            rows.append(dict(sample=f"{folder.parent.name}/{folder.name}", n=prep["n"], seed=prep["seed"], cell_mass=x.value,
                             source="rerun", phi=x.phi, duration=x.duration, rate=x.max_rate_over_limit,
                             peak=x.get("peak_stress_over_p", math.nan),
                             peak_1t=math.nan if trace is None else stress_over_1t(trace, x.p_to).max()))
    t = pd.DataFrame(rows, columns=["sample", "n", "seed", "cell_mass", "source", "phi", "duration", "rate", "peak", "peak_1t"])
    return t.drop_duplicates(["n", "seed", "cell_mass", "source"]).reset_index(drop=True)


def first_compression_against_n(df: pd.DataFrame, results: Path, paper_phi: tuple, out: Path | None = None) -> list[str]:
    """Phi after the first compression from the gel (Table II's P* = 0.01, the step Fig. 7 slows down) of type 2 samples
    with RR, against N and the cell's mass: mean +- seeds' std over the studies' stages and the reruns from the same
    P = 0 states (first_compressions); differences paired by sample (same N and seed: the same gel): another cell against
    the default, stage against stage, rerun against rerun and rerun against the default's stage, and the default's rerun
    against its stage; paper_phi: the paper's Table II value (value, error), from N = 1400, 5600 and 10976 together.
    With out, also the figure out/first_compression_vs_n.png (first_compression_figure)."""
    t = first_compressions(df, results)
    if t.empty:
        return ["missing (no first compression of a main-series type 2 sample with RR yet)"]
    default = Loading().cell_mass
    lines = [f"Type 2 samples with RR (mu_R/a = 0.005), numerics at their defaults but the cell's mass (in units of the disks' "
             f"total mass; default {default:g}). \"stage\": the sample's own stage 00-load-p0.01; \"rerun\": the same "
             "compression rerun from the sample's P = 0 state (yade-scripts/one_step.py; a rebuilt scene, so a replica of the "
             f"stage with the same cell). Paper (Table II, N = 1400, 5600 and 10976 together): {paper_phi[0]:g} +- {paper_phi[1]:g}.", "",
             "| N | cell mass | source | samples | Phi(0.01) | Phi - paper | time [T0] | largest strain rate / I_a limit | "
             "peak stress / P, instantaneous (range over the samples) | peak stress / P, mean over 1 T0 (range) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (n, mass, source), g in t.groupby(["n", "cell_mass", "source"]):
        spread = f" +- {g.phi.std(ddof=1):.4f}" if len(g) > 1 else ""
        rate = g.rate.dropna()
        lines.append(f"| {n} | {mass:g} | {source} | {len(g)} | {g.phi.mean():.4f}{spread} | {g.phi.mean() - paper_phi[0]:+.4f} | "
                     f"{g.duration.mean():.0f} | {f'{rate.max():.2f}' if len(rate) else '-'} | {value_range(g.peak)} | "
                     f"{value_range(g.peak_1t)} |")
    by_sample = t.pivot_table(index=["n", "seed"], columns=["source", "cell_mass"], values="phi", aggfunc="first")
    pairs = []

    def paired(a, b, what):
        if a in by_sample and b in by_sample:
            for n, g in by_sample[[a, b]].dropna().groupby(level="n"):
                d = g[a] - g[b]
                pairs.append(f"- N = {n}: {what}: {d.mean():+.4f}" + (f" +- {d.std(ddof=1):.4f}" if len(d) > 1 else "")
                             + f" ({len(d)} sample{'s' * (len(d) > 1)})")

    for mass in sorted({m for _, m in by_sample.columns if m != default}):
        paired(("stage", mass), ("stage", default), f"cell mass {mass:g} against {default:g}, the samples' own stages (the same seed and gel)")
        paired(("rerun", mass), ("rerun", default), f"cell mass {mass:g} against {default:g}, both rerun from the same P = 0 state")
        paired(("rerun", mass), ("stage", default), f"cell mass {mass:g}, rerun from the P = 0 state, against the default's own stage")
    paired(("rerun", default), ("stage", default),
           "the default cell's rerun against the sample's own stage (the compression's chaos, and any change of the code since the stage ran)")
    figure = []
    if out is not None:
        first_compression_figure(t, default, paper_phi, out / "first_compression_vs_n.png")
        figure = ["", "![Phi(0.01) against N](first_compression_vs_n.png)"]
    return lines + (["", "Paired by sample:", "", *pairs] if pairs else []) + reruns_by_sample(t, default) + figure


def first_compression_figure(t: pd.DataFrame, default: float, paper_phi: tuple, path: Path) -> None:
    """Phi(0.01) against N (first_compressions' table t): each gel (small marks) and the mean +- seeds' std of each cell
    and source, the default cell's stages and reruns, the other cells' stages and reruns; the paper's Table II band."""
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.axhspan(paper_phi[0] - paper_phi[1], paper_phi[0] + paper_phi[1], color="0.85", label="paper, Table II (N = 1400-10976)")
    groups = sorted(t.groupby(["cell_mass", "source"]), key=lambda kv: (kv[0][0] != default, kv[0]))
    for k, ((mass, source), g) in enumerate(groups):
        shift = 1.0 + 0.04 * (k - (len(groups) - 1) / 2)  # side by side on the log axis
        colour = "C0" if mass == default else f"C{1 + k}"
        marker = "o" if source == "stage" else "^"
        ax.plot(g.n * shift, g.phi, marker, color=colour, ms=3, alpha=0.5)
        m = g.groupby("n").phi
        ax.errorbar(np.array(m.mean().index) * shift, m.mean(), yerr=m.std(ddof=1).fillna(0), fmt=marker + "-", color=colour, ms=6,
                    capsize=3, lw=1, label=f"cell mass {mass:g}{' (default)' if mass == default else ''}, {source}s")
    ax.set_xscale("log")
    ax.set_xticks(sorted(t.n.unique()))
    ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%d"))
    ax.xaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_xlabel("N (disks)")
    ax.set_ylabel("Phi after the first compression, P* = 0 -> 0.01")
    ax.set_title("Type 2 with RR: first compression from the gel", fontsize=10)
    ax.legend(fontsize=7)
    plotting.save(fig, path)


def value_range(x: pd.Series) -> str:
    """"lowest-highest" of x's values to one decimal ("-" if none)."""
    x = x.dropna()
    return "-" if x.empty else f"{x.min():.1f}" + (f"-{x.max():.1f}" if len(x) > 1 else "")


def reruns_by_sample(t: pd.DataFrame, default: float) -> list[str]:
    """The reruns of first_compressions, one row per gel (N, seed) rerun with several cells: each cell's Phi(0.01) and
    the peaks of its stress over P (instantaneous, and over 1 T0), and each other cell's Phi less the default's."""
    reruns = t[t.source == "rerun"].groupby(["n", "seed"]).filter(lambda g: g.cell_mass.nunique() > 1)
    if reruns.empty:
        return []
    masses = sorted(reruns.cell_mass.unique())
    others = [m for m in masses if m != default] if default in masses else []
    lines = ["", "Reruns from the same P = 0 state, gel by gel (peaks: the largest mean stress over the target P during the "
             "compression, instantaneous / averaged over 1 T0):", "",
             "| N | seed | " + " | ".join(f"Phi, cell {m:g} | peaks, cell {m:g}" for m in masses)
             + "".join(f" | Phi(cell {m:g}) - Phi(cell {default:g})" for m in others) + " |",
             "|---|---|" + "---|---|" * len(masses) + "---|" * len(others)]
    for (n, seed), g in reruns.groupby(["n", "seed"]):
        by_mass = g.drop_duplicates("cell_mass").set_index("cell_mass")
        cells = [f"{by_mass.phi[m]:.4f} | {value_range(by_mass.peak[[m]])} / {value_range(by_mass.peak_1t[[m]])}" if m in by_mass.index
                 else "- | -" for m in masses]
        diffs = [f"{by_mass.phi[m] - by_mass.phi[default]:+.4f}" if m in by_mass.index and default in by_mass.index else "-" for m in others]
        lines.append(f"| {n} | {seed} | " + " | ".join(cells + diffs) + " |")
    return lines


def ratio_cell(x: float) -> str:
    """A residual over its tolerance, 3 digits, never rounded up to 1 from below."""
    s = f"{x:.3g}"
    return f"{x:.6f}" if x < 1 <= float(s) else s


def saved_equilibrium(df: pd.DataFrame) -> list[str]:
    """Section II D 1's four criteria recomputed from each stage's state file alone (balance.ratios: net forces and
    moments from the exported contacts, the stress of Eq. 2 from their branch vectors, the kinetic energy from the
    disks' radii and velocities), per study with state files: the largest residual over its tolerance among the
    states the run's check found equilibrated (all below 1: the files show it), how many reach 1, and the largest
    difference from the residuals the run recorded (summary.csv: what YADE measured), over the tolerance; the shear
    stress |sigma_12| / P the checked states carry (under P > 0), which no criterion bounds; the stages
    not equilibrated, by name, and the files with no record of their run (meta), which cannot be checked."""
    lines = ["| study | state files | equilibrated (the run's check) | largest residual / tolerance, recomputed: force, moment, "
             "stress, kinetic | recomputed >= 1 | largest difference from the run's record / tolerance | shear stress abs(sigma_12) / P: median, "
             "largest | not checked: not equilibrated (or no record of the run) |",
             "|---|---|---|---|---|---|---|---|"]
    without = []
    for study, g in (df.groupby("study", sort=False) if len(df) else ()):
        files = [(r, path) for r in g.itertuples() if (path := Path(r.folder) / "states" / f"{r.stage}.npz").is_file()]
        if not files:
            without.append(study)
            continue
        worst, above, differ, checked, shear, others = dict.fromkeys(balance.CRITERIA, 0.0), 0, 0.0, 0, [], Counter()
        for r, path in files:
            s = state_file.load(path) if r.equilibrated is True else None
            if s is None or "stage" not in s.meta or "loading" not in s.meta:  # study.py records both
                others[r.stage if s is None else "no record of its run, not checked"] += 1
                continue
            stage, tol = s.meta["stage"], balance.tolerances(s.meta["loading"])
            res = balance.residuals(s, stage["pressure"], stage["f0"])
            q = res.ratios(tol)
            worst = {k: max(worst[k], q[k]) for k in balance.CRITERIA}
            above += max(q.values()) >= 1
            recorded = Residuals(*(getattr(r, f"res_{k}") for k in balance.CRITERIA), f1=res.f1).ratios(tol)  # the run's
            differ = max(differ, *(abs(q[k] - recorded[k]) for k in balance.CRITERIA))
            checked += 1
            if stage["pressure"] > 0:
                shear.append(abs(balance.stress_tensor(s)[0, 1]) / stage["pressure"])
        flagged = sum(r.equilibrated is True for r, _ in files)
        lines.append(f"| {study} | {len(files)} | {flagged} | " + (", ".join(ratio_cell(worst[k]) for k in balance.CRITERIA) if checked else "-")
                     + f" | {above if checked else '-'} | {f'{differ:.1e}' if checked else '-'} | "
                     + (f"{np.median(shear):.2g}, {max(shear):.2g}" if shear else "-") + " | "
                     + (", ".join(f"{name} ({k})" for name, k in sorted(others.items())) or "none") + " |")
    if len(lines) == 2:
        return ["missing (no state file yet)"]
    return lines + ["", "Recomputed in numpy from the files, without YADE: F1 = max(F0, P a), tolerances the sample's (the paper's: "
                    "1e-5 for force, moment and stress, 5e-8 for the kinetic energy per grain). Two stages of the type 2 "
                    "preparation end without equilibrium by design: prep-aggregated, the gel at the end of its free aggregation in a fixed cell "
                    "(no equilibrium check), and prep-p0, the gel under pressure control at P = 0, which creeps and ends at "
                    "Loading.p0_time unless equilibrated before (the paper sets this intermediate state aside, section II C; "
                    "the first compression starts from it); any other stage that does not reach equilibrium stops its sample "
                    "(\"Stages that failed\"). The shear stress sigma_12 is not controlled (the cell stays rectangular, as the "
                    "paper's, whose method imposes sigma_1 = sigma_2 = P only): what the packing keeps of it at equilibrium."
                    + (f" Studies whose state files are not committed: {', '.join(without)}." if without else "")]


def extremes(df: pd.DataFrame, results: Path) -> list[str]:
    table = TABLES / "extremes.table"
    rows = check_table(table)
    lines = ["| case | stages done / planned | equilibrated | largest residual / tolerance (force, moment, stress, kinetic) | steps | wall [s] | what happened |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        folder = results / "extremes" / r.description
        g = df[(df.study == "extremes") & (df["sample"] == r.description)] if len(df) else df
        failure = json.loads((folder / "failure.json").read_text()) if (folder / "failure.json").is_file() else None
        planned = len(json.loads((folder / "stages.json").read_text())) if (folder / "stages.json").is_file() else "?"
        if g.empty and failure is None:
            lines.append(f"| {r.description} | missing | | | | | not run yet |")
            continue
        tol = (r.loading.tol_force, r.loading.tol_moment, r.loading.tol_stress, r.loading.tol_kinetic)
        res = ", ".join(f"{(g[k] / g.f1).max() / t:.2g}" for k, t in zip(("res_force", "res_moment", "res_stress", "res_kinetic"), tol)) if len(g) else "-"
        eq = "all" if len(g) and (g.equilibrated.astype(str) == "True").all() else ("none" if g.empty else "not all")
        what = f"stopped at {failure['stage']}: {failure['message']}" if failure else ("finished" if len(g) == planned else "running or interrupted")
        lines.append(f"| {r.description} | {len(g)} / {planned} | {eq} | {res} | {int(g.steps.sum()) if len(g) else 0} | "
                     f"{g.wall_time_s.sum():.0f} | {what} |")
    return lines


#: what each setting of the cell-dynamics table changes (its description before "-s<seed>", without the kind's "t1-")
CELL_SETTINGS = {"base": "defaults: cell_mass 1, cell_damping 0.25, I_a 0.05", "m0.01": "cell_mass 0.01", "m10": "cell_mass 10",
                 "ia0.01": "I_a 0.01", "ia0.5": "I_a 0.5", "d0": "cell_damping 0"}


def cell_dynamics(df: pd.DataFrame, paper_phi: dict) -> list[str]:
    """Phi of direct compressions (cohesionless, type 1 and type 2, no RR) against the cell's mass and damping
    and I_a (yade-scripts/tables/cell-dynamics.table): mean and spread over seeds, beside the paper's Table II value
    of the kind (paper_phi: kind -> (value, error))."""
    rows = check_table(TABLES / "cell-dynamics.table")
    sel = df[df.study == "cell-dynamics"] if len(df) else df
    lines = [f"Disks without RR, N = {rows[0].prep.n}, compressed from the fluid (Phi_I = 0.36): cohesionless to P / K_N = 1e-5, "
             "type 1 to P* = 0.01; type 2 aggregated at Phi_I, equilibrated at P = 0, then compressed to P* = 0.01 (only "
             "this last compression is a cell's). One numerical choice changed per setting. The strain-rate column is the largest cell "
             "strain rate of the compression over its limit I_a / T (1: the limit binds).", "",
             "| kind | setting | seeds done / planned | Phi (mean +- spread) | Phi - paper (N = 1400) | z | largest strain rate / limit | "
             "time to equilibrium [T] | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|"]
    settings = list(dict.fromkeys((r.prep.kind, setting_of(r.description)) for r in rows))
    for kind, s in settings:
        planned = [r.description for r in rows if (r.prep.kind, setting_of(r.description)) == (kind, s)]
        g = sel[sel["sample"].isin(planned)] if len(sel) else sel
        g = g[g.branch == "load"] if len(g) else g  # the compression's stage (type 2's "prep" stages make the gel)
        label = CELL_SETTINGS.get(s.removeprefix("t1-").removeprefix("t2-"), s)
        ref, ref_pm = paper_phi[kind]
        if g.empty:
            lines.append(f"| {kind} | {label} | 0 / {len(planned)} | missing | paper {ref:g} +- {ref_pm:g} | | | | |")
            continue
        phi = g.phi.to_numpy()
        spread = f" +- {phi.std(ddof=1):.4f}" if len(phi) > 1 else ""
        # in T = sqrt(a m / F), F = F0 or a P without adhesion (a = m = 1)
        t = g.sim_time * np.sqrt(np.where(g.f0 > 0, g.f0, g.pressure))
        rate = g.max_rate_over_limit.dropna() if "max_rate_over_limit" in g else pd.Series(dtype=float)
        lines.append(f"| {kind} | {label} | {len(g)} / {len(planned)} | {phi.mean():.4f}{spread} | {phi.mean() - ref:+.4f} | {g.z.mean():.3f} | "
                     f"{f'{rate.mean():.2f}' if len(rate) else '-'} | {t.mean():.0f} | {g.wall_time_s.mean():.0f} |")
    return lines


def quench_zeta(df: pd.DataFrame, table: Path = TABLES / "quench-zeta.table") -> list[str]:
    """The quench's damping ratio side by side (yade-scripts/tables/quench-zeta.table): the rows of one sample (one
    kind, N, seed and law) start from the same copied states and run the later stages each with its own damping ratio
    (Loading.quench_damping) and local damping (Loading.quench_local_damping).  Per stage, each row's simulated time
    to equilibrium, steps and Phi; a stage whose row is the same in every run that has it (the same iteration, steps
    and Phi: a copied state) shows once, as shared, and the totals are those of the other stages, against the default
    quench's on the stages both ran (its last row in the table: a rerun under a newer revision is appended)."""
    rows = check_table(table)
    sel = df[df.study == table.stem] if len(df) else df
    groups = {}
    for r in rows:
        groups.setdefault((r.prep.kind, r.prep.n, r.prep.seed, r.law.mur_over_a, r.law.kr_over_kn_a2), []).append(r)
    default = (Loading().quench_damping()[0], Loading().quench_local_damping)  # (zeta, local damping) of the default quench
    lines = []
    for (kind, n, seed, mur, kr), members in groups.items():
        runs = {r.description: sel[sel["sample"] == r.description] if len(sel) else sel for r in members}
        quench = {r.description: (r.loading.quench_damping()[0], r.loading.quench_local_damping) for r in members}
        lines += [f"{kind}, N = {n}, seed {seed}, mu_R/a = {mur:g}, K_R / (K_N a^2) = {kr:g}; each cell: simulated time [T0], "
                  "steps [M], Phi (missing: not run yet).", "",
                  "| stage | " + " | ".join(f"{d} (zeta = {z:.2g}" + (f", local damping {ld:g})" if ld else ")") for d, (z, ld) in quench.items()) + " |",
                  "|---|" + "---|" * len(runs)]
        names = list(dict.fromkeys(st for g in runs.values() for st in g.stage))
        own = {d: {} for d in runs}  # each run's stages not shared: stage -> (simulated time, steps)
        for st in names:
            cells = {d: g[g.stage == st].iloc[0] if (g.stage == st).any() else None for d, g in runs.items()}
            done = [c for c in cells.values() if c is not None]
            if len(done) > 1 and len({(int(c.iter), int(c.steps), float(c.phi)) for c in done}) == 1:
                c = done[0]
                lines.append(f"| {st} | shared: {c.sim_time:.0f}, {c.steps / 1e6:.2f}, {c.phi:.4f} |" + " |" * (len(runs) - 1))
                continue
            for d, c in cells.items():
                if c is not None:
                    own[d][st] = (float(c.sim_time), int(c.steps))
            lines.append(f"| {st} | " + " | ".join("missing" if c is None else f"{c.sim_time:.0f}, {c.steps / 1e6:.2f}, {c.phi:.4f}"
                                                    for c in cells.values()) + " |")
        ref = next((d for d in reversed(runs) if quench[d] == default), None)

        def total(d):
            t, k = sum(v[0] for v in own[d].values()), sum(v[1] for v in own[d].values())
            common = [st for st in own[d] if ref and st in own[ref]]
            if not own[d]:
                return "missing"
            if d == ref or not common:
                return f"{t:.0f}, {k / 1e6:.2f}"
            ratio = sum(own[d][st][1] for st in common) / sum(own[ref][st][1] for st in common)
            return f"{t:.0f}, {k / 1e6:.2f} ({ratio:.2f} of the default's steps on the {len(common)} stages both ran)"
        lines += ["| not shared, in all | " + " | ".join(total(d) for d in runs) + " |", ""]
    return lines


def stage_variants(results: Path) -> list[str]:
    """Real stages rerun from their parents' checkpoints with one Loading setting changed (yade-scripts/stage_speed.py
    --variant NAME=VALUE: results/benchmark/stages-NAME-VALUE.json): per stage, the steps and CPU time with the row's
    setting and with the variant, their ratios, and how far apart the two equilibrium states are (Phi, z, and each
    one's largest residual over the row's tolerances at its end); the totals over the stages."""
    files = sorted(Path(results).glob("benchmark/stages-*.json"))
    runs = [r for r in (json.loads(f.read_text()) for f in files) if r.get("variant")]
    if not runs:
        return ["No stage rerun with a setting changed yet (yade-scripts/stage_speed.py --variant)."]
    lines = []
    for r in runs:
        name, _, value = r["variant"].partition("=")
        lines += [f"Sample {r['sample']} ({Path(r['table']).name}:{r['line']}): each stage rerun from its parent's checkpoint with the "
                  f"row's {name} and with {name} = {value}, one after the other (git {r['git']}, plugin {r['plugin']}, YADE {r['yade']}, "
                  f"{r['threads']} thread, {r['date']}, load average {r['load_average']:.1f}: other runs shared the cores). Two "
                  "trajectories to two equilibrium states; dPhi, dz: the variant's minus the row's; residual: the largest of the four "
                  "over its tolerance at the end.", "",
                  "| stage | N | steps, row / variant | steps ratio | CPU time, row / variant [s] | CPU ratio | Phi (row) | dPhi | dz | "
                  "residual, row / variant |", "|---|---|---|---|---|---|---|---|---|---|"]
        for stage, v in r["stages"].items():
            a, b = v["row"], v["variant"]
            lines.append(f"| {stage} | {a['n']} | {a['steps']} / {b['steps']} | {a['steps'] / b['steps']:.2f} | {a['cpu_s']:.0f} / "
                         f"{b['cpu_s']:.0f} | {a['cpu_s'] / b['cpu_s']:.2f} | {a['phi']:.5f} | {b['phi'] - a['phi']:+.1e} | "
                         f"{b['z'] - a['z']:+.3f} | {a['worst_residual']:.2f} / {b['worst_residual']:.2f} |")
        total = {k: {q: sum(v[k][q] for v in r["stages"].values()) for q in ("steps", "cpu_s")} for k in ("row", "variant")}
        a, b = total["row"], total["variant"]
        lines += [f"| all {len(r['stages'])} | | {a['steps']} / {b['steps']} | {a['steps'] / b['steps']:.2f} | {a['cpu_s']:.0f} / "
                  f"{b['cpu_s']:.0f} | {a['cpu_s'] / b['cpu_s']:.2f} | | | | |", ""]
    return lines


def held_of(runs: pd.DataFrame) -> str:
    """The Loading parameters a one_step.py folder held in every run (its --with; runs.csv's `held`), "" for none."""
    held = runs["held"].dropna().astype(str) if "held" in runs else pd.Series(dtype=str)
    return held.iloc[0] if len(held) else ""


def trace_of(runs: Path, value: float) -> pd.DataFrame | None:
    """The trace of one run of one_step.py (runs: its runs.csv; value: the setting's value), None if not written."""
    f = runs.parent / f"trace-{value:.10g}.csv"
    return pd.read_csv(f) if f.is_file() else None


def stress_over_1t(trace: pd.DataFrame, p: float) -> pd.Series:
    """The trace's mean stress (sigma_1 + sigma_2) / 2 over the target pressure p, averaged over one inertial time (its
    columns are in units of T): the cell's sustained overshoot, without the instantaneous peaks of impacts."""
    window = max(1, int(round(1.0 / max(trace.t.diff().median(), 1e-9))))
    return (0.5 * (trace.sigma1 + trace.sigma2) / p).rolling(window, center=True, min_periods=1).mean()


def one_step(results: Path, out: Path) -> list[str]:
    """One pressure step (loading or unloading) rerun from the same saved state with several values of a numerical setting
    (yade-scripts/one_step.py, results/one-step/<case>/runs.csv and trace-<value>.csv): the step's Phi,
    its duration, the range of the stress over P on the way, against the value; a figure of the traces."""
    cases = sorted(Path(results).glob("one-step/*/runs.csv"))
    if not cases:
        return ["No one-step experiment under results/one-step/ yet (yade-scripts/one_step.py)."]
    lines = ["Each row: the scene rebuilt from the saved state, the pressure raised (or lowered) by one step of the ladder and the "
             "packing equilibrated as a stage of the study does, with one setting changed. Stress: the mean of the two "
             "diagonal 2D stresses (compression positive) over the imposed P, sampled every 0.05 inertial times (the figures "
             "show its running mean over one inertial time T, the table its extremes). The paper gives neither the mass of its "
             "cell nor its damping; the study's defaults are cell_mass 1 (the disks' total mass) and cell_damping 0.25. "
             "Values within 1e-5 of the default (time-step factors 0.0999998-0.1000002: changes no discretisation error can "
             "follow) are replicas: their "
             "spread shows how far the step's chaos alone moves Phi, the floor against which the other values are read.", "",
             "| state | step | setting | value | Phi before | Phi after | Delta Phi | Phi after - default's | duration [T] | "
             "stress / P (lowest, highest) | largest kinetic energy per grain [F0 a] | largest strain rate / limit | equilibrated | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    figures, replicas = [], []
    for runs in cases:
        r = pd.read_csv(runs).sort_values("value")
        value0 = getattr(Loading(), r.setting.iloc[0], math.nan)
        setting = r.setting.iloc[0] + (f" ({h} held)" if (h := held_of(r)) else "")
        default = r[r.value == value0].phi
        same = r[(r.value / value0 - 1).abs() < 1e-5]
        if len(same) > 1:
            replicas.append(f"- {runs.parent.name}: {len(same)} replicas of {r.setting.iloc[0]} = {value0:g}, Phi after "
                            f"{same.phi.mean():.5f} +- {same.phi.std(ddof=1):.1e} (range {same.phi.min():.5f}-{same.phi.max():.5f}), "
                            f"duration {same.duration.min():.0f}-{same.duration.max():.0f} T")
        for _, x in r.iterrows():
            lines.append(f"| {x.state} | {x.p_from:.4g} -> {x.p_to:.4g} | {setting} | {x.value:.7g} | {x.phi_start:.5f} | {x.phi:.5f} | "
                         f"{x.phi - x.phi_start:+.2e} | {f'{x.phi - default.iloc[0]:+.2e}' if len(default) else '-'} | {x.duration:.1f} | "
                         f"{x.lowest_stress_over_p:.2f}, {x.peak_stress_over_p:.2f} | "
                         f"{x.max_kinetic:.2g} | {x.max_rate_over_limit:.3f} | {x.equilibrated} | {x.wall_time_s:.0f} |")
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
        for k, (_, x) in enumerate(r.iterrows()):
            t = trace_of(runs, x.value)
            colour = plt.cm.viridis(0.85 * k / max(1, len(r) - 1))
            a1.plot(t.t, stress_over_1t(t, x.p_to), color=colour, lw=1.0, label=f"{x.setting} = {x.value:.7g}")
            a2.plot(t.t, t.phi, color=colour, lw=1.2)
        a1.axhline(1, color="k", lw=0.5, ls=":")
        a1.set_xlabel("t [T]")
        a1.set_ylabel("(sigma_1 + sigma_2) / (2 P), mean over 1 T")
        a1.legend(fontsize=7)
        a2.set_xlabel("t [T]")
        a2.set_ylabel("Phi")
        state = Path(str(r.state.iloc[0]))
        fig.suptitle(f"{state.parent.parent.name} {state.stem}: P {r.p_from.iloc[0]:.4g} -> {r.p_to.iloc[0]:.4g} "
                     "(P* with adhesion, P / K_N without)", fontsize=9)
        name = f"one_step_{runs.parent.name}.png"
        plotting.save(fig, out / name)
        figures.append(f"![{runs.parent.name}]({name})")
    if replicas:
        lines += ["", "The step's chaos:", "", *replicas]
    return lines + ["", *figures]
