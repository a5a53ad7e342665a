"""Force network pictures, drawn as the paper's Figs. 2-4, 20 and 25.

A segment joins the centres of two interacting disks, its width proportional to
|N| (N the total normal force); red compressive (N > eps F1), green tensile
(N < -eps F1, distant attractions included), blue for |N| <= eps F1.  Across the
periodic boundaries each segment is drawn at both ends (from each disk to the
other's image), clipped to the cell.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402


def segments(state):
    """(2M, 2, 2) segments: each interaction from disk 1 to disk 2's image, and from disk 2 back to disk 1's image."""
    x1 = state.pos[state.ids[:, 0]]
    x2 = state.pos[state.ids[:, 1]]
    a = np.stack([x1, x1 + state.branch], axis=1)
    b = np.stack([x2 - state.branch, x2], axis=1)
    return np.concatenate([a, b]), np.concatenate([state.fn, state.fn])


def colours(fn, f1, eps=1e-5):
    c = np.empty((len(fn), 3))
    c[:] = (0.1, 0.2, 0.9)
    c[fn > eps * f1] = (0.85, 0.05, 0.05)
    c[fn < -eps * f1] = (0.0, 0.6, 0.0)
    return c


def disks(ax, state, facecolor: str, edgecolor: str, linewidth: float = 0.2) -> EllipseCollection:
    """The disks of a state as one collection in data units, for axes ax (the same pixels as a Circle patch per disk,
    drawn in half the time)."""
    d = 2 * np.asarray(state.radius, dtype=float)
    return EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=state.pos, offset_transform=ax.transData,
                             facecolor=facecolor, edgecolor=edgecolor, linewidth=linewidth)


def draw(state, f1: float, path, title: str = "", max_width: float = 3.0) -> None:
    segs, fn = segments(state)
    width = max_width * np.abs(fn) / max(np.abs(fn).max(), 1e-300)
    width = np.maximum(width, 0.3)
    fig, ax = plt.subplots(figsize=(6.5, 6.5 * state.cell[1] / state.cell[0]))
    ax.add_collection(disks(ax, state, "0.92", "0.75"))
    ax.add_collection(LineCollection(segs, linewidths=width, colors=colours(fn, f1)))
    ax.set_xlim(0, state.cell[0])
    ax.set_ylim(0, state.cell[1])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title + "\nred: compressive, green: tensile, blue: |N| < 1e-5 F1; width ~ |N|", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def draw_increments(state, delta_n, energy, path, title: str = "", share: float = 0.95, max_width: float = 3.0) -> None:
    """Normal force increments of a pressure step (Fig. 24): width ~ |Delta N|, red for the contacts that
    together hold `share` of the elastic energy (the largest first), grey for the others."""
    order = np.argsort(energy)[::-1]
    cum = np.cumsum(energy[order])
    top = np.zeros(len(energy), bool)
    top[order[: int(np.searchsorted(cum, share * cum[-1])) + 1]] = True
    segs, _ = segments(state)
    dn = np.concatenate([delta_n, delta_n])
    width = np.maximum(max_width * np.abs(dn) / max(np.abs(dn).max(), 1e-300), 0.2)
    colours2 = np.where(np.concatenate([top, top])[:, None], np.array([[0.85, 0.05, 0.05]]), np.array([[0.6, 0.6, 0.6]]))
    fig, ax = plt.subplots(figsize=(6.5, 6.5 * state.cell[1] / state.cell[0]))
    ax.add_collection(disks(ax, state, "0.95", "0.8"))
    ax.add_collection(LineCollection(segs, linewidths=width, colors=colours2))
    ax.set_xlim(0, state.cell[0])
    ax.set_ylim(0, state.cell[1])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title + f"\nwidth ~ |Delta N|; red: the {100 * top.mean():.0f}% of bonds holding {100 * share:.0f}% of the energy", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
