"""The study's report: results/report/report.md with its figures, and its appendix of every sample's stages
(results/report/report-stages.md), from whatever runs exist.

    /usr/bin/python3 analysis/report.py [RESULTS] [OUT]     (make report)

Reads every results/<study>/<sample>/ folder (analysis/samples.py), compares with
the paper's values (analysis/paper_values.csv) and says which samples and stages
exist and which are missing: a missing value shows as "missing", never as a number.
Pressures: P* = a P / F0 for cohesive samples, P / K_N for cohesionless ones;
stresses compression positive (the paper's convention).
"""
from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from cycler import cycler  # noqa: E402

# twenty distinct line colours, not matplotlib's ten: the figures draw up to a dozen samples (tab20's dark shades, then
# its light ones)
plt.rcParams["axes.prop_cycle"] = cycler(color=plt.cm.tab20.colors[0::2] + plt.cm.tab20.colors[1::2])

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import consolidation  # noqa: E402
import coordination  # noqa: E402
import forces  # noqa: E402
import network  # noqa: E402
import plotting  # noqa: E402
import report_cases as cases  # noqa: E402
import report_compression_rate as compression_rate  # noqa: E402
import report_elastic as elastic  # noqa: E402
import report_engine as engine  # noqa: E402
import report_geometry as geometry  # noqa: E402
import report_numerics as numerics  # noqa: E402
import report_statements as statements  # noqa: E402
import report_structure as structure  # noqa: E402
import report_work as work  # noqa: E402
import state as state_file  # noqa: E402
from samples import PAPER_N, SUPERSEDED, expected_stages, in_file_name, load_samples, superseded  # noqa: E402

KIND_LABEL = {"type1": "type 1", "type2": "type 2", "cohesionless": "cohesionless"}


def paper_values() -> pd.DataFrame:
    return pd.read_csv(HERE / "paper_values.csv", comment="#")


def paper(quantity: str, case: str):
    v = paper_values()
    row = v[(v.quantity == quantity) & (v.case == case)]
    if row.empty:
        raise KeyError(f"no paper value for {quantity}, {case}")
    pm = row.plus_minus.iloc[0]
    return float(row.value.iloc[0]), (float(pm) if pd.notna(pm) else None)


def eq11_of(case: str) -> dict:
    """The paper's Eq. 11 fit of a case of Table III ("mu_R/a=0.005"): the keyword arguments of consolidation.eq11."""
    return {k: paper(q, case)[0] for k, q in (("phi0", "Phi0"), ("lam", "lambda"), ("alpha", "alpha"), ("p1", "P1*"), ("p0", "P0*"))}


def fmt(x, digits=3) -> str:
    return "missing" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def deviation(mean, std, ref, ref_pm) -> str:
    """Difference in units of the combined error bars, or a plain difference where either has none."""
    if mean is None or math.isnan(mean):
        return "missing"
    if std is not None and ref_pm is not None and std > 0:
        return f"{(mean - ref) / math.hypot(std, ref_pm):+.1f} sigma"
    return f"{mean - ref:+.3f} (no combined error bar)"


def mean_std(values):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return None, None, 0
    return float(np.mean(values)), (float(np.std(values, ddof=1)) if len(values) > 1 else None), len(values)


#: studies of the numerics (issue 6), left out of the physics sections (their own sections and the provenance show them)
NUMERICS_STUDIES = ("extremes", "error-vs-time", "quench-zeta", "cell-dynamics", "first-compression")

#: the report's appendix, beside report.md: each sample's stage table and the microstructure of its states
STAGES_FILE = "report-stages.md"


def sizes(df: pd.DataFrame) -> list[int]:
    """The paper's N first, then the other sample sizes present: samples of different N are never averaged together."""
    return [PAPER_N] + sorted(int(n) for n in set(df.n) if int(n) != PAPER_N) if len(df) else [PAPER_N]


def table_ii_rows(df: pd.DataFrame) -> list[dict]:
    """Table II's rows (section II C): per sample size (the paper's N always, others where samples exist), kind and RR,
    the mean and spread of Phi (and z) at the lowest pressure over the samples, beside the paper's values."""
    rows = []
    for n_disks in sizes(df):
        for kind, case, pressure in [("cohesionless", "cohesionless {} P/K_N=1e-5", "P/K_N = 1e-5"), ("type1", "type 1 {} P*=0.01", "P* = 0.01"),
                                     ("type2", "type 2 {} P*=0.01", "P* = 0.01")]:
            for rr in (False, True):
                sel = df[(df.n == n_disks) & (df.kind == kind) & (df.rr == rr) & (df.mur_over_a <= 0.005) & df.main_prep
                         & df.stage.str.startswith("00-load")] if len(df) else df
                if n_disks != PAPER_N and not len(sel):
                    continue
                m, s, n = mean_std(list(sel.phi) if len(sel) else [])
                ref, ref_pm = paper("Phi", case.format("RR" if rr else "noRR"))
                zm, _, _ = mean_std(list(sel.z) if len(sel) else [])
                z_ref = None if kind == "cohesionless" else paper("z", "cohesive RR P*=0.01" if rr else "cohesive noRR P*=0.01")[0]
                rows.append(dict(label=f"{KIND_LABEL[kind]} ({pressure})", rr=rr, n_disks=n_disks, samples=n, mean=m, std=s,
                                 ref=ref, ref_pm=ref_pm, z=zm, z_ref=z_ref))
    return rows


