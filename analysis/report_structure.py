"""The report's sections on structure: per-stage microstructure, contact changes (Table IV,
Fig. 28), the displacement field (Fig. 27), the consolidation curve as 1/Phi (Fig. 11) and
Eq. 8 for cohesionless backbones.  Each returns Markdown lines; report.py assembles them.
A section without its states says so ("missing").
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import consolidation  # noqa: E402
import contacts  # noqa: E402
import coordination  # noqa: E402
import displacement  # noqa: E402
import forces  # noqa: E402
import plotting  # noqa: E402
import state as state_file  # noqa: E402
from samples import in_file_name, law_of  # noqa: E402

#: the paper's Table IV step and Fig. 27's step, P* before and after
TABLE_IV_STEP = (0.01 * 10 ** (10 / 8), 0.01 * 10 ** (11 / 8))
FIG27_STEP = (0.01 * 10 ** (4 / 8), 0.01 * 10 ** (5 / 8))


def state_path(r) -> Path:
    return Path(r.folder) / "states" / f"{r.stage}.npz"


def f1_of(r) -> float:
    return max(r.f0, r.pressure)


def stage_at(g: pd.DataFrame, p_star: float, branch: str = "load", key: str = "p_star"):
    """g's first row on `branch` at pressure p_star (in the column key: p_star, or p_over_kn for P / K_N), None if none."""
    rows = g[(g.branch == branch) & ((g[key] / p_star - 1).abs() < 2e-3)]
    return None if rows.empty else rows.iloc[0]


def microstructure_table(g: pd.DataFrame) -> list[str]:
    """Per stage: z+, z-, z0 (coordination.split), x0 and z* (backbone), x22, Z2 (Eq. 15), <N> against Eq. 13."""
    law = law_of(g.folder.iloc[0])
    kr = law["kr_over_kn_a2"] if law["mur_over_a"] > 0 else 0.0
    lines = ["| stage | z+ | z- | z0 | x0 | z* | x22 | Z2 (Eq. 15) | <N> / Eq. 13 |", "|---|---|---|---|---|---|---|---|---|"]
    for _, r in g.iterrows():
        p = state_path(r)
        if not p.is_file():
            lines.append(f"| {r.stage} | state file missing | | | | | | | |")
            continue
        s = state_file.load(p)
        c = coordination.split(s, f1_of(r))
        bb = coordination.backbone(s, f1_of(r))
        phi = np.pi * (s.radius**2).sum() / (s.cell[0] * s.cell[1])
        eq13 = forces.eq13_mean_force(r.pressure, c["z"], phi, 2 * s.radius) if r.pressure > 0 else math.nan
        ratio = forces.mean_normal_force(s) / eq13 if eq13 > 0 else math.nan
        lines.append(f"| {r.stage} | {c['z_plus']:.3f} | {c['z_minus']:.3f} | {c['z_zero']:.3f} | {bb['x0']:.3f} | {bb['z_star']:.3f} | "
                     f"{contacts.x22(s):.3f} | {forces.z2_tilde(s, law['kt_over_kn'], kr):.3f} | {'-' if math.isnan(ratio) else f'{ratio:.3f}'} |")
    return lines


def table_iv_changes(df: pd.DataFrame) -> list[dict]:
    """Contact changes in the loading step P* 0.177 -> 0.237 of each cohesive sample with mu_R/a = 0.005 or 0.5 that has
    both states (Table IV): mur, sample, n, kind and contacts.changes' dict."""
    rows = []
    for mur in (0.005, 0.5):
        for sample, g in df[(df.kind != "cohesionless") & (df.mur_over_a == mur)].groupby("sample"):
            a, b = (stage_at(g, p) for p in TABLE_IV_STEP)
            if a is None or b is None or not (state_path(a).is_file() and state_path(b).is_file()):
                continue
            rows.append(dict(mur=mur, sample=sample, n=int(g.n.iloc[0]), kind=g.kind.iloc[0],
                             changes=contacts.changes(state_file.load(state_path(a)), state_file.load(state_path(b)))))
    return rows


