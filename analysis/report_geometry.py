"""The report's section on geometry (section IV, Figs. 15-16, Eq. 12): I(k), d_F, xi and xi' per state."""
from __future__ import annotations

import itertools
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import geometry_table  # noqa: E402
import plotting  # noqa: E402
from samples import PAPER_N  # noqa: E402

#: the pressures of Fig. 15 (and P* = 0)
FIG15_PRESSURES = (0.0, 0.01, 0.1778, 1.0)


def measure(df: pd.DataFrame) -> pd.DataFrame:
    """d_F, xi (Fisher-Burford fit), xi' for every cohesive state (load branch and P = 0), from each sample's cache
    (geometry_table)."""
    rows = []
    pick = df[(df.kind != "cohesionless") & df.branch.isin(["load", "prep"]) & (df.stage != "prep-aggregated")]
    for folder, g in pick.groupby("folder", sort=False):
        entries = geometry_table.update(folder, list(g.stage))
        for _, r in g.iterrows():
            if (e := entries.get(r.stage)) is None:
                continue
            rows.append(dict(study=r.study, sample=r["sample"], n=int(r.n), kind=r.kind, rr=r.rr, mur_over_a=r.mur_over_a, main_prep=r.main_prep,
                             stage=r.stage, p_star=r.p_star, phi=r.phi, **{k: e[k] for k in ("d_f_slope", "d_f_fit", "xi", "xi_err", "note",
                                                                                             "xi_prime", "pores", "spanning")},
                             k=np.asarray(e["k"]), i=np.asarray(e["i"])))
    return pd.DataFrame(rows)


def figure_intensity(g: pd.DataFrame, out: Path) -> str | None:
    """I(k) at the pressures of Fig. 15, averaged over the type 2 samples with RR of each size that have
    them (each sample's I(k) interpolated, in log-log, on the k bins of the first: their cells differ; bins of I = 0, which
    only small test cells have, left out of the interpolation);
    the paper's N = 1400 solid with circles, each other size a line style and marker of its own.  Only the main series
    (mu_R/a = 0.005, its preparation), as the paper."""
    g = g[(g.kind == "type2") & (g.mur_over_a == 0.005) & g.main_prep]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    drawn = False
    colours = dict(zip(FIG15_PRESSURES, ("tab:blue", "tab:orange", "tab:green", "tab:red")))
    sizes = sorted(set(g.n), key=lambda n: (n != PAPER_N, n))
    others = itertools.cycle(("s--", "^:", "D-."))
    styles = {n: "o-" if n == PAPER_N else next(others) for n in sizes}
    for n in sizes:
        for p in FIG15_PRESSURES:
            sel = at_pressure(g[g.n == n], p)
            if sel.empty:
                continue
            k = sel.k.iloc[0]
            curves = [np.exp(np.interp(np.log(k), np.log(kk[i > 0]), np.log(i[i > 0]))) for kk, i in zip(sel.k, sel.i)]
            ax.loglog(k, np.mean(curves, axis=0), styles[n], ms=3, color=colours[p], lw=1,
                      label=f"P* = {p:g}, N = {n} ({len(curves)} sample(s))")
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.axvline(2 * np.pi, color="0.6", lw=0.8, ls=":")
    ax.text(2 * np.pi, ax.get_ylim()[0], " 2 pi / a", fontsize=7, color="0.4")
    ax.set_xlabel("k [1 / a]")
    ax.set_ylabel("I(k) = |chi(k)|^2 / A  [a^2]")
    ax.set_title("Fig. 15: type 2 samples with RR (mu_R/a = 0.005)", fontsize=9)
    ax.legend(fontsize=7)
    return plotting.save(fig, out / "scattering.png")


def with_fractal_range(g: pd.DataFrame) -> pd.DataFrame:
    """The rows of g (measure's) whose I(k) shows a fractal range (no note from scattering.of_state), the only ones
    whose xi is a blob size."""
    return g[(g.note == "") & g.xi.notna()]


def figure_blob(g: pd.DataFrame, out: Path) -> str | None:
    """xi' against P* (Fig. 16) and xi against Phi (Eq. 12)."""
    if g.empty:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 4.4))
    for k, (sample, h) in enumerate(g.groupby("sample")):
        pos = h[h.p_star > 0]
        line, = axes[0].semilogx(pos.p_star, pos.xi_prime, "o-", ms=4, color=plt.cm.tab20(k % 20), label=sample)
        ok = with_fractal_range(h)
        axes[1].loglog(ok.phi, ok.xi, "s", ms=4, color=line.get_color())
        axes[1].loglog(h.phi, h.xi_prime, "o", ms=4, mfc="none", color=line.get_color())
    axes[0].set_xlabel("P*")
    axes[0].set_ylabel("xi' (pores' mass-averaged radius of gyration) [a]")
    axes[1].set_xlabel("Phi")
    axes[1].set_ylabel("blob size [a]")
    axes[1].set_title("Eq. 12: xi ~ Phi^(-1/(2 - d_F))", fontsize=9)
    # samples by colour (both panels; the left one's upper right is empty once the packings are dense), sizes by marker
    axes[0].legend(fontsize=7, ncol=2, title="sample", title_fontsize=7, loc="upper right")
    keys = [Line2D([], [], color="k", marker="s", linestyle="", ms=4), Line2D([], [], color="k", marker="o", mfc="none", linestyle="", ms=4)]
    axes[1].legend(keys, ["xi (I(k) fit)", "xi' (pores)"], fontsize=7, loc="lower left")
    return plotting.save(fig, out / "blob_size.png")


