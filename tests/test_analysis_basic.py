"""Coordination split, rattlers and the report on hand-built inputs whose answers are known."""
import dataclasses
import json

import numpy as np
import pandas as pd
import pytest

import consolidation
import coordination
import report
from params import ContactLaw, Preparation
from samples import load_samples
from state import State
from test_report_structure import summary_row, write_sample


def chain_state(fn, contact=None):
    """A ring of len(fn) disks, pair k joining disks k and k+1 (mod n), normal forces fn."""
    n = len(fn)
    ids = np.array([[k, (k + 1) % n] for k in range(n)])
    fn = np.asarray(fn, dtype=float)
    arrays = dict(radius=np.full(n, 0.5), ids=ids, fn_elastic=np.where(fn > 0, fn, 0.0) + 1.0, fn_adhesive=np.full(n, -1.0) + np.where(fn < 0, fn, 0.0),
                  fn_viscous=np.zeros(n), contact=np.ones(n, bool) if contact is None else np.asarray(contact))
    return State(arrays, {})


def test_coordination_splits_by_the_sign_of_the_total_normal_force():
    s = chain_state([0.5, -0.2, 1e-7, 2.0], contact=[True, False, True, True])
    z = coordination.split(s, f1=1.0)
    assert z == dict(z=2.0, z_plus=1.0, z_minus=0.5, z_zero=0.5, n_distant=1)


def test_contacts_unbearable_without_adhesion_break_the_coulomb_or_rolling_bound_on_their_total_force():
    """Section III E: with F0 = 0 at fixed forces, N is all elastic; |T| <= mu N, |Gamma_R| <= mu_R N, N >= 0."""
    import forces

    # N = 2, 0.5, -0.5 (F_N^e = N + F0), and a distant attraction that is no contact
    s = chain_state([2.0, 0.5, -0.5, -0.3], contact=[True, True, True, False])
    arrays = dict(s.arrays, ft=np.array([0.9, 0.3, 0.0, 0.0]), ft_viscous=np.zeros(4), rolling_moment=np.array([0.011, 0.001, 0.0, 0.0]))
    # mu F_N^e = 1.5, 0.75: all bearable with adhesion; without it the bounds are mu N = 1, 0.25 and mu_R N = 0.01, 0.0025
    u = forces.unbearable_without_adhesion(State(arrays, {}), mu=0.5, mu_r=0.005)
    assert u == dict(contacts=3, tensile=1 / 3, sliding=1 / 3, rolling=1 / 3, any=1.0)
    arrays["ft"] = np.array([0.9, 0.2, 0.0, 0.0])  # within mu N = 0.25 now: the second contact slides no more
    arrays["rolling_moment"] = np.array([0.009, 0.001, 0.0, 0.0])
    assert forces.unbearable_without_adhesion(State(arrays, {}), mu=0.5, mu_r=0.005)["any"] == pytest.approx(1 / 3)


def test_rattlers_are_removed_recursively():
    # a triangle 0-1-2 (the backbone) with a dangling chain 2-3-4 and a disk 5 with one contact on 4
    ids = np.array([[0, 1], [1, 2], [2, 0], [2, 3], [3, 4], [4, 5]])
    r = coordination.rattlers(ids, np.ones(len(ids), bool), 6)
    assert list(np.flatnonzero(r)) == [3, 4, 5]  # 5 first, then 4, then 3
    # a contact that carries no force does not count
    carrying = np.array([True, True, False, True, True, True])
    assert coordination.rattlers(ids, carrying, 6).all()


def test_backbone_coordination_is_z_over_one_minus_x0():
    s = chain_state([1.0] * 6)  # a ring: everyone has two carrying contacts, no rattler
    b = coordination.backbone(s, f1=1.0)
    assert b == dict(x0=0.0, z_star=2.0)


def test_deviation_uses_combined_error_bars_or_says_there_is_none():
    assert report.deviation(0.53, 0.006, 0.524, 0.008) == "+0.6 sigma"
    assert report.deviation(0.53, None, 0.524, 0.008) == "+0.006 (no combined error bar)"
    assert report.deviation(float("nan"), None, 0.524, 0.008) == "missing"


