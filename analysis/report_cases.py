"""The report's consolidation curves case by case: against the number of disks N (Fig. 5), and against the
agitation of the aggregation V0/V* and the rolling resistance (Figs. 8-9: Phi and the coordination number z, distant
attractions included, against P*).  Each sample is one curve, loading filled and unloading open; report.py places
the figures.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import consolidation  # noqa: E402
import plotting  # noqa: E402
from report_numerics import held_of, mean_pm  # noqa: E402
from samples import PAPER_N, default_numerics, main_series_samples, parameters  # noqa: E402
from params import Loading, Preparation  # noqa: E402  (yade-scripts/params.py, on the path samples sets)


def draw_cycle(ax, g: pd.DataFrame, y: str, colour, label: str | None) -> None:
    """One sample's loading (filled) and unloading (open) of column y against P*."""
    g = g[g.branch.isin(["load", "unload"])]
    load = g.branch == "load"
    ax.plot(g.p_star[load], g[y][load], "o-", ms=3, lw=0.8, color=colour, label=label)
    if (~load).any():
        ax.plot(g.p_star[~load], g[y][~load], "o--", ms=3, lw=0.8, mfc="none", color=colour)


def figure_against_n(every: pd.DataFrame, eq11: dict, out: Path) -> str | None:
    """Fig. 5: Phi against P* of samples.main_series_samples, a colour per N, with the paper's Eq. 11 fit (eq11:
    consolidation.eq11's keywords)."""
    picked = [(int(g.n.iloc[0]), s, g[g.p_star > 0]) for s, g in main_series_samples(every) if (g.p_star > 0).any()]
    if not picked:
        return None
    sizes = sorted({n for n, *_ in picked})
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    seen = set()
    for n, sample, g in sorted(picked, key=lambda t: t[:2]):
        draw_cycle(ax, g, "phi", f"C{sizes.index(n)}", None if n in seen else f"N = {n}")
        seen.add(n)
    q = np.geomspace(eq11["p0"], 13.34, 60)
    ax.plot(q, 1 / consolidation.eq11(q, **eq11), "k--", lw=1, label="paper, Eq. 11 fit (mu_R/a = 0.005)")
    ax.set_xscale("log")
    ax.set_xlabel("P* = a P / F0")
    ax.set_ylabel("solid fraction Phi")
    ax.set_title("Type 2 with RR: consolidation against N (Fig. 5)", fontsize=10)
    ax.legend(fontsize=7)
    return plotting.save(fig, out / "consolidation_vs_n.png")


def case_label(params: dict) -> str:
    """V0/V*, mu_R/a and K_R / (K_N a^2) (the latter only with RR)."""
    law, prep = params["law"], params["preparation"]
    rr = f", K_R/(K_N a^2) = {law['kr_over_kn_a2']:g}" if law["mur_over_a"] > 0 else ""
    return f"V0/V* = {prep['v0_over_vstar']:g}, mu_R/a = {law['mur_over_a']:g}{rr}"


def samples_by_case(df: pd.DataFrame) -> list[tuple[str, str, pd.DataFrame]]:
    """(case_label, sample, its stages with P* > 0) of the type 2 samples of the paper's size loaded from the main
    series' first pressure (not Fig. 12's lower one), sorted."""
    sel = df[(df.kind == "type2") & (df.n == PAPER_N) & (df.p_star > 0)] if len(df) else df
    first = Preparation(kind="type2").first_pressure
    picked = []
    for sample, g in sel.groupby("sample") if len(sel) else []:
        params = parameters(g.folder.iloc[0])
        if params["preparation"].get("first_pressure", first) == first:
            picked.append((case_label(params), sample, g))
    return sorted(picked, key=lambda t: t[:2])


def figure_cases(df: pd.DataFrame, out: Path) -> str | None:
    """Figs. 8-9: Phi and z against P* of samples_by_case, a colour per case: the main series and the special samples."""
    picked = samples_by_case(df)
    if not picked:
        return None
    cases = sorted({c for c, *_ in picked})
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, y, name in zip(axes, ("phi", "z"), ("solid fraction Phi", "coordination number z (distant attractions included)")):
        seen = set()
        for case, sample, g in picked:
            draw_cycle(ax, g, y, f"C{cases.index(case)}", None if case in seen else case)
            seen.add(case)
        ax.set_xscale("log")
        ax.set_xlabel("P* = a P / F0")
        ax.set_ylabel(name)
    axes[0].set_title(f"Type 2, N = {PAPER_N}: agitation and RR (Fig. 8)", fontsize=10)
    axes[1].set_title("The same samples' z (Fig. 9)", fontsize=10)
    axes[0].legend(fontsize=7)
    return plotting.save(fig, out / "consolidation_cases.png")


