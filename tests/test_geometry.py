"""Geometry of packings (section IV): I(k), d_F and xi; pores and xi'.  Validated on random Sierpinski-type
fractals of exact dimension, an off-lattice aggregate of disks of prescribed mass dimension, a homogeneous
hard-disk fluid, and hand-built pores."""
import json
import sys

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

import aggregate
import pores
import scattering
from conftest import ROOT
from state import State

sys.path.insert(0, str(ROOT / "yade-scripts"))
import fluid  # noqa: E402  (plain numpy)


def random_fractal(level, keep, rng):
    """Each occupied pixel becomes a 3 x 3 block with `keep` of its 9 sub-squares occupied, at random:
    exact dimension ln(keep) / ln 3 (keep = 8: a random Sierpinski carpet, ln 8 / ln 3)."""
    c = np.ones((1, 1), bool)
    for _ in range(level):
        n = c.shape[0]
        blocks = (rng.random((n, n, 9)).argsort(axis=2) < keep).reshape(n, n, 3, 3).transpose(0, 2, 1, 3).reshape(3 * n, 3 * n)
        c = np.repeat(np.repeat(c, 3, 0), 3, 1) & blocks
    return c


@pytest.mark.parametrize("keep", [8, 5])
def test_the_scattering_slope_gives_the_dimension_of_a_random_fractal(keep):
    rng = np.random.default_rng(keep)
    chis = [random_fractal(6, keep, rng) for _ in range(6)]
    size = chis[0].shape[0]  # 729 pixels of unit size
    k, _, _ = scattering.intensity(chis[0], (size, size), bins_per_decade=8)
    i = np.mean([scattering.intensity(c, (size, size), bins_per_decade=8)[1] for c in chis], axis=0)
    exact = np.log(keep) / np.log(3)
    assert scattering.slope(k, i, 2 * np.pi / 243, 2 * np.pi / 9) == pytest.approx(exact, abs=0.05)
    # the box-counting dimension, measured independently, on boxes of 3^j pixels
    assert scattering.box_counting(chis[0], [3, 9, 27, 81]) == pytest.approx(exact, abs=0.02)


def test_an_aggregate_of_disks_is_built_touching_and_obeys_its_mass_radius_relation():
    x = aggregate.aggregate(7, 1.5, 1.3, np.random.default_rng(3))  # 256 disks of diameter 1
    pairs = cKDTree(x).query_pairs(1 + 1e-9, output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    assert d.min() > 1 - 1e-9  # no overlap: every pair within a diameter is a contact
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(x), len(x)))
    assert connected_components(graph, directed=False)[0] == 1  # one cluster, held by its contacts
    assert np.sqrt(aggregate._gyration2(x)) == pytest.approx(0.5 * (256 / 1.3) ** (1 / 1.5), rel=1e-9)
    half = x[:128]  # the first of the two clusters of the last merge obeys it too
    assert np.sqrt(aggregate._gyration2(half)) == pytest.approx(0.5 * (128 / 1.3) ** (1 / 1.5), rel=1e-9)


def test_the_scattering_slope_and_box_counting_give_an_aggregates_dimension_back():
    """8192 disks, d_F = 1.5 (the paper's type 2 aggregates: 1.52).  Over seeds 11-14 box counting gave
    1.445-1.461 and the slope from R_g / 2 to 2 a 1.477-1.510, to a (the report's window) 1.507-1.532."""
    d_f = 1.5
    x = aggregate.aggregate(12, d_f, 1.3, np.random.default_rng(11))
    rg = np.sqrt(aggregate._gyration2(x))
    side = 64 * np.ceil(1.25 * np.ptp(x, axis=0).max() / 64)  # room around the cluster, in a periodic cell
    cell = np.array([side, side])
    chi = scattering.indicator(x - x.mean(axis=0) + side / 2, np.full(len(x), 0.5), cell, 0.25)
    boxes = scattering.box_counting(chi, [8, 16, 32, 64])  # boxes of 2 a to 16 a
    k, i, _ = scattering.intensity(chi, cell, bins_per_decade=8)
    fractal_range = scattering.slope(k, i, 2 * np.pi / (rg / 2), 2 * np.pi / 2)
    report_window = scattering.slope(k, i, 2 * np.pi / (rg / 2), 2 * np.pi)
    assert boxes == pytest.approx(d_f, abs=0.05)
    assert fractal_range == pytest.approx(boxes, abs=0.05)
    assert fractal_range == pytest.approx(d_f, abs=0.05)
    assert report_window == pytest.approx(d_f, abs=0.05)


