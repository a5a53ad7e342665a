"""Hand-built states whose contact networks are known, for the analysis tests."""
import json

import numpy as np

from state import FIELDS, State


def lattice_state(n_side=6, spacing=1.0, cell=None, jitter=None, contact=None, fn=None, ft=None, gamma=None):
    """A square lattice of disks of diameter `spacing` with contacts between nearest neighbours (periodic)."""
    pos = np.array([[(i + 0.5) * spacing, (j + 0.5) * spacing] for j in range(n_side) for i in range(n_side)])
    if jitter is not None:
        pos = pos + jitter
    cell = np.array([n_side * spacing] * 2) if cell is None else np.asarray(cell, float)
    ids, branch = [], []
    for j in range(n_side):
        for i in range(n_side):
            k = j * n_side + i
            ids += [[k, j * n_side + (i + 1) % n_side], [k, ((j + 1) % n_side) * n_side + i]]
            branch += [[spacing, 0.0], [0.0, spacing]]
    m = len(ids)
    fn = np.ones(m) if fn is None else np.asarray(fn, float)
    arrays = dict(pos=pos % cell, cell=cell, radius=np.full(n_side**2, spacing / 2), ids=np.array(ids), branch=np.array(branch),
                  normal=np.array(branch) / spacing, contact=np.ones(m, bool) if contact is None else np.asarray(contact),
                  fn_elastic=fn, fn_adhesive=np.zeros(m), fn_viscous=np.zeros(m), ft=np.zeros(m) if ft is None else np.asarray(ft, float),
                  ft_viscous=np.zeros(m), rolling_moment=np.zeros(m) if gamma is None else np.asarray(gamma, float))
    return State(arrays, {})


def save(state: State, path, meta: dict | None = None) -> None:
    """Write `state` as a state file (yade-scripts/export.py's format), zeros where it has no value."""
    n, m = len(state.radius), len(state.ids)
    zeros = dict(out_of_plane=np.array(3.0), vel=np.zeros((n, 2)), spin=np.zeros(n), force=np.zeros((n, 2)), moment=np.zeros(n),
                 gap=np.zeros(m), sliding=np.zeros(m, bool), rolling=np.zeros(m, bool), fn_elastic=np.zeros(m), fn_adhesive=np.zeros(m),
                 fn_viscous=np.zeros(m), ft=np.zeros(m), ft_viscous=np.zeros(m), rolling_viscous=np.zeros(m), rolling_moment=np.zeros(m),
                 normal=np.zeros((m, 2)), branch=np.zeros((m, 2)))
    arrays = {f: state.arrays.get(f, zeros.get(f)) for f in FIELDS}
    np.savez_compressed(path, meta=np.array(json.dumps(meta or {})), **arrays)