def agitation(every: pd.DataFrame) -> list[str]:
    """Section III C 3 (Figs. 8-9) in numbers: every type 2 sample loaded from the main series' first pressure with
    every numerical setting at its default (samples.default_numerics), of any N and study, grouped by V0/V*,
    RR and N: z at P = 0 (stage prep-p0), Phi and z at the first pressure (its first loading stage); mean +- the
    seeds' std.  A gel counts once (the same V0/V*, RR, N and seed: reruns of its compression, as quench-zeta's, are
    left out after the first, in study and sample order).  Rows of N = 400 set the V0/V* = 0.095 sample (too slow to
    aggregate at N = 1400) beside samples of its own size."""
    first = Preparation(kind="type2").first_pressure
    sel = every[(every.kind == "type2") & (every.source == "")] if len(every) else every
    rows = []
    for _, g in sel.groupby(["study", "sample"]) if len(sel) else []:
        params = parameters(g.folder.iloc[0])
        if params["preparation"].get("first_pressure", first) != first or not default_numerics(params):
            continue
        p0, p1 = g[g.stage == "prep-p0"], g[(g.branch == "load") & np.isclose(g.p_star, first, rtol=1e-9)]
        if len(p0) and len(p1):
            law = params["law"]
            rows.append(dict(v0=params["preparation"]["v0_over_vstar"], mur=law["mur_over_a"], kr=law["kr_over_kn_a2"] if law["mur_over_a"] > 0 else 0.0,
                             n=int(g.n.iloc[0]), seed=params["preparation"]["seed"], z0=p0.z.iloc[0], phi=p1.phi.iloc[0], z=p1.z.iloc[0]))
    if not rows:
        return ["missing (no type 2 sample with the default numerics compressed to its first pressure yet)"]
    fmt = lambda x: mean_pm(x, ".3f", ".3f")  # noqa: E731
    lines = [f"Type 2 samples from the main series' first pressure, every numerical setting at its default, any study: z at P = 0 "
             f"(after the aggregation at Phi_I) and Phi, z at P* = {first:g}; mean +- seeds' std. The paper (section III C 3, "
             "paper I): z at P = 0 above 3 for V0/V* = 100, near 2 for V0/V* about 0.1; the effect on z strongly reduced "
             "at P* = 0.01; a decrease of V0, like a larger RR, \"stabilizes looser systems under low P*, with smaller "
             "coordination numbers\".", "",
             f"| mu_R/a | K_R/(K_N a^2) | N | V0/V* | samples | z at P = 0 | Phi at P* = {first:g} | z at P* = {first:g} |",
             "|---|---|---|---|---|---|---|---|"]
    gels = pd.DataFrame(rows).drop_duplicates(["v0", "mur", "kr", "n", "seed"])
    for (mur, kr, n, v0), h in gels.groupby(["mur", "kr", "n", "v0"]):
        lines.append(f"| {mur:g} | {kr:g} | {n} | {v0:g} | {len(h)} | {fmt(h.z0)} | {fmt(h.phi)} | {fmt(h.z)} |")
    return lines


