"""Saving the report's figures with readable axes (narrow log ranges, tiny linear ranges)."""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as ticker  # noqa: E402


def save(fig, path, dpi: int = 120) -> str:
    """Save `fig` (tight layout) and close it, return the file's name; on log axes, minor ticks lose their labels
    (they overlap on wide ranges), except on an axis with no power of ten inside its range, whose only labels they are."""
    for ax in fig.axes:
        for axis, scale, limits in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()), (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale == "log":
                lo, hi = sorted(limits)
                no_decade = lo > 0 and math.floor(math.log10(hi)) == math.floor(math.log10(lo))
                axis.set_minor_formatter(ticker.FormatStrFormatter("%g") if no_decade else ticker.NullFormatter())
            elif isinstance(axis.get_major_formatter(), ticker.ScalarFormatter):
                axis.get_major_formatter().set_useOffset(False)  # plain values, no "1e-5 + 1.893" offset
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return Path(path).name
