"""The paper's numbers that only its text gives (sections II C, III A, V A 2, V A 4, V B 3, V B 5, V C), each against
this work's samples of Table II's cases at N = 1400 (the main series: the main preparation, mu_R/a = 0 or 0.005), and
the sample with large RR (mu_R/a = 0.5) for x22 and its forces: one row per statement, this work's value as the mean
+- spread over the samples and its range over them.

  isolated disks (II C)   share of the disks without any interaction in the cohesive samples' first state (P* = 0.01);
                          where there are some, their gaps over D0, diameters, the time to close the gaps at their
                          speeds, and the pressure by which the compression has caught them all;
  x0 (III A)              rattler fraction of the cohesionless samples (coordination.backbone, in moduli.csv) in
                          their first state (P / K_N = 1e-5) and at P / K_N = 1e-3;
  z* range (III A)        the backbone coordination's largest over its smallest over each cohesionless cycle;
  contacts gained (V A 2) type 2, over the plastic collapse: contacts per disk (z_contacts, distant attractions left
                          out) at P* = 13.34 over those at P* = 0.01, less 1, and the same of Phi;
  cohesionless gain (V A 2) z and Phi gained over the cohesionless loading (first to last state);
  distant pairs (V A 2)   cohesive (types 1 and 2): distant attractions n_distant in the first state, per 5600 disks;
                          over all interactions z N / 2, the largest over each sample's loading states and unloading ones;
  B / B^R (V B 3)         type 2 at P* = 0.1 and 13.34, B^R of Eq. 16;
  95 % of the energy (V B 5) the fraction of the contacts that carry 95 % of the elastic energy of a pressure step's
                          force increments: type 2 with RR at P* = 0.01 (the loose state of Fig. 24), type 2 at
                          P* = 13.34 (the densest), and every cohesionless state;
  forces (V C, V A 4)     with mu_R/a = 0.5 and 0: P(N) of the contacts just beyond N = F0/5 and -F0/10 at P* = 0.01,
                          P(N) from -F0 to -0.9 F0 at P* = 1; without RR, the largest N after the cycle;
  x22 (V C)               contacts joining two disks of two contacts each (contacts.x22): every state of the
                          mu_R/a = 0.005 type 2 samples' loading, and the largest and smallest over the mu_R/a = 0.5
                          samples' loading states with Phi from 0.4 to 0.5;
  loops (V C)             with mu_R/a = 0.5, at P = 0 and P* = 0.01: the contact graph's independent loops per disk,
                          its contacts on loops (contacts.bridges), and the share of the forces beyond F0/5 on them.

`paper` is report.paper; `tabs` elastic.tables and `df` the pooled summary rows, as the report has them.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy.sparse import coo_matrix  # noqa: E402
from scipy.sparse.csgraph import connected_components  # noqa: E402

import contacts  # noqa: E402
import coordination  # noqa: E402
import plotting  # noqa: E402
import report_elastic as elastic  # noqa: E402
import report_structure as structure  # noqa: E402
import samples  # noqa: E402
import state as state_file  # noqa: E402
from report_numerics import mean_pm  # noqa: E402
from samples import PAPER_N  # noqa: E402


def spread(values, digits: int = 3, fmt: str | None = None) -> str:
    """Mean +- spread (from min to max) of the per-sample values, with `digits` decimals (or the format spec fmt,
    such as ".1e"); "missing" without any."""
    v = np.asarray([x for x in values if np.isfinite(x)], dtype=float)
    f = fmt or f".{digits}f"
    if not len(v):
        return "missing"
    if len(v) == 1:
        return f"{v[0]:{f}} (one sample)"
    return f"{mean_pm(pd.Series(v), f, f)} (from {v.min():{f}} to {v.max():{f}})"


def main_rows(df: pd.DataFrame, n: int = PAPER_N) -> pd.DataFrame:
    """The summary rows of the main series at N = n."""
    return df[(df.n == n) & df.main_prep & df.mur_over_a.isin([0.0, 0.005])] if len(df) else df


def large_rr_rows(df: pd.DataFrame, n: int = PAPER_N) -> pd.DataFrame:
    """The summary rows of the type 2 samples with large RR (mu_R/a = 0.5) at N = n, main preparation."""
    return df[(df.n == n) & df.main_prep & (df.kind == "type2") & (df.mur_over_a == 0.5)] if len(df) else df


def per_sample(t: pd.DataFrame, column: str, pick) -> list[float]:
    """column at the row pick(rows of one sample) returns (None: the sample has no such state), one value per sample."""
    out = []
    for _, g in t.groupby("sample"):
        r = pick(g)
        if r is not None:
            out.append(float(r[column]))
    return out


def at_pressure(p: float, key: str = "p_star"):
    """A pick for per_sample: the sample's first loading row at pressure p (structure.stage_at; key p_star or p_over_kn)."""
    return lambda g: structure.stage_at(g, p, key=key)


