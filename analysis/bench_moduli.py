"""Time of the elastic-moduli solve (section V B) against N, as issue 5 asks ("sizes up to N = 10976").

    /usr/bin/python3 analysis/bench_moduli.py [STATE.npz] [--out FOLDER]      (make bench-moduli)

A committed equilibrium state (default: the t2RR-s1 sample, N = 1400, at P* = 1; a type 2 state with RR,
distant attractive pairs and floppy disks) is tiled 1 x 1, 2 x 2 and 2 x 4 times (N = 1400, 5600, 11200,
the same moduli: tests/test_study.py) and solved with and without its geometric term; each time is the
median of three solves.  Writes FOLDER/moduli.md (default results/benchmark).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import moduli  # noqa: E402
import moduli_table  # noqa: E402
import stiffness  # noqa: E402
from state import load  # noqa: E402

ROOT = HERE.parent
TILINGS = ((1, 1), (2, 2), (2, 4))


def timed(b, n, cell, geometric: bool, repeat: int = 3):
    times, m = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        m = moduli.solve(b, n, cell, geometric=geometric)
        times.append(time.perf_counter() - t)
    return statistics.median(times), m


def main(argv) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("state", nargs="?", type=Path)
    p.add_argument("--out", type=Path, default=ROOT / "results" / "benchmark")
    a = p.parse_args(argv)
    path = a.state or default_state()
    if not path.is_file():
        sys.exit(f"error: no state file {path}")
    s = load(path)
    law = s.meta["law"]
    own_kr = law["kr_over_kn_a2"] if law["mur_over_a"] > 0 else 0.0  # the sample's own K_R (none without RR)
    kn, kt, kr, f0 = moduli_table.stiffnesses(law, own_kr)
    b = stiffness.bonds_of(s, kn, kt, kr, f0, law["d0_over_a"])
    lines = [f"# Elastic moduli solve time against N ({time.strftime('%Y-%m-%d %H:%M')}, one process)", "",
             f"State: {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path} (Phi = {s.meta['stage']['phi']:.4f}), "
             "tiled; medians of three solves.", "",
             "| N | contacts and distant pairs | solve [s] | B / K_N | with geometric term [s] |", "|---|---|---|---|---|"]
    for nx, ny in TILINGS:
        bb, n, cell = stiffness.tiled(b, s.pos, s.cell, nx, ny) if (nx, ny) != (1, 1) else (b, len(s.radius), s.cell)
        t0, m = timed(bb, n, cell, geometric=False)
        t1, _ = timed(bb, n, cell, geometric=True)
        lines.append(f"| {n} | {len(bb.ids)} | {t0:.2f} | {m.bulk / kn:.4g} | {t1:.2f} |")
        print(lines[-1], flush=True)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "moduli.md").write_text("\n".join(lines) + "\n")
    print(f"written {a.out / 'moduli.md'}")


def default_state() -> Path:
    """The t2RR-s1 loading state nearest P* = 1."""
    states = [f for f in (ROOT / "results" / "series-n1400" / "t2RR-s1" / "states").glob("*-load-p*.npz") if "history" not in f.name]
    return min(states, key=lambda f: abs(float(f.stem.split("-p")[-1]) - 1.0))


if __name__ == "__main__":
    main(sys.argv[1:])
