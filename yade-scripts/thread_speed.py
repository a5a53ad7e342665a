"""One against two OpenMP threads on a real state of the study, alternated in one run (issue 6).  Run by yade:

    yade -n -j1 -x yade-scripts/thread_speed.py STATE.npz [--steps S] [--pairs K]     (make bench-threads STATE=...)

STATE is an engine-free state file of a study (a stage's states/<stage>.npz or a pause's pauses/<stage>.npz; cohesive
or not): its law and loading parameters are read from it.  Each measurement is a subprocess started with
OMP_NUM_THREADS = 1 or 2 (OpenMP's thread count is fixed when YADE starts): it rebuilds the scene from STATE
(restore.py, as the study resumes a stage on another machine, a pause's controller settings included), makes 2000
steps to warm up, then S steps, timed.  One thread and two alternate K times; printed: each pair's steps per second
and their ratio, and the median ratio.  Nothing is written: the figures go to the README (section "Speed").
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import benchmark  # noqa: E402
import compression  # noqa: E402
import restore  # noqa: E402
from table import law_and_loading  # noqa: E402

WARM_UP = 2000


def one_rate(path: Path, steps: int) -> None:
    """In the subprocess: print 'RATE <steps/s>' of this process's thread count on STATE, stepped as the study steps."""
    _, meta = restore.read(path)
    law, loading = law_and_loading(meta)
    restore.scene_from_state(path, law, loading)
    compression.advance(WARM_UP)
    print(f"RATE {benchmark.rate(steps)[0]}")


def measured(path: Path, threads: int, steps: int) -> float:
    try:
        return benchmark.read_rate(benchmark.yade_subprocess(threads, path, "--steps", steps, "--one", stderr=subprocess.PIPE))
    except RuntimeError as e:
        raise SystemExit(f"error: the {threads}-thread run on {path}: {e}")


def main(argv: list[str]) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("state", type=Path)
    p.add_argument("--steps", type=int, default=8000)
    p.add_argument("--pairs", type=int, default=5)
    p.add_argument("--one", action="store_true", help=argparse.SUPPRESS)  # internal: one timed run in this process
    a = p.parse_args(argv)
    if not a.state.is_file():
        raise SystemExit(f"error: no state file {a.state}")
    if a.steps < 1 or a.pairs < 1:
        raise SystemExit(f"error: --steps and --pairs must be at least 1, got {a.steps} and {a.pairs}")
    if a.one:
        one_rate(a.state, a.steps)
        return
    ratios = []
    for k in range(a.pairs):
        one, two = measured(a.state, 1, a.steps), measured(a.state, 2, a.steps)
        ratios.append(two / one)
        print(f"pair {k + 1}: one thread {one:.0f} steps/s, two {two:.0f}, ratio {two / one:.2f}", flush=True)
    print(f"{a.state}: two threads / one, median of {a.pairs} pairs {statistics.median(ratios):.2f} "
          f"(range {min(ratios):.2f}-{max(ratios):.2f}), {a.steps} steps each after {WARM_UP} to warm up")


if __name__ == "__main__":
    main(sys.argv[1:])