def test_a_homogeneous_fluid_scatters_flat_at_small_k_and_the_grid_does_not_matter():
    f = fluid.hard_disk_fluid(1400, 0.36, np.random.default_rng(4))
    cell = np.asarray(f.box, float)
    k, i, _ = scattering.intensity(scattering.indicator(f.positions, f.radii, cell, 0.1), cell)
    small = k < 2 * np.pi / 5  # wavelengths beyond five grains
    assert abs(scattering.slope(k, i, k[small].min(), k[small].max())) < 0.35
    # the default grid (a / 20) against one twice as fine, at the k used for d_F and xi (below 2 pi / a)
    k1, i1, _ = scattering.intensity(scattering.indicator(f.positions, f.radii, cell, 0.05), cell)
    k2, i2, _ = scattering.intensity(scattering.indicator(f.positions, f.radii, cell, 0.025), cell)
    used = k1 < 2 * np.pi
    assert np.allclose(i2[: used.sum()], i1[used], rtol=0.05)


@pytest.mark.parametrize("xi, d_f", [(12.0, 1.52), (40.0, 2.3), (80.0, 1.9)])
def test_the_crossover_fit_gives_back_the_xi_and_d_f_of_a_fisher_burford_intensity(xi, d_f):
    """I(k) = I0 [1 + (k xi / (2 pi))^2]^(-d_F / 2) on 30 log-spaced k from 2 pi / (200 a) to 2 pi / a, with 5 %
    log-normal noise: the fit finds xi and d_F back within three of its standard errors, 5 % and 0.03."""
    k = np.logspace(np.log10(2 * np.pi / 200), np.log10(2 * np.pi), 30)
    i = 3.0 * (1 + (k * xi / (2 * np.pi)) ** 2) ** (-d_f / 2) * np.exp(0.05 * np.random.default_rng(1).standard_normal(30))
    fit = scattering.fit_crossover(k, i, 2 * np.pi)
    assert abs(fit["xi"] - xi) < min(3 * fit["xi_err"], 0.05 * xi)
    assert abs(fit["d_f"] - d_f) < min(3 * fit["d_f_err"], 0.03)


def test_a_crossover_fit_below_the_grain_gives_no_fractal_range_and_no_xi(monkeypatch):
    """Dense states can fit I(k) with xi far below a grid spacing (t2RR-s5 at P* = 5.6: xi = 3e-11 a) and 0.5 < d_F
    < 2.5: there is then no k between 2 pi / xi and 2 pi / a to measure d_F on, and that xi is no blob size."""
    f = fluid.hard_disk_fluid(300, 0.36, np.random.default_rng(5))
    s = State(dict(pos=np.asarray(f.positions, float), radius=np.asarray(f.radii, float), cell=np.asarray(f.box, float)), {})
    monkeypatch.setattr(scattering, "fit_crossover", lambda k, i, k_hi: dict(i0=1.0, xi=3e-11, d_f=1.5, xi_err=0.0, d_f_err=0.0))
    out = scattering.of_state(s)
    assert "fewer than three k bins" in out["error"]
    assert not {"xi", "d_f", "d_f_slope"} & set(out)