def named(stage: str):
    """A pick for per_sample: the sample's row of that stage (prep-p0: its P = 0 state), None if it has none."""
    return lambda g: next((r for _, r in g.iterrows() if r.stage == stage), None)


def statement(text: str, section: str, paper: str, values: list[float], digits: int = 3, fmt: str | None = None) -> dict:
    """One row of the table: this work's per-sample values, as spread shows them."""
    return dict(statement=text, section=section, paper=paper, ours=spread(values, digits, fmt), samples=len(values))


def rattlers(mod: pd.DataFrame, paper) -> list[dict]:
    """x0 of the cohesionless samples at P / K_N = 1e-5 (with and without RR) and at 1e-3 (section III A)."""
    free = mod[mod.kind == "cohesionless"]
    first = at_pressure(1e-5, key="p_over_kn")
    return [statement("rattler fraction x0, cohesionless with RR, P / K_N = 1e-5", "III A", f"more than {paper('x0', 'cohesionless RR P/K_N=1e-5')[0]:g}",
                      per_sample(free[free.rr.astype(bool)], "x0", first)),
            statement("rattler fraction x0, cohesionless without RR, P / K_N = 1e-5", "III A", f"{paper('x0', 'cohesionless noRR P/K_N=1e-5')[0]:g}",
                      per_sample(free[~free.rr.astype(bool)], "x0", first)),
            statement("rattler fraction x0, cohesionless, P / K_N = 1e-3", "III A", f"{paper('x0', 'cohesionless P/K_N=1e-3')[0]:g}",
                      per_sample(free, "x0", at_pressure(1e-3, key="p_over_kn")))]


def backbone_range(mod: pd.DataFrame, paper) -> list[dict]:
    """How much the backbone coordination z* varies over each cohesionless sample's cycle, its largest over its
    smallest less 1, in % (section III A: about 10%)."""
    free = mod[mod.kind == "cohesionless"]
    spans = [100.0 * (g.z_star.max() / g.z_star.min() - 1.0) for _, g in free.groupby("sample")] if len(free) else []
    return [statement("z* over the cohesionless cycle, largest / smallest - 1 (%)", "III A",
                      f"about {paper('dz_star_cohesionless_percent', 'cycle')[0]:g}", spans, digits=1)]


def contacts_gained(main: pd.DataFrame, paper) -> list[dict]:
    """Contacts per disk at P* = 13.34 over those at 0.01, less 1, in %, per type 2 sample, and the same of Phi
    (section V A 2)."""
    rows = []
    for rr in (False, True):
        gains = []
        for _, g in main[(main.kind == "type2") & (main.rr == rr)].groupby("sample"):
            lo, hi = structure.stage_at(g, 0.01), structure.stage_at(g, 13.34)
            if lo is not None and hi is not None:
                gains.append((100.0 * (hi.z_contacts / lo.z_contacts - 1.0), 100.0 * (hi.phi / lo.phi - 1.0)))
        label = "with" if rr else "without"
        rows += [statement(f"contacts gained from P* = 0.01 to 13.34 (%), type 2 {label} RR", "V A 2",
                           f"{paper('dz_plastic_collapse_percent', 'RR' if rr else 'noRR')[0]:g}", [g[0] for g in gains], digits=1),
                 statement(f"Phi gained there (%), {label} RR", "V A 2", f"more than {paper('dphi_plastic_collapse_percent', 'type 2')[0]:g}",
                           [g[1] for g in gains], digits=1)]
    return rows


