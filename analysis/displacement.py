"""Displacement field between two equilibrium states of one sample, its affine part removed (Fig. 27).

Between states a and b the cell maps x -> F x with F = diag(L_b / L_a) (the cell stays
rectangular).  Disk i moves by u_i = x_i^b - x_i^a, taken to its nearest periodic image
in the final cell; its affine part is (F - 1) x_i^a and the rest, minus the mean (a rigid
translation of a periodic packing means nothing), is the non-affine displacement.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from contacts import contact_pairs  # noqa: E402
from network import disks, segments  # noqa: E402


def fields(a, b) -> dict:
    """Per disk: total, affine and non-affine displacements (N, 2), and the rms of the last two."""
    f = b.cell / a.cell
    affine = a.pos * (f - 1)
    u = b.pos - a.pos
    u_na = u - affine
    u_na -= b.cell * np.round(u_na / b.cell)  # nearest image
    u_na -= u_na.mean(axis=0)
    total = affine + u_na
    rms = lambda v: float(np.sqrt((v**2).sum(axis=1).mean()))  # noqa: E731
    return dict(total=total, affine=affine, nonaffine=u_na, rms_affine=rms(affine), rms_nonaffine=rms(u_na))


def draw(a, b, path, title: str, scale: float = 1.0) -> None:
    """Disks of state a, arrows to their positions in b (affine part removed), and contacts of a
    that b loses filled in grey (as Fig. 27)."""
    d = fields(a, b)
    fig, ax = plt.subplots(figsize=(7.5, 7.5 * a.cell[1] / a.cell[0]))
    ax.add_collection(disks(ax, a, "none", "0.6", linewidth=0.3))
    kept = contact_pairs(b)
    lost = np.array([bool(c) and (min(i, j), max(i, j)) not in kept for (i, j), c in zip(a.ids.tolist(), a.contact)])
    segs, _ = segments(a)  # both periodic images of each pair
    contact2, lost2 = np.tile(a.contact, 2), np.tile(lost, 2)
    ax.add_collection(LineCollection(segs[contact2 & ~lost2], colors="k", lw=0.3))
    ax.add_collection(LineCollection(segs[lost2], colors="0.5", lw=2.5))
    ax.quiver(a.pos[:, 0], a.pos[:, 1], d["nonaffine"][:, 0], d["nonaffine"][:, 1], angles="xy", scale_units="xy",
              scale=1 / scale, color="tab:red", width=0.002)
    ax.set_xlim(0, a.cell[0])
    ax.set_ylim(0, a.cell[1])
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
