"""Speed of CohPowderEngine2D against the plugin's engines on YADE's containers and against LAMMPS, as ratios measured
side by side in one run.  Run by yade:

    yade -n -j1 -x yade-scripts/engine_speed.py [STATE.npz] [--steps S] [--rounds R] [--out FOLDER]     (make bench)

From an equilibrated state file (default: the cohesionless free-s1 at P / K_N = 1e-5, as benchmark.py) tiled 1 x 1,
2 x 2 and 4 x 2 times (N = 1400, 5600, 11200), the scene is rebuilt with its contact memory (restore.py: the
tangential forces keep the packing jammed; without them it unjams and loses most of its contacts) and stepped under
the cell controller at the state's pressure, as in the study.  Measured:
  - steps per second of both engines, alternated R rounds (medians), one thread, in this process;
  - CohPowderEngine2D on 1 and 2 OpenMP threads (subprocesses, alternated R rounds);
  - LAMMPS (Debian's lammps: gran/hooke/history, fix enforce2d) on the same packing, time step and stiffness, in a
    fixed box, if `lmp` is installed, over LAMMPS_STEPS steps (its shear history starts at zero and the packing
    unjams after a few thousand: the contacts it keeps are counted), alternated with the engines;
  - where a step of CohPowderEngine2D spends its time (CohPowderEngine2D.timing) and its memory
    (CohPowderEngine2D.memory), at each N.
Writes FOLDER/engine.json and engine.md (default results/benchmark).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import numpy as np  # noqa: E402
from yade import O  # noqa: E402

import benchmark  # noqa: E402
import compression  # noqa: E402
import restore  # noqa: E402
import scene  # noqa: E402
from study import ROOT, git_revision, plugin_build, yade_version  # noqa: E402
from table import law_and_loading  # noqa: E402

TILES = ((1, 1), (2, 2), (4, 2))

#: steps of a LAMMPS measurement: its shear history starts at zero, and the packing, jammed by its tangential forces,
#: unjams: at N = 1400 it keeps some 1700 of its 1795 contacts for 3000 steps, then loses nearly all by 6000, after
#: which a step costs LAMMPS a third of what it cost (2026-12-25)
LAMMPS_STEPS = 2000


def tiled_state(path: Path, nx: int, ny: int, out: Path) -> Path:
    """The state file `path` repeated nx x ny times into `out`: disks, and each interaction with its memory, joined to
    the copy of its second disk that its branch reaches (an equilibrium stays one)."""
    with np.load(path) as z:
        s = {k: z[k] for k in z.files}
    n, cell = len(s["radius"]), s["cell"]
    tiles = [(i, j) for i in range(nx) for j in range(ny)]
    t = {k: np.concatenate([s[k]] * len(tiles)) for k in ("vel", "vel_fluctuation", "radius", "spin", "force", "moment") if k in s}
    t["pos"] = np.concatenate([s["pos"] + np.array(d) * cell for d in tiles])
    a, b = s["ids"][:, 0], s["ids"][:, 1]
    hop = np.round((s["pos"][a] + s["branch"] - s["pos"][b]) / cell).astype(int)  # small cells from b's copy to a's partner
    ids = []
    for k, (i, j) in enumerate(tiles):
        other = ((i + hop[:, 0]) % nx) * ny + (j + hop[:, 1]) % ny
        ids.append(np.stack([a + k * n, b + other * n], axis=1))
    t["ids"] = np.concatenate(ids)
    for key in ("ft", "rolling_moment", "contact", "gap_rate", "branch", "normal", "gap"):
        if key in s:
            t[key] = np.concatenate([s[key]] * len(tiles))
    t.update(cell=cell * (nx, ny), out_of_plane=s["out_of_plane"], meta=s["meta"])
    np.savez(out, **t)
    return out


def build(state: Path, engine: str) -> None:
    """The scene of a state file on `engine`, at the state's pressure under the cell controller, warmed up 50 steps."""
    with np.load(state) as z:
        meta = json.loads(str(z["meta"]))
    law, loading = law_and_loading(meta, engine=engine)
    restore.scene_from_state(state, law, loading)
    compression.set_pressure(meta["stage"]["pressure"], loading, f0=0.0)
    compression.advance(50)


def rate(steps: int) -> tuple[float, int]:
    """(steps per second, contacts at the end) over `steps` steps."""
    t = time.perf_counter()
    compression.advance(steps)
    return steps / (time.perf_counter() - t), sum(1 for i in O.interactions if i.isReal)


def profile(state: Path, steps: int) -> dict:
    """CohPowderEngine2D's share of each phase of a step and its bytes per disk and per pair."""
    build(state, "flat")
    engine = scene.flat_engine()
    O.timingEnabled = True
    engine.timing()
    t = time.perf_counter()
    compression.advance(steps)
    wall = time.perf_counter() - t
    O.timingEnabled = False
    phases = engine.timing()
    memory = engine.memory()
    return dict(phases={k: v / wall for k, v in phases.items()}, other=1 - sum(phases.values()) / wall, memory=memory,
                contacts=sum(1 for i in O.interactions if i.isReal), rebuilds=engine.rebuilds)


def subprocess_rate(state: Path, threads: int, steps: int) -> float:
    proc = benchmark.yade_subprocess(threads, state, "--one", "flat", "--steps", steps, stderr=subprocess.PIPE)
    return benchmark.read_rate(proc)