def cohesionless_gain(main: pd.DataFrame, paper) -> list[dict]:
    """z and Phi gained over each cohesionless sample's loading, from its first state to its last (section V A 2: z
    up by more than 10% for minute density increases, against the few % of the cohesive collapse)."""
    t = main[(main.kind == "cohesionless") & (main.branch == "load")]
    z = [100.0 * (g.z.iloc[-1] / g.z.iloc[0] - 1.0) for _, g in t.groupby("sample")]
    phi = [float(g.phi.iloc[-1] - g.phi.iloc[0]) for _, g in t.groupby("sample")]
    return [statement("z gained over the cohesionless loading, its first state to its last (%)", "V A 2",
                      f"more than {paper('dz_cohesionless_percent', 'loading')[0]:g}", z, digits=1),
            statement("Phi gained there", "V A 2", "minute", phi, digits=4)]


def distant_pairs(main: pd.DataFrame, paper) -> list[dict]:
    """Distant attractions in each cohesive sample's first state (per 5600 disks, the paper's N there), their largest
    share among the interactions over its loading states and, which the paper does not give, over its unloading ones
    (section V A 2)."""
    t = main[main.kind.isin(["type1", "type2"])]
    t = t.assign(share=t.n_distant / (t.z * t.n / 2.0))
    first = [float(g.n_distant.iloc[0] * 5600 / g.n.iloc[0]) for _, g in t[t.branch == "load"].groupby("sample")]
    largest = {b: list(t[t.branch == b].groupby("sample").share.max()) for b in ("load", "unload")}
    return [statement("distant attractions in the first state (P* = 0.01), per 5600 disks, types 1 and 2", "V A 2",
                      f"typically {paper('distant_pairs_first', 'per 5600 disks')[0]:g}", first, digits=1),
            statement("distant attractions / all interactions, the largest over the loading, types 1 and 2", "V A 2",
                      f"below {paper('distant_pairs_fraction', 'cohesive')[0]:g}", largest["load"], digits=4),
            statement("the same over the unloading", "V A 2", "-", largest["unload"], digits=4)]


def isolated(main: pd.DataFrame, paper) -> list[dict]:
    """The share of disks with no interaction at all in each cohesive sample's first state, type 1 and type 2 apart
    (section II C: none, "because of the initial aggregation process"); where there are some, what keeps them free:
    coordination.isolated's gaps (over D0, the range of the attraction) and diameters, the time their speeds need to
    close those gaps, and the pressure of the first loading state without any (nan: none in the files)."""
    rows = []
    for kind, label in (("type1", "type 1"), ("type2", "type 2")):
        shares, lone = [], []
        for _, g in main[(main.kind == kind) & (main.branch == "load")].groupby("sample"):
            g = g.sort_values("pressure")
            path = structure.state_path(g.iloc[0])
            if not path.is_file():
                continue
            first = state_file.load(path)
            free = coordination.isolated(first)
            shares.append(len(free["ids"]) / float(len(first.radius)))
            if len(free["ids"]):
                later = (r for _, r in g.iloc[1:].iterrows() if structure.state_path(r).is_file())  # read until one has none
                none_left = (r.p_star for r in later if not len(coordination.isolated(state_file.load(structure.state_path(r)))["ids"]))
                caught = next(none_left, np.nan)
                d0 = samples.law_of(g.iloc[0].folder)["d0_over_a"]
                lone.append(dict(gap=free["gap"].min() / d0, diameter=free["diameter"].max(),
                                 time=(free["gap"] / np.maximum(free["speed"], 1e-300)).min(), caught=caught))
        rows.append(statement(f"disks with no interaction, first state (P* = 0.01), {label}", "II C",
                              f"{paper('isolated_disks', 'cohesive')[0]:g} (none)", shares, digits=4))
        if lone:
            rows += [statement(f"those disks' gap to their nearest neighbour / D0, the smallest ({label})", "II C", "-",
                               [x["gap"] for x in lone], digits=1),
                     statement(f"their diameter / a, the largest ({label}; the disks' range: 0.5 to 1)", "II C", "-",
                               [x["diameter"] for x in lone], digits=2),
                     statement(f"the time their speed needs to close that gap (T0), the shortest ({label})", "II C", "-",
                               [x["time"] for x in lone], fmt=".1e"),
                     statement(f"P* of the first loading state without any ({label})", "II C", "-", [x["caught"] for x in lone], digits=3)]
    return rows