def table_iv_reference(paper, mur: float) -> dict:
    """The paper's Table IV row for mu_R/a = mur; the contact numbers also as fractions of the initial contacts."""
    case = f"mu_R/a={mur:g} P* 0.177->0.237"
    ref = {q: paper(q, case)[0] for q in ("dPhi_percent", "dz_percent", "N_maintained", "N_destroyed", "N_created")}
    n0 = ref["N_maintained"] + ref["N_destroyed"]
    return ref | {f"{k}_frac": ref[f"N_{k}"] / n0 for k in ("maintained", "destroyed", "created")}


def table_iv(changes: list[dict], paper) -> list[str]:
    """Table IV: the paper's rows and each sample's (table_iv_changes), with their differences."""
    lines = ["| sample | mu_R/a | dPhi (%) | dz (%) | N(=) | N(-) | N(+) |", "|---|---|---|---|---|---|---|"]
    for mur in (0.005, 0.5):
        ref = table_iv_reference(paper, mur)
        lines.append(f"| paper (N = 1400) | {mur:g} | {ref['dPhi_percent']:.1f} | {ref['dz_percent']:.2f} | "
                     + " | ".join(f"{ref[f'N_{k}']:.0f} ({100 * ref[f'{k}_frac']:.1f} %)" for k in ("maintained", "destroyed", "created")) + " |")
        rows = [r for r in changes if r["mur"] == mur]
        for r in rows:
            c = r["changes"]
            lines.append(f"| {r['sample']} (N = {r['n']}) | {mur:g} | {c['d_phi_pct']:.1f} | {c['d_z_pct']:.2f} | "
                         + " | ".join(f"{c[k]} ({100 * c[f'{k}_frac']:.1f} %)" for k in ("maintained", "destroyed", "created")) + " |")
            diff = [c["d_phi_pct"] - ref["dPhi_percent"], c["d_z_pct"] - ref["dz_percent"]]
            diff += [100 * (c[f"{k}_frac"] - ref[f"{k}_frac"]) for k in ("maintained", "destroyed", "created")]
            lines.append(f"| difference (this - paper) | | {diff[0]:+.1f} | {diff[1]:+.2f} | {diff[2]:+.1f} points | {diff[3]:+.1f} points | {diff[4]:+.1f} points |")
        if not rows:
            lines.append(f"| missing (no sample with both states) | {mur:g} | | | | | |")
    return lines + ["", "Differences are plain differences (the paper gives no error bars for Table IV); fractions are of the initial "
                    "contacts, contacts only (distant attractions left out)."]


