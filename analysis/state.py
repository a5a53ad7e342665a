"""Reading the engine-free state files written by yade-scripts/export.py (plain numpy).

The file format is described in yade-scripts/export.py; forces act on the second
disk of each pair, normal forces are positive in compression.
"""
from __future__ import annotations

import json
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FIELDS = ("cell", "out_of_plane", "pos", "vel", "radius", "spin", "force", "moment", "ids", "branch", "normal", "gap",
          "fn_elastic", "fn_adhesive", "fn_viscous", "ft", "rolling_moment", "sliding", "rolling", "contact",
          "ft_viscous", "rolling_viscous")
#: fields that files written before they existed lack (yade-scripts/export.py)
OPTIONAL = ("image", "vel_fluctuation", "gap_rate")


@dataclass(frozen=True)
class State:
    arrays: dict
    meta: dict

    def __getattr__(self, name):
        try:
            return self.arrays[name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def fn(self) -> np.ndarray:
        """Total normal force N = F_N^e + F_N^a + F_N^v of each interaction."""
        return self.fn_elastic + self.fn_adhesive + self.fn_viscous

    @property
    def tangent(self) -> np.ndarray:
        """t = e_z x n."""
        return np.column_stack([-self.normal[:, 1], self.normal[:, 0]])

    @property
    def ft_total(self) -> np.ndarray:
        """Tangential force T + T^v (the viscous part is 0 at rest and without the optional viscosity)."""
        return self.ft + self.ft_viscous

    def pair_forces(self) -> np.ndarray:
        """(M, 2) force on the second disk of each pair: N n + (T + T^v) t."""
        return self.fn[:, None] * self.normal + self.ft_total[:, None] * self.tangent

    def net_forces(self) -> np.ndarray:
        """(N, 2) sum of the pair forces on each disk (Newton's third law for the first)."""
        f = np.zeros((len(self.radius), 2))
        pf = self.pair_forces()
        np.add.at(f, self.ids[:, 1], pf)
        np.add.at(f, self.ids[:, 0], -pf)
        return f


#: the most bytes of arrays that load() keeps within `cached()`
CACHE_BYTES = 1 << 30
_cache: OrderedDict | None = None  # within cached(): (resolved path, mtime in ns, size) -> (State, bytes of its arrays)
_cached_bytes = 0
_cache_limit = CACHE_BYTES


@contextmanager
def cached(max_bytes: int = CACHE_BYTES):
    """Within it, load() keeps the States it reads (up to max_bytes of arrays in all, the least recently read dropped
    first) and hands one out again while its file's size and modification time stay the same: for a pass over files
    that do not change meanwhile, such as the report's, which reads each state file in several sections.  Nested, the
    outer one's cache serves."""
    global _cache, _cached_bytes, _cache_limit
    if _cache is not None:
        yield
        return
    _cache, _cached_bytes, _cache_limit = OrderedDict(), 0, max_bytes
    try:
        yield
    finally:
        _cache, _cached_bytes = None, 0


def load(path) -> State:
    """The state in file `path`, its arrays read-only (within cached(), the same State may be handed out again)."""
    global _cached_bytes
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no state file {path}")
    key = None
    if _cache is not None:
        stat = path.stat()
        key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
        if key in _cache:
            _cache.move_to_end(key)
            return _cache[key][0]
    with np.load(path, allow_pickle=False) as z:
        missing = [f for f in FIELDS if f not in z.files]
        if missing:
            raise ValueError(f"{path} is not a state file: missing {', '.join(missing)}")
        arrays = {f: z[f] for f in FIELDS + OPTIONAL if f in z.files}
        meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
    for a in arrays.values():
        a.flags.writeable = False
    s = State(arrays, meta)
    if key is not None:
        _cache[key] = (s, sum(a.nbytes for a in arrays.values()))
        _cached_bytes += _cache[key][1]
        while _cached_bytes > _cache_limit and len(_cache) > 1:
            _cached_bytes -= _cache.popitem(last=False)[1][1]
    return s
