"""The report's section on the engines (docs/engines.md): the type 2 cycles with RR at N = 1400 run on
CohPowderEngine2D beside those of the main series run on YADE's containers: their solid fractions and
coordinations at the cycle's landmarks (Table II's P* = 0.01, Phi_max at P* = 13.34, the unloaded state; z of
Eq. 8's states) within the samples' spread, and the time they took."""
from __future__ import annotations

import numpy as np
import pandas as pd

from samples import PAPER_N, main_series_samples

#: the cycle's landmarks: (stage, what it is)
LANDMARKS = (("00-load-p0.01", "P* = 0.01, first loading"), ("25-load-p13.34", "P* = 13.34 (Phi_max)"),
             ("50-unload-p0.01", "P* = 0.01 after unloading"))

#: the engine of a summary row without one: the rows written before CohPowderEngine2D existed ran on YADE's containers
BEFORE = "yade"


def engine_of(g: pd.DataFrame) -> str:
    """The engine every stage of a sample ran on ("flat", "yade"), or "mixed"."""
    engines = set(g.engine.fillna(BEFORE).astype(str)) if "engine" in g else {BEFORE}
    return engines.pop() if len(engines) == 1 else "mixed"


def cycle_figures(g: pd.DataFrame) -> dict | None:
    """Phi and z at the landmarks, the largest Phi of the cycle, and its cost; None if a landmark is missing."""
    by = g.set_index("stage")
    if not all(s in by.index for s, _ in LANDMARKS):
        return None
    out = {f"phi {s}": float(by.phi[s]) for s, _ in LANDMARKS} | {f"z {s}": float(by.z[s]) for s, _ in LANDMARKS}
    cpu = g.cpu_s.sum() if "cpu_s" in g and g.cpu_s.notna().all() else np.nan
    return out | dict(phi_max=float(g.phi.max()), steps=float(g.steps.sum()), wall_h=float(g.wall_time_s.sum() / 3600),
                      cpu_h=float(cpu / 3600), rate=float(g.steps.sum() / g.wall_time_s.sum()))


def section(df: pd.DataFrame) -> list[str]:
    samples = [(s, g, engine_of(g)) for s, g in main_series_samples(df) if int(g.n.iloc[0]) == PAPER_N]
    figures = {s: (e, f) for s, g, e in samples if (f := cycle_figures(g)) is not None}
    flat = [s for s, (e, _) in figures.items() if e == "flat"]
    yade = [s for s, (e, _) in figures.items() if e == BEFORE]
    if not flat or len(yade) < 2:
        return ["missing (no complete type 2 cycle with RR at N = 1400 on CohPowderEngine2D, or fewer than two on YADE's containers)"]
    rows = [(f"Phi, {what}", f"phi {s}", 4) for s, what in LANDMARKS] + [(f"z, {what}", f"z {s}", 3) for s, what in LANDMARKS]
    rows += [("largest Phi of the cycle", "phi_max", 4), ("steps of the cycle [10^6]", "steps", 1), ("wall time [h]", "wall_h", 2),
             ("CPU time [h]", "cpu_h", 2), ("steps per second of wall time", "rate", 0)]
    lines = [f"The type 2 cycle with RR at N = {PAPER_N} on CohPowderEngine2D ({', '.join(flat)}) beside the main series' samples "
             f"on YADE's containers ({', '.join(yade)}; mean, standard deviation and range). \"dev.\": the difference from their mean "
             "in their standard deviations, for the physical numbers. Times as each sample ran, on this machine's two cores, "
             "with other runs beside it most of the time (the samples' provenance says which build and threads).", "",
             "| quantity | YADE's containers: mean +- std (range) | " + " | ".join(flat) + " | dev. |",
             "|---|---|" + "---|" * len(flat) + "---|"]
    for label, key, digits in rows:
        ref = np.array([figures[s][1][key] for s in yade])
        scale = 1e-6 if key == "steps" else 1
        mine = [figures[s][1][key] for s in flat]
        physical = key.startswith(("phi", "z"))
        dev = ", ".join(f"{(m - ref.mean()) / ref.std(ddof=1):+.1f}" for m in mine) if physical and ref.std(ddof=1) > 0 else ""
        theirs = (f"{ref.mean() * scale:.{digits}f} +- {ref.std(ddof=1) * scale:.{digits}f} ({ref.min() * scale:.{digits}f}-"
                  f"{ref.max() * scale:.{digits}f})") if np.isfinite(ref).all() else "not recorded"
        lines.append(f"| {label} | {theirs} | " + " | ".join(f"{m * scale:.{digits}f}" for m in mine) + f" | {dev} |")
    return lines
