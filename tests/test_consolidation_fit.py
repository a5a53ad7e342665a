"""Eqs. 9-11 of the paper: the crossover, Table III's consistency, and a fit that recovers its parameters."""
import numpy as np
import pytest

import consolidation as cons
import jumps

#: Table III, mu_R / a = 0.005 (P1* from its caption)
RR = dict(phi0=0.515, lam=0.194, alpha=1.08, p1=0.900, p0=0.0316)


def test_eq11_joins_eq9_at_low_pressure_and_eq10_at_high_pressure():
    p = 1e-3
    assert cons.eq11(p, **RR) == pytest.approx(cons.eq9(p, RR["phi0"], RR["lam"], RR["p0"]), abs=1e-12)
    high = 1e4
    phimax = cons.phi_max(RR["phi0"], RR["lam"], RR["p1"], RR["p0"])
    a = cons.amplitude(RR["lam"], RR["alpha"], RR["p1"])
    assert cons.eq11(high, **RR) == pytest.approx(1 / phimax + a / high ** RR["alpha"], rel=1e-9)


def test_table_iii_phi_max_follows_from_the_other_parameters():
    # the corrected relation: 1/Phi_max = 1/Phi0 - lambda ln(P1*/P0*)
    assert cons.phi_max(0.469, 0.349, 0.271, 0.0237) == pytest.approx(0.7808, abs=0.001)
    assert cons.phi_max(0.515, 0.194, 0.900, 0.0316) == pytest.approx(0.7745, abs=0.001)
    assert cons.phi_max(0.382, 0.25, 2.6, 0.0178) == pytest.approx(0.724, abs=0.006)  # 0.729: P1* = 2.6 +- 0.4 is rounded


def test_a_fit_to_noisy_synthetic_data_recovers_the_parameters():
    rng = np.random.default_rng(7)
    p = 0.0316 * 10 ** (np.arange(0, 23) / 8)  # the paper's ladder from P0* to 13.33
    phi = 1 / cons.eq11(p, **RR) + rng.normal(0, 5e-4, p.size)
    fit = cons.fit_eq11(p, phi, p0=RR["p0"])
    assert fit.lam == pytest.approx(RR["lam"], abs=3 * fit.errors["lam"] + 1e-3)
    assert fit.alpha == pytest.approx(RR["alpha"], abs=3 * fit.errors["alpha"] + 0.02)
    assert fit.phi0 == pytest.approx(RR["phi0"], abs=0.005)
    assert fit.phi_max == pytest.approx(0.7745, abs=0.003)


def test_eq9_fit_recovers_the_plasticity_index_of_a_straight_yield_locus():
    rng = np.random.default_rng(2)
    p = 0.0316 * 10 ** (np.arange(6) / 8)
    phi = 1 / (cons.eq9(p, 0.515, 0.194, 0.0316) + rng.normal(0, 1e-3, p.size))
    f = cons.fit_eq9(p, phi, 0.0316)
    assert f["lam"] == pytest.approx(0.194, abs=4 * f["lam_err"])
    assert f["phi0"] == pytest.approx(0.515, abs=4 * f["phi0_err"])
    assert f["lam_err"] < 0.02


# ---------------------------------------------------------------- strain jumps (section VI)

def test_step_strains_are_the_log_ratios_of_phi_within_the_range():
    p = [0.01, 0.02, 0.04, 0.08, 0.16]
    phi = [0.50, 0.50, 0.55, 0.66, 0.66]
    e = jumps.step_strains(p, phi, 0.02, 0.08)  # states at 0.02, 0.04, 0.08: two steps
    assert e == pytest.approx([np.log(1.1), np.log(1.2)], rel=1e-12)
    with pytest.raises(ValueError, match="must increase"):
        jumps.step_strains([0.01, 0.01], [0.5, 0.6], 0.0, 1.0)


def test_jerkiness_of_even_steps_and_of_a_single_jump():
    even = jumps.jerkiness([0.02] * 5)
    assert (even.largest_share, even.cv) == pytest.approx((0.2, 0.0), abs=1e-12)
    # all the strain S in one of k steps: mean S/k, population std S sqrt(k-1)/k, so cv = sqrt(k-1)
    one = jumps.jerkiness([0, 0, 0.3, 0, 0])
    assert (one.largest_share, one.cv, one.strain) == pytest.approx((1.0, 2.0, 0.3), rel=1e-12)
    with pytest.raises(ValueError, match="positive total"):
        jumps.jerkiness([0.0, 0.0])


def test_eq11s_smooth_steps_are_eq9s_far_below_p1():
    # P1* far above the ladder: the bracket of Eq. 11 is 1 and 1/Phi = 1/Phi0 - lambda ln(P*/P0*) (Eq. 9)
    fit = dict(RR, p1=1e9)
    p = 0.0316 * 10 ** (np.arange(0, 6) / 8)
    inv = 1 / fit["phi0"] - fit["lam"] * np.log(p / fit["p0"])
    assert jumps.smooth_steps(p, **fit) == pytest.approx(np.log(inv[:-1] / inv[1:]), rel=1e-9)


def test_a_loading_that_stops_in_regime_ii_leaves_eq11_undetermined():
    """Nine states on Eq. 9's straight line (1/Phi linear in ln P*, regime II) from P0* to 10 P0*: the crossover P1*
    to regime III is free, and the fit says so; the paper's whole ladder to 13.33 (the test above) constrains it."""
    rng = np.random.default_rng(1)
    p = 0.0178 * 10 ** (np.arange(9) / 8)
    phi = 1 / (cons.eq9(p, 0.386, 0.25, 0.0178) + rng.normal(0, 1e-4, p.size))
    assert not cons.fit_eq11(p, phi, p0=0.0178).determined
    p = 0.0316 * 10 ** (np.arange(0, 23) / 8)
    phi = 1 / cons.eq11(p, **RR) + rng.normal(0, 5e-4, p.size)
    assert cons.fit_eq11(p, phi, p0=RR["p0"]).determined
