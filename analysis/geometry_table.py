"""The geometry of every cohesive state of a sample (section IV: I(k), d_F and xi, Fig. 15, Eq. 12; xi', Fig. 16),
cached in <sample>/geometry.json by report_geometry.measure (the states it asks for).

One entry per state file: scattering.of_state's curve I(k) and fit (d_F from the slope and from the fit, xi, its
error, or the reason there is no fractal range) and pores.of_state's xi', pore count and spanning pores. An entry is
recomputed when its state file or the code that reads and measures it (state.py, scattering.py, pores.py) changes:
the CRC-32 of the file and of that code is its key. The measures take some 0.2 s a state, 1.5 minutes for the
report's 470.
"""
from __future__ import annotations

import json
import zlib
from pathlib import Path

import numpy as np

import pores
import scattering
import state as state_file

HERE = Path(__file__).resolve().parent

CACHE = "geometry.json"
#: the code that reads and measures a state, part of each entry's key
CODE = (HERE / "state.py", HERE / "scattering.py", HERE / "pores.py")


def code_key() -> str:
    crc = 0
    for f in CODE:
        crc = zlib.crc32(f.read_bytes(), crc)
    return f"{crc:08x}"


def measure(s) -> dict:
    """The entry of state s: plain numbers and lists (JSON)."""
    sc, po = scattering.of_state(s), pores.of_state(s)
    return dict(d_f_slope=float(sc.get("d_f_slope", np.nan)), d_f_fit=float(sc.get("d_f", np.nan)), xi=float(sc.get("xi", np.nan)),
                xi_err=float(sc.get("xi_err", np.nan)), note=sc.get("error", ""), xi_prime=float(po["xi_prime"]), pores=int(po["pores"]),
                spanning=int(po["spanning"]), k=np.asarray(sc["k"], float).tolist(), i=np.asarray(sc["i"], float).tolist())


def update(folder, stages) -> dict[str, dict]:
    """The entries of the stages of a sample folder whose state file exists, computing those missing from its cache
    (and writing it if any was); the cache keeps only these stages."""
    folder = Path(folder)
    cache = folder / CACHE
    old = json.loads(cache.read_text()) if cache.is_file() else {}
    code = code_key()
    out, changed = {}, False
    for stage in stages:
        path = folder / "states" / f"{stage}.npz"
        if not path.is_file():
            continue
        key = f"{zlib.crc32(path.read_bytes()):08x}-{code}"
        if old.get(stage, {}).get("key") == key:
            out[stage] = old[stage]
            continue
        out[stage] = dict(key=key, **measure(state_file.load(path)))
        changed = True
    if changed or set(out) != set(old):
        cache.write_text("{\n" + ",\n".join(f"{json.dumps(st)}: {json.dumps(e)}" for st, e in out.items()) + "\n}\n")  # a line a state
    return out

