"""Density correlations of a packing: the scattering intensity I(k) (section IV, Fig. 15, Eq. 12).

The indicator field chi(r) (1 inside disks, 0 outside) is sampled on a periodic grid of
spacing h (pixel centres), Fourier transformed, chi_hat(k) = sum chi(r) exp(-i k.r) h^2,
and I(k) = |chi_hat(k)|^2 / A, A = L1 L2 the cell area, averaged over the wave vectors
k = 2 pi (n1 / L1, n2 / L2) in logarithmic bins of |k| (k = 0 left out).

Fractal range: I(k) ~ k^-d_F for a << 2 pi / k << xi, a plateau below 2 pi / xi.  Here d_F
is the slope of log I against log k between k_lo = 2 pi / xi and the grain scale
k_hi = 2 pi / a, and xi comes from the crossover of the fit function
    I(k) = I0 [1 + (k xi / (2 pi))^2]^(-d_F / 2)      (Fisher-Burford form),
fitted over k < k_hi; both are returned.

Validation (tests/test_geometry.py, tests/aggregate.py): off-lattice cluster-cluster aggregates of 8192 equal
disks with a prescribed mass dimension.  At d_F = 1.5 (the paper's type 2 aggregates: 1.52) box counting gives
1.445-1.461 (four seeds), the slope from k = 2 pi / (R_g / 2) to 2 pi / (2 a) 1.477-1.510, and the window used
here, to 2 pi / a, 1.507-1.532.  The window's grain-scale end matters for compact aggregates: at d_F = 1.7
(box counting 1.64-1.68) the slope to 2 pi / a is 1.49-1.54, to 2 pi / (3 a) 1.53-1.65 (single aggregates).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import curve_fit


def grid_shape(cell, spacing: float) -> tuple[int, int]:
    return int(round(cell[0] / spacing)), int(round(cell[1] / spacing))


def indicator(pos, radius, cell, spacing: float, dilation: float = 0.0) -> np.ndarray:
    """chi on the grid (m1, m2) of pixel centres, periodic; disks grown by `dilation` if asked.

    A pixel is inside a disk of centre (x, y) and radius r when ((i + 1/2) h1 - x)^2 + ((j + 1/2) h2 - y)^2 <= r^2.
    All disks at once, pixel (i0 + a, j0 + b) of each disk's bounding box for each offset (a, b), (i0, j0) the box's
    corner: a loop over the box's pixels, not over the disks."""
    m1, m2 = grid_shape(cell, spacing)
    h1, h2 = cell[0] / m1, cell[1] / m2
    chi = np.zeros((m1, m2), dtype=bool)
    pos = np.asarray(pos, dtype=float)
    x, y, r = pos[:, 0], pos[:, 1], np.asarray(radius, dtype=float) + dilation
    if len(r) == 0:
        return chi
    i0, j0 = np.floor((x - r) / h1).astype(np.int64), np.floor((y - r) / h2).astype(np.int64)
    n1 = int((np.ceil((x + r) / h1) - i0).max()) + 1  # the largest box, in pixels
    n2 = int((np.ceil((y + r) / h2) - j0).max()) + 1
    for a in range(n1):
        i = i0 + a
        dx2 = ((i + 0.5) * h1 - x) ** 2
        for b in range(n2):
            j = j0 + b
            inside = dx2 + ((j + 0.5) * h2 - y) ** 2 <= r * r
            chi[i[inside] % m1, j[inside] % m2] = True
    return chi