def figure_history(df: pd.DataFrame, out: Path) -> str | None:
    """x+ and x- between records 0.16 T0 apart against the relative density increase (Fig. 28): one panel each, a
    colour per sample, the legend beside them."""
    fig, (ax_plus, ax_minus) = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    drawn = False
    for sample, g in df.groupby("sample"):
        table_iv_end = stage_at(g, TABLE_IV_STEP[1])  # the stage recorded as a rule: named only if another
        for _, r in g[g.branch == "load"].iterrows():
            p = Path(r.folder) / "states" / f"{r.stage}.history.npz"
            if not p.is_file():
                continue
            h = contacts.history_rates(p)
            step = "" if table_iv_end is not None and r.stage == table_iv_end.stage else f", {r.stage}"
            line, = ax_plus.plot(100 * h.rel_density, h.x_plus, "s", ms=2, label=f"{sample} (mu_R/a = {r.mur_over_a:g}{step})")
            ax_minus.plot(100 * h.rel_density, h.x_minus, "^", ms=2, color=line.get_color(), mfc="none")
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    for ax, what in ((ax_plus, "gained, x+"), (ax_minus, "lost, x-")):
        ax.set_xlabel("relative density increase (Phi / Phi_start - 1) [%]")
        ax.set_title(f"contacts {what}")
        ax.set_yscale("symlog", linthresh=1e-3)
    ax_plus.set_ylabel("share of the previous record's contacts")
    fig.suptitle(f"Fig. 28: records 0.16 T0 apart in the loading step P* = {TABLE_IV_STEP[0]:.3g} to {TABLE_IV_STEP[1]:.3g}", fontsize=10)
    ax_minus.legend(*ax_plus.get_legend_handles_labels(), fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    return plotting.save(fig, out / "contact_history.png")


def figure_displacement(df: pd.DataFrame, out: Path) -> list[str]:
    """Non-affine displacements from P* = 0.0316 to 0.0422 of type 2 samples with small RR (Fig. 27)."""
    lines = []
    for sample, g in df[(df.kind == "type2") & (df.mur_over_a == 0.005)].groupby("sample"):
        a, b = (stage_at(g, p) for p in FIG27_STEP)
        if a is None or b is None or not (state_path(a).is_file() and state_path(b).is_file()):
            continue
        sa, sb = state_file.load(state_path(a)), state_file.load(state_path(b))
        d = displacement.fields(sa, sb)
        c = contacts.changes(sa, sb)
        name = f"displacement_{in_file_name(sample)}.png"
        displacement.draw(sa, sb, out / name, f"{sample}: {a.stage} -> {b.stage}, affine part removed (grey: contacts lost)")
        lines += [f"![{sample} displacements]({name})", "",
                  f"{sample}: Phi {a.phi:.4f} -> {b.phi:.4f}; rms affine displacement {d['rms_affine']:.4f} a, rms non-affine "
                  f"{d['rms_nonaffine']:.4f} a; contacts maintained {100 * c['maintained_frac']:.1f} % (paper: more than 90 %)."]
    return lines or ["missing (no type 2 sample with small RR has both states yet)"]


def figure_inverse_phi(df: pd.DataFrame, out: Path, paper) -> str | None:
    """1/Phi against ln P* on loading, with the fit of Eq. 11 (Fig. 11)."""
    sel = df[(df.kind == "type2") & (df.branch == "load")]
    fig, ax = plt.subplots(figsize=(9.5, 4.6))
    drawn = False
    for sample, g in sel.groupby("sample"):
        mur = g.mur_over_a.iloc[0]
        p0 = paper("P0*", f"mu_R/a={mur:g}")[0] if mur in (0.0, 0.005, 0.5) else g.p_star.min()
        line, = ax.plot(g.p_star, 1 / g.phi, "o", ms=4, label=f"{sample} (mu_R/a = {mur:g})")
        drawn = True
        pts = g[g.p_star >= p0 * (1 - 1e-3)]
        try:
            f = consolidation.fit_eq11(pts.p_star.values, pts.phi.values, p0) if len(pts) >= 8 else None
        except RuntimeError:  # no crossover in these data: the points alone
            f = None
        if f is not None:
            q = np.geomspace(p0, g.p_star.max(), 200)
            ax.plot(q, consolidation.eq11(q, f.phi0, f.lam, f.alpha, f.p1, p0), "-", color=line.get_color(), lw=1,
                    label=f"Eq. 11: lambda {f.lam:.3f}, alpha {f.alpha:.2f}, P1* {f.p1:.2f}")
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xscale("log")
    ax.set_xlabel("P* (log scale)")
    ax.set_ylabel("1 / Phi")
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1))  # beside the curves, not over them
    return plotting.save(fig, out / "inverse_phi.png")