def table_ii(rows: list[dict]) -> str:
    """Table II from table_ii_rows."""
    lines = ["| sample type | RR | N | samples | Phi (this work) | Phi (paper, N = 1400) | deviation | z (this work) | z (paper, typical) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        m, s = r["mean"], r["std"]
        phi = "missing" if m is None else (f"{m:.3f} +- {s:.3f}" if s is not None else f"{m:.3f} (one sample)")
        ref = f"{r['ref']:.3f}" + (f" +- {r['ref_pm']:.3f}" if r["ref_pm"] else "")
        z_ref = "" if r["z_ref"] is None else f"{r['z_ref']:.1f}"
        lines.append(f"| {r['label']} | {'yes' if r['rr'] else 'no'} | {r['n_disks']} | {r['samples']} | {phi} | {ref} | "
                     f"{deviation(m, s, r['ref'], r['ref_pm'])} | {fmt(r['z'], 2)} | {z_ref} |")
    return "\n".join(lines)


def phi_max_values(df: pd.DataFrame, n_disks: int) -> tuple[float | None, float | None, int]:
    """Phi_max of the finished full consolidation cycles of type 2 samples with RR of N disks (section III B): mean,
    spread (None under two samples) and count."""
    sel = df[(df.kind == "type2") & df.rr & (df.mur_over_a == 0.005) & (df.program == "consolidation") & df.main_prep
             & (df.n == n_disks)] if len(df) else df
    values = []
    for sample, g in (sel.groupby("sample") if len(sel) else []):
        if (g.branch == "unload").any() and g.stage.iloc[-1].endswith("unload-p0.01"):
            values.append(float(g.phi.max()))
    return mean_std(values)


def phi_max(df: pd.DataFrame) -> str:
    """Phi_max of the full consolidation cycle of type 2 samples with RR (section III B), per sample size."""
    ref, ref_pm = paper("Phi_max", "type 2 RR")
    out = []
    for n_disks in sizes(df):
        m, s, n = phi_max_values(df, n_disks)
        if n_disks != PAPER_N and not n:
            continue
        out.append(f"Phi_max of type 2 samples with RR at N = {n_disks} after the full cycle to P* = 13.33 and back: "
                   f"{'missing (no finished cycle yet)' if m is None else f'{m:.4f}' + (f' +- {s:.4f}' if s else '') + f' over {n} sample(s)'}; "
                   f"paper (N = 1400) {ref:.3f} +- {ref_pm:.3f}; deviation {deviation(m, s, ref, ref_pm)}.")
    return "\n\n".join(out)


def check_share(g: pd.DataFrame) -> str:
    if "check_wall_s" not in g or g.check_wall_s.isna().all():
        return "not recorded"
    ok = g.check_wall_s.notna()
    return f"{100 * g.check_wall_s[ok].sum() / max(g.wall_time_s[ok].sum(), 1e-9):.1f}"


def provenance(df: pd.DataFrame) -> str:
    lines = ["| study | sample | kind | RR mu_R/a | N | seed | program | stages done / planned | steps | simulated time [T0] | wall time [h] | equilibrium checks [% of wall] | git | plugin built from | YADE | threads |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for (study, sample), g in df.groupby(["study", "sample"], sort=True):
        planned = expected_stages(g.folder.iloc[0])
        gits = ", ".join(sorted(set(g.git.astype(str))))
        # the plugin's build revision, recorded since the install is stamped (rows before it: unrecorded)
        plugins = ", ".join(sorted(set(g.plugin.fillna("unrecorded").astype(str)))) if "plugin" in g else "unrecorded"
        if superseded(g.folder.iloc[0]) is not None:
            sample += " (superseded: see Work left)"
        lines.append(f"| {study} | {sample} | {KIND_LABEL[g.kind.iloc[0]]} | {g.mur_over_a.iloc[0]:g} | {g.n.iloc[0]} | {g.seed.iloc[0]} | "
                     f"{g.program.iloc[0]} | {len(g)} / {planned if planned else '?'} | {int(g.steps.sum())} | {g.sim_time.sum():.0f} | "
                     f"{g.wall_time_s.sum() / 3600:.2f} | {check_share(g)} | {gits} | {plugins} | {', '.join(sorted(set(g.yade.astype(str))))} | "
                     f"{', '.join(sorted(set(g.threads.astype(str))))} |")
    return "\n".join(lines)


def not_started(results: Path) -> list[str]:
    """The rows of each table under yade-scripts/tables with no finished stage, none under way and none failed yet."""
    lines = [f"- {stem} ({n - len(missing)} of {n} started): {', '.join(r.description for r in missing)}"
             for stem, (n, missing) in work.unstarted_rows(results).items() if missing]
    return lines or ["- none"]


def standing(every: pd.DataFrame, results: Path) -> str:
    """Where the study stands, one row per study: its samples with every planned stage done (samples.expected_stages),
    those with some done or one under way (stages done / planned; "failed" with a failure.json), those another
    replaces (samples.superseded), and its table's rows not started.  The paper's series first, by name; the
    numerical studies (NUMERICS_STUDIES) by count of complete samples."""
    unstarted = work.unstarted_rows(results)
    done_rows = dict(tuple(every.groupby("folder"))) if len(every) else {}
    folders = {Path(f) for f in done_rows} | {f.parent for pat in ("*/*/progress.json", "*/*/failure.json", f"*/*/{SUPERSEDED}")
                                              for f in Path(results).glob(pat)}
    studies = sorted({f.parent.name for f in folders} | set(unstarted), key=lambda s: (s in NUMERICS_STUDIES, s))
    lines = ["| study | complete | under way (stages done / planned) | superseded | not started |", "|---|---|---|---|---|"]
    for study in studies:
        done, going, replaced = [], [], []
        for folder in sorted(f for f in folders if f.parent.name == study):
            n_done = len(done_rows.get(str(folder), ()))
            planned = expected_stages(folder)
            if superseded(folder) is not None:
                replaced.append(folder.name)
            elif planned is not None and n_done >= planned:
                done.append(folder.name)
            else:
                failed = ", failed" if (folder / "failure.json").is_file() else ""
                going.append(f"{folder.name} ({n_done} / {planned if planned else '?'}{failed})")
        missing = [r.description for r in unstarted.get(study, (0, []))[1]]
        if not (done or going or replaced or missing):
            continue
        named = f": {', '.join(done)}" if done and study not in NUMERICS_STUDIES else ""
        lines.append(f"| {study} | {len(done)}{named} | {', '.join(going) or '-'} | {', '.join(replaced) or '-'} | {', '.join(missing) or '-'} |")
    return "\n".join(lines)


def in_progress(results: Path) -> list[str]:
    """Samples with a stage under way, as of its last pause (their progress.json)."""
    lines = []
    for f in sorted(Path(results).glob("*/*/progress.json")):
        r = json.loads(f.read_text())
        why = superseded(f.parent)
        lines.append(f"- {f.parent.parent.name} / {f.parent.name}: stage {r['stage']} ({r['loop']}), {r['steps'] / 1e6:.2f} M steps, "
                     f"{r['sim_time']:.0f} T0, {r['wall_time_s'] / 3600:.2f} h so far, Phi = {r['phi']:.4f} (last pause {r['date']}, git {r['git']})"
                     + (f"; superseded, {why}" if why else ""))
    return lines or ["- none"]


def failures(results: Path) -> list[str]:
    """Samples whose last attempt at a stage failed (their failure.json), with the message."""
    lines = []
    for f in sorted(Path(results).glob("*/*/failure.json")):
        r = json.loads(f.read_text())
        lines.append(f"- {f.parent.parent.name} / {f.parent.name}: stage {r['stage']} failed ({r.get('date', '?')}, git {r.get('git', '?')}): {r['message']}")
    return lines or ["- none"]


def stage_table(g: pd.DataFrame) -> str:
    lines = ["| stage | pressure | Phi | void ratio e = 1/Phi - 1 | z | z contacts | distant pairs | equilibrated | residuals force / moment / stress / kinetic (units of F1, F1 a, F1/a, F1 a) | steps | simulated [T0] | wall [s] | largest strain rate / its limit I_a / T | started from |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in g.iterrows():
        p = r.p_over_kn if r.f0 == 0 else r.p_star
        unit = "P/K_N" if r.f0 == 0 else "P*"
        res = " / ".join(f"{r[k] / r.f1:.1e}" if not math.isnan(r[k]) else "-" for k in ("res_force", "res_moment", "res_stress", "res_kinetic"))
        lines.append(f"| {r.stage} | {unit} = {p:.4g} | {r.phi:.4f} | {1 / r.phi - 1:.4f} | {r.z:.3f} | {r.z_contacts:.3f} | {int(r.n_distant)} | "
                     f"{'n/a' if pd.isna(r.equilibrated) else r.equilibrated} | "
                     f"{res} | {int(r.steps)} | {r.sim_time:.1f} | {r.wall_time_s:.0f} | {rate_cell(r)} | {started_from(r)} |")
    return "\n".join(lines)


def rate_cell(r) -> str:
    """The stage's largest cell strain rate over the limit of Eqs. 4-5 ("-": not recorded by the run, or no pressure control)."""
    v = r.get("max_rate_over_limit")
    return "-" if v is None or pd.isna(v) else f"{v:.2f}"


def started_from(r) -> str:
    """Where a stage started: its parent's checkpoint, or its parent's state file rebuilt (yade-scripts/restore.py),
    and whether it went on from a pause rebuilt from the pause's state file."""
    parent = r.get("parent")
    origin = "the fluid" if pd.isna(parent) or parent == "" else str(parent)
    return {"state file": f"{origin}, rebuilt from its state file",
            "pause state file": f"{origin}, resumed from a pause rebuilt from its state file"}.get(r.get("start"), origin)


def figure_phi(df: pd.DataFrame, out: Path) -> str:
    """Phi against P* (cohesive, Figs. 5-8, with the paper's Eq. 11 fits of Table III) and against P/K_N (cohesionless,
    Fig. 1): loading filled, unloading open."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.6), width_ratios=(1.25, 1))
    for ax, cohesive in zip(axes, (True, False)):
        sel = df[(df.kind != "cohesionless") == cohesive]
        for sample, g in sel.groupby("sample"):
            g = g[g.branch.isin(["load", "unload"])]
            if g.empty:
                continue
            p = g.p_star if cohesive else g.p_over_kn
            load = g.branch == "load"
            line, = ax.plot(p[load], g.phi[load], "o-", ms=4, label=sample)
            if (~load).any():
                ax.plot(p[~load], g.phi[~load], "o--", ms=4, mfc="none", color=line.get_color())
        if cohesive:  # the paper's fits of Eq. 11 (Table III), from P0* up, for the two RR levels of Table II
            for mur, style in (("0", ":"), ("0.005", "--")):
                case = f"mu_R/a={mur}"
                fit = eq11_of(case)
                q = np.geomspace(fit["p0"], 13.34, 60)
                ax.plot(q, 1 / consolidation.eq11(q, **fit), "k", ls=style, lw=0.8,
                        label=f"paper, Eq. 11 fit, mu_R/a = {mur}")
        cases = (["type 1 noRR P*=0.01", "type 1 RR P*=0.01", "type 2 noRR P*=0.01", "type 2 RR P*=0.01"] if cohesive
                 else ["cohesionless noRR P/K_N=1e-5", "cohesionless RR P/K_N=1e-5"])
        refs = [paper("Phi", c) for c in cases]
        ax.errorbar([0.01 if cohesive else 1e-5] * len(refs), [v for v, _ in refs], yerr=[e or 0 for _, e in refs], fmt="kx", ms=7,
                    capsize=3, label="paper, Table II")
        for c, (v, _) in zip(cases, refs):  # which marker is which case: "type 1 RR", "no RR", ...
            name = c.rsplit(" ", 1)[0].replace("cohesionless ", "").replace("noRR", "no RR")
            ax.annotate(name, (0.01 if cohesive else 1e-5, v), xytext=(-6, 0), textcoords="offset points", ha="right", va="center", fontsize=6)
        ax.set_xscale("log")
        ax.set_xlim(left=(0.01 if cohesive else 1e-5) / 4)  # room for those names inside the axes
        ax.set_xlabel("P* = a P / F0" if cohesive else "P / K_N")
        ax.set_ylabel("solid fraction Phi")
        ax.set_title("cohesive samples" if cohesive else "cohesionless samples")
        if cohesive:  # many samples: the legend beside the axes, where it hides no curve
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0)
        else:
            ax.legend(fontsize=7)
        if sel.empty:
            ax.text(0.5, 0.5, "no sample yet", transform=ax.transAxes, ha="center")
    return plotting.save(fig, out / "phi_vs_pressure.png")


def draw_network(r: pd.Series, out: Path) -> str | None:
    """The force network of the state of summary row r, drawn into out (network.draw): its file name, None if the
    state file is missing."""
    path = Path(r.folder) / "states" / f"{r.stage}.npz"
    if not path.is_file():
        return None
    name = f"network_{in_file_name(r['sample'])}_{r.stage}.png"
    p = r.p_over_kn if r.f0 == 0 else r.p_star
    load = "fixed cell, after aggregation" if r.stage == "prep-aggregated" else f"{'P/K_N' if r.f0 == 0 else 'P*'} = {p:.4g}"
    network.draw(state_file.load(path), max(r.f0, r.pressure), out / name, f"{r['sample']}, {r.stage}: {load}, Phi = {r.phi:.3f}")
    return name


def network_pictures(df: pd.DataFrame, out: Path) -> list[str]:
    """Force networks of each sample at P = 0 (type 2), at its lowest pressure and at its last finished stage."""
    lines = []
    for (study, sample), g in df.groupby(["study", "sample"], sort=True):
        picks = [r for _, r in g[(g.stage == "prep-p0") | g.stage.str.startswith("00-load")].iterrows()] + [g.iloc[-1]]
        for r in {r.stage: r for r in picks}.values():
            name = draw_network(r, out)
            lines.append(f"![{sample} {r.stage}]({name})" if name else f"- {sample} / {r.stage}: state file missing")
    return lines


#: the paper's force-network figures: (figure, mu_R/a, branch, P*, what it shows); P* = None: the top of the loading.
#: The Phi of those whose caption gives it are in paper_values.csv (quantity Phi, case the figure).
PAPER_NETWORKS = (("Fig. 2", 0.005, "load", 0.01, "a 1400-disk sample with RR in its initial state"),
                  ("Fig. 3", 0.005, "load", 0.1778, "the same sample under P* = 0.178"),
                  ("Fig. 4", 0.005, "load", None, "the same sample under the largest pressure, P* = 13.3"),
                  ("Fig. 20", 0.005, "unload", 0.01, "the same sample, dense and overconsolidated, at P* = 0.01 after the cycle"),
                  ("Fig. 25", 0.5, "load", 0.01, "a loose sample with large RR (mu_R/a = 0.5) under P* = 0.01"))


def caption_phi(figure: str) -> float | None:
    """The Phi that the paper's caption of figure gives, if it does."""
    try:
        return paper("Phi", figure)[0]
    except KeyError:
        return None


def paper_network_rows(df: pd.DataFrame) -> list[tuple[tuple, pd.Series | None]]:
    """The states to draw as the paper's Figs. 2-4, 20 and 25 (PAPER_NETWORKS), each with its summary row (None: no
    such state yet).  Figs. 2-4 and 20 show one sample: of the type 2 samples with RR of the main series at the paper's
    N whose cycle is complete, the one whose Phi at P* = 0.01 is nearest Fig. 2's; Fig. 25, the first large-RR one by
    name."""
    type2 = df[(df.kind == "type2") & df.main_prep & (df.n == PAPER_N)] if len(df) else df
    candidates = {}
    for mur in {f[1] for f in PAPER_NETWORKS}:
        g = type2[type2.mur_over_a == mur] if len(type2) else type2
        full = [s for s, h in (g.groupby("sample") if len(g) else [])
                if structure.stage_at(h, 0.01, "unload") is not None and structure.stage_at(h, 0.01) is not None]
        nearest_fig2 = lambda s: abs(structure.stage_at(g[g["sample"] == s], 0.01).phi - caption_phi("Fig. 2"))  # noqa: E731
        candidates[mur] = sorted(full, key=nearest_fig2) if mur == PAPER_NETWORKS[0][1] else sorted(full)
    rows = []
    for figure in PAPER_NETWORKS:
        _, mur, branch, p, _ = figure
        if not candidates[mur]:
            rows.append((figure, None))
            continue
        g = type2[type2["sample"] == candidates[mur][0]]
        rows.append((figure, structure.stage_at(g, p, branch) if p is not None else g[g.branch == "load"].nlargest(1, "p_star").iloc[0]))
    return rows


def paper_networks(df: pd.DataFrame, out: Path) -> list[str]:
    """The paper's force-network figures beside this work's states (paper_network_rows): a table and the pictures."""
    lines = ["| paper | what it shows | Phi (paper) | this work's state | Phi (this work) |", "|---|---|---|---|---|"]
    pictures = []
    for (figure, _, _, _, what), r in paper_network_rows(df):
        phi = caption_phi(figure)
        ref = f"{phi:.4f}" if phi is not None else "-"
        if r is None:
            lines.append(f"| {figure} | {what} | {ref} | missing (no complete sample of this case yet) | missing |")
            continue
        lines.append(f"| {figure} | {what} | {ref} | {r['sample']} / {r.stage} | {r.phi:.4f} |")
        name = draw_network(r, out)
        pictures.append(f"![{figure}: {r['sample']} {r.stage}]({name})" if name else f"- {figure}, {r['sample']} / {r.stage}: state file missing")
    return lines + ["", "Figs. 2-4 and 20 show one sample: of the complete type 2 samples with RR at N = 1400, the one whose Phi "
                    "at P* = 0.01 is nearest Fig. 2's. Colours as the paper's: red compressive, green tensile (distant "
                    "attractions included), blue zero.", "", *pictures]


def states_of(g: pd.DataFrame):
    """(summary row, State) of every stage of a sample whose state file exists, load and unload branches."""
    for _, r in g[g.branch.isin(["load", "unload"])].iterrows():
        path = Path(r.folder) / "states" / f"{r.stage}.npz"
        if path.is_file():
            yield r, state_file.load(path)


#: colours of the coordination numbers: those of the force networks (red compressive, green tensile, blue zero)
COORDINATION_COLOURS = (("z", "black", "z"), ("z_plus", "tab:red", "z+ (compressive)"), ("z_minus", "tab:green", "z- (tensile)"),
                        ("z_zero", "tab:blue", "z0 (|N| < 1e-5 F1)"))


def figure_coordination(df: pd.DataFrame, out: Path) -> str | None:
    """z, z+, z-, z0 against P* for the cohesive samples (Fig. 17): mean over the samples of each case
    (kind, RR, N; the main series' preparation only) at each pressure, error bars the sample-to-sample standard deviation; a colour per
    number, a marker per case."""
    from matplotlib.lines import Line2D

    sel = df[(df.kind != "cohesionless") & df.main_prep]
    if sel.empty:
        return None
    rows = []
    for sample, g in sel.groupby("sample"):
        for r, s in states_of(g):
            c = coordination.split(s, max(r.f0, r.pressure))
            rr = f" RR (mu_R/a = {r.mur_over_a:g})" if r.rr else ""
            rows.append(dict(case=f"{KIND_LABEL[r.kind]}{rr}, N = {int(r.n)}", sample=sample, p=round(r.p_star, 6),
                             branch=r.branch, **c))
    if not rows:
        return None
    table = pd.DataFrame(rows)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    markers = "osD^vP"
    cases = []
    for k, (case, g) in enumerate(table.groupby("case")):
        marker = markers[k % len(markers)]
        cases.append(Line2D([], [], color="grey", marker=marker, ls="-", ms=4, label=f"{case} ({g['sample'].nunique()} sample(s))"))
        for key, colour, _ in COORDINATION_COLOURS:
            for branch, fill, line in (("load", colour, "-"), ("unload", "none", "--")):
                h = g[g.branch == branch].groupby("p")[key]
                if not len(h):
                    continue
                mean, std = h.mean(), h.std().fillna(0.0)
                ax.errorbar(mean.index, mean.values, yerr=std.values, fmt=marker + line, ms=4, mfc=fill, capsize=2, color=colour, lw=1)
    ax.set_xscale("log")
    ax.set_xlabel("P*")
    ax.set_ylabel("coordination per disk")
    ax.set_title("Fig. 17: mean over samples; filled and solid: loading, open and dashed: unloading", fontsize=8)
    numbers = [Line2D([], [], color=c, lw=2, label=label) for _, c, label in COORDINATION_COLOURS]
    first = ax.legend(handles=numbers, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="number", title_fontsize=7)
    ax.add_artist(first)
    ax.legend(handles=cases, fontsize=7, loc="lower left", bbox_to_anchor=(1.01, 0.0), title="case", title_fontsize=7)
    return plotting.save(fig, out / "coordination.png")


def force_case(sel: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """The states (loading and unloading) of one case of cohesive samples for Figs. 18-19: the paper's (no RR),
    type 2 first, else the first case with loading states; one sample size (the paper's N, else the largest).
    Kinds, RR levels, sizes and preparations (main_prep) are never pooled.  Returns the rows and the case's label."""
    sel = sel[(sel.kind != "cohesionless") & sel.branch.isin(["load", "unload"]) & sel.main_prep]
    for kind, rr in (("type2", False), ("type1", False), ("type2", True), ("type1", True)):
        case = sel[(sel.kind == kind) & (sel.rr == rr) & (sel.mur_over_a <= 0.005)]
        loads = case[case.branch == "load"]
        if len(loads):
            n = PAPER_N if (loads.n == PAPER_N).any() else int(loads.n.max())
            return case[case.n == n], f"{KIND_LABEL[kind]}{' with RR' if rr else ', no RR'}, N = {n}"
    return sel.iloc[:0], ""


def figure_force_pdf(df: pd.DataFrame, out: Path) -> str | None:
    """P(N) in units of F0 at the pressures of Fig. 18 (whichever exist), one case (force_case), and at P* = 0.01
    after the cycle (the overconsolidated state, dashed)."""
    sel, case = force_case(df)
    if sel.empty:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    sets = {}
    for target, branch in ((0.01, "load"), (0.178, "load"), (1.0, "load"), (2.37, "load"), (0.01, "unload")):
        rows = sel[((sel.p_star / target - 1).abs() < 2e-3) & (sel.branch == branch)]
        values = [state_file.load(p).fn for p in (Path(r.folder) / "states" / f"{r.stage}.npz" for _, r in rows.iterrows()) if p.is_file()]
        if values:
            sets[target, branch] = values
    if sets:
        every = np.concatenate([v for values in sets.values() for v in values])
        lo, hi = every.min(), every.max()
        bins = np.linspace(lo, hi, 61) if hi > lo else np.linspace(lo - 0.5, hi + 0.5, 61)
    for (target, branch), values in sets.items():
        x, h = forces.pdf(np.concatenate(values), bins)
        ocs = branch == "unload"
        ax.semilogy(x, np.where(h > 0, h, np.nan), "--" if ocs else "o-", ms=3,
                    label=f"P* = {target:g}{', after the cycle (OCS)' if ocs else ''} ({len(values)} state(s))")
    if not sets:
        plt.close(fig)
        return None
    ax.set_xlabel("N / F0")
    ax.set_ylabel("P(N)")
    ax.set_title(case, fontsize=9)
    ax.legend(fontsize=8)
    return plotting.save(fig, out / "force_pdf.png")


def eq9_cell(pts: pd.DataFrame, p0: float) -> str:
    regime2 = pts[pts.p_star <= 0.1 * (1 + 1e-3)]
    if len(regime2) < 3:
        return "missing (fewer than 3 points)"
    f = consolidation.fit_eq9(regime2.p_star.values, regime2.phi.values, p0)
    return f"{f['lam']:.3f} +- {f['lam_err']:.3f}"


def figure_force_wing(df: pd.DataFrame, out: Path) -> str | None:
    """Positive wing of P(N / (a P)) at P* >= 1, compressive forces in units of the pressure's force a P (Fig. 19)."""
    sel, case = force_case(df[df.p_star >= 1 - 1e-3])  # the first case that has such states
    sel = sel[sel.branch == "load"]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = False
    for p, rows in sel.groupby(sel.p_star.round(3)):
        values = [state_file.load(path).fn for path in (Path(r.folder) / "states" / f"{r.stage}.npz" for _, r in rows.iterrows()) if path.is_file()]
        if not values:
            continue
        x = np.concatenate(values) / p
        pos = x[x > 0]
        c, h = forces.pdf(x, np.linspace(0, max(pos.max(), 1e-9), 41))
        ax.semilogy(c, np.where(h > 0, h, np.nan), "o-", ms=3, label=f"P* = {p:g} ({len(values)} state(s))")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("N / (a P)")
    ax.set_ylabel("P(N / (a P)), N > 0")
    ax.set_title(case, fontsize=9)
    ax.legend(fontsize=7)
    return plotting.save(fig, out / "force_pdf_scaled.png")


#: the cases of Table III, by mu_R/a
TABLE_III_MUR = (0.0, 0.005, 0.5)


@dataclass
class Eq11Sample:
    """One type 2 sample's loading branch from the paper's P0* on, and its fit of Eq. 11 (None: why not, in `why`)."""
    label: str
    n_disks: int
    pts: pd.DataFrame
    fit: consolidation.Eq11Fit | None
    why: str = ""


#: the fewest loading states from P0* on that Eq. 11 (four parameters) is fitted to, alone or in a mean
EQ11_MIN_POINTS = 8


def eq11_samples(df: pd.DataFrame, mur: float, p0: float) -> list[Eq11Sample]:
    """Eq. 11 fitted to the loading branch of each type 2 sample of this mu_R/a, from P0* on (Table III)."""
    loads = df[(df.kind == "type2") & (df.branch == "load") & df.main_prep & (df.mur_over_a == mur)] if len(df) else df
    out = []
    for sample, g in (loads.groupby("sample") if len(loads) else []):
        n_disks = int(g.n.iloc[0])
        label = sample if n_disks == PAPER_N else f"{sample} (N = {n_disks})"
        pts = g[g.p_star >= p0 * (1 - 1e-3)]
        if len(pts) < EQ11_MIN_POINTS:
            out.append(Eq11Sample(label, n_disks, pts, None, f"missing (fewer than {EQ11_MIN_POINTS} loading states above P0* = {p0:g})"))
            continue
        try:
            f = consolidation.fit_eq11(pts.p_star.values, pts.phi.values, p0)
        except RuntimeError:
            out.append(Eq11Sample(label, n_disks, pts, None, "missing (the fit of Eq. 11 did not converge)"))
            continue
        if not f.determined:
            top = pts.p_star.max()
            p1 = f"P1* = {f.p1:.2g} +- {f.errors['p1']:.2g}" if f.p1 < top and np.isfinite(f.errors["p1"]) else "its fit puts P1* beyond them"
            out.append(Eq11Sample(label, n_disks, pts, None, f"undetermined (loading states up to P* = {top:.3g}: Eq. 11's P1*, "
                                  f"alpha and Phi_max are left free; {p1})"))
            continue
        out.append(Eq11Sample(label, n_disks, pts, f))
    return out


def paper_n_fits(samples: list[Eq11Sample]) -> list[Eq11Sample]:
    """The samples of the paper's N whose loading branch Eq. 11 fits on its own."""
    return [e for e in samples if e.fit is not None and e.n_disks == PAPER_N]


def eq11_mean(samples: list[Eq11Sample], p0: float) -> tuple[int, dict | None]:
    """Eq. 11 fitted to the mean 1/Phi of the samples of the paper's N, with bootstrap errors over samples
    (consolidation.bootstrap_eq11): their count and the bootstrap's result, with the number of pressures in its
    "points" (None under two samples, or if the fit did not converge).

    The mean takes every sample whose loading branch has the most pressures of them all (a sample still under way,
    with fewer, waits), whether or not Eq. 11 fits it alone: the paper averages over all available samples (end of
    section II C), and leaving out those whose own fit is undetermined would choose the samples by their curves."""
    branches = [(e.pts.p_star.values, e.pts.phi.values) for e in samples if e.n_disks == PAPER_N and len(e.pts) >= EQ11_MIN_POINTS]
    if not branches:
        return 0, None
    widest = max(branches, key=lambda c: len(c[0]))[0]
    same = [c for c in branches if len(c[0]) == len(widest) and np.allclose(c[0], widest, rtol=1e-6)]
    if len(same) < 2:
        return len(same), None
    try:
        return len(same), {**consolidation.bootstrap_eq11(same, p0), "points": len(widest)}
    except (RuntimeError, ValueError):
        return len(same), None


def table_iii_fits(df: pd.DataFrame) -> dict[float, tuple[list[Eq11Sample], tuple[int, dict | None]]]:
    """Table III's fits by mu_R/a: each sample's, and that of their mean."""
    fits = {}
    for mur in TABLE_III_MUR:
        p0 = paper("P0*", f"mu_R/a={mur:g}")[0]
        samples = eq11_samples(df, mur, p0)
        fits[mur] = samples, eq11_mean(samples, p0)
    return fits


def table_iii(fits: dict) -> str:
    """Table III from table_iii_fits."""
    lines = ["| sample | mu_R/a | points | lambda | alpha | P1* | Phi0 | Phi_max | lambda of Eq. 9 (P0* to 0.1) | paper lambda | paper alpha | paper P1* | paper Phi_max |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for mur, (samples, (count, b)) in fits.items():
        case = f"mu_R/a={mur:g}"
        p0 = paper("P0*", case)[0]
        refs = " | ".join(f"{v:.3g}" + (f" +- {e:.2g}" if e else "") for v, e in (paper(q, case) for q in ("lambda", "alpha", "P1*", "Phi_max")))
        if not samples:
            lines.append(f"| missing | {mur:g} | 0 | missing | missing | missing | missing | missing | missing | {refs} |")
        for e in samples:
            f = e.fit
            if f is None:
                eq9 = f" {eq9_cell(e.pts, p0)} " if len(e.pts) >= 8 else " "  # too few points: Eq. 9 not fitted either
                lines.append(f"| {e.label} | {mur:g} | {len(e.pts)} | {e.why} | | | | |{eq9}| {refs} |")
                continue
            err = f.errors
            lines.append(f"| {e.label} | {mur:g} | {len(e.pts)} | {f.lam:.3f} +- {err['lam']:.3f} | {f.alpha:.2f} +- {err['alpha']:.2f} | "
                         f"{f.p1:.3f} +- {err['p1']:.3f} | {f.phi0:.3f} | {f.phi_max:.4f} | {eq9_cell(e.pts, p0)} | {refs} |")
        if count >= 2 and b is None:
            lines.append(f"| mean of {count} samples | {mur:g} | | missing (the fit of Eq. 11 did not converge) | | | | | | {refs} |")
        elif b is not None:
            f, err = b["fit"], b["errors"]
            lines.append(f"| mean of {count} samples (bootstrap, {b['resamples']} resamples) | {mur:g} | {b['points']} | {f.lam:.3f} +- {err['lam']:.3f} | "
                         f"{f.alpha:.2f} +- {err['alpha']:.2f} | {f.p1:.3f} +- {err['p1']:.3f} | {f.phi0:.4f} +- {err['phi0']:.4f} | "
                         f"{f.phi_max:.4f} +- {err['phi_max']:.4f} | | {refs} |")
    return "\n".join(lines)


def glance_row(quantity: str, ref: float, ref_pm: float | None, mean: float | None, err: float | None, error_bar: str,
               samples: int, where: str, digits: int = 3) -> str:
    """A row of the glance table: the paper's value beside this work's, and their deviation (deviation())."""
    this = "missing" if mean is None else f"{mean:.{digits}f}" + (f" +- {err:.{digits}f}" if err is not None else "")
    return (f"| {quantity} | {ref:.{digits}f}{f' +- {ref_pm:.{digits}f}' if ref_pm else ''} | {this} | "
            f"{error_bar if mean is not None and err is not None else '-'} | {samples} | {deviation(mean, err, ref, ref_pm)} | {where} |")


#: the pressures at which the glance compares the consolidation curves with the paper's Eq. 11 (regimes II and III)
EQ11_PRESSURES = (0.1, 1.0, 13.34)


def glance_eq11_curve(df: pd.DataFrame) -> list[str]:
    """The consolidation curve at EQ11_PRESSURES: Phi of the paper's Eq. 11 (its Table III fit) against the mean of the
    type 2 samples' Phi there (loading, main preparation, N = 1400), for each mu_R/a of Table III."""
    lines = []
    for mur in TABLE_III_MUR:
        sel = df[(df.kind == "type2") & df.main_prep & (df.mur_over_a == mur) & (df.n == PAPER_N)] if len(df) else df
        for p_star in EQ11_PRESSURES:
            rows = [r for _, g in (sel.groupby("sample") if len(sel) else []) if (r := structure.stage_at(g, p_star)) is not None]
            m, e, n = mean_std([float(r.phi) for r in rows])
            ref = 1.0 / float(consolidation.eq11(p_star, **eq11_of(f"mu_R/a={mur:g}")))
            lines.append(glance_row(f"Phi at P* = {p_star:g} (loading), type 2, mu_R/a = {mur:g}", ref, None, m, e,
                                    "spread over samples", n, "Table III", 4))
    return lines


#: the pressures at which the glance compares the Eq. 8 curves (the ends of the cohesionless loading)
EQ8_PRESSURES = (1e-5, 1.334e-3)


def glance_eq8(eq8: list[dict]) -> list[str]:
    """The glance's rows of Eq. 8 (z0*, K, beta of the cohesionless loading branches, structure.eq8_fits) at N = 1400,
    and the curves at EQ8_PRESSURES: the paper's Eq. 8 against the mean of each sample's (its own fit)."""
    lines = []
    for rr in (True, False):
        fitted = [r["fit"] for r in eq8 if r["rr"] == rr and r["branch"] == "load" and r["n"] == PAPER_N and r["fit"] is not None]
        for quantity, key, digits in (("z0*", "z0_star", 3), ("K", "k", 2), ("beta", "beta", 2)):
            if len(fitted) == 1:
                m, e, bar = fitted[0][key], fitted[0][f"{key}_err"], "the fit's standard error"
            else:
                m, e, _ = mean_std([f[key] for f in fitted])
                bar = "spread over samples"
            lines.append(glance_row(f"{quantity} of Eq. 8, cohesionless {'with' if rr else 'without'} RR, loading",
                                    *paper(quantity, structure.eq8_case(rr, "load")), m, e, bar, len(fitted), "Eq. 8", digits))
        # K and beta go together: the curves, at both ends of the loading
        ref = [paper(q, structure.eq8_case(rr, "load"))[0] for q in ("z0*", "K", "beta")]
        for p_over_kn in EQ8_PRESSURES:
            m, e, _ = mean_std([float(coordination.eq8(p_over_kn, f["z0_star"], f["k"], f["beta"])) for f in fitted])
            lines.append(glance_row(f"z* of Eq. 8 at P/K_N = {p_over_kn:g}, cohesionless {'with' if rr else 'without'} RR, loading",
                                    float(coordination.eq8(p_over_kn, *ref)), None, m, e, "spread over samples", len(fitted), "Eq. 8", 3))
    return lines


def glance_table_iv(iv: list[dict]) -> list[str]:
    """The glance's rows of Table IV (structure.table_iv_changes: type 2 samples of N = 1400, mean and spread)."""
    lines = []
    for mur in (0.005, 0.5):
        ref = structure.table_iv_reference(paper, mur)
        changes = [r["changes"] for r in iv if r["mur"] == mur and r["n"] == PAPER_N and r["kind"] == "type2"]
        for quantity, key, ref_value, scale, digits in (("dPhi (%)", "d_phi_pct", ref["dPhi_percent"], 1, 1),
                                                        ("dz (%)", "d_z_pct", ref["dz_percent"], 1, 2),
                                                        ("contacts destroyed (% of the initial)", "destroyed_frac", 100 * ref["destroyed_frac"], 100, 1),
                                                        ("contacts created (% of the initial)", "created_frac", 100 * ref["created_frac"], 100, 1)):
            m, e, _ = mean_std([scale * c[key] for c in changes])
            lines.append(glance_row(f"{quantity} from P* = 0.177 to 0.237, type 2, mu_R/a = {mur:g}", ref_value, None, m, e,
                                    "spread over samples", len(changes), "Table IV", digits))
    return lines


def glance_geometry(geo: pd.DataFrame) -> list[str]:
    """The glance's rows of section IV: d_F of the type 2 samples of the main series at N = 1400 (geometry.measure's
    states with a fractal range), where the paper gives it."""
    main = geometry.with_fractal_range(geo[(geo.kind == "type2") & geo.main_prep & (geo.n == PAPER_N)]) if len(geo) else geo
    lines = []
    for mur, p in ((0.005, 0.0), (0.005, 0.01), (0.0, 0.0)):
        case = f"type 2 {'RR' if mur else 'noRR'} P*={p:g}"
        h = geometry.at_pressure(main[main.mur_over_a == mur], p) if len(main) else main
        m, e, n = mean_std(list(h.d_f_slope)) if len(h) else (None, None, 0)
        lines.append(glance_row(f"d_F at P* = {p:g}, type 2 {'with' if mur else 'without'} RR", *paper("d_F", case), m, e,
                                "spread over samples", n, "Geometry", 2))
    return lines


def glance(ii: list[dict], df: pd.DataFrame, fits: dict, eq8: list[dict], iv: list[dict], geo: pd.DataFrame) -> list[str]:
    """The paper's headline numbers at its N = 1400 beside this work's, from the sections that compare them: Table II
    (Phi at the lowest pressure), Phi_max of the full cycle (section III B), the Eq. 11 fits of Table III and its curve
    (glance_eq11_curve), Eq. 8's fits to the cohesionless loading branches and their curves (section III A, glance_eq8),
    Table IV's contact changes in type 2 samples and section IV's fractal dimension.  ii, fits, eq8, iv and geo:
    table_ii_rows, table_iii_fits, structure.eq8_fits, structure.table_iv_changes and geometry.measure of df."""
    lines = ["| quantity | paper (N = 1400) | this work (N = 1400) | error bar | samples | deviation | section |",
             "|---|---|---|---|---|---|---|"]
    for r in (r for r in ii if r["n_disks"] == PAPER_N):
        lines.append(glance_row(f"Phi, {r['label']}, {'with' if r['rr'] else 'without'} RR", r["ref"], r["ref_pm"], r["mean"], r["std"],
                                "spread over samples", r["samples"], "Table II"))
    m, s, n = phi_max_values(df, PAPER_N)
    lines.append(glance_row("Phi_max of the cycle to P* = 13.33 and back, type 2 with RR", *paper("Phi_max", "type 2 RR"), m, s,
                            "spread over samples", n, "Consolidation", 4))
    for mur, (samples, (count, b)) in fits.items():
        fitted = paper_n_fits(samples)
        if b is not None:
            f, err, bar, n = b["fit"], b["errors"], f"bootstrap over {count} samples", count
        elif len(fitted) == 1:
            f, err, bar, n = fitted[0].fit, fitted[0].fit.errors, "the fit's standard error", 1
        else:
            f, err, bar, n = None, {}, "", len(fitted)
        for quantity, key, digits in (("lambda", "lam", 3), ("alpha", "alpha", 2), ("P1*", "p1", 3), ("Phi_max", "phi_max", 4)):
            lines.append(glance_row(f"{quantity} of Eq. 11, mu_R/a = {mur:g}", *paper(quantity, f"mu_R/a={mur:g}"),
                                    None if f is None else getattr(f, key), err.get(key), bar, n, "Table III", digits))
    lines += glance_eq11_curve(df) + glance_eq8(eq8) + glance_table_iv(iv) + glance_geometry(geo)
    return lines + ["", "Deviation: in units of the combined error bars where both have one, else the plain difference. "
                    "Each section discusses its own numbers; the mean Eq. 11 fits take every sample whose loading branch is complete. "
                    "Fitted parameters go together (in Eq. 8 a larger K with a larger beta draws nearly the same curve): hence the curves "
                    "of Eqs. 8 and 11 at a few pressures. Table IV's changes are those of one pressure step, which vary much from sample "
                    "to sample (its section)."]


def physics_sections(every: pd.DataFrame, df: pd.DataFrame, out: Path, all_studies: pd.DataFrame, results: Path, ii: list[dict],
                     fits: dict, eq8: list[dict], iv: list[dict], geo: pd.DataFrame, tabs: dict) -> list[str]:
    """The sections that compare the samples with the paper (every study but the numerical ones; the agitation table
    also takes the numerical studies' samples whose settings are all at their defaults, from all_studies; the first
    compressions rerun against I_a, results/one-step/).  A branch
    (Loading.branch_of: moist tamping, unloading paths) shows in its own section only: the rest pools the samples of df,
    every's rows without the branches.  ii, fits, eq8 and iv: table_ii_rows, table_iii_fits, structure.eq8_fits and
    structure.table_iv_changes of df, which the glance shares; geo and tabs: geometry.measure and elastic.tables of df,
    which the appendix shares."""
    parts = ["## Table II: solid fraction at the lowest pressure", "",
              "Samples with the paper's main parameters (mu_R/a = 0 or 0.005, V0/V* = 9.5). Mean +- sample-to-sample "
              "standard deviation; deviation in units of the combined error bars.", "", table_ii(ii), "",
              "Type 1 and cohesionless samples are compressed from the fluid by the stress-controlled cell, whose mass and "
              "damping the paper does not give: they move Phi by about 0.01 (section \"The cell's dynamics\" below).", "",
              "## Consolidation", "", phi_max(df), "", f"![Phi against pressure]({figure_phi(df, out)})", "",
              "### Against the aggregation's agitation and the rolling resistance (Figs. 8-9)", "",
              f"![Phi and z by case]({fig8})" if (fig8 := cases.figure_cases(df, out)) else "missing (no type 2 sample yet)", "",
              *cases.agitation(all_studies), "",
              *cases.first_compression_rate(results, out), "",
              "### Type 1 against type 2 (Fig. 6)", "", *cases.types(df, out), "",
              "### From a lower first pressure (Fig. 12)", "", *cases.low_first_pressure(df, eq11_of("mu_R/a=0.005"), out), "",
              "## Table III: fit of Eq. 11 (regimes II-III)", "",
              "Each type 2 sample's loading branch from the paper's P0* on; one standard error from the fit's covariance; "
              "with two samples or more, the fit of their mean 1/Phi with bootstrap errors over samples. The mean takes every "
              "sample whose loading branch is complete, those that Eq. 11 leaves undetermined alone included (the paper "
              "averages over all its samples).", "",
              table_iii(fits), ""]
    inv = structure.figure_inverse_phi(df, out, paper)
    parts += ["## 1/Phi against ln P* with Eq. 11 (Fig. 11)", "", f"![1/Phi]({inv})" if inv else "missing (no type 2 loading state yet)", "",
              "## Cohesionless cycle (section III A) and Eq. 8", "", *structure.cohesionless_cycle(df), "",
              *structure.table_eq8(eq8, paper), "",
              "## Moist tamping (section III E)", "", *structure.moist_tamping(every, paper), "",
              "Contacts whose forces no contact without adhesion bears, along the loading (forces.unbearable_without_adhesion: "
              "N >= 0, |T| <= mu N, |Gamma_R| <= mu_R N on the whole normal force N): what setting F0 to zero starts from.", "",
              f"![unbearable without adhesion]({unb})" if (unb := structure.figure_unbearable(df, out)) else "missing (no cohesive loading state yet)", "",
              "## Unloading from intermediate states (Fig. 13)", "",
              "Each path: Phi at its lowest pressure so far, its change from the state at P_c* and, in brackets, the change "
              "Eq. 7 predicts with that state's bulk modulus (stiffness matrix); reloaded, Phi back at P_c* and past it. "
              "The paper: no density change below P_c*, and past it the direct curve again.", "",
              *structure.unloading_paths(every, out), "",
              "## Table IV: contact changes from P* = 0.177 to 0.237", "", *structure.table_iv(iv, paper), ""]
    hist = structure.figure_history(df, out)
    parts += ["## Contact changes within that step (Fig. 28)", "",
              f"![contact history]({hist})" if hist else "missing (no recorded stage yet)", "",
              "## Displacement field, affine part removed (Fig. 27)", "", *structure.figure_displacement(df, out), ""]
    parts += ["## Geometry: fractal dimension and blob size (section IV, Figs. 15-16, Eq. 12)", "", *geometry.section(df, out, paper, geo), ""]
    mod = elastic.figure_moduli(tabs, df, out)
    z_fig, z_text = elastic.figure_eq17(tabs, df, out)
    kr_fig = elastic.figure_kr(tabs, out)
    parts += ["## Elastic moduli from the stiffness matrix (section V B, Figs. 21-24, 26)", "",
              "B and G from K U = F (Eq. 6) on each state, floppy modes eliminated (analysis/moduli.py); the geometric "
              "(prestress) term left out, as in the paper (its effect on B: the appendix's tables). "
              "Moduli in units of K_N.", "",
              f"![moduli]({mod})" if mod else "missing (no state with pressure yet)", "",
              f"![moduli against z*]({z_fig})" if z_fig else "", z_text, "",
              "### Fig. 26: moduli over K_R in loose states", "",
              "The same states evaluated with K_R = 1e-2, 1e-3 and 1e-4 K_N a^2 (the sample's own: 1e-2): where the moduli are "
              "proportional to K_R (the paper: approximately, in the loosest states; section V C) the three symbols coincide.", "",
              f"![moduli against K_R]({kr_fig})" if kr_fig else "missing (no mu_R/a = 0.05 sample yet)", "",
              *elastic.table_kr(tabs), "",
              "### Moduli over the samples", "",
              "Samples of Table II's cases at N = 1400 (mean +- spread over samples, each at its own K_R; a mechanism, a state "
              "with a floppy mode the solve could not eliminate, is counted apart). Every state's moduli: the appendix, "
              "[report-stages.md](report-stages.md).", "",
              *elastic.summary(tabs, df), "", *elastic.paper_checks(tabs, df, paper), ""]
    blob = elastic.figure_blob_moduli(tabs, df, geo, out)
    parts += ["### Bulk modulus against blob size (section V B 6: B ~ xi^-3)", "",
              "The states with a fractal range (section \"Geometry\"): xi from the fit of I(k), B from the stiffness matrix.", "",
              f"![B against xi]({blob})" if blob else "missing (no state with both a blob size and a modulus yet)", "",
              "### Force increments of a pressure step (Fig. 24)", "", *elastic.pictures_increments(df, out), ""]
    eq7 = elastic.figure_eq7(tabs, df, out)
    parts += ["### Eq. 7: linear elasticity about reference states (Figs. 1, 14)", "",
              f"![Eq. 7]({eq7})" if eq7 else "missing (no unloaded sample yet)", ""]
    for title, name in (("Coordination numbers (Fig. 17)", figure_coordination(df, out)),
                        ("Normal force distributions (Fig. 18)", figure_force_pdf(df, out)),
                        ("Normal forces in units of a P at large P* (Fig. 19)", figure_force_wing(df, out))):
        parts += [f"## {title}", "", f"![{title}]({name})" if name else "missing (no state at these pressures yet)", ""]
    return parts


def statements_figure(df: pd.DataFrame, out: Path) -> list[str]:
    """The force distributions behind the text numbers' rows of section V C (statements.figure_force_shapes)."""
    name = statements.figure_force_shapes(statements.main_rows(df), df, out) if len(df) else None
    return [f"![P(N) with large RR]({name})", ""] if name else []


def build(results: Path, out: Path) -> Path:
    """Write out/report.md, its appendix and its figures from the runs under results; the path of report.md."""
    with state_file.cached():  # the sections read each state file in turn: read once
        return write(results, out)


def write(results: Path, out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    every = load_samples(results)
    # the numerical studies (issue 6) push parameters to their ends: only their own sections show them; a sample that
    # another replaces (samples.superseded) shows only in the provenance and the numerical sections
    replaced = {f for f in every.folder.unique() if superseded(f) is not None} if len(every) else set()
    df = every[~every.study.isin(NUMERICS_STUDIES) & ~every.folder.isin(replaced)] if len(every) else every
    parts = ["# Cohesive powders under isotropic loads: report", "",
             "Reproduction of Gilabert, Roux & Castellanos, Phys. Rev. E 78, 031305 (2008). Generated by `make report` "
             "from the runs under `results/`. Pressures: P* = a P / F0 (cohesive), P / K_N (cohesionless); stresses compression positive. "
             "Values the runs have not produced yet show as *missing*.", ""]
    one_step = ["## One pressure step against a numerical setting (the cell's mass and damping, the time step)", "", *numerics.one_step(results, out), ""]
    pooled = df[df.source == ""] if len(df) else df  # a branch (Loading.branch_of) shows in its own sections only
    ii, fits = (table_ii_rows(pooled), table_iii_fits(pooled)) if len(pooled) else ([], {})
    eq8, iv = (structure.eq8_fits(pooled), structure.table_iv_changes(pooled)) if len(pooled) else ([], [])
    geo, tabs = (geometry.measure(pooled), elastic.tables(pooled)) if len(pooled) else (pd.DataFrame(), {})
    if every.empty:
        parts += ["No study under results/ yet.", "", *one_step]
    else:
        parts += ["## Where the study stands", "",
                  "Samples by study (the paper's series first; a stage under way is not counted done). "
                  "What each sample's remaining stages should cost: \"Work left\", at the end of the next section.", "",
                  standing(every, results), "",
                  "## The paper's numbers at a glance", "", *glance(ii, pooled, fits, eq8, iv, geo), "",
                  "### The numbers of the paper's text", "",
                  "Sections II C to V C state these in words, without error bars (report_statements.py says which states each "
                  "compares): the main series at N = 1400, and the large-RR sample (mu_R/a = 0.5) where the paper speaks of it. "
                  "Forces N in units of F0, compression positive.", "",
                  *statements.table(statements.rows(pooled, tabs, paper)), "",
                  *statements_figure(pooled, out),
                  "## Samples and provenance", "", provenance(every), "",
                  "Rows of the parameter tables (yade-scripts/tables/) not started yet:", "", *not_started(results), "",
                  "Stages under way, as of their last pause (Loading.pause_interval; the sample has not finished them yet):", "",
                  *in_progress(results), "",
                  "Stages that failed (the sample stopped there; its earlier states stand):", "", *failures(results), "",
                  "Work left (an estimate from the finished samples' stages):", "", *work.work_left(every, results), "",
                  "## Equilibrium of the saved states, recomputed from their files (section II D 1)", "",
                  *numerics.saved_equilibrium(every), ""]
        if df.empty:
            parts += [f"No sample outside the numerical studies ({', '.join(NUMERICS_STUDIES)}) yet.", ""]
        else:
            parts += physics_sections(df, pooled, out, every, results, ii, fits, eq8, iv, geo, tabs)
        parts += ["## Error against run time (issue 6)", "", *numerics.error_vs_time(every, out), "",
                  "## Steps to equilibrium against N (issue 6)", "", *numerics.steps_against_n(every), "",
                  "## A cycle on CohPowderEngine2D against the main series (docs/engines.md)", "", *engine.section(df), "",
                  "## Consolidation against N (Fig. 5)", "",
                  f"![Phi by N]({fig5})" if (fig5 := cases.figure_against_n(every, eq11_of("mu_R/a=0.005"), out)) else "missing (no type 2 sample with RR yet)", "",
                  "## Strain jumps against N (section VI)", "", *numerics.strain_jumps(every, eq11_of("mu_R/a=0.005"), out), "",
                  "## The first compression against N and the cell's mass (issue 6)", "",
                  *numerics.first_compression_against_n(every, results, paper("Phi", "type 2 RR P*=0.01"), out), "",
                  "## Stiff and extreme cases (issue 6)", "", *numerics.extremes(every, results), "",
                  "## The cell's dynamics and the solid fraction of direct compressions", "",
                  *numerics.cell_dynamics(every, {"cohesionless": paper("Phi", "cohesionless noRR P/K_N=1e-5"),
                                                  "type1": paper("Phi", "type 1 noRR P*=0.01"),
                                                  "type2": paper("Phi", "type 2 noRR P*=0.01")}), "",
                  "## The quench's damping ratio (issue 6)", "", *numerics.quench_zeta(every),
                  "At N = 1400, real stages rerun with a setting changed:", "", *numerics.stage_variants(results),
                  "## The first compression's rate with large RR (issue 6)", "",
                  "The large-RR gel (mu_R/a = 0.5) compressed from P = 0 to P* = 0.01 at the default I_a, where the cell's inertia "
                  "binds, and at I_a = 1e-4, which binds (yade-scripts/tables/first-compression.table, `make first-compression`): "
                  "does the slower compression leave fewer forces beyond F0/5 (section V C: \"extremely scarce\")? The first rows "
                  "ran it first; the table's rows start from their gel's P = 0 state (rebuilt from its state file, so even the "
                  "control at the default I_a follows another trajectory). Forces in F0, compression positive. "
                  "The work left counts their stage at the default rate's cost.", "",
                  *compression_rate.table(every), "",
                  f"![P(N) against the first compression's rate]({name})" if (name := compression_rate.figure(every, out)) else "", "",
                  *one_step]
        parts += ["## Force networks (Figs. 2-4, 20, 25)", "", *paper_networks(pooled, out), "",
                  "Every sample's, at P = 0 (type 2), at its lowest pressure and at its last stage:", "",
                  *(network_pictures(df, out) if not df.empty else ["missing"]), "",
                  "## Stages of each sample", "",
                  f"Each sample's stages (pressure, Phi, z, residuals, steps, times, provenance) and the microstructure of its states, "
                  f"one section per sample: [{STAGES_FILE}]({STAGES_FILE}).", ""]
    stages = ["# Cohesive powders under isotropic loads: the stages of each sample", "",
              "Appendix of [report.md](report.md), generated with it by `make report`.", ""]
    for (study, sample), g in (every.groupby(["study", "sample"], sort=True) if len(every) else ()):
        stages += [f"## {study} / {sample}", "", stage_table(g), "", "Microstructure of the same states:", "",
                   *structure.microstructure_table(g), ""]
        shapes = geo[(geo.study == study) & (geo["sample"] == sample)] if len(geo) else geo
        if len(shapes):
            stages += ["Geometry of its cohesive states (section IV; the report's section \"Geometry\"):", "", *geometry.table(shapes), ""]
        if sample in tabs and ((pooled.study == study) & (pooled["sample"] == sample)).any():
            stages += ["Elastic moduli of its states (section V B; the report's section \"Elastic moduli\"), in units of K_N:", "",
                       *elastic.table(tabs[sample]), ""]
    (out / STAGES_FILE).write_text("\n".join(stages) + "\n")
    path = out / "report.md"
    text = "\n".join(parts) + "\n"
    path.write_text(text)
    for png in out.glob("*.png"):  # figures of an earlier build that this one no longer shows
        if f"({png.name})" not in text:
            png.unlink()
    return path


if __name__ == "__main__":
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE.parent / "results"
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else root / "report"
    print(f"report: {build(root, out)}")
