"""The first compression's rate with large RR (issue 6; README, "Disagreements"): does a slower compression of the
large-RR gel (mu_R/a = 0.5, K_R = K_N a^2) from P = 0 to P* = 0.01 leave fewer forces beyond F0/5, which section V C
finds "extremely scarce" there?

yade-scripts/tables/first-compression.table reruns that compression from special-n1400's gel (t2RR-large-ld's P = 0
state) at a binding I_a and at the default one.  This section puts its rows beside the special-n1400 samples that ran
it first (REFERENCES), one row each: its I_a (Eqs. 4-5), the cell's largest strain rate in the stage
(max_rate_over_limit x I_a, in 1 / T0), the stage's simulated time and steps, Phi and z at P* = 0.01, its contacts
with |N| > F0/5 (count and share), P(N) just beyond F0/5 and -F0/10 (report_statements.tail_density) and the contact
graph's loops (report_statements.state_loops), and a figure of their P(N) at P = 0 and P* = 0.01 (figure).  Forces
N in units of F0, compression positive.
"""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import plotting  # noqa: E402
import report_structure as structure  # noqa: E402
import state as state_file  # noqa: E402
from report_statements import at_pressure, contact_forces, force_pdf, mark_tail_bounds, named, state_loops, tail_density  # noqa: E402
from samples import TABLES, parameters  # noqa: E402
from table import check_table  # noqa: E402  (plain Python: the rows of a table; samples puts yade-scripts/ on the path)

#: the samples whose first compression the table's rows repeat: (study, sample folder)
REFERENCES = (("special-n1400", "t2RR-large"), ("special-n1400", "t2RR-large-ld"))

#: the sample whose P = 0 state (prep-p0) the table's rows start from (t2RR-large's gel, equilibrated at P = 0 again
#: with its own numerics)
GEL = ("special-n1400", "t2RR-large-ld")

#: the force beyond which a contact counts in the tail, in F0 (section V C's F0/5)
TAIL = 0.2


def sample_rows(every: pd.DataFrame, table: Path = TABLES / "first-compression.table") -> list[tuple[str, str, pd.DataFrame | None]]:
    """(study, sample, its summary rows or None if it has none yet) of REFERENCES and of the table's rows, in order."""
    wanted = [*REFERENCES, *((table.stem, r.description) for r in check_table(table))]
    names = every.folder.map(lambda f: Path(f).name) if len(every) else pd.Series(dtype=str)
    out = []
    for study, sample in wanted:
        g = every[(every.study == study) & (names == sample)] if len(every) else every
        out.append((study, sample, g if len(g) else None))
    return out


def cells(g: pd.DataFrame) -> list[str] | None:
    """The table's cells after the sample's name for its first compression (the row at P* = 0.01), None without it."""
    r = structure.stage_at(g, 0.01)
    if r is None:
        return None
    i_a = parameters(r.folder)["loading"]["i_a"]
    if not (path := structure.state_path(r)).is_file():
        forces = ["state file missing"] + [""] * 4
    else:
        s = state_file.load(path)
        f, loops = s.fn[s.contact], state_loops(s, tail=TAIL)
        beyond = int((np.abs(f) > TAIL).sum())
        forces = [f"{beyond} of {len(f)}", f"{tail_density(f):.4f}", f"{loops[0]:.4f}", f"{loops[1]:.3f}", f"{loops[2]:.3f}"]
    return [f"{i_a:g}", f"{r.max_rate_over_limit * i_a:.2e}", f"{r.sim_time:.0f}", f"{r.steps / 1e6:.2f}", f"{r.phi:.4f}", f"{r.z:.3f}", *forces]


def table(every: pd.DataFrame, table_file: Path = TABLES / "first-compression.table") -> list[str]:
    """The section's lines: one row per sample (sample_rows; "missing" where its first compression is not done)."""
    lines = [f"| study | sample | I_a | largest strain rate [1/T0] | time [T0] | steps [M] | Phi | z | contacts with abs(N) > F0/5 | "
             "P(N) just beyond F0/5 and -F0/10 | loops per disk | contacts on loops | of those beyond F0/5, on loops |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for study, sample, g in sample_rows(every, table_file):
        got = cells(g) if g is not None else None
        lines.append(f"| {study} | {sample} | " + (" | ".join(got) if got else f"missing ({under_way(g)})" + " |" * 10) + " |")
    return lines


def under_way(g: pd.DataFrame | None) -> str:
    """Where a sample without its first compression stands: not started (no summary rows: a copied folder has no
    parameters.json before its run, samples.load_samples), started with no pause saved yet, or its last pause's time
    and Phi (progress.json)."""
    if g is None:
        return "first compression not started"
    progress = Path(g.folder.iloc[0]) / "progress.json"
    if not progress.is_file():
        return "first compression started, no pause saved yet"
    p = json.loads(progress.read_text())
    return f"{p['stage']} under way: {p['sim_time']:.0f} T0 in, Phi = {p['phi']:.4f}, as of its last pause"


def figure(every: pd.DataFrame, out: Path, table_file: Path = TABLES / "first-compression.table") -> str | None:
    """P(N) at P = 0 (GEL's prep-p0 state, which the table's rows start from) and at P* = 0.01, one line per sample of
    sample_rows with that state, with I_a in its label; None (no figure) without any state at P* = 0.01."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True, sharey=True)
    drawn = False
    for study, sample, g in sample_rows(every, table_file):
        if g is None or (f := contact_forces(g, at_pressure(0.01))) is None or not len(f):
            continue
        if (study, sample) == GEL and (f0 := contact_forces(g, named("prep-p0"))) is not None and len(f0):
            force_pdf(axes[0], f0, f"{sample}'s prep-p0")
        i_a = parameters(g.folder.iloc[0])["loading"]["i_a"]
        force_pdf(axes[1], f, f"{study}/{sample}, I_a = {i_a:g}")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    for ax, title in zip(axes, ("P = 0: the gel the table's rows start from", "P* = 0.01, after the first compression")):
        mark_tail_bounds(ax)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("N / F0 (contacts, compression positive)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("P(N)")
    fig.suptitle("type 2, mu_R/a = 0.5, N = 1400 (dotted: N = F0/5 and -F0/10)", fontsize=9)
    return plotting.save(fig, out / "force_pdf_first_compression.png")