def reuss_ratio(mod: pd.DataFrame, paper) -> list[dict]:
    """B / B^R (Eq. 16) of the type 2 samples at P* = 0.1 and, as the paper has it slightly decrease on compression,
    at P* = 13.34 (section V B 3)."""
    t = mod[mod.kind == "type2"]
    t = t.assign(ratio=t.bulk / t.b_reuss)
    rows = []
    for rr in (False, True):
        h = t[t.rr.astype(bool) == rr]
        rows += [statement(f"B / B^R at P* = 0.1, type 2 {'with' if rr else 'without'} RR", "V B 3", f"about {paper('B/B^R', 'cohesive P*~0.1')[0]:g}",
                           per_sample(h, "ratio", at_pressure(0.1)), digits=2),
                 statement(f"the same at P* = 13.34, {'with' if rr else 'without'} RR", "V B 3", "slightly less",
                           per_sample(h, "ratio", at_pressure(13.34)), digits=2)]
    return rows


def energy_shares(mod: pd.DataFrame, paper) -> list[dict]:
    """The fraction of the contacts that hold 95 % of the energy of a pressure step's increments (section V B 5)."""
    t2, free = mod[mod.kind == "type2"], mod[mod.kind == "cohesionless"]
    lo, hi = paper("contacts_for_95pct_energy", "cohesionless min")[0], paper("contacts_for_95pct_energy", "cohesionless max")[0]
    return [statement("contacts holding 95 % of the energy, type 2 with RR, P* = 0.01 (Fig. 24's loose state)", "V B 5",
                      f"{paper('contacts_for_95pct_energy', 'loose RR (Fig. 24)')[0]:g}", per_sample(t2[t2.rr.astype(bool)], "carrying_95", at_pressure(0.01))),
            statement("the same, type 2 at P* = 13.34 (the densest states)", "V B 5", f"about {paper('contacts_for_95pct_energy', 'densest cohesive')[0]:g}",
                      per_sample(t2, "carrying_95", at_pressure(13.34))),
            statement("the same, cohesionless, the mean over each sample's states", "V B 5", f"{lo:g} to {hi:g}",
                      list(free.groupby("sample").carrying_95.mean()) if len(free) else [])]


def x22_of(g: pd.DataFrame, keep=lambda r: True) -> list[float]:
    """x22 of the states of one sample's rows g that keep(row) takes and that have their state file."""
    out = []
    for _, r in g.iterrows():
        if keep(r) and (path := structure.state_path(r)).is_file():
            out.append(contacts.x22(state_file.load(path)))
    return out


def chains(main: pd.DataFrame, df: pd.DataFrame, paper, n: int = PAPER_N) -> list[dict]:
    """x22 in the mu_R/a = 0.005 type 2 samples (each sample's mean over its loading) and in the large-RR ones (the
    largest and the smallest over each one's loading states with Phi from 0.4 to 0.5)."""
    small = main[(main.kind == "type2") & (main.mur_over_a == 0.005) & (main.branch == "load")]
    means = [float(np.mean(v)) for _, g in small.groupby("sample") if (v := x22_of(g))]
    large = large_rr_rows(df, n)
    large = large[large.branch == "load"] if len(large) else large
    loose = [v for _, g in large.groupby("sample") if (v := x22_of(g, lambda r: 0.4 <= r.phi <= 0.5))]
    lo, hi = paper("x22", "main series min")[0], paper("x22", "main series max")[0]
    return [statement("x22, type 2 with mu_R/a = 0.005, the mean over each sample's loading", "V C", f"{lo:g} to {hi:g}", means),
            statement("x22, type 2 with mu_R/a = 0.5, the largest over its loading states with Phi from 0.4 to 0.5", "V C",
                      f"{paper('x22', 'large RR low P')[0]:g} (reached)", [max(v) for v in loose]),
            statement("the same, the smallest", "V C", "-", [min(v) for v in loose])]


def contact_forces(g: pd.DataFrame, stage_of) -> np.ndarray | None:
    """The total normal forces N / F0 of the contacts of the state stage_of(g) picks (a summary row, None: none), or None
    without it or its file."""
    r = stage_of(g)
    if r is None or not (path := structure.state_path(r)).is_file():
        return None
    s = state_file.load(path)
    return s.fn[s.contact]


def last_unload(p_star: float):
    """A pick: the sample's last unloading row at p_star (the end of its cycle)."""
    return lambda g: structure.stage_at(g.iloc[::-1], p_star, branch="unload")