def measure(state: Path, steps: int, rounds: int, folder: Path, tmp: Path) -> dict:
    res = dict(state=str(state.relative_to(ROOT) if ROOT in state.resolve().parents else state), steps=steps, rounds=rounds, git=git_revision(),
               plugin=plugin_build(), yade=yade_version(), machine_cores=os.cpu_count(), date=time.strftime("%Y-%m-%d %H:%M"),
               load_average_start=os.getloadavg()[0], lammps_steps=LAMMPS_STEPS, sizes={})
    with np.load(state) as z:
        base = {k: z[k] for k in ("pos", "radius", "vel", "cell")}
        base["meta"] = json.loads(str(z["meta"]))
    for nx, ny in TILES:
        path = tiled_state(state, nx, ny, tmp / f"tiled-{nx}x{ny}.npz")
        n = len(base["radius"]) * nx * ny
        k = max(300, steps // (nx * ny))
        print(f"N = {n}: both engines and LAMMPS, {rounds} alternated rounds of {k} steps ({LAMMPS_STEPS} for LAMMPS) ...", flush=True)
        tiles = benchmark.tiled(base, nx, ny)
        runs, lammps = {"flat": [], "yade": []}, []
        for _ in range(rounds):
            for engine in runs:
                build(path, engine)
                runs[engine].append(rate(k))
            lammps.append(benchmark.lammps(tiles, LAMMPS_STEPS, folder / "lammps"))
        r = {e: dict(steps_s=statistics.median(x[0] for x in v), contacts=v[-1][1]) for e, v in runs.items()}
        ok = [x for x in lammps if x and "steps_s" in x]
        r["lammps"] = dict(steps_s=statistics.median(x["steps_s"] for x in ok), contacts=ok[-1]["contacts"], version=ok[-1]["version"],
                           rounds=[x["steps_s"] for x in ok]) if ok else (lammps[-1] or None)
        print(f"  flat {r['flat']['steps_s']:.0f}, yade {r['yade']['steps_s']:.0f}, LAMMPS "
              f"{r['lammps']['steps_s'] if r['lammps'] and 'steps_s' in r['lammps'] else '-'} steps/s", flush=True)
        print("  threads (subprocesses) ...", flush=True)
        one, two = [], []
        for _ in range(rounds):
            one.append(subprocess_rate(path, 1, 4 * k))
            two.append(subprocess_rate(path, 2, 4 * k))
        r["threads"] = dict(one=statistics.median(one), two=statistics.median(two), pairs=list(zip(one, two)))
        r["profile"] = profile(path, k)
        res["sizes"][n] = r
    res["load_average_end"] = os.getloadavg()[0]
    return res


def markdown(r: dict) -> str:
    lines = [f"# CohPowderEngine2D: speed ({r['date']}, git {r['git']}, plugin built from {r['plugin']}, YADE {r['yade']}, "
             f"{r['machine_cores']} cores; load average {r['load_average_start']:.2f} at the start, {r['load_average_end']:.2f} at the end)", "",
             f"State: {r['state']}, tiled; contact memory restored; under the cell controller at its pressure. Medians of {r['rounds']} "
             f"alternated rounds; LAMMPS in a fixed box over {r.get('lammps_steps', '-')} steps, its shear history from zero (contacts "
             "counted at its end). Threads: the flat engine in subprocesses, 1 and 2 alternated.", "",
             "| N | flat [steps/s] | YADE's containers [steps/s] | flat / containers | LAMMPS [steps/s] | flat / LAMMPS | "
             "2 threads / 1 (flat) | contacts: flat, LAMMPS |", "|---|---|---|---|---|---|---|---|"]
    for n, v in r["sizes"].items():
        lm = v.get("lammps") or {}
        lsps = lm.get("steps_s")
        lines.append(f"| {n} | {v['flat']['steps_s']:.0f} | {v['yade']['steps_s']:.0f} | {v['flat']['steps_s'] / v['yade']['steps_s']:.1f} | "
                     + (f"{lsps:.0f} | {v['flat']['steps_s'] / lsps:.2f} | " if lsps else "not run | - | ")
                     + f"{v['threads']['two'] / v['threads']['one']:.2f} ({v['threads']['two']:.0f} against {v['threads']['one']:.0f}) | "
                     + f"{v['flat']['contacts']}, {lm.get('contacts', '-')} |")
    lines += ["", "Where a step of CohPowderEngine2D spends its time (share of the wall time, O.timingEnabled), and its memory:", "",
              "| N | forces | leapfrog | cell and guard | list builds | pull | publish | other | bytes per disk | bytes per pair (hot) | pairs per contact |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for n, v in r["sizes"].items():
        p, m = v["profile"]["phases"], v["profile"]["memory"]
        lines.append(f"| {n} | " + " | ".join(f"{100 * p[k]:.1f} %" for k in ("forces", "leapfrog", "cell", "build", "pull", "publish"))
                     + f" | {100 * v['profile']['other']:.1f} % | {m['disk']} | {m['pair']} ({m['pairHot']}) | {m['pairs'] / max(1, v['profile']['contacts']):.2f} |")
    return "\n".join(lines) + "\n"


def main(argv):
    p = argparse.ArgumentParser(prog="engine_speed.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("state", nargs="?", default=str(benchmark.DEFAULT_STATE))
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--out", default=str(ROOT / "results" / "benchmark"))
    p.add_argument("--one", help=argparse.SUPPRESS)  # internal: the rate of one engine on STATE, for a subprocess
    a = p.parse_args(argv)
    state = Path(a.state)
    if a.one:
        build(state, a.one)
        print(f"RATE {rate(a.steps)[0]}", flush=True)
        return
    out = Path(a.out)
    with tempfile.TemporaryDirectory() as tmp:
        res = measure(state, a.steps, a.rounds, out, Path(tmp))
    out.mkdir(parents=True, exist_ok=True)
    (out / "engine.json").write_text(json.dumps(res, indent=1, default=float) + "\n")
    (out / "engine.md").write_text(markdown(res))
    print(markdown(res))


if __name__ == "__main__":
    main(sys.argv[1:])
