"""Reading the engine-free state files written by yade-scripts/export.py (plain numpy).

The file format is described in yade-scripts/export.py; forces act on the second
disk of each pair, normal forces are positive in compression.
"""
from __future__ import annotations

import json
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


def load(path) -> State:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no state file {path}")
    with np.load(path, allow_pickle=False) as z:
        missing = [f for f in FIELDS if f not in z.files]
        if missing:
            raise ValueError(f"{path} is not a state file: missing {', '.join(missing)}")
        arrays = {f: z[f] for f in FIELDS + OPTIONAL if f in z.files}
        meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
    return State(arrays, meta)