def test_the_report_shows_missing_runs_as_missing_and_never_mixes_sample_sizes(tmp_path):
    row = dict(stage="00-load-p0.01", parent="prep-p0", branch="load", pressure=0.01, p_star=0.01, p_over_kn=1e-7, f0=1.0, phi=0.53, z=3.02,
               z_contacts=3.0, n_distant=10, res_force=5e-6, res_moment=1e-7, res_stress=1e-7, res_kinetic=1e-9, f1=1.0, equilibrated=True,
               steps=1000, sim_time=10.0, wall_time_s=5.0, iter=1000, cell_l1=40.0, cell_l2=40.0, git="abc", yade="2025.2.0", threads=1)
    for name, n, phi in (("t2RR", 1400, 0.53), ("t2RR-small", 300, 0.60)):
        sample = tmp_path / "series" / name
        (sample / "states").mkdir(parents=True)
        params = dict(description=name, law=dataclasses.asdict(ContactLaw(mur_over_a=0.005)), preparation=dict(kind="type2", n=n, seed=1, v0_over_vstar=9.5),
                      loading=dict(program="consolidation"))
        (sample / "parameters.json").write_text(json.dumps(params))
        (sample / "stages.json").write_text(json.dumps([{"stage": s} for s in ("prep-aggregated", "prep-p0", "00-load-p0.01", "01-load-p0.01334")]))
        pd.DataFrame([dict(row, phi=phi)]).to_csv(sample / "summary.csv", index=False)
    text = report.build(tmp_path, tmp_path / "report").read_text()
    assert "| type 2 (P* = 0.01) | yes | 1400 | 1 | 0.530 (one sample) | 0.524 +- 0.008 | +0.006 (no combined error bar) | 3.02 | 3.0 |" in text
    assert "| type 2 (P* = 0.01) | yes | 300 | 1 | 0.600 (one sample) | 0.524 +- 0.008 |" in text  # its own row, not averaged in
    assert "| type 1 (P* = 0.01) | no | 1400 | 0 | missing | 0.723 +- 0.001 | missing |" in text
    assert "| type 1 (P* = 0.01) | no | 300 |" not in text  # other sizes only where they have samples
    assert "| 1 / 4 |" in text  # one stage done of four planned
    assert "at N = 1400 after the full cycle to P* = 13.33 and back: missing (no finished cycle yet)" in text
    # the glance at the top takes the paper's N only, with the same numbers as Table II
    assert "| Phi, type 2 (P* = 0.01), with RR | 0.524 +- 0.008 | 0.530 | - | 1 | +0.006 (no combined error bar) | Table II |" in text
    assert "| Phi, type 1 (P* = 0.01), without RR | 0.723 +- 0.001 | missing | - | 0 | missing | Table II |" in text
    assert "| lambda of Eq. 11, mu_R/a = 0.005 | 0.194 +- 0.004 | missing | - | 0 | missing | Table III |" in text
    assert text.index("## The paper's numbers at a glance") < text.index("## Table II")
    assert (tmp_path / "report" / "phi_vs_pressure.png").is_file()


def write_consolidation_sample(root, name, p, inv_phi):
    """A type 2 sample with RR (mu_R/a = 0.005, N = 1400) under root/series/name whose loading states are at P* = p
    with 1/Phi = inv_phi."""
    sample = root / "series" / name
    sample.mkdir(parents=True)
    params = dict(description=name, law=dataclasses.asdict(ContactLaw(mur_over_a=0.005)), preparation=dict(kind="type2", n=1400, seed=1, v0_over_vstar=9.5),
                  loading=dict(program="consolidation"))
    (sample / "parameters.json").write_text(json.dumps(params))
    rows = [dict(stage=f"{k:02d}-load-p{q:.4g}", parent="", branch="load", pressure=q, p_star=q, p_over_kn=q / 1e5, f0=1.0,
                 phi=1 / y, z=3.0, z_contacts=3.0, n_distant=0, res_force=0, res_moment=0, res_stress=0,
                 res_kinetic=0, f1=max(1.0, q), equilibrated=True, steps=1, sim_time=1.0, wall_time_s=1.0, iter=k, cell_l1=40.0, cell_l2=40.0,
                 git="abc", yade="2025.2.0", threads=1)
            for k, (q, y) in enumerate(zip(p, inv_phi))]
    pd.DataFrame(rows).to_csv(sample / "summary.csv", index=False)


