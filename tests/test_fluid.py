"""The initial hard-disk fluid: no overlap, the requested solid fraction, reproducible, random."""
import numpy as np
import pytest

from fluid import hard_disk_fluid


def min_gap(f):
    d = f.positions[:, None, :] - f.positions[None, :, :]
    d -= np.round(d / np.array(f.box)) * np.array(f.box)
    dist = np.sqrt((d**2).sum(axis=2))
    gaps = dist - (f.radii[:, None] + f.radii[None, :])
    np.fill_diagonal(gaps, np.inf)
    return gaps.min()


def test_fluid_has_no_overlap_and_the_requested_solid_fraction():
    f = hard_disk_fluid(300, 0.36, np.random.default_rng(3))
    assert min_gap(f) >= 0
    assert f.solid_fraction == pytest.approx(0.36, rel=1e-12)
    assert f.radii.min() >= 0.25 and f.radii.max() <= 0.5
    assert (f.positions >= 0).all() and (f.positions < f.box[0]).all()
    assert 0.2 < f.acceptance < 1  # the Monte Carlo sweeps moved the disks


def test_fluid_is_reproducible_from_its_seed_and_differs_between_seeds():
    a = hard_disk_fluid(100, 0.36, np.random.default_rng(7))
    b = hard_disk_fluid(100, 0.36, np.random.default_rng(7))
    c = hard_disk_fluid(100, 0.36, np.random.default_rng(8))
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.radii, b.radii)
    assert not np.allclose(a.positions, c.positions)


def test_fluid_density_is_homogeneous():
    """Counts in the four quadrants agree within Poisson-like scatter (no clustering from insertion)."""
    f = hard_disk_fluid(400, 0.36, np.random.default_rng(11))
    half = f.box[0] / 2
    q = (f.positions[:, 0] > half).astype(int) + 2 * (f.positions[:, 1] > half)
    counts = np.bincount(q, minlength=4)
    assert np.abs(counts - 100).max() < 4 * np.sqrt(100)


@pytest.mark.parametrize("bad", [dict(n=1, phi=0.36), dict(n=10, phi=0.6), dict(n=10, phi=0.0)])
def test_fluid_refuses_bad_input(bad):
    with pytest.raises(ValueError):
        hard_disk_fluid(rng=np.random.default_rng(0), **bad)