def test_pores_are_closed_at_contacts_and_narrow_gaps_and_their_radii_of_gyration_exact():
    # a ring of 16 disks with gaps of 0.15 a around a central void, in a cell that leaves an outer void
    n, r, gap = 16, 0.5, 0.15
    ring = (2 * r + gap) / (2 * np.sin(np.pi / n))
    ang = 2 * np.pi * np.arange(n) / n
    cell = np.array([12.0, 12.0])
    pos = cell / 2 + ring * np.column_stack([np.cos(ang), np.sin(ang)])
    s = State(dict(pos=pos, radius=np.full(n, r), cell=cell), {})
    assert pores.of_state(s, spacing=0.025, dilation=0.0)["pores"] == 1  # the void leaks through the gaps
    closed = pores.of_state(s, spacing=0.025, dilation=0.1)  # closes gaps below 0.2 a
    assert closed["pores"] == 2 and closed["spanning"] == 1  # the inner pore, and the outer void wrapping the cell
    inner_rg = closed["xi_prime"]
    assert inner_rg == pytest.approx((ring - r - 0.1) / np.sqrt(2), rel=0.05)  # about a disk's: R / sqrt 2
    # square pores of side 5 and 7 pixels, one across the periodic boundary: Rg^2 = (s^2 - 1) / 6 pixels^2
    void = np.zeros((40, 30), bool)
    void[10:15, 10:15] = True
    void[-3:, 20:27] = void[:4, 20:27] = True
    labels, count = pores.periodic_labels(void)
    area, rg = pores.gyration(labels, count, (0.5, 0.5))
    assert count == 2
    assert sorted(area) == [25 * 0.25, 49 * 0.25]
    assert sorted(rg) == pytest.approx([0.5 * np.sqrt(24 / 6), 0.5 * np.sqrt(48 / 6)])
    # a 3 x 3 square across both periodic edges (the cell's corner), and a band along every row: spanning
    void = np.zeros((20, 16), bool)
    void[np.ix_([19, 0, 1], [15, 0, 1])] = True
    void[:, 6:8] = True
    labels, count = pores.periodic_labels(void)
    area, rg = pores.gyration(labels, count, (0.5, 0.25))
    corner = labels[0, 0] - 1
    assert count == 2 and area[corner] == 9 * 0.125
    assert rg[corner] == pytest.approx(np.sqrt(8 / 12 * (0.5 ** 2 + 0.25 ** 2)))
    assert np.isnan(rg[1 - corner])


def test_the_geometry_cache_holds_each_states_measures_and_recomputes_them_when_the_file_changes(tmp_path, monkeypatch):
    """A sample folder with two state files (hard-disk fluids of 300 disks) and a stage without one: the cache's
    entries are scattering.of_state's and pores.of_state's of each file; a second update reads them without measuring;
    a rewritten state file is measured again, and a stage no longer asked for leaves the cache."""
    import geometry_table
    from synthetic import save

    (tmp_path / "states").mkdir()
    fluids = {}
    for seed, stage in ((1, "00-load-p0.01"), (2, "01-load-p0.01334")):
        f = fluid.hard_disk_fluid(300, 0.36, np.random.default_rng(seed))
        fluids[stage] = State(dict(pos=np.asarray(f.positions, float), radius=np.asarray(f.radii, float), cell=np.asarray(f.box, float),
                                   ids=np.zeros((0, 2), int), contact=np.zeros(0, bool)), {})
        save(fluids[stage], tmp_path / "states" / f"{stage}.npz")
    stages = ["00-load-p0.01", "01-load-p0.01334", "02-load-p0.01778"]
    got = geometry_table.update(tmp_path, stages)
    assert sorted(got) == stages[:2]
    for stage, s in fluids.items():
        sc, po = scattering.of_state(s), pores.of_state(s)
        assert np.allclose(got[stage]["i"], sc["i"]) and np.allclose(got[stage]["k"], sc["k"])
        assert got[stage]["xi_prime"] == pytest.approx(po["xi_prime"]) and got[stage]["pores"] == po["pores"]
        assert got[stage]["note"] == sc.get("error", "")

    def unmeasured(s):
        raise AssertionError("measured again")
    monkeypatch.setattr(geometry_table, "measure", unmeasured)
    assert json.dumps(geometry_table.update(tmp_path, stages)) == json.dumps(got)  # from the cache (nan != nan: as text)
    save(fluids["00-load-p0.01"], tmp_path / "states" / "01-load-p0.01334.npz")  # another state in that file
    with pytest.raises(AssertionError, match="measured again"):
        geometry_table.update(tmp_path, stages)
    monkeypatch.undo()
    again = geometry_table.update(tmp_path, stages[1:])
    assert list(again) == ["01-load-p0.01334"] and np.allclose(again["01-load-p0.01334"]["i"], got["00-load-p0.01"]["i"])
    assert list(json.loads((tmp_path / geometry_table.CACHE).read_text())) == ["01-load-p0.01334"]