def test_the_report_fits_eq11_to_a_consolidation_curve(tmp_path):
    import consolidation as cons

    p = 0.01 * 10 ** (np.arange(26) / 8)
    truth = dict(phi0=0.515, lam=0.194, alpha=1.08, p1=0.900, p0=0.0316)
    for name, offset in (("synthetic", 0.0), ("shifted", 0.004)):  # two samples, 1/Phi shifted by 0.004
        write_consolidation_sample(tmp_path, name, p, cons.eq11(p, **truth) + offset)
    text = report.build(tmp_path, tmp_path / "report").read_text()
    line = next(l for l in text.splitlines() if l.startswith("| synthetic | 0.005 |"))
    cells = [c.strip() for c in line.split("|")]
    assert cells[4].startswith("0.194") and cells[8].startswith("0.774")  # lambda and Phi_max recovered
    mean = next(l for l in text.splitlines() if l.startswith("| mean of 2 samples"))
    cells = [c.strip() for c in mean.split("|")]
    lam, lam_err = (float(x) for x in cells[4].split("+-"))
    assert lam == pytest.approx(0.194, abs=1e-3) and lam_err < 1e-3  # a uniform shift of 1/Phi leaves lambda alone
    phi0, phi0_err = (float(x) for x in cells[7].split("+-"))
    assert phi0 == pytest.approx(1 / (1 / 0.515 + 0.002), abs=6e-4) and 0 < phi0_err < 2e-3  # printed to 3 digits
    assert "| missing | 0 | 0 | missing |" in text  # no sample without RR
    # the glance: the mean fit's parameters, those of the curves' truth (a uniform shift of 1/Phi moves Phi0 and Phi_max
    # only), no deviation from the paper's Table III, whose values the truth has
    glance = {c[1]: c for c in ([x.strip() for x in l.split("|")] for l in text.splitlines()) if len(c) > 7 and c[7] == "Table III"}
    for quantity, value, tolerance in (("lambda", 0.194, 1e-3), ("alpha", 1.08, 0.01), ("P1*", 0.900, 0.01)):
        cells = glance[f"{quantity} of Eq. 11, mu_R/a = 0.005"]
        assert float(cells[3].split("+-")[0]) == pytest.approx(value, abs=tolerance)
        assert cells[4] == "bootstrap over 2 samples" and cells[5] == "2"
        assert cells[6].endswith(" sigma") and abs(float(cells[6].split()[0])) < 0.3
    assert glance["lambda of Eq. 11, mu_R/a = 0.005"][3] == f"{lam:.3f} +- {lam_err:.3f}"  # Table III's mean row
    assert glance["lambda of Eq. 11, mu_R/a = 0"][3] == "missing"


def test_the_mean_eq11_fit_takes_every_complete_loading_branch_even_one_undetermined_alone(tmp_path):
    """Three complete branches whose mean 1/Phi is Eq. 11 with Table III's RR values: one a straight line in ln P*
    (Eq. 9 alone, which leaves Eq. 11's P1* free), two that make up the mean.  The mean fit takes all three and finds
    the truth; without the straight line it would fit the other two's mean, whose lambda is not the truth's.  A fourth
    sample, under way (its first 12 pressures), waits."""
    import consolidation as cons

    p = 0.01 * 10 ** (np.arange(26) / 8)
    truth = dict(phi0=0.515, lam=0.194, alpha=1.08, p1=0.900, p0=0.0316)
    line = cons.eq9(p, 0.515, 0.12, 0.0316)
    rest = (3 * cons.eq11(p, **truth) - line) / 2
    for name, inv_phi in (("a-underway", rest[:12]), ("line", line), ("plus", rest + 0.003), ("minus", rest - 0.003)):
        write_consolidation_sample(tmp_path, name, p[:len(inv_phi)], inv_phi)
    every = report.load_samples(tmp_path)
    samples, (count, b) = report.table_iii_fits(every)[0.005]
    alone = {e.label: e for e in samples}
    assert alone["line"].fit is None and alone["plus"].fit is not None
    assert len(alone["a-underway"].pts) == 8  # its P* >= P0* = 0.0316: enough for a fit of its own, not for the mean
    assert count == 3 and b["points"] == 22
    assert b["fit"].lam == pytest.approx(truth["lam"], abs=1e-6) and b["fit"].p1 == pytest.approx(truth["p1"], rel=1e-4)
    two = cons.fit_eq11(alone["plus"].pts.p_star.values, 1 / rest[4:], 0.0316)  # the mean of "plus" and "minus"
    assert abs(two.lam - truth["lam"]) > 0.01


