"""Wall time of real stages before and after the plugin's engines, side by side in one run (issue 6).  Run by yade:

    yade -n -j1 -x yade-scripts/stage_speed.py TABLE LINE --stages NAME,NAME,... [--out FOLDER]   (make bench-stages)

Each named stage of the study's row TABLE:LINE is rerun from its parent's checkpoint (which must be on this
machine: results/<table>/<row>/checkpoints/) exactly as the study runs it (its stage function, equilibrium
included), once with the scene's engines upgraded to the plugin's (scene.upgrade_engines: InteractionLoop2D,
DiagonalStressCb, NewtonIntegrator2D) and once with YADE's InteractionLoop and NewtonIntegrator
(scene.yade_engines; the cell controller is the plugin's in both, its stress then summed in a second pass),
alternated.  Both must give the same stage, bit for bit: the same steps and the same solid fraction (checked).
Recorded per run: steps, wall time and this process's CPU time (the CPU time is the steadier figure on a
machine shared with other runs).  Nothing of the study is written: the stages' history files, if any, go to a
scratch folder.  Writes FOLDER/stages.json and stages.md (default results/benchmark).

    yade -n -j1 -x yade-scripts/stage_speed.py TABLE LINE --stages ... --variant NAME=VALUE

compares a numerical setting instead (a parameter of params.Loading, e.g. quench_local_damping=0.7): each stage
is rerun from the same checkpoint on the plugin's engines with the row's value and with VALUE, alternated.  The
two are different trajectories: recorded are the steps and times of each, and how far apart their equilibrium
states are (solid fraction, coordination, largest residual over the row's tolerances).  Writes
FOLDER/stages-NAME-VALUE.json, which the report shows (section "The quench's damping ratio").
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

from yade import O  # noqa: E402

import compression  # noqa: E402
import measure  # noqa: E402
import pause  # noqa: E402
import scene  # noqa: E402
from params import Loading, ParameterError  # noqa: E402
from study import ROOT, Study, git_revision, plugin_build, sample_folder, stages, yade_version  # noqa: E402
from table import cell_value, row_or_exit  # noqa: E402

#: the two engine sets; a checkpoint of any revision first gets the plugin's (its cell controller among them)
ENGINES = {"plugin": scene.upgrade_engines, "yade": lambda: (scene.upgrade_engines(), scene.yade_engines())}


def rerun(checkpoint: Path, stage, engines: str, tol) -> dict:
    """Stage `stage` from `checkpoint` on the engine set `engines`; its largest residual over the tolerances `tol`."""
    O.load(str(checkpoint))
    ENGINES[engines]()
    compression.reset_stage_records()
    iter0, wall0, cpu0 = O.iter, time.perf_counter(), time.process_time()
    residuals = stage.action(pause.NONE)
    worst = max(residuals.ratios(tol).values()) if residuals is not None else float("nan")
    return dict(steps=O.iter - iter0, wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0, phi=measure.solid_fraction(),
                z=measure.coordination()["z"], worst_residual=worst, n=len(measure.disks()))


def variant(text: str, loading: Loading) -> Loading:
    """The row's Loading with one setting changed, from NAME=VALUE; SystemExit naming the problem."""
    name, sep, value = text.partition("=")
    fields = {f.name for f in dataclasses.fields(Loading)}
    if not sep or name not in fields:
        sys.exit(f"error: --variant {text!r}: expected NAME=VALUE with NAME a parameter of Loading ({', '.join(sorted(fields))})")
    try:
        return dataclasses.replace(loading, **{name: cell_value(value)})
    except (ParameterError, ValueError, SyntaxError, NameError) as e:
        sys.exit(f"error: --variant {text!r}: {e}")


