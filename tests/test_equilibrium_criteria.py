"""The equilibrium criteria of section II D 1 flag a state that violates each one."""
import numpy as np
import pytest

from equilibrium import Tolerances, force_scale, residuals

N = 50


def balanced(pressure=0.5, f0=1.0):
    return dict(forces=np.zeros((N, 2)), moments=np.zeros(N), stress_diagonal=(pressure, pressure), pressure=pressure, kinetic_per_grain=0.0, f0=f0)


def test_force_scale_is_the_larger_of_adhesion_and_pressure_force():
    assert force_scale(1.0, 0.01) == 1.0
    assert force_scale(1.0, 13.3) == 13.3
    assert force_scale(0.0, 1e-5) == 1e-5  # cohesionless: F1 = P a


def test_a_balanced_state_is_equilibrated():
    assert residuals(**balanced()).equilibrated()


@pytest.mark.parametrize("pressure,f0", [(0.01, 1.0), (13.33, 1.0), (1e-5, 0.0)])
@pytest.mark.parametrize("criterion", ["force", "moment", "stress", "kinetic"])
def test_each_criterion_flags_a_violation_just_above_its_tolerance(criterion, pressure, f0):
    f1 = max(f0, pressure)
    tol = Tolerances()
    state = balanced(pressure, f0)
    for factor, expected in ((0.9, True), (1.1, False)):
        s = dict(state)
        if criterion == "force":
            s["forces"] = state["forces"].copy()
            s["forces"][7] = factor * tol.force * f1 * np.array([0.6, 0.8])  # |F| along a diagonal
        elif criterion == "moment":
            s["moments"] = state["moments"].copy()
            s["moments"][3] = -factor * tol.moment * f1
        elif criterion == "stress":
            s["stress_diagonal"] = (pressure, pressure - factor * tol.stress * f1)
        else:
            s["kinetic_per_grain"] = factor * tol.kinetic * f1
        r = residuals(**s)
        assert r.equilibrated() is expected, (criterion, factor, r.ratios())
        assert r.ratios()[criterion] == pytest.approx(factor)