def test_the_glance_averages_eq8_over_the_cohesionless_samples_of_the_paper_n():
    """Two samples whose z*(P/K_N) follow Eq. 8 with the paper's with-RR loading values, plus a small noise: the
    glance's mean fits are those values, and so are its curves at both ends of the loading; a sample of another N and
    one not fitted are left out."""
    p = 1e-5 * 10 ** (np.arange(18) / 8)
    truth = dict(z0_star=3.031, k=3.5, beta=0.34)
    rng = np.random.default_rng(3)
    fits = [coordination.fit_eq8(p, coordination.eq8(p, *truth.values()) + rng.normal(0, 1e-4, len(p))) for _ in range(2)]
    eq8 = [dict(sample=f"freeRR-s{k}", n=1400, rr=True, branch="load", points=len(p), fit=f, why="") for k, f in enumerate(fits)]
    eq8 += [dict(sample="freeRR-small", n=300, rr=True, branch="load", points=len(p), fit=dict(z0_star=9.0, k=9.0, beta=9.0), why=""),
            dict(sample="freeRR-s9", n=1400, rr=True, branch="load", points=3, fit=None, why="missing (fewer than 5 states)")]
    rows = {c[1]: c for c in ([x.strip() for x in l.split("|")] for l in report.glance([], pd.DataFrame(), {}, eq8, [], pd.DataFrame())) if len(c) > 7}
    for quantity, key, tolerance in (("z0*", "z0_star", 1e-3), ("K", "k", 0.05), ("beta", "beta", 0.01)):
        cells = rows[f"{quantity} of Eq. 8, cohesionless with RR, loading"]
        mean, spread = (float(x) for x in cells[3].split("+-"))
        assert mean == pytest.approx(truth[key], abs=tolerance)
        assert spread == pytest.approx(abs(fits[0][key] - fits[1][key]) / np.sqrt(2), abs=10 ** -(2 if key != "z0_star" else 3))
        assert cells[4] == "spread over samples" and cells[5] == "2"
    for p_over_kn in report.EQ8_PRESSURES:  # the curves: the paper's Eq. 8 against the mean of the two fits, at both ends
        cells = rows[f"z* of Eq. 8 at P/K_N = {p_over_kn:g}, cohesionless with RR, loading"]
        assert float(cells[2]) == pytest.approx(coordination.eq8(p_over_kn, *truth.values()), abs=5e-4)
        assert float(cells[3].split("+-")[0]) == pytest.approx(float(cells[2]), abs=1e-3) and cells[5] == "2"
    assert rows["z* of Eq. 8 at P/K_N = 1e-05, cohesionless without RR, loading"][3] == "missing"
    assert rows["z0* of Eq. 8, cohesionless without RR, loading"][3] == "missing"
    assert rows["dPhi (%) from P* = 0.177 to 0.237, type 2, mu_R/a = 0.005"][3] == "missing"


def test_within_cached_a_state_file_is_read_once_and_again_once_rewritten(tmp_path):
    """state.cached: the report's sections share one read of each file; a file rewritten since is read anew, and
    the arrays handed out are read-only, so that no section can change what the next one reads."""
    import os

    import state
    from synthetic import lattice_state, save

    path = tmp_path / "s.npz"
    a = lattice_state(n_side=4)
    save(a, path)
    assert state.load(path) is not state.load(path)  # outside cached(): read each time
    with state.cached():
        first = state.load(path)
        assert state.load(path) is first
        with pytest.raises(ValueError):
            first.pos[0, 0] = 1.0
        save(State(dict(a.arrays, pos=a.pos + 0.25), a.meta), path)
        os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 10**9))  # past the clock's granularity
        again = state.load(path)
        assert again is not first and np.allclose(again.pos, a.pos + 0.25)
        with state.cached(max_bytes=0):  # nested: the outer cache serves
            assert state.load(path) is again
    with state.cached(max_bytes=1):  # room for the last one read only
        state.load(path)
        other = tmp_path / "t.npz"
        save(a, other)
        kept = state.load(other)
        assert state.load(other) is kept
        state.load(path)  # drops other's
        assert state.load(other) is not kept


def test_the_glance_compares_the_consolidation_curve_with_the_papers_eq11_at_three_pressures(tmp_path):
    """Two type 2 samples with mu_R/a = 0.005 whose Phi lies 0.01 above and below the paper's Eq. 11 at P* = 0.1, 1
    and 13.34: the glance's mean is Eq. 11's Phi, its spread 0.01 sqrt(2); no sample without RR: missing."""
    curve = {p: 1.0 / float(consolidation.eq11(p, **report.eq11_of("mu_R/a=0.005"))) for p in report.EQ11_PRESSURES}
    for name, shift in (("a", 0.01), ("b", -0.01)):
        rows = [summary_row(f"{k:02d}-load-p{p:.4g}", p, curve[p] + shift) for k, p in enumerate(report.EQ11_PRESSURES)]
        write_sample(tmp_path / "series" / name, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=1400), rows, {})
    rows = {c[1]: c for c in ([x.strip() for x in l.split("|")] for l in report.glance_eq11_curve(load_samples(tmp_path)))}
    for p in report.EQ11_PRESSURES:
        cells = rows[f"Phi at P* = {p:g} (loading), type 2, mu_R/a = 0.005"]
        assert cells[2] == f"{curve[p]:.4f}" and cells[3] == f"{curve[p]:.4f} +- {0.01 * np.sqrt(2):.4f}" and cells[5] == "2"
    assert rows["Phi at P* = 1 (loading), type 2, mu_R/a = 0"][3] == "missing"