def arguments(argv):
    p = argparse.ArgumentParser(prog="stage_speed.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("table")
    p.add_argument("line", type=int)
    p.add_argument("--stages", required=True, help="comma-separated stage names of the row")
    p.add_argument("--out", default=str(ROOT / "results" / "benchmark"))
    p.add_argument("--variant", help="NAME=VALUE: compare the row's Loading.NAME with VALUE instead of the two engine sets")
    return p.parse_args(argv)


def main(argv):
    a = arguments(argv)
    row = row_or_exit(a.table, a.line)
    sample = Study(row, sample_folder(a.table, row))  # where the sample's checkpoints are
    scratch = Path(tempfile.mkdtemp(prefix="stage-speed-"))
    (scratch / "states").mkdir()  # where a stage that records its contacts' history writes it
    # each run: its engine set and the stages of its row
    runs_of = ({"row": ("plugin", row), "variant": ("plugin", row._replace(loading=variant(a.variant, row.loading)))} if a.variant
               else {"plugin": ("plugin", row), "yade": ("yade", row)})
    by_name = {k: (engines, {s.name: s for s in stages(r, scratch)}) for k, (engines, r) in runs_of.items()}
    first = next(iter(by_name.values()))[1]
    wanted = a.stages.split(",")
    for name in wanted:  # everything checked before any simulation
        if name not in first:
            sys.exit(f"error: {row.description} has no stage {name} (its stages: {', '.join(first)})")
        parent = first[name].parent
        if parent is None or not sample.checkpoint(parent).is_file():
            sys.exit(f"error: stage {name} needs its parent's checkpoint {sample.checkpoint(parent or '(none)')} on this machine")
    res = dict(table=a.table, line=a.line, sample=row.description, git=git_revision(), plugin=plugin_build(), yade=yade_version(),
               threads=int(O.numThreads), date=time.strftime("%Y-%m-%d %H:%M"), load_average=os.getloadavg()[0], variant=a.variant,
               stages={})
    tol = compression.tolerances(row.loading)
    for name in wanted:
        checkpoint = sample.checkpoint(first[name].parent)
        runs = {}
        for k, (engines, of_row) in by_name.items():
            print(f"{name}: {k} ...", flush=True)
            runs[k] = rerun(checkpoint, of_row[name], engines, tol)
            print(f"  {runs[k]}", flush=True)
        if not a.variant:
            p, y = runs["plugin"], runs["yade"]
            runs["same_stage"] = p["steps"] == y["steps"] and p["phi"] == y["phi"]
            runs["wall_ratio"], runs["cpu_ratio"] = y["wall_s"] / p["wall_s"], y["cpu_s"] / p["cpu_s"]
        res["stages"][name] = runs
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.variant:  # the report's section "The quench's damping ratio" shows it (analysis/report_numerics.stage_variants)
        path = out / ("stages-" + re.sub(r"[^A-Za-z0-9_.+-]", "", a.variant.replace("=", "-")) + ".json")
        path.write_text(json.dumps(res, indent=1) + "\n")
        print(f"written {path}")
        return
    (out / "stages.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "stages.md").write_text(markdown(res))
    print(markdown(res))
    if not all(r["same_stage"] for r in res["stages"].values()):
        sys.exit("error: the two engine sets gave different stages (see stages.md)")


def markdown(r: dict) -> str:
    lines = [f"# Stages rerun on the plugin's engines and on YADE's ({r['date']}, git {r['git']}, plugin built from {r['plugin']}, "
             f"YADE {r['yade']}, {r['threads']} thread, load average {r['load_average']:.2f} at the start: other runs share the cores)", "",
             f"Sample {r['sample']} ({r['table']}:{r['line']}). Each stage rerun from its parent's checkpoint with the plugin's engines "
             "(InteractionLoop2D, DiagonalStressCb, NewtonIntegrator2D) and with YADE's InteractionLoop and NewtonIntegrator "
             "(the cell's stress in a second pass; the controller is the plugin's in both), one after the other.", "",
             "| stage | N | steps | same stage, bit for bit | wall time, plugin / YADE's [s] | CPU time, plugin / YADE's [s] | "
             "speed-up (wall) | speed-up (CPU) |", "|---|---|---|---|---|---|---|---|"]
    for name, v in r["stages"].items():
        p, y = v["plugin"], v["yade"]
        lines.append(f"| {name} | {p['n']} | {p['steps']} | {'yes' if v['same_stage'] else 'NO'} | {p['wall_s']:.0f} / {y['wall_s']:.0f} | "
                     f"{p['cpu_s']:.0f} / {y['cpu_s']:.0f} | {v['wall_ratio']:.2f} | {v['cpu_ratio']:.2f} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # yade -x runs a script as __main__; an import only defines
    main(sys.argv[1:])
