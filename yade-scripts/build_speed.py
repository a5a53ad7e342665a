"""Two builds of YADE with the plugin, side by side on a run's own checkpoints (issue 6).  Run by yade:

    yade -n -j1 -x yade-scripts/build_speed.py --against PREFIX CHECKPOINT... [--steps N] [--rounds R] [--out FOLDER]
                                                                                    (make bench-builds OTHER=PREFIX)

Each checkpoint is loaded (its engines upgraded, scene.upgrade_engines) and stepped N times, in a new process of
this build and of the build installed under PREFIX (a clone's .yade/install, e.g. one built from the revision
before a change to the plugin), alternately, R rounds.  A checkpoint of a real run, not a scene built afresh,
because its memory is laid out as a run's: interactions made and broken over millions of steps, each in its
own allocations, scattered, which is what prefetching (InteractionLoop2D, NewtonIntegrator2D) is about; a
freshly built scene is laid out in the order it is visited and hides it.  Recorded per process: CPU time
(steadier than wall time on a machine shared with other runs), steps/s, and a hash of every disk's position,
velocity and spin after the steps: equal hashes, the same bits.  Writes FOLDER/builds.json and builds.md
(default results/benchmark).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

from yade import O, config  # noqa: E402

import scene  # noqa: E402
from study import ROOT, git_revision, plugin_build, plugin_build_of, yade_version  # noqa: E402

#: steps run before timing (the collider's first sort after loading, caches)
WARM_STEPS = 200


def one(checkpoint: Path, steps: int) -> dict:
    """This process's rate on checkpoint, and the hash of the state it reaches."""
    O.load(str(checkpoint))
    scene.upgrade_engines()
    for _ in range(WARM_STEPS):
        O.step()
    cpu0 = time.process_time()
    for _ in range(steps):
        O.step()
    cpu = time.process_time() - cpu0
    digest = hashlib.sha1()
    for b in O.bodies:
        digest.update(repr((tuple(b.state.pos), tuple(b.state.vel), tuple(b.state.angVel))).encode())
    return dict(cpu_s=cpu, steps_s=steps / cpu, hash=digest.hexdigest()[:16], n=len(O.bodies), interactions=len(O.interactions))


def in_process(prefix: Path, checkpoint: Path, steps: int) -> dict:
    cmd = [str(prefix / "bin" / "yade"), "-n", "-j1", "-x", os.path.abspath(sys.argv[0]), "--one", str(checkpoint), "--steps", str(steps)]
    out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"), check=True).stdout
    return json.loads(next(line for line in out.splitlines() if line.startswith("{")))


def markdown(r: dict) -> str:
    lines = [f"# Two builds on a run's checkpoints ({r['date']})", "",
             f"This build: plugin {r['this']['plugin']}; the other: plugin {r['other']['plugin']} ({r['other']['prefix']}). "
             f"YADE {r['yade']}, one thread each, {r['steps']} steps per process after {WARM_STEPS}, {r['rounds']} rounds alternated, "
             f"load average {r['load_average']:.1f} on {r['machine_cores']} cores at the start. CPU time per process.", "",
             "| checkpoint | N | interactions | this build [steps/s] | other build [steps/s] | this / other (median of rounds) | same bits |",
             "|---|---|---|---|---|---|---|"]
    for c in r["checkpoints"]:
        mine, theirs = [x["steps_s"] for x in c["this"]], [x["steps_s"] for x in c["other"]]
        ratios = [a / b for a, b in zip(mine, theirs)]
        same = len({x["hash"] for x in c["this"] + c["other"]}) == 1
        lines.append(f"| {c['checkpoint']} | {c['this'][0]['n']} | {c['this'][0]['interactions']} | "
                     f"{', '.join(f'{v:.0f}' for v in mine)} | {', '.join(f'{v:.0f}' for v in theirs)} | "
                     f"{statistics.median(ratios):.2f} ({min(ratios):.2f}-{max(ratios):.2f}) | {'yes' if same else 'NO'} |")
    return "\n".join(lines) + "\n"


def main(argv):
    p = argparse.ArgumentParser(prog="build_speed.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("checkpoints", nargs="+", type=Path)
    p.add_argument("--against", type=Path, help="the other build's install prefix")
    p.add_argument("--steps", type=int, default=15000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--out", type=Path, default=ROOT / "results" / "benchmark")
    p.add_argument("--one", action="store_true", help=argparse.SUPPRESS)  # internal: one rate, printed as JSON
    a = p.parse_args(argv)
    missing = [str(c) for c in a.checkpoints if not c.is_file()]
    if missing:
        raise SystemExit(f"error: no checkpoint {', '.join(missing)} (checkpoints stay on the machine that wrote them)")
    if a.one:
        print(json.dumps(one(a.checkpoints[0], a.steps)), flush=True)
        return
    if a.against is None or not (a.against / "bin" / "yade").is_file():
        raise SystemExit(f"error: --against must be an install prefix with bin/yade, got {a.against}")
    this = Path(config.prefix)
    r = dict(date=time.strftime("%Y-%m-%d %H:%M"), git=git_revision(), yade=yade_version(), steps=a.steps, rounds=a.rounds,
             machine_cores=os.cpu_count(), load_average=os.getloadavg()[0],
             this=dict(prefix=str(this), plugin=plugin_build()), other=dict(prefix=str(a.against), plugin=plugin_build_of(a.against)),
             checkpoints=[])
    for c in a.checkpoints:
        runs = dict(checkpoint=str(c.resolve().relative_to(ROOT) if c.resolve().is_relative_to(ROOT) else c), this=[], other=[])
        for k in range(a.rounds):
            for side, prefix in (("this", this), ("other", a.against)):
                runs[side].append(in_process(prefix, c.resolve(), a.steps))
                print(f"  {c.name} round {k + 1} {side}: {runs[side][-1]['steps_s']:.0f} steps/s", flush=True)
        r["checkpoints"].append(runs)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "builds.json").write_text(json.dumps(r, indent=1) + "\n")
    (a.out / "builds.md").write_text(markdown(r))
    print(markdown(r))


if __name__ == "__main__":  # yade -x runs a script as __main__; an import only defines
    main(sys.argv[1:])