def eq8_fits(df: pd.DataFrame) -> list[dict]:
    """Eq. 8 fitted to z*(P/K_N) of each cohesionless sample, loading and unloading branches: sample, n, rr, branch,
    points, fit (coordination.fit_eq8's dict, None if not fitted) and why not ("" if fitted)."""
    rows = []
    for sample, g in df[df.kind == "cohesionless"].groupby("sample"):
        for branch in ("load", "unload"):
            pts = [(r.p_over_kn, coordination.backbone(state_file.load(state_path(r)), f1_of(r))["z_star"])
                   for _, r in g[g.branch == branch].iterrows() if state_path(r).is_file()]
            row = dict(sample=sample, n=int(g.n.iloc[0]), rr=bool(g.rr.iloc[0]), branch=branch, points=len(pts), fit=None, why="")
            if len(pts) < 5:
                row["why"] = "missing (fewer than 5 states)"
            else:
                try:
                    row["fit"] = coordination.fit_eq8(*np.array(pts).T)
                except RuntimeError:
                    row["why"] = "fit did not converge"
            rows.append(row)
    return rows


def eq8_case(rr: bool, branch: str) -> str:
    """The case name of the paper's Eq. 8 values (paper_values.csv)."""
    return f"cohesionless {'RR' if rr else 'noRR'} {branch}"


def table_eq8(fits: list[dict], paper) -> list[str]:
    """Eq. 8's fits of each cohesionless sample (eq8_fits) beside the paper's."""
    lines = ["| sample | branch | points | z0* | K | beta | paper z0* | paper K | paper beta |", "|---|---|---|---|---|---|---|---|---|"]
    for r in fits:
        refs = " | ".join(f"{v:.3g}" + (f" +- {e:.2g}" if e else "") for v, e in (paper(q, eq8_case(r["rr"], r["branch"])) for q in ("z0*", "K", "beta")))
        head = f"| {r['sample']} | {r['branch']} | {r['points']} |"
        if r["fit"] is None:
            lines.append(f"{head} {r['why']} | | | {refs} |")
            continue
        f = r["fit"]
        lines.append(f"{head} {f['z0_star']:.3f} +- {f['z0_star_err']:.3f} | {f['k']:.2f} +- {f['k_err']:.2f} | "
                     f"{f['beta']:.2f} +- {f['beta_err']:.2f} | {refs} |")
    return lines if len(lines) > 2 else lines + ["| missing (no cohesionless sample yet) | | | | | | | | |"]


def cohesionless_cycle(df: pd.DataFrame) -> list[str]:
    """Share of the density increase recovered on decompression (section III A: more than 90 %)."""
    lines = []
    for sample, g in df[df.kind == "cohesionless"].groupby("sample"):
        load, unload = g[g.branch == "load"], g[g.branch == "unload"]
        if unload.empty or not unload.stage.iloc[-1].endswith(load.stage.iloc[0].split("-p")[1]):
            lines.append(f"- {sample}: missing (cycle not finished)")
            continue
        share = consolidation.recovered_share(load.phi.iloc[0], g.phi.max(), unload.phi.iloc[-1])
        lines.append(f"- {sample}: Phi {load.phi.iloc[0]:.4f} -> {g.phi.max():.4f} -> {unload.phi.iloc[-1]:.4f}, "
                     f"recovered share {100 * share:.0f} % (paper: more than 90 %)")
    return lines or ["- missing (no cohesionless sample yet)"]


def source_rows(df: pd.DataFrame, g: pd.DataFrame) -> pd.DataFrame:
    """The stage rows of the sample that branch g shares its first stages with (Loading.branch_of), or none."""
    source = g.source.iloc[0]
    if not source:
        return df.iloc[:0]
    return df[df.folder.map(lambda f: str(Path(f).resolve())) == source]


