"""The report's section on elastic moduli (section V B, Figs. 21-24, 26), from each sample's moduli.csv
(moduli_table.py).  Moduli in units of K_N (2D moduli and K_N are both forces per length)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import forces  # noqa: E402
import moduli  # noqa: E402
import moduli_table  # noqa: E402
import network  # noqa: E402
import plotting  # noqa: E402
import report_geometry as geometry  # noqa: E402
import state as state_file  # noqa: E402
import stiffness  # noqa: E402
from report_numerics import mean_pm  # noqa: E402
from samples import PAPER_N, in_file_name, law_of  # noqa: E402


def tables(df: pd.DataFrame) -> dict:
    """{sample: moduli table} for every sample with states, updated from its state files."""
    out = {}
    for sample, g in df.groupby("sample"):
        t = moduli_table.update(g.folder.iloc[0])
        if len(t):
            t["kind"], t["rr"], t["mur_over_a"] = g.kind.iloc[0], g.rr.iloc[0], g.mur_over_a.iloc[0]
            out[sample] = t
    return out


#: marker and line of each modulus in the moduli figure
MODULI_STYLE = {"B": "o-", "G": "s-", "B^V (Eq. 14)": "v:", "B^R (Eq. 16)": "^--"}


def figure_moduli(tabs: dict, df: pd.DataFrame, out: Path) -> str | None:
    """B/K_N and G/K_N against pressure, with the Voigt and Reuss bulk estimates (Figs. 21-22)."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.6))
    drawn = False
    for sample, t in tabs.items():
        law_kr = law_kr_of(df, sample)
        t = t[np.isclose(t.kr_over_kn_a2, law_kr) & t.bulk.notna() & (t.pressure > 0)]
        if t.empty:
            continue
        cohesive = t.kind.iloc[0] != "cohesionless"
        ax = axes[0 if cohesive else 1]
        p = t.p_star if cohesive else t.p_over_kn
        load = t.branch != "unload"
        line, = ax.loglog(p[load], t.bulk[load], MODULI_STYLE["B"], ms=4, label=sample)
        for key, column in (("G", "shear"), ("B^V (Eq. 14)", "b_voigt"), ("B^R (Eq. 16)", "b_reuss")):
            ax.loglog(p[load], t[column][load], MODULI_STYLE[key], ms=4, color=line.get_color(), lw=1 if key != "G" else 1.5,
                      mfc="none" if key == "G" else None)
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    for ax, xlabel, title in zip(axes, ("P*", "P / K_N"), ("cohesive samples (loading)", "cohesionless samples (loading)")):
        ax.set_xlabel(xlabel)
        ax.set_ylabel("modulus / K_N")
        ax.set_title(title, fontsize=9)
        if ax.get_legend_handles_labels()[0]:  # samples by colour, quantities by marker and line
            samples = ax.legend(fontsize=6, title="sample", title_fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
            ax.add_artist(samples)
            keys = [Line2D([], [], color="k", marker=style[0], linestyle=style[1:], ms=4, mfc="none" if key == "G" else "k")
                    for key, style in MODULI_STYLE.items()]
            ax.legend(keys, list(MODULI_STYLE), fontsize=6, title="modulus", title_fontsize=7, loc="lower left", bbox_to_anchor=(1.01, 0))
        else:
            ax.text(0.5, 0.5, "no sample yet", transform=ax.transAxes, ha="center")
    return plotting.save(fig, out / "moduli.png")


def law_kr_of(df: pd.DataFrame, sample: str) -> float:
    folder = Path(df[df["sample"] == sample].folder.iloc[0])
    law = law_of(folder)
    return law["kr_over_kn_a2"] if law["mur_over_a"] > 0 else 0.0


def table(t: pd.DataFrame) -> list[str]:
    """Every state of one sample's moduli table (tables), each K_R it was evaluated with."""
    lines = ["| stage | pressure | K_R / (K_N a^2) | B / K_N | G / K_N | B^V / K_N | B^R / K_N | Z2 | contacts with 95% of the energy | B change with geometric term | solve [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in t.iterrows():
        p = f"P/K_N = {r.p_over_kn:.4g}" if r.kind == "cohesionless" else f"P* = {r.p_star:.4g}"
        if isinstance(r.mechanism, str) and r.mechanism:
            lines.append(f"| {r.stage} | {p} | {r.kr_over_kn_a2:g} | mechanism: {r.mechanism} | | | | | | | {r.solve_s:.2f} |")
            continue
        lines.append(f"| {r.stage} | {p} | {r.kr_over_kn_a2:g} | {r.bulk:.3e} | {r.shear:.3e} | {r.b_voigt:.3e} | {r.b_reuss:.3e} | "
                     f"{r.z2:.3g} | {100 * r.carrying_95:.0f} % | {r.geometric_rel:+.1e} | {r.solve_s:.2f} |")
    return lines


#: how the summary names the kinds of sample
KIND_LABELS = {"cohesionless": "cohesionless", "type1": "type 1", "type2": "type 2"}

#: the states of the summary, (branch, pressure): P/K_N for the cohesionless cycle, P* for the cohesive ones
SUMMARY_STATES = {"cohesionless": (("load", 1e-5), ("load", 1.334e-3), ("unload", 1e-5)),
                  "cohesive": (("load", 0.01), ("load", 0.1), ("load", 1.0), ("load", 13.34), ("unload", 0.01))}


def main_series(tabs: dict, df: pd.DataFrame, n: int = PAPER_N) -> pd.DataFrame:
    """The moduli of the samples of Table II's cases at N = n (the main series' preparation, mu_R/a = 0 or 0.005), each
    at its own K_R, in one table with a column `sample`."""
    rows = []
    for sample, t in tabs.items():
        d = df[df["sample"] == sample]
        if int(d.n.iloc[0]) == n and bool(d.main_prep.iloc[0]) and t.mur_over_a.iloc[0] in (0.0, 0.005):
            rows.append(t[np.isclose(t.kr_over_kn_a2, law_kr_of(df, sample))].assign(sample=sample))
    return pd.concat(rows) if rows else pd.DataFrame()


def z2_parts_of(rows: pd.DataFrame, df: pd.DataFrame) -> pd.DataFrame:
    """The three terms of Eq. 15 (forces.z2_parts: normal, tangential, rolling) of the states of `rows` (main_series
    rows, each at its own K_R) that have their state file, one row each."""
    parts = []
    for sample, g in rows.groupby("sample"):
        folder = Path(df[df["sample"] == sample].folder.iloc[0])
        kt = law_of(folder)["kt_over_kn"]
        for r in g.itertuples():
            if (path := folder / "states" / f"{r.stage}.npz").is_file():
                parts.append(forces.z2_parts(state_file.load(path), kt, r.kr_over_kn_a2))
    return pd.DataFrame(parts, columns=["normal", "tangential", "rolling"])


def paper_checks(tabs: dict, df: pd.DataFrame, paper, n: int = PAPER_N) -> list[str]:
    """Section V B's statements on the estimates, against the main series (main_series): Z2 below 1.35 over the
    cohesionless cycle (with Eq. 15's three terms from the state files, z2_parts_of, and Z2's correlation with z*); in
    loose states (type 2, P* = 0.01) B^V and G^V too large by 30 to 50 times and Z2 of order 1e2-1e3.  paper: report.paper."""
    t = main_series(tabs, df, n)
    if t.empty:
        return ["missing (no state of the main series with its moduli yet)"]
    t = t[t.mechanism.fillna("").astype(str) == ""]
    lines = []
    free = t[(t.kind == "cohesionless") & t.branch.isin(["load", "unload"])]
    if len(free):
        parts = z2_parts_of(free, df)
        span = lambda v: f"from {v.min():.2f} to {v.max():.2f}" if len(v) else "missing"  # noqa: E731
        normal, tangential, rolling = parts["normal"], parts["tangential"], parts["rolling"]
        lines.append(f"- Cohesionless cycles ({len(free)} states of {free['sample'].nunique()} samples): Z2 {span(free.z2)}; the paper: "
                     f"below {paper('Z2', 'cohesionless cycle max')[0]:g} (section V B 2). Its terms (Eq. 15, each over <F_N>^2): "
                     f"normal {span(normal)}, tangential {span(tangential)}, rolling {span(rolling[rolling > 0])} (with RR). "
                     f"Z2 against the backbone coordination z*: correlation {np.corrcoef(free.z_star, free.z2)[0, 1]:.2f} "
                     f"(z* {span(free.z_star)}).")
    loose = t[(t.kind == "type2") & (t.branch == "load") & np.isclose(t.p_star, 0.01, rtol=2e-3)]
    for mur, h in loose.groupby("mur_over_a"):
        kt = h["sample"].map(lambda sample: law_of(Path(df[df["sample"] == sample].folder.iloc[0]))["kt_over_kn"])
        g_v = h.b_voigt * (1 + kt) / 2  # G^V = (K_N + K_T) B^V / (2 K_N), Eq. 14
        lines.append(f"- Loose states, type 2 with mu_R/a = {mur:g} at P* = 0.01 ({len(h)} samples): B^V / B = {(h.b_voigt / h.bulk).mean():.0f} "
                     f"(from {(h.b_voigt / h.bulk).min():.0f} to {(h.b_voigt / h.bulk).max():.0f}), G^V / G = {(g_v / h.shear).mean():.0f} "
                     f"(from {(g_v / h.shear).min():.0f} to {(g_v / h.shear).max():.0f}), Z2 from {h.z2.min():.3g} to {h.z2.max():.3g}; the paper: "
                     f"B^V and G^V both {paper('Voigt excess', 'loose states min')[0]:g} to {paper('Voigt excess', 'loose states max')[0]:g} "
                     f"times too large, Z2 of order {paper('Z2', 'loose states min')[0]:g} to {paper('Z2', 'loose states max')[0]:g} (section V B 3).")
    return lines


def summary(tabs: dict, df: pd.DataFrame, n: int = PAPER_N) -> list[str]:
    """B, G, B^V (Eq. 14), B^R (Eq. 16) and Z2 (Eq. 15) at a few states of the cycle (SUMMARY_STATES), mean +- spread
    over the samples of each case of Table II at N = n (the main series' preparation, mu_R/a = 0 or 0.005), each at
    its own K_R; mechanisms (floppy states) left out of the means and counted."""
    def cell(x: pd.Series, fmt: str = ".3g", spread: str = ".2g") -> str:
        return "-" if x.empty else mean_pm(x, fmt, spread)

    t = main_series(tabs, df, n)
    if t.empty:
        return ["missing (no state of the main series with its moduli yet)"]
    lines = ["| case | branch | pressure | samples | mechanisms | Phi | B / K_N | G / K_N | B^V / K_N | B^R / K_N | Z2 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (kind, mur), h in t.groupby(["kind", "mur_over_a"], sort=True):
        cohesionless = kind == "cohesionless"
        pressure = h.p_over_kn if cohesionless else h.p_star
        for branch, p in SUMMARY_STATES["cohesionless" if cohesionless else "cohesive"]:
            at = h[(h.branch == branch) & np.isclose(pressure, p, rtol=2e-3)]
            if at.empty:
                continue
            floppy = at.mechanism.fillna("").astype(str) != ""
            ok = at[~floppy]
            label = f"{'P/K_N' if cohesionless else 'P*'} = {p:g}"
            lines.append(f"| {KIND_LABELS.get(kind, kind)}, mu_R/a = {mur:g} | {branch} | {label} | {at['sample'].nunique()} | {int(floppy.sum())} | "
                         f"{cell(ok.phi, '.4f', '.4f')} | "
                         f"{cell(ok.bulk)} | {cell(ok.shear)} | {cell(ok.b_voigt)} | {cell(ok.b_reuss)} | {cell(ok.z2)} |")
    return lines


def figure_eq17(tabs: dict, df: pd.DataFrame, out: Path) -> tuple[str | None, str]:
    """G* = G / (K_N Phi (1 - x0)) against z* without RR (Eq. 17, Fig. 23): the linear fit over the
    cohesionless states should vanish near z* = 3; cohesive states (G and B) drawn beside them."""
    free, cohesive = [], []
    for sample, t in tabs.items():
        t = t[(t.kr_over_kn_a2 == 0) & t.shear.notna() & (t.pressure > 0)]
        for _, r in t.iterrows():
            scale = r.phi * (1 - r.x0)
            (free if r.kind == "cohesionless" else cohesive).append((r.z_star, r.shear / scale, r.bulk / scale))
    fig, ax = plt.subplots(figsize=(5.5, 4))
    text = "missing (fewer than three cohesionless states without RR)"
    if free:
        z, g, _ = zip(*free)
        ax.plot(z, g, "ko", ms=4, mfc="none", label="cohesionless G*")
        if len(free) >= 3:
            slope, intercept = np.polyfit(z, g, 1)
            x = np.linspace(min(min(z), -intercept / slope), max(z), 50)
            ax.plot(x, slope * x + intercept, "k--", lw=1, label=f"linear fit: zero at z* = {-intercept / slope:.2f}")
            text = f"Linear fit over {len(free)} cohesionless states without RR: G* vanishes at z* = {-intercept / slope:.3f} (paper: near 3)."
    if cohesive:
        z, g, b = zip(*cohesive)
        ax.plot(z, g, "rx", ms=5, label="cohesive G*")
        ax.plot(z, b, "r*", ms=5, label="cohesive B / (K_N Phi (1 - x0))")
    if not free and not cohesive:
        plt.close(fig)
        return None, "missing (no state without RR yet)"
    ax.set_xlabel("z* (coordination without rattlers)")
    ax.set_ylabel("modulus / (K_N Phi (1 - x0))")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    return plotting.save(fig, out / "moduli_vs_zstar.png"), text


#: Fig. 26's symbols: K_R / (K_N a^2) -> (colour, marker)
FIG26_STYLE = {1e-2: ("black", "s"), 1e-3: ("red", "^"), 1e-4: ("blue", "o")}


def figure_kr(tabs: dict, out: Path) -> str | None:
    """Moduli of the same states evaluated with several K_R, normalized by K_R as in Fig. 26 (mu_R/a = 0.05,
    K_R = 1e-2, 1e-3, 1e-4 K_N a^2; the paper's symbols): B a^2 / K_R (filled) and G a^2 / K_R (open), which
    coincide where the moduli are proportional to K_R (the loosest states, section V C).  Against Phi, so that
    the state at P = 0 is drawn too."""
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = False
    for sample, t in tabs.items():
        t = t[t.bulk.notna() & (t.branch != "unload")]
        if t.kr_over_kn_a2.nunique() < 2:
            continue
        for kr, g in t.groupby("kr_over_kn_a2"):
            colour, marker = FIG26_STYLE.get(kr, (None, "d"))
            g = g.sort_values("phi")
            line, = ax.semilogy(g.phi, g.bulk / kr, marker=marker, color=colour, ms=6, ls="-", label=f"B, K_R = {kr:g} K_N a^2")
            ax.semilogy(g.phi, g.shear / kr, marker=marker, color=line.get_color(), ms=6, mfc="none", ls="--", label=f"G, K_R = {kr:g} K_N a^2")
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("Phi  (load branch from P = 0)")
    ax.set_ylabel("modulus a^2 / K_R")
    ax.set_title(f"Fig. 26: moduli over K_R in loose states ({', '.join(s for s, t in tabs.items() if t.kr_over_kn_a2.nunique() > 1)})", fontsize=9)
    ax.legend(fontsize=7)
    return plotting.save(fig, out / "moduli_vs_kr.png")


def table_kr(tabs: dict) -> list[str]:
    """Fig. 26 as numbers: B a^2 / K_R and G a^2 / K_R of each state for every K_R it was evaluated with
    (equal along a row where the moduli are proportional to K_R)."""
    lines = []
    for sample, t in tabs.items():
        t = t[t.bulk.notna() & (t.branch != "unload")]
        krs = sorted(t.kr_over_kn_a2.unique(), reverse=True)
        if len(krs) < 2:
            continue
        head = " | ".join(f"B a^2/K_R, G a^2/K_R at K_R = {kr:g}" for kr in krs)
        lines += [f"{sample} (K_R in units of K_N a^2):", "", f"| stage | P* | Phi | {head} |", "|---|---|---|" + "---|" * len(krs)]
        for stage, g in t.groupby("stage", sort=False):
            g = g.set_index("kr_over_kn_a2")
            cells = " | ".join(f"{g.bulk[kr] / kr:.3g}, {g.shear[kr] / kr:.3g}" if kr in g.index else "" for kr in krs)
            lines.append(f"| {stage} | {g.p_star.iloc[0]:.4g} | {g.phi.iloc[0]:.4f} | {cells} |")
        lines.append("")
    return lines


def figure_eq7(tabs: dict, df: pd.DataFrame, out: Path) -> str | None:
    """Eq. 7 about reference states, with their bulk moduli from the stiffness matrix: the cohesionless cycle
    from its lowest and highest pressure states (Fig. 1), the unloading of consolidated samples from the top
    and final states (Fig. 14).  Pressures as P / K_N, moduli as B / K_N."""
    import consolidation

    panels = []
    for sample, t in tabs.items():
        g = df[df["sample"] == sample]
        unload = g[g.branch == "unload"]
        if unload.empty:
            continue
        t = t[np.isclose(t.kr_over_kn_a2, law_kr_of(df, sample))].set_index("stage")
        top = g[g.branch == "load"].iloc[-1]
        last = unload.iloc[-1]
        refs = [r for r in ((g[g.branch == "load"].iloc[0] if t.kind.iloc[0] == "cohesionless" else last), top) if r.stage in t.index]
        panels.append((sample, g, [(r, t.loc[r.stage, "bulk"]) for r in refs if np.isfinite(t.loc[r.stage, "bulk"])]))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False)
    for ax, (sample, g, refs) in zip(axes[0], panels):
        branch = g[g.branch.isin(["load", "unload"])]
        low = branch.p_over_kn.min()
        for b, style in (("load", "o-"), ("unload", "s--")):
            h = branch[branch.branch == b]
            ax.semilogx(h.p_over_kn, h.phi, style, ms=4, mfc="none" if b == "unload" else None, label=f"{sample} {b}")
        p = np.geomspace(low, branch.p_over_kn.max(), 100)
        for r, bulk in refs:
            ax.semilogx(p, consolidation.eq7(p, r.phi, r.p_over_kn, bulk), ":", lw=1.2, label=f"Eq. 7 about {r.stage} (B = {bulk:.3g} K_N)")
        ax.set_xlabel("P / K_N")
        ax.set_ylabel("Phi")
        ax.legend(fontsize=6)
    return plotting.save(fig, out / "eq7_elastic_prediction.png")


def pictures_increments(df: pd.DataFrame, out: Path) -> list[str]:
    """Fig. 24: the force increments of a pressure step at each sample's lowest pressure and, if there, P* = 0.178."""
    lines = []
    for sample, g in df[df.branch == "load"].groupby("sample"):
        law = law_of(g.folder.iloc[0])
        kn = law["kappa"]
        kr = law["kr_over_kn_a2"] * kn if law["mur_over_a"] > 0 else 0.0
        picks = [g.iloc[0]] + [r for _, r in g.iterrows() if abs(r.p_star / 0.1778 - 1) < 2e-3]
        for r in picks:
            path = Path(r.folder) / "states" / f"{r.stage}.npz"
            if not path.is_file():
                continue
            s = state_file.load(path)
            b = stiffness.bonds_of(s, kn, law["kt_over_kn"] * kn, kr, 1.0 if law["cohesive"] else 0.0, law["d0_over_a"])
            try:
                energy, forces = moduli.pressure_step_energies(b, len(s.radius), s.cell)
            except moduli.MechanismError as e:
                lines.append(f"- {sample} / {r.stage}: {e}")
                continue
            name = f"increments_{in_file_name(sample)}_{r.stage}.png"
            network.draw_increments(s, forces[:, 0], np.maximum(energy, 0), out / name, f"{sample}, {r.stage}: Phi = {r.phi:.3f}")
            lines += [f"![{sample} {r.stage} increments]({name})", ""]
    return lines or ["missing (no loading state yet)"]


def figure_blob_moduli(tabs: dict, df: pd.DataFrame, geometry_rows: pd.DataFrame, out: Path) -> str | None:
    """B against the blob size xi (section V B 6: B ~ xi^-3)."""
    if geometry_rows is None or geometry_rows.empty:
        return None
    fig, ax = plt.subplots(figsize=(7.5, 4))
    every = []
    for sample, t in tabs.items():
        t = t[np.isclose(t.kr_over_kn_a2, law_kr_of(df, sample)) & t.bulk.notna()].set_index("stage")
        g = geometry.with_fractal_range(geometry_rows[geometry_rows["sample"] == sample])
        pts = [(r.xi, t.loc[r.stage, "bulk"]) for _, r in g.iterrows() if r.stage in t.index]
        if pts:
            ax.loglog(*zip(*pts), "o", ms=4, label=sample)
            every += pts
    if not every:
        plt.close(fig)
        return None
    xi, bulk = np.log(np.array(every)).T
    x = np.exp(np.linspace(xi.min() - 0.5, xi.max() + 0.5, 2))
    ax.loglog(x, np.exp(bulk.mean()) * (x / np.exp(xi.mean())) ** -3, "k:", lw=1, label="slope -3 through the data's centre")
    ax.set_xlabel("xi [a]")
    ax.set_ylabel("B / K_N")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1))
    return plotting.save(fig, out / "bulk_vs_xi.png")