def first_compression_rate(results: Path, out: Path | None = None) -> list[str]:
    """Section III C 3's point (3), slower compressions reduce the preconsolidation "especially when the very first
    non-vanishing pressure value is imposed": the first compression (P = 0 -> the first pressure) of type 2 gels rerun
    from their P = 0 states with several I_a (Eqs. 4-5: the cell's strain rate is at most I_a / T, T the inertial time,
    T0 with adhesion; yade-scripts/one_step.py, results/one-step/*/runs.csv of stage prep-p0 and setting i_a), one
    row per gel and I_a: Phi after, the compression's duration, its largest strain rate over the limit (1: the limit
    bound) and times T (the largest inertial number I reached), the highest stress over P on the way; each gel's
    V0/V*, mu_R/a and N from its sample's parameters.json, and what its runs held (held_of).  With out, also the figure
    out/first_compression_rate.png (Phi after against I_a)."""
    runs = [pd.read_csv(f) for f in sorted(Path(results).glob("one-step/*/runs.csv"))]
    runs = [r for r in runs if len(r) and (r.stage == "prep-p0").all() and (r.setting == "i_a").all()]
    if not runs:
        return ["missing (no first compression rerun against I_a under results/one-step/ yet: make one-step)"]
    lines = ["The first compression rerun from the gel's P = 0 state with other I_a (`make one-step`; the study's "
             f"default {Loading().i_a:g}): Phi at the first pressure, the duration in inertial times T (T0 with adhesion), "
             "the largest strain rate over its limit I_a / T (1: the limit bound) and times T (the largest inertial number "
             "reached: below it, the limit does not bind), the highest stress over P on the way.", "",
             "| gel (sample) | V0/V* | mu_R/a | N | I_a | Phi after | duration [T] | largest strain rate / limit | largest I | "
             "highest stress / P | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    curves = []
    for r in runs:
        r = r.sort_values("value", ascending=False)
        state = Path(str(r.state.iloc[0]))
        params = parameters(Path(results, *state.parts[-4:-2]))  # state: results/<study>/<sample>/states/prep-p0.npz
        v0, mur, n = params["preparation"]["v0_over_vstar"], params["law"]["mur_over_a"], params["preparation"]["n"]
        gel = state.parent.parent.name + (f", {h}" if (h := held_of(r)) else "")
        for x in r.itertuples():
            lines.append(f"| {gel} | {v0:g} | {mur:g} | {n} | {x.value:g} | {x.phi:.4f} | {x.duration:.0f} | "
                         f"{x.max_rate_over_limit:.2f} | {x.max_rate_over_limit * x.value:.2g} | {x.peak_stress_over_p:.1f} | {x.wall_time_s:.0f} |")
        curves.append((f"{gel} (V0/V* = {v0:g}, mu_R/a = {mur:g}, N = {n})", r.value.values, r.phi.values, bool(held_of(r))))
    if out is not None:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for k, (label, i_a, phi, held) in enumerate(curves):  # runs that held a parameter: open squares
            ax.semilogx(i_a, phi, "s--" if held else "o-", color=f"C{k}", mfc="none" if held else None, label=label)
        ax.axvline(Loading().i_a, color="k", lw=0.5, ls=":")
        ax.set_xlabel("I_a of the first compression")
        ax.set_ylabel(f"Phi at P* = {Preparation(kind='type2').first_pressure:g}")
        ax.margins(y=0.3)  # room for the legend below the curves
        ax.legend(fontsize=7, loc="lower right")
        plotting.save(fig, Path(out) / "first_compression_rate.png")
        lines += ["", "![Phi after the first compression against I_a](first_compression_rate.png)"]
    return lines


def low_first_pressure(df: pd.DataFrame, eq11: dict, out: Path) -> list[str]:
    """Fig. 12: type 2 samples with RR loaded from a first pressure below the main series' (Preparation.first_pressure)
    against Eq. 9 with the paper's Table III parameters (eq11: phi0, lam, p0 of consolidation.eq11's keywords),
    extrapolated below P0*, and against the main series' samples of the same RR and N; a line per sample with its largest
    distance |Phi - Phi_Eq.9| from its first pressure to P0*."""
    first = Preparation(kind="type2").first_pressure
    sel = df[(df.kind == "type2") & (df.mur_over_a == 0.005) & (df.branch == "load")] if len(df) else df
    low, main = [], []
    for sample, g in sel.groupby("sample") if len(sel) else []:
        p_first = parameters(g.folder.iloc[0])["preparation"].get("first_pressure", first)
        if p_first < first:
            low.append((sample, g))
        elif g.main_prep.iloc[0]:
            main.append((sample, g))
    if not low:
        return ["missing (no type 2 sample with RR loaded from a lower first pressure yet)"]
    sizes = sorted({g.n.iloc[0] for _, g in low})
    main = [(sample, g) for sample, g in main if g.n.iloc[0] in sizes]  # the same N as the low ones
    eq9 = lambda p: 1 / consolidation.eq9(p, eq11["phi0"], eq11["lam"], eq11["p0"])  # noqa: E731
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for k, (sample, g) in enumerate(main):
        ax.plot(g.p_star, g.phi, "^", color="k", ms=4, label=f"main series, N = {', '.join(map(str, sizes))} (first pressure {first:g})" if k == 0 else None)
    lines = []
    for k, (sample, g) in enumerate(low):
        ax.plot(g.p_star, g.phi, "^", color=f"C{k}", mfc="none", ms=6, label=f"{sample} (first pressure {g.p_star.min():g})")
        below = g[g.p_star <= eq11["p0"] * (1 + 1e-3)]
        gap = np.abs(below.phi - eq9(below.p_star.values))
        lines.append(f"- {sample}: Phi {below.phi.iloc[0]:.4f} at P* = {below.p_star.iloc[0]:g}; from there to P0* = {eq11['p0']:g}, "
                     f"at most {gap.max():.3f} from Eq. 9 extrapolated ({len(below)} states)")
    q = np.geomspace(min(g.p_star.min() for _, g in low), 0.3, 60)
    ax.plot(q, eq9(q), "k-", lw=1, label=f"Eq. 9, Table III (lambda = {eq11['lam']:g}, P0* = {eq11['p0']:g})")
    ax.axvline(eq11["p0"], color="0.6", ls=":", lw=1, label="P0*, main series (Table III)")
    ax.set_xscale("log")
    ax.set_xlabel("P* = a P / F0")
    ax.set_ylabel("solid fraction Phi")
    ax.set_title("Type 2 with RR from a lower first pressure (Fig. 12)", fontsize=10)
    ax.legend(fontsize=7)
    plotting.save(fig, out / "low_first_pressure.png")
    return ["The paper (N = 5600, first pressure 0.002): the points lie on the intrinsic curve, Eq. 9 extrapolated below "
            "P0*, within the error bars.", "", *lines, "", "![low first pressure](low_first_pressure.png)"]


#: the pressures at which Fig. 6's table compares type 1 with type 2, and the RR levels of the main series (Table II)
TYPES_AT = (0.01, 0.1, 1.0, 13.34)
MAIN_MUR = (0.0, 0.005)


def types(df: pd.DataFrame, out: Path) -> list[str]:
    """Fig. 6: type 1 against type 2 samples of the paper's size and the main preparation, with and without RR (MAIN_MUR): Phi
    against P*, and for each type 1 sample its Phi minus the mean Phi of the type 2 samples of the same RR, on the
    loading branch at the pressures TYPES_AT (the paper: once compacted, the difference is smaller than the sample to
    sample rms fluctuation)."""
    sel = (df[df.kind.isin(["type1", "type2"]) & (df.n == PAPER_N) & df.main_prep & (df.p_star > 0) & df.mur_over_a.isin(MAIN_MUR)]
           if len(df) else df)
    if not len(sel) or sel[sel.kind == "type1"].empty:
        return ["missing (no type 1 sample of N = 1400 yet)"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    colours = {("type1", 0.0): "C0", ("type1", 0.005): "C1", ("type2", 0.0): "C2", ("type2", 0.005): "C3"}
    seen = set()
    for (kind, mur, sample), g in sel.groupby(["kind", "mur_over_a", "sample"]):
        label = f"{kind.replace('type', 'type ')}, mu_R/a = {mur:g}"
        draw_cycle(ax, g, "phi", colours[kind, mur], None if (kind, mur) in seen else label)
        seen.add((kind, mur))
    ax.set_xscale("log")
    ax.set_xlabel("P* = a P / F0")
    ax.set_ylabel("solid fraction Phi")
    ax.set_title(f"Type 1 against type 2, N = {PAPER_N} (Fig. 6)", fontsize=10)
    ax.legend(fontsize=7)
    plotting.save(fig, out / "types.png")
    loads = sel[sel.branch == "load"]
    lines = ["| type 1 sample | mu_R/a | type 2 samples | " + " | ".join(f"Phi1 - Phi2 at P* = {p:g}" for p in TYPES_AT) + " |",
             "|---|---|---|" + "---|" * len(TYPES_AT)]
    for (mur, sample), g in loads[loads.kind == "type1"].groupby(["mur_over_a", "sample"]):
        two = loads[(loads.kind == "type2") & (loads.mur_over_a == mur)]
        cells = []
        for p in TYPES_AT:
            one, other = g[np.isclose(g.p_star, p, rtol=1e-3)], two[np.isclose(two.p_star, p, rtol=1e-3)]
            if one.empty or other.empty:
                cells.append("missing")
                continue
            spread = f" (type 2 spread {other.phi.std(ddof=1):.3f})" if len(other) > 1 else ""
            cells.append(f"{one.phi.iloc[0] - other.phi.mean():+.3f}{spread}")
        lines.append(f"| {sample} | {mur:g} | {two['sample'].nunique()} | " + " | ".join(cells) + " |")
    return ["The paper: type 1 samples, denser at first, bear larger pressures before they compact; then their curve is very "
            "close to type 2's, within the sample-to-sample fluctuation.", "", *lines, "", "![types](types.png)"]