def moist_tamping(df: pd.DataFrame, paper) -> list[str]:
    """Section III E: F0 set to zero at the top pressure, at once or through the fractions of Loading.tamp_fractions
    (each state's Phi and the contacts lost and created since the one before), then unloaded to P / K_N = 1e-5."""
    lines = []
    for sample, g in df[df.program == "moist_tamping"].groupby("sample"):
        tamp = g[g.branch == "tamp"]
        top = g[g.branch == "load"]
        if top.empty:  # a branch: its loading is its source's
            top = (src := source_rows(df, g))[src.branch == "load"]
        if tamp.empty or top.empty:
            lines.append(f"- {sample}: missing ({'its loading is missing' if top.empty else 'not tamped yet'})")
            continue
        ref = paper("Phi", f"cohesionless {'RR' if g.rr.iloc[0] else 'noRR'} P/K_N=1e-5")[0]
        off = tamp[tamp.f0 == 0]
        if off.empty:
            lines.append(f"- {sample}: missing (F0 not set to zero yet)")
            continue
        a, b = top.iloc[-1], off.iloc[0]
        steps = [a, *(r for _, r in tamp[tamp.f0 > 0].iterrows()), b]
        lines += [f"- {sample}" + (f" (a branch of {Path(a.folder).parent.name}/{Path(a.folder).name})" if g.source.iloc[0] else "") + ":",
                  f"  - Phi {a.phi:.4f} at P* = {a.p_star:.4g} (Phi_max {top.phi.max():.4f}), {b.phi:.4f} once F0 = 0, "
                  f"{tamp.phi.iloc[-1]:.4f} at P / K_N = {tamp.p_over_kn.iloc[-1]:.3g} ({tamp.stage.iloc[-1]}); cohesionless "
                  f"samples compressed directly: {ref:.3f} (paper, Table II)"]
        if state_path(a).is_file() and state_path(b).is_file():
            sa, sb = state_file.load(state_path(a)), state_file.load(state_path(b))
            c = contacts.changes(sa, sb)
            law = law_of(a.folder)
            u = forces.unbearable_without_adhesion(sa, law["mu"], law["mur_over_a"] if law["kr_over_kn_a2"] > 0 else 0.0)
            lines += [f"  - when F0 goes to zero: of {c['n_initial']} contacts {c['maintained']} kept, {c['destroyed']} lost, "
                      f"{c['created']} created; rms displacement, affine part removed, {displacement.fields(sa, sb)['rms_nonaffine']:.2g} a "
                      f"(the paper: very small displacements, hardly any change in the contact network)",
                      f"  - contacts at P* = {a.p_star:.4g} whose forces no cohesionless contact bears (forces.unbearable_without_adhesion: "
                      f"the bounds on the whole normal force N): {100 * u['any']:.0f} % ({100 * u['tensile']:.0f} % tensile, "
                      f"{100 * u['sliding']:.0f} % beyond mu N, {100 * u['rolling']:.0f} % beyond mu_R N)"]
        if len(steps) > 2:  # a gradual removal: each state against the one before
            parts = []
            for r0, r1 in zip(steps, steps[1:]):
                if not (state_path(r0).is_file() and state_path(r1).is_file()):
                    parts.append(f"F0 = {r1.f0:g}: Phi {r1.phi:.4f}")
                    continue
                c = contacts.changes(state_file.load(state_path(r0)), state_file.load(state_path(r1)))
                parts.append(f"F0 = {r1.f0:g}: Phi {r1.phi:.4f}, {c['destroyed']} lost, {c['created']} created")
            lines.append(f"  - F0 removed in {len(steps) - 1} steps at P* = {a.p_star:.4g} (units of the initial F0): " + "; ".join(parts))
        if len(off) > 1:  # from F0 = 0 down: the unloading without adhesion, and the step that compacts it most
            d = off.phi.diff().iloc[1:]
            k = int(d.values.argmax())
            most = (f"its largest compaction, P / K_N = {off.p_over_kn.iloc[k]:.4g} -> {off.p_over_kn.iloc[k + 1]:.4g}: {d.iloc[k]:+.4f}"
                    if d.iloc[k] > 0 else "no step compacts it")
            lines.append(f"  - unloaded without adhesion: Phi {off.phi.iloc[0]:.4f} -> {off.phi.iloc[-1]:.4f}; {most}")
    return lines or ["- missing (no moist-tamping sample yet)"]


