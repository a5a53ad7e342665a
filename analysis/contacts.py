"""Contact changes between two states of one sample (section V A, Table IV, Fig. 28).

A contact is an interaction with overlap (`contact` True in the state file); distant
attractions are left out, as they are in the recorded history (yade-scripts/history.py).
Disks keep their rows in the state files of one sample, so a contact is the pair of
rows (i, j), i < j.  Counts are given in numbers and as fractions of the first
state's contacts, as Table IV gives them.
"""
from __future__ import annotations

import numpy as np
import pandas as pd


def contact_pairs(state) -> set:
    ids = np.sort(state.ids[state.contact], axis=1)
    return set(map(tuple, ids.tolist()))


def changes(before, after) -> dict:
    """Maintained N(=), destroyed N(-) and created N(+) contacts from `before` to `after`,
    with the relative changes of Phi and z in % (Table IV)."""
    a, b = contact_pairs(before), contact_pairs(after)
    n = len(before.radius)
    phi = [np.pi * (s.radius**2).sum() / (s.cell[0] * s.cell[1]) for s in (before, after)]
    z = [2.0 * len(a) / n, 2.0 * len(b) / n]
    out = dict(n_initial=len(a), maintained=len(a & b), destroyed=len(a - b), created=len(b - a),
               d_phi_pct=100.0 * (phi[1] / phi[0] - 1), d_z_pct=100.0 * (z[1] / z[0] - 1))
    for k in ("maintained", "destroyed", "created"):
        out[f"{k}_frac"] = out[k] / len(a) if a else float("nan")
    return out


def history_rates(path) -> pd.DataFrame:
    """Per record of a stage's contact history: time, Phi, and the proportions x+ and x- of
    contacts gained and lost since the previous record, relative to its list (Fig. 28)."""
    with np.load(path) as h:
        rec, created, n = h["event_record"], h["event_created"], h["n_contacts"]
        t, phi = h["t"], h["phi"]
    gained = np.bincount(rec[created], minlength=len(n))
    lost = np.bincount(rec[~created], minlength=len(n))
    prev = np.concatenate([[np.nan], n[:-1]]).astype(float)
    df = pd.DataFrame(dict(t=t, phi=phi, n_contacts=n, gained=gained, lost=lost))
    df["x_plus"], df["x_minus"] = gained / prev, lost / prev
    df["rel_density"] = phi / phi[0] - 1
    return df.iloc[1:].reset_index(drop=True)


def x22(state) -> float:
    """Fraction of contacts joining two disks that have exactly two contacts each (section III C)."""
    ids = state.ids[state.contact]
    if not len(ids):
        return float("nan")
    count = np.bincount(ids.ravel(), minlength=len(state.radius))
    return float(((count[ids[:, 0]] == 2) & (count[ids[:, 1]] == 2)).mean())


def bridges(ids: np.ndarray, n: int) -> np.ndarray:
    """Whether each edge (ids, (M, 2) disk pairs among n disks) is a bridge of the graph: on no loop, so that cutting
    it splits its component (Tarjan's low-link, iterative). An edge that is no bridge lies on a loop, the
    independent loops being M - n + components (section V C: loops and strands with large RR). Periodic images are
    not told apart: a strand that closes on itself across the cell is a loop."""
    ids = np.asarray(ids, dtype=np.int64).reshape(-1, 2)
    m = len(ids)
    adjacency = [[] for _ in range(n)]
    for k, (i, j) in enumerate(ids.tolist()):
        adjacency[i].append((j, k))
        adjacency[j].append((i, k))
    order, low = np.full(n, -1), np.zeros(n, dtype=np.int64)
    bridge = np.zeros(m, dtype=bool)
    counter = 0
    for root in range(n):
        if order[root] >= 0:
            continue
        order[root] = low[root] = counter
        counter += 1
        stack = [(root, -1, iter(adjacency[root]))]  # (disk, the edge it was reached by, its edges left)
        while stack:
            v, via, edges = stack[-1]
            for w, k in edges:
                if k == via:
                    continue
                if order[w] < 0:
                    order[w] = low[w] = counter
                    counter += 1
                    stack.append((w, k, iter(adjacency[w])))
                    break
                low[v] = min(low[v], order[w])
            else:
                stack.pop()
                if stack:
                    parent = stack[-1][0]
                    low[parent] = min(low[parent], low[v])
                    if low[v] > order[parent]:
                        bridge[via] = True
    return bridge