def tail_density(f: np.ndarray) -> float:
    """P(N) just beyond F0/5 and -F0/10 (section V C): the share of the normal forces f (N / F0) in 0.2 <= N/F0 < 0.3
    or -0.2 <= N/F0 < -0.1, per unit N / F0 (the two bins' width, 0.2)."""
    return float((((f >= 0.2) & (f < 0.3)) | ((f >= -0.2) & (f < -0.1))).mean() / 0.2)


def force_shapes(main: pd.DataFrame, df: pd.DataFrame, paper, n: int = PAPER_N) -> list[dict]:
    """Section V C's force distributions with large RR, each beside the main series' samples without RR (Fig. 18's),
    and section V A 4's largest force left after the cycle: P(N) just beyond F0/5 and -F0/10 (over 0.2 <= N/F0 < 0.3
    and -0.2 <= N/F0 < -0.1) at P* = 0.01; P(N) over -F0 <= N < -0.9 F0 (the contacts there over 0.1 F0) at P* = 1;
    the largest N / F0 at P* = 0.01 after the cycle."""
    large = large_rr_rows(df, n)
    free = main[(main.kind == "type2") & (main.mur_over_a == 0.0)]

    def values(t, pick, measure):
        return [measure(f) for _, g in t.groupby("sample") if (f := contact_forces(g, pick)) is not None and len(f)]
    edge = lambda f: float(((f >= -1.0) & (f < -0.9)).mean() / 0.1)  # noqa: E731
    low, one = at_pressure(0.01), at_pressure(1.0)
    lo, hi = paper("largest force after the cycle", "noRR min")[0], paper("largest force after the cycle", "noRR max")[0]
    return [statement("P(N) just beyond F0/5 and -F0/10 (N/F0 from 0.2 to 0.3 and -0.2 to -0.1), type 2 with mu_R/a = 0.5, P* = 0.01", "V C",
                      f"extremely scarce (P(N) about {paper('P(N) tails', 'large RR P*=0.01')[0]:g} there)", values(large, low, tail_density), digits=4),
            statement("the same, without RR", "V C", "wider", values(free, low, tail_density), digits=4),
            statement("P(N) from -F0 to -0.9 F0 (per F0), type 2 with mu_R/a = 0.5, P* = 1", "V C",
                      f"below {paper('P(N) near -F0', 'large RR P*=1')[0]:g}", values(large, one, edge), digits=4),
            statement("the same, without RR", "V C", "much larger (Fig. 18)", values(free, one, edge), digits=4),
            statement("the largest N / F0 after the cycle (P* = 0.01, unloading), type 2 without RR", "V A 4", f"{lo:g} or {hi:g}",
                      values(free, last_unload(0.01), lambda f: float(f.max())), digits=2)]


def loop_shares(g: pd.DataFrame, stage_of, tail: float = 0.2) -> tuple[float, float, float] | None:
    """In the state stage_of(g) picks, the independent loops of the contact graph per disk (contacts - disks +
    connected parts, over disks), the share of the contacts on loops (contacts.bridges: no bridge), and the share of
    those with |N| > tail F0 on loops (nan: no such force); None without the state."""
    r = stage_of(g)
    if r is None or not (path := structure.state_path(r)).is_file():
        return None
    return state_loops(state_file.load(path), tail)


def state_loops(s, tail: float = 0.2) -> tuple[float, float, float]:
    """loop_shares' three numbers of the state s (a state.State)."""
    ids, n = s.ids[s.contact], len(s.radius)
    parts = connected_components(coo_matrix((np.ones(len(ids)), (ids[:, 0], ids[:, 1])), shape=(n, n)), directed=False)[0]
    loop = ~contacts.bridges(ids, n)
    big = np.abs(s.fn[s.contact]) > tail
    return (len(ids) - n + parts) / n, float(loop.mean()), float(loop[big].mean()) if big.any() else np.nan