def bulk_modulus_of(r) -> float:
    """B / K_N of the state of summary row r from its sample's moduli table (moduli_table.py, the sample's own K_R),
    NaN where there is none."""
    import moduli_table

    law = law_of(r.folder)
    t = moduli_table.update(r.folder)
    kr = law["kr_over_kn_a2"] if law["mur_over_a"] > 0 else 0.0
    hit = t[(t.stage == r.stage) & np.isclose(t.kr_over_kn_a2, kr)] if len(t) else t
    return float(hit.bulk.iloc[0]) if len(hit) else math.nan


def figure_unbearable(df: pd.DataFrame, out: Path) -> str | None:
    """Along the loading of each cohesive sample, the shares of contacts whose forces a contact without adhesion could
    not bear (forces.unbearable_without_adhesion): how far from a cohesionless equilibrium setting F0 to zero starts
    (section III E)."""
    sel = df[(df.kind != "cohesionless") & (df.branch == "load") & df.main_prep & (df.source == "")]
    panels = (("any", "any of the three"), ("tensile", "tensile: N < 0"), ("sliding", "|T| > mu N"), ("rolling", "|Gamma_R| > mu_R N"))
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.8), sharey=True)
    drawn = False
    for sample, g in sel.groupby("sample"):
        law = law_of(g.folder.iloc[0])
        mu_r = law["mur_over_a"] if law["kr_over_kn_a2"] > 0 else 0.0
        rows = [(r.p_star, forces.unbearable_without_adhesion(state_file.load(state_path(r)), law["mu"], mu_r))
                for _, r in g.iterrows() if state_path(r).is_file()]
        if len(rows) < 2:
            continue
        drawn = True
        for ax, (key, _) in zip(axes, panels):
            ax.plot([p for p, _ in rows], [u[key] for _, u in rows], "o-", ms=3, lw=1, label=f"{sample} ({g.kind.iloc[0]}, mu_R/a = {mu_r:g})")
    if not drawn:
        plt.close(fig)
        return None
    for ax, (_, title) in zip(axes, panels):
        ax.set_xscale("log")
        ax.set_xlabel("P*")
        ax.set_title(title, fontsize=9)
    axes[0].set_ylabel("share of the contacts")
    axes[0].legend(fontsize=6)
    plotting.save(fig, out / "unbearable_without_adhesion.png")
    return "unbearable_without_adhesion.png"


def unloading_path_line(sample: str, branch: str, p: pd.DataFrame, start, direct: pd.DataFrame, bulk: float) -> str:
    """One unloading path of Fig. 13: from P_c* down (Phi against Eq. 7 about the state at P_c*, bulk modulus `bulk`),
    and, reloaded, back at P_c* and past it against the direct curve."""
    low = p.p_star.idxmin()
    text = (f"- {sample}, path {branch}: unloaded from P_c* = {start.p_star:.4g} (Phi {start.phi:.4f}) to "
            f"{p.p_star[low]:.4g}: Phi {p.phi[low]:.4f} ({p.phi[low] - start.phi:+.1e}")
    if np.isfinite(bulk):
        text += f"; Eq. 7 about P_c*, B = {bulk:.3g} K_N: {consolidation.eq7(p.p_over_kn[low], start.phi, start.p_over_kn, bulk) - start.phi:+.1e}"
    text += ")"
    up = p.loc[low:].iloc[1:]
    again = up[(up.p_star / start.p_star - 1).abs() < 2e-3]
    if len(again):
        text += f"; reloaded to P_c*: {again.phi.iloc[0]:.4f} ({again.phi.iloc[0] - start.phi:+.1e})"
        past = up[up.p_star > start.p_star * 1.002]
        if len(past):
            last = past.iloc[-1]
            ref = direct[(direct.branch == "load") & ((direct.p_star / last.p_star - 1).abs() < 2e-3)]
            text += (f"; at P* = {last.p_star:.4g}: {last.phi:.4f}" + (f" against {ref.phi.iloc[0]:.4f} on the direct curve" if len(ref) else ""))
    return text


