"""Pores of a packing and their mass-averaged radius of gyration xi' (section IV, Fig. 16; paper I).

Pores are the connected regions of the void (periodic grid, 4-connected pixels).  On a
grid, whether two disks at a contact or at a distant attraction's gap (up to D0) leave
a path of void pixels between them is a matter of chance, so the disks are grown by
`dilation` (default one grid spacing) before the void is labelled: every contact, and
every gap narrower than twice the dilation, closes.  For each pore p of area A_p (pixels) and radius of
gyration R_p, xi' = sum_p A_p R_p / sum_p A_p (area-weighted mean).  A pore that wraps
around the cell (its pixels occupy every row or every column) has no radius of gyration:
it is counted and reported apart (`spanning`), and left out of xi'.
"""
from __future__ import annotations

import numpy as np
from scipy import ndimage

import scattering


def periodic_labels(void: np.ndarray) -> tuple[np.ndarray, int]:
    """Labels (0 = solid, 1..n) of the 4-connected void regions, joined across the periodic edges."""
    lab, n = ndimage.label(void)
    parent = np.arange(n + 1)

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in ((lab[0, :], lab[-1, :]), (lab[:, 0], lab[:, -1])):
        for x, y in zip(a, b):
            if x and y:
                rx, ry = root(x), root(y)
                if rx != ry:
                    parent[max(rx, ry)] = min(rx, ry)
    roots = np.array([root(a) for a in range(n + 1)])
    uniq, compact = np.unique(roots, return_inverse=True)
    return compact.reshape(-1)[lab] if n else lab, len(uniq) - 1


def _unwrapped(coord: np.ndarray, lab: np.ndarray, n: int, length: int) -> np.ndarray:
    """Coordinates along one axis, each pore's cut at its empty lines; nan for a pore that occupies every line.

    A 4-connected pore's lines form one periodic interval, so its empty lines (if any) are one interval too.
    A pore that occupies the first and the last line wraps: its lines at or after the last empty one move
    down by `length`, which joins them to the others.
    """
    occupied = np.zeros((n, length), dtype=bool)
    occupied[lab, coord] = True
    full = occupied.all(axis=1)
    wraps = occupied[:, 0] & occupied[:, -1] & ~full
    last_empty = length - 1 - np.argmax(~occupied[:, ::-1], axis=1)
    cut = np.where(wraps, last_empty, length)  # lines above the cut belong below the first line
    out = np.where(coord > cut[lab], coord - length, coord).astype(float)
    out[full[lab]] = np.nan
    return out


def gyration(labels: np.ndarray, n: int, spacing: tuple[float, float]):
    """Per pore: area (in units of the grid's), radius of gyration (nan if spanning)."""
    ii, jj = np.nonzero(labels)
    lab = labels[ii, jj] - 1
    count = np.bincount(lab, minlength=n)
    area = count * spacing[0] * spacing[1]
    rg2 = np.zeros(n)
    for coord, length, h in ((ii, labels.shape[0], spacing[0]), (jj, labels.shape[1], spacing[1])):
        u = _unwrapped(coord, lab, n, length)
        mean = np.bincount(lab, u, minlength=n) / count
        rg2 += np.bincount(lab, (u - mean[lab]) ** 2, minlength=n) / count * h ** 2
    return area.astype(float), np.sqrt(rg2)


def of_state(state, spacing: float = 0.05, dilation: float | None = None) -> dict:
    """xi' of a state, with the pore count, the spanning pores and their share of the void."""
    dilation = spacing if dilation is None else dilation
    void = ~scattering.indicator(state.pos, state.radius, state.cell, spacing, dilation)
    labels, n = periodic_labels(void)
    m1, m2 = void.shape
    area, rg = gyration(labels, n, (state.cell[0] / m1, state.cell[1] / m2))
    ok = ~np.isnan(rg)
    xi = float((area[ok] * rg[ok]).sum() / area[ok].sum()) if ok.any() else float("nan")
    return dict(xi_prime=xi, pores=n, spanning=int((~ok).sum()), spanning_share=float(area[~ok].sum() / area.sum()) if n else 0.0)