def loops(df: pd.DataFrame, n: int = PAPER_N) -> list[dict]:
    """Where the large-RR forces of section V C lie: on the loops of the contact graph, at P = 0 and at P* = 0.01
    (the paper: as z -> 2 "the force network has a vanishing number of loops")."""
    large = large_rr_rows(df, n)
    out = []
    for label, pick in (("P = 0", named("prep-p0")), ("P* = 0.01", at_pressure(0.01))):
        shares = [x for _, g in large.groupby("sample") if (x := loop_shares(g, pick)) is not None]
        out += [statement(f"independent loops of the contact graph per disk, type 2 with mu_R/a = 0.5, {label}", "V C",
                           "vanishing", [x[0] for x in shares], digits=4),
                 statement(f"its contacts on loops (not bridges), {label}", "V C", "-", [x[1] for x in shares]),
                 statement(f"of its contacts with abs(N) > F0/5, those on loops, {label}", "V C", "-", [x[2] for x in shares])]
    return out


def force_pdf(ax, f: np.ndarray, label: str) -> None:
    """P(N) of the normal forces f (N / F0) on ax, log scale, in bins of F0/20 from -F0 (empty bins left out)."""
    h, edges = np.histogram(f, bins=np.arange(-1.0, max(1.0, f.max()) + 0.05, 0.05), density=True)
    ax.semilogy(0.5 * (edges[1:] + edges[:-1]), np.where(h > 0, h, np.nan), "o-", ms=3, label=label)


def mark_tail_bounds(ax) -> None:
    """Section V C's bounds N = F0/5 and -F0/10, dotted."""
    for x in (0.2, -0.1):
        ax.axvline(x, color="0.6", lw=0.8, ls=":")


def figure_force_shapes(main: pd.DataFrame, df: pd.DataFrame, out, n: int = PAPER_N) -> str | None:
    """P(N) of the contacts with large RR (mu_R/a = 0.5) against the main series' (mu_R/a = 0 and 0.005, pooled over
    their samples) at P* = 0.01 and 1, the bounds of section V C's statements marked (N = F0/5, -F0/10; P(N) = 1e-3
    and 1e-2): force_shapes as a figure."""
    large = large_rr_rows(df, n)
    cases = [("mu_R/a = 0.5", large), *((f"mu_R/a = {m:g}", main[(main.kind == "type2") & (main.mur_over_a == m)]) for m in (0.0, 0.005))]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    drawn = False
    for ax, p_star, level in zip(axes, (0.01, 1.0), (1e-3, 1e-2)):
        for label, t in cases:
            forces_ = [f for _, g in t.groupby("sample") if (f := contact_forces(g, at_pressure(p_star))) is not None and len(f)]
            if not forces_:
                continue
            force_pdf(ax, np.concatenate(forces_), f"{label} ({len(forces_)} sample{'s' if len(forces_) > 1 else ''})")
            drawn = True
        mark_tail_bounds(ax)
        ax.axhline(level, color="0.6", lw=0.8, ls="--")
        ax.set_title(f"type 2, P* = {p_star:g} (dotted: N = F0/5, -F0/10; dashed: P(N) = {level:g})", fontsize=8)
        ax.set_xlabel("N / F0 (contacts)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("P(N)")
    if not drawn:
        plt.close(fig)
        return None
    return plotting.save(fig, out / "force_pdf_large_rr.png")


#: the moduli columns the statements read, for an empty moduli table
MODULI_COLUMNS = ["sample", "kind", "rr", "branch", "p_star", "p_over_kn", "x0", "z_star", "bulk", "b_reuss", "carrying_95", "mechanism"]


def rows(df: pd.DataFrame, tabs: dict, paper, n: int = PAPER_N) -> list[dict]:
    """Every statement: dict(statement, section, paper, ours (spread's text), samples); none without samples."""
    if df.empty:
        return []
    main = main_rows(df, n)
    mod = elastic.main_series(tabs, df, n) if tabs else pd.DataFrame()
    mod = mod[mod.mechanism.fillna("").astype(str) == ""] if len(mod) else pd.DataFrame(columns=MODULI_COLUMNS)
    return [*isolated(main, paper), *rattlers(mod, paper), *backbone_range(mod, paper), *contacts_gained(main, paper),
            *cohesionless_gain(main, paper), *distant_pairs(main, paper), *reuss_ratio(mod, paper), *energy_shares(mod, paper),
            *chains(main, df, paper, n), *force_shapes(main, df, paper, n), *loops(df, n)]


def table(statements: list[dict]) -> list[str]:
    lines = ["| statement | section | paper | this work (mean +- spread over the samples) | samples |", "|---|---|---|---|---|"]
    return lines + [f"| {s['statement']} | {s['section']} | {s['paper']} | {s['ours']} | {s['samples']} |" for s in statements]