def unloading_paths(df: pd.DataFrame, out: Path) -> list[str]:
    """Fig. 13 (section III E): Phi along unloadings from intermediate states of the consolidation curve (program
    'reload'), against the direct curve; the paper: no density change below the consolidation pressure P_c*, a
    response close to linear elasticity (Eq. 7, Fig. 14), and a reloading that retraces the direct curve past P_c*."""
    lines, drawn = [], []
    for sample, g in df[df.program == "reload"].groupby("sample"):
        own_load = g[g.branch == "load"]
        direct = own_load if len(own_load) else (src := source_rows(df, g))[src.branch.isin(["load", "unload"])]
        by_stage = {r.stage: r for _, r in pd.concat([direct, g]).iterrows()}
        paths = [(by_stage.get(p.parent.iloc[0]), p) for b, p in g.groupby("branch", sort=True) if b.startswith("u")]
        paths = [(start, p, bulk_modulus_of(start)) for start, p in paths if start is not None]
        if direct.empty or not paths:
            lines.append(f"- {sample}: missing ({'its loading is missing' if direct.empty else 'no unloading yet'})")
            continue
        lines += [unloading_path_line(sample, p.branch.iloc[0], p, start, direct, bulk) for start, p, bulk in paths]
        drawn.append((sample, direct, paths))
    if not drawn:
        return lines or ["- missing (no sample with program 'reload' yet)"]
    fig, axes = plt.subplots(len(drawn), 2, figsize=(13, 4.6 * len(drawn)), squeeze=False)
    for (ax, zoom), (sample, direct, paths) in zip(axes, drawn):
        for branch, style, label in (("load", "k.-", "direct loading"), ("unload", "k.:", "unloading from the top")):
            d = direct[direct.branch == branch]
            if len(d):
                ax.plot(d.p_star, d.phi, style, ms=4, lw=0.8, label=label)
        for start, p, bulk in paths:
            x, y = [start.p_star] + p.p_star.tolist(), [start.phi] + p.phi.tolist()
            line, = ax.plot(x, y, "o-", ms=5, mfc="none", lw=1, label=f"path {p.branch.iloc[0]} (from P_c* = {start.p_star:.3g})")
            down = p.loc[: p.p_star.idxmin()]  # the unloading, before any reloading
            zoom.plot(down.p_star / start.p_star, down.phi - start.phi, "o", ms=5, mfc="none", color=line.get_color(),
                      label=f"path {p.branch.iloc[0]}")
            if np.isfinite(bulk):
                q = np.geomspace(down.p_star.min(), start.p_star, 50)
                zoom.plot(q / start.p_star, consolidation.eq7(q * start.p_over_kn / start.p_star, start.phi, start.p_over_kn, bulk) - start.phi,
                          "-", lw=0.8, color=line.get_color(), label=f"Eq. 7, B = {bulk:.3g} K_N at P_c*")
        ax.set_xscale("log")
        ax.set_xlabel("P* = a P / F0")
        ax.set_ylabel("solid fraction Phi")
        ax.set_title(f"{sample}: unloading and reloading (as Fig. 13)")
        ax.legend(fontsize=7)
        zoom.set_xscale("log")
        zoom.set_xlabel("P* / P_c*")
        zoom.set_ylabel("Phi - Phi(P_c*)")
        zoom.set_title("the unloadings, and linear elasticity about P_c* (Eq. 7, as Fig. 14)")
        zoom.legend(fontsize=7)
    plotting.save(fig, out / "unloading_paths.png")
    return ["![unloading paths](unloading_paths.png)", "", *lines]
