"""The report's "Work left": what the unfinished samples' stages and the table rows not started yet should cost, in
steps and one-core hours, estimated from the finished samples' like stages (work_left)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from samples import SUPERSEDED, TABLES, case_of, default_numerics, parameters, planned_stages, superseded, twin
from table import Row, check_table  # (plain Python: the rows of a table; samples puts yade-scripts/ on the path)
from table import parameters as row_parameters


#: how a stage's steps to equilibrium grow with N ("Steps to equilibrium against N": N^0.55 +- 0.06 over N = 200-1400);
#: a step's cost grows as N
STEPS_EXPONENT = 0.55


def stage_key(name: str) -> tuple:
    """What makes two samples' stages alike: (branch, log10 of the pressure) of a ladder stage NN-<branch>-p<pressure>,
    the name itself for the others (prep-aggregated, prep-p0, a tamping's F0 steps)."""
    parts = name.split("-", 2)
    if len(parts) == 3 and parts[0].isdigit() and parts[2].startswith("p"):
        try:
            return parts[1], math.log10(float(parts[2][1:]))
        except ValueError:
            pass
    return name, None


def reference_samples(case: dict, finished: list[pd.DataFrame]) -> list[list[pd.DataFrame]]:
    """Of the finished samples with default numerics (default_numerics), those most like a sample of `case`
    (samples.case_of), as pools from the most alike on: those of the same kind and V0/V* and the same mu_R/a, then
    those of any mu_R/a (each pool its samples of the N closest to the case's); a stage is estimated from the first
    pool that has it (a short numerics study of the same mu_R/a has only its first stages)."""
    def nearest(pool):
        distance = {id(f): abs(math.log(f.n.iloc[0] / case["n"])) for f in pool}
        return [f for f in pool if distance[id(f)] == min(distance.values())]

    like = [f for f in finished if (f.kind.iloc[0], f.v0_over_vstar.iloc[0]) == (case["kind"], case["v0_over_vstar"])]
    return [nearest(pool) for pool in ([f for f in like if f.mur_over_a.iloc[0] == case["mur_over_a"]], like) if pool]


def step_speed(done) -> tuple[float, int]:
    """(how much faster than its references a sample computes a step of one disk, how many stages that is measured on):
    done holds, for each stage the sample has done, (steps, wall time, N) and the references' like stages as a list of
    (steps, wall time, N); the ratio of the references' wall time per disk-step, sum(wall) / sum(steps N), to the
    sample's.  (1, 0) without stages."""
    if not done:
        return 1.0, 0
    own = sum(w for _, w, _, _ in done) / sum(s * n for s, _, n, _ in done)
    theirs = [r for *_, like in done for r in like]
    return sum(w for _, w, _ in theirs) / sum(s * n for s, _, n in theirs) / own, len(done)


def unstarted_rows(results: Path, tables: Path = TABLES) -> dict[str, tuple[int, list[Row]]]:
    """For each table under `tables` (by its name, that of its study's folder under `results`): its number of rows and
    those with no finished stage, none under way, none failed yet and no other sample replacing them (samples.superseded)."""
    out = {}
    for table in sorted(Path(tables).glob("*.table")):
        rows = check_table(table)
        out[table.stem] = (len(rows), [r for r in rows if not any((Path(results) / table.stem / r.description / f).is_file()
                                                                  for f in ("summary.csv", "progress.json", "failure.json", SUPERSEDED))])
    return out


def work_left(df: pd.DataFrame, results: Path, tables: Path = TABLES) -> list[str]:
    """The unfinished samples under `results` (fewer stages done than planned, samples.planned_stages; also those
    with none done yet), then the rows of `tables` not started (unstarted_rows) whose program a sample already has
    (samples.twin: the same parameters but for the seed), each with an estimate of its steps and one-core wall time
    left.  Each stage left is the mean of the same stage (stage_key; a pressure within a sixteenth of a decade) in
    the first of its reference_samples' pools that has it (the samples used are listed): their simulated time scaled
    from their N to its by N^STEPS_EXPONENT and counted in steps of the sample's own time step (that of its stages
    done, the references' if none: a large K_R takes a shorter one), each step at the cost of a reference's step of
    one disk times N, over the sample's own speed against the references' (step_speed, on the stages both have
    done, the steps of its stage under way included: a reference run on an older build or a busier machine counts at
    the sample's pace; 1 if none).  With the
    references' time step this is their stage's steps times (N / N_ref)^STEPS_EXPONENT and wall time times
    (N / N_ref)^(1 + STEPS_EXPONENT).  A stage under way counts each reference's estimate less the steps it has
    made (none left when it has made more: such a stage has outrun its references).  A sample another replaces
    (samples.superseded) is listed apart, with no work left counted; so are the rows not started with no twin."""
    groups = dict(tuple(df.groupby("folder"))) if len(df) else {}
    planned = {str(p.parent): planned_stages(p.parent) for p in sorted(Path(results).glob("*/*/stages.json"))}  # each read once
    finished = [g for folder, g in groups.items() if folder in planned and len(g) >= len(planned[folder])
                and default_numerics(parameters(folder))]
    keys = {id(f): [stage_key(st) for st in f.stage] for f in finished}  # each reference stage's key, once

    def estimate(case: dict, left: list[str], g: pd.DataFrame | None, under_way: dict | None = None) -> tuple[float, float, int, set, float, int]:
        """(steps, wall time [s], stages with no reference, references used, speed, stages the speed is measured on)
        of the stages `left` of a sample of `case` whose stages done are g (None: none) and whose stage under way has
        made the steps of under_way (its last pause's progress.json: stage, steps, wall_time_s, sim_time; None: none)."""
        n, pools = case["n"], reference_samples(case, finished)

        def refs(name):  # (sample, steps, wall time, N, simulated time) of the first pool's stages like `name`
            branch, logp = stage_key(name)
            for pool in pools:
                found = [(f["sample"].iloc[0], *r) for f in pool for (b, lp), *r in zip(keys[id(f)], f.steps, f.wall_time_s, f.n, f.sim_time)
                         if b == branch and (logp is None or abs(lp - logp) < 1 / 16)]
                if found:
                    return found
            return []

        own = [] if g is None else [(row.steps, row.wall_time_s, n, [r[1:4] for r in refs(row.stage)]) for row in g.itertuples()]
        if under_way and under_way["steps"] > 0:  # the steps of a stage under way cost what they cost
            own.append((under_way["steps"], under_way["wall_time_s"], n, [r[1:4] for r in refs(under_way["stage"])]))
        speed, shared = step_speed([o for o in own if o[3]])
        steps_done = (0 if g is None else g.steps.sum()) + (under_way["steps"] if under_way else 0)
        time_done = (0 if g is None else g.sim_time.sum()) + (under_way["sim_time"] if under_way else 0)
        dt = time_done / steps_done if steps_done else None  # its time step (K_R may make it another)
        steps = wall = 0.0
        unknown, used = 0, set()
        for name in left:
            like = refs(name)
            if not like:
                unknown += 1
                continue
            used.update(r[0] for r in like)
            # each reference stage's simulated time scaled to N, in the sample's steps, at the reference's cost of a
            # disk-step over the sample's speed
            est = [((r_t / dt) if dt else r_steps) * (n / r_n) ** STEPS_EXPONENT for _, r_steps, _, r_n, r_t in like]
            if under_way and name == under_way["stage"]:  # what it has made is not left (nothing, if it made more)
                est = [max(k - under_way["steps"], 0.0) for k in est]
            steps += np.mean(est)
            wall += np.mean([k * n * r_wall / (r_steps * r_n) for k, (_, r_steps, r_wall, r_n, _) in zip(est, like)]) / speed
        return steps, wall, unknown, used, speed, shared

    lines = ["| study | sample | N | stages left | estimated from | its speed / the references' (stages) | steps left [M] | "
             "wall time left, one core [h] | stages with no reference |", "|---|---|---|---|---|---|---|---|---|"]
    total, total_unstarted, replaced, no_plan = 0.0, 0.0, [], []

    def add(study: str, sample: str, case: dict, left: list[str], n_planned: int, g: pd.DataFrame | None, under_way: dict | None = None) -> float:
        """A row of the table for the stages `left` (of n_planned) of a sample: its wall time left [s]."""
        steps, wall, unknown, used, speed, shared = estimate(case, left, g, under_way)
        pace = f"{speed:.2f} ({shared})" if shared else "none done: 1"
        lines.append(f"| {study} | {sample} | {case['n']} | {len(left)} of {n_planned} | {', '.join(sorted(used)) or 'none'} | {pace} | "
                     f"{steps / 1e6:.1f} | {wall / 3600:.1f} | {unknown} |")
        return wall

    for folder, names in planned.items():
        folder, g = Path(folder), groups.get(folder)
        done = set() if g is None else set(g.stage)
        left = [name for name in names if name not in done]
        if not left:
            continue
        if (why := superseded(folder)) is not None:
            replaced.append(f"- {folder.parent.name} / {folder.name} ({len(left)} of {len(names)} stages left): superseded, {why}")
            continue
        progress = folder / "progress.json"
        under_way = json.loads(progress.read_text()) if progress.is_file() else None
        if under_way is not None and under_way["stage"] in done:  # a stage finished since: its row counts it
            under_way = None
        total += add(folder.parent.name, folder.name, case_of(parameters(folder)), left, len(names), g, under_way)
    current = [f for f in planned if superseded(f) is None]  # the programs a row not started would run
    for study, (_, rows) in unstarted_rows(results, tables).items():
        for row in rows:
            if (like := twin(row, current)) is None:
                no_plan.append(f"{study} / {row.description}")
                continue
            names = planned_stages(like)
            total_unstarted += add(study, f"{row.description} (not started; the program of {like.name})",
                                   case_of(row_parameters(row)), names, len(names), None)
    apart = ["", "Not counted (another sample replaces them; their folders' superseded.txt):", "", *replaced] if replaced else []
    if no_plan:
        apart += ["", f"Not counted (not started, and no sample has their parameters but for the seed): {', '.join(no_plan)}."]
    if len(lines) == 2:
        return ["- none: every sample started has finished its program", *apart]
    unstarted = f", {total_unstarted / 3600:.0f} of them for the rows not started" if total_unstarted else ""
    return lines + ["", f"In all about {(total + total_unstarted) / 3600:.0f} hours of one core{unstarted} (stages with no "
                        "reference not counted); the study runs two samples at a time, one per core.", *apart]