def intensity(chi: np.ndarray, cell, bins_per_decade: int = 10):
    """Radially averaged I(k): (k centres, I, number of wave vectors per bin)."""
    m1, m2 = chi.shape
    area = cell[0] * cell[1]
    pixel = area / (m1 * m2)
    c = np.fft.fft2(chi.astype(float)) * pixel
    power = np.abs(c) ** 2 / area
    k1 = 2 * np.pi * np.fft.fftfreq(m1, d=cell[0] / m1)
    k2 = 2 * np.pi * np.fft.fftfreq(m2, d=cell[1] / m2)
    k = np.hypot(k1[:, None], k2[None, :]).ravel()
    power = power.ravel()
    keep = k > 0
    k, power = k[keep], power[keep]
    edges = np.logspace(np.log10(k.min()) - 1e-9, np.log10(k.max()) + 1e-9, int(np.log10(k.max() / k.min()) * bins_per_decade) + 2)
    which = np.digitize(k, edges) - 1
    count = np.bincount(which, minlength=len(edges) - 1)
    total = np.bincount(which, weights=power, minlength=len(edges) - 1)
    ksum = np.bincount(which, weights=k, minlength=len(edges) - 1)
    ok = count > 0
    return ksum[ok] / count[ok], total[ok] / count[ok], count[ok]


def slope(k, i, k_lo: float, k_hi: float) -> float:
    """-d log I / d log k between k_lo and k_hi (least squares): d_F in a fractal range."""
    sel = (k >= k_lo) & (k <= k_hi) & (i > 0)
    if sel.sum() < 3:
        raise ValueError(f"fewer than three k bins between {k_lo:.3g} and {k_hi:.3g}")
    return float(-np.polyfit(np.log(k[sel]), np.log(i[sel]), 1)[0])


def log_fisher_burford(k, log_i0, log_xi, d_f):
    """log I of the Fisher-Burford form, log I0 - (d_F / 2) log[1 + (k xi / (2 pi))^2], written in logs so that it
    stays finite for any trial (xi, d_F) of a fit, where I itself would underflow to 0."""
    return log_i0 - 0.5 * d_f * np.log1p((k * np.exp(log_xi) / (2 * np.pi)) ** 2)


def fit_crossover(k, i, k_hi: float, guess_xi: float = 5.0) -> dict:
    """xi, d_F and I0 of the Fisher-Burford form fitted on log I for k <= k_hi."""
    sel = (k <= k_hi) & (i > 0)
    if sel.sum() < 4:
        raise ValueError("fewer than four k bins with intensity below the grain scale")
    popt, pcov = curve_fit(log_fisher_burford, k[sel], np.log(i[sel]), p0=(np.log(i[sel][0]), np.log(guess_xi), 1.5),
                           maxfev=20000)
    err = np.sqrt(np.diag(pcov))
    return dict(i0=float(np.exp(popt[0])), xi=float(np.exp(popt[1])), d_f=float(popt[2]), xi_err=float(np.exp(popt[1]) * err[1]),
                d_f_err=float(err[2]))


def box_counting(chi: np.ndarray, sizes) -> float:
    """Box-counting dimension of the set chi (an independent estimate of d_F for validation):
    minus the slope of log(number of occupied boxes) against log(box size in pixels)."""
    counts = []
    for s in sizes:
        m1, m2 = chi.shape[0] // s * s, chi.shape[1] // s * s
        counts.append(chi[:m1, :m2].reshape(m1 // s, s, m2 // s, s).any(axis=(1, 3)).sum())
    return float(-np.polyfit(np.log(sizes), np.log(counts), 1)[0])


def of_state(state, spacing: float = 0.05, grain: float = 1.0) -> dict:
    """I(k) of a state, the crossover fit, and d_F from the slope between 2 pi / xi and 2 pi / grain; where there is no
    fractal range (the fit fails or leaves it out of bounds, or the range holds fewer than three k bins), "error" says
    why and the fit's values are left out."""
    chi = indicator(state.pos, state.radius, state.cell, spacing)
    k, i, n = intensity(chi, state.cell)
    out = dict(k=k, i=i, n=n)
    k_hi = 2 * np.pi / grain
    try:
        fit = fit_crossover(k, i, k_hi)
        if not (0.5 < fit["d_f"] < 2.5 and fit["xi"] < 0.5 * min(state.cell)):
            raise ValueError(f"no fractal range (fit: d_F = {fit['d_f']:.2f}, xi = {fit['xi']:.3g} a)")
        out.update(fit, d_f_slope=slope(k, i, 2 * np.pi / fit["xi"], k_hi))
    except (RuntimeError, ValueError) as e:
        out["error"] = str(e)
    return out