def table(g: pd.DataFrame) -> list[str]:
    """Every state's d_F, xi and xi' (rows of measure)."""
    lines = ["| stage | P* | Phi | d_F (slope 2 pi/xi to 2 pi/a) | d_F (fit) | xi [a] | xi' [a] | pores (spanning) |", "|---|---|---|---|---|---|---|---|"]
    for _, r in g.iterrows():
        if r.note:
            lines.append(f"| {r.stage} | {r.p_star:.4g} | {r.phi:.4f} | {r.note} | | | {r.xi_prime:.2f} | {r.pores} ({r.spanning}) |")
        else:
            lines.append(f"| {r.stage} | {r.p_star:.4g} | {r.phi:.4f} | {r.d_f_slope:.2f} | {r.d_f_fit:.2f} | {r.xi:.1f} +- {r.xi_err:.1f} | "
                         f"{r.xi_prime:.2f} | {r.pores} ({r.spanning}) |")
    return lines


def at_pressure(g: pd.DataFrame, p: float) -> pd.DataFrame:
    """The rows of g at P* = p (P = 0: the prep-p0 state)."""
    return g[(g.p_star == 0) if p == 0 else ((g.p_star / p - 1).abs() < 2e-3)]


def summary(g: pd.DataFrame, paper) -> list[str]:
    """d_F, xi and xi' at the pressures of Fig. 15, mean +- spread over the type 2 samples of the main series at the
    paper's N, with and without RR, beside section IV's values (paper(quantity, case), KeyError where it gives none):
    d_F and xi over the states that show a fractal range (measure: a crossover fit with 0.5 < d_F < 2.5 and xi below
    half the cell), xi' over all."""
    def cell(x: pd.Series, digits: int) -> str:
        if x.empty:
            return "-"
        return f"{x.mean():.{digits}f}" + (f" +- {x.std(ddof=1):.{digits}f}" if len(x) > 1 else "")

    def ref(quantity: str, case: str) -> str:
        try:
            v, pm = paper(quantity, case)
        except KeyError:
            return "-"
        return f"{v:g}" + (f" +- {pm:g}" if pm else "")

    main = g[(g.kind == "type2") & g.main_prep & (g.n == PAPER_N)] if len(g) else g
    lines = ["| mu_R/a | P* | samples | Phi | with a fractal range | d_F (slope) | d_F (fit) | xi [a] | xi' [a] | paper d_F | paper xi [a] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for mur in (0.0, 0.005):
        case = "type 2 RR" if mur else "type 2 noRR"
        for p in FIG15_PRESSURES:
            h = at_pressure(main[main.mur_over_a == mur], p) if len(main) else main
            if h.empty:
                lines.append(f"| {mur:g} | {p:g} | 0 | missing | | | | | | {ref('d_F', f'{case} P*={p:g}')} | {ref('xi', f'{case} P*={p:g}')} |")
                continue
            ok = with_fractal_range(h)
            lines.append(f"| {mur:g} | {p:g} | {len(h)} | {cell(h.phi, 3)} | {len(ok)} | {cell(ok.d_f_slope, 2)} | {cell(ok.d_f_fit, 2)} | "
                         f"{cell(ok.xi, 1)} | {cell(h.xi_prime, 2)} | {ref('d_F', f'{case} P*={p:g}')} | {ref('xi', f'{case} P*={p:g}')} |")
    return lines


def section(df: pd.DataFrame, out: Path, paper, g: pd.DataFrame | None = None) -> list[str]:
    """The section's lines; g: measure(df), if already computed; paper: report.paper (section IV's values)."""
    g = measure(df) if g is None else g
    if g.empty:
        return ["missing (no cohesive state yet)"]
    a, b = figure_intensity(g, out), figure_blob(g, out)
    return ["I(k) of the indicator field on a grid of a/20 (analysis/scattering.py); d_F from the slope between 2 pi / xi and 2 pi / a, "
            "xi from the fit I0 [1 + (k xi / 2 pi)^2]^(-d_F / 2) (the Fisher-Burford form; the paper's fit function, from its paper I, "
            "is not given, so xi is comparable in trend, not in value); xi' the area-weighted radius of gyration of the pores, "
            "disks grown by one grid spacing so that pores close at contacts (analysis/pores.py). A state shows a fractal range "
            "when the fit finds 0.5 < d_F < 2.5 and xi below half the cell.", "",
            f"![I(k)]({a})" if a else "", "", f"![blob size]({b})" if b else "", "",
            f"Type 2 samples of the main series at N = {PAPER_N}, at the pressures of Fig. 15 (mean +- spread over samples; d_F and xi over "
            "the states with a fractal range). The paper (section IV, from its paper I) gives d_F = 1.52 with RR at P* = 0 and 0.01 "
            "(1.9 without), and xi from 9.3 +- 0.4 to 5.1 +- 0.2 between them.", "", *summary(g, paper), "",
            "Every state's values, other samples' included: the appendix, [report-stages.md](report-stages.md)."]
