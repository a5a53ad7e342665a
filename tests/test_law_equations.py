"""The plain equations of the law (CohPowderLaw.*) against formulas written out independently."""
import math

import numpy as np
import pytest
from yade.wrapper import CohPowderLaw

from params import ContactLaw, ParameterError

KN, F0, D0 = 1e5, 1.0, 1e-3


def expected_static_normal_force(h):
    """Section II B: -K_N h - F0 in contact; -F0 (1 - h/D0) up to D0; 0 beyond."""
    if h < 0:
        return -KN * h - F0
    if h < D0:
        return -F0 * (1 - h / D0)
    return 0.0


@pytest.mark.parametrize("h", np.concatenate([np.linspace(-3e-4, -1e-12, 25), np.linspace(0, 1.2e-3, 25)]))
def test_static_normal_force_matches_the_paper_on_both_branches(h):
    el, ad, vi = CohPowderLaw.normalForce(h, 0.0, KN, F0, D0, 0.0)
    assert el + ad + vi == pytest.approx(expected_static_normal_force(h), rel=1e-12, abs=1e-12)
    assert el >= 0 and -F0 <= ad <= 0 and vi == 0


def test_normal_force_is_continuous_at_contact_and_at_the_range():
    assert sum(CohPowderLaw.normalForce(-1e-15, 0, KN, F0, D0, 0)) == pytest.approx(-F0, abs=1e-9)  # pull-off force
    assert sum(CohPowderLaw.normalForce(+1e-15, 0, KN, F0, D0, 0)) == pytest.approx(-F0, abs=1e-9)
    assert sum(CohPowderLaw.normalForce(D0 * (1 - 1e-12), 0, KN, F0, D0, 0)) == pytest.approx(0, abs=1e-9)
    el, _, _ = CohPowderLaw.normalForce(-F0 / KN, 0, KN, F0, D0, 0)
    assert el == pytest.approx(F0)  # equilibrium overlap h0 = F0 / K_N


def test_viscous_force_acts_only_in_contact_and_opposes_the_gap_rate():
    cn = 7.0
    assert CohPowderLaw.normalForce(-1e-5, 0.2, KN, F0, D0, cn)[2] == pytest.approx(-cn * 0.2)
    assert CohPowderLaw.normalForce(-1e-5, -0.2, KN, F0, D0, cn)[2] == pytest.approx(cn * 0.2)
    assert CohPowderLaw.normalForce(+1e-5, 0.2, KN, F0, D0, cn)[2] == 0


@pytest.mark.parametrize("e_n", [0.015, 0.1, 0.5, 0.9, 1.0])
def test_damping_coefficient_gives_the_damped_oscillator_restitution(e_n):
    m, k = 0.5, 1e5
    c = CohPowderLaw.dampingCoefficient(e_n, m, k)
    zeta = c / (2 * math.sqrt(m * k))
    # x'' + 2 zeta w x' + w^2 x = 0 from x = 0: back at x = 0 after pi / w_d, velocity ratio exp(-zeta pi / sqrt(1 - zeta^2))
    assert math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)) == pytest.approx(e_n, rel=1e-12)


def test_spring_slider_is_linear_then_saturates_at_the_bound_with_its_sign():
    kt, mu, fne = 1e5, 0.5, 3.0
    t, total = 0.0, 0.0
    for _ in range(100):
        t, sliding = CohPowderLaw.tangentialForce(t, kt, 1e-6, mu, fne)
        total += 1e-6
        if kt * total <= mu * fne:
            assert t == pytest.approx(-kt * total) and not sliding
        else:
            assert t == pytest.approx(-mu * fne) and sliding
    t, sliding = CohPowderLaw.tangentialForce(t, kt, -1e-6, mu, fne)  # unloading is elastic at once
    assert t == pytest.approx(-mu * fne + kt * 1e-6) and not sliding
    assert CohPowderLaw.tangentialForce(0.0, kt, 1e-3, mu, 0.0) == (0.0, True)  # no elastic force, no friction
    assert CohPowderLaw.rollingMoment(0.0, 10.0, 1e-3, 0.005, 2.0)[0] == pytest.approx(-0.01)  # |Gamma| <= mu_R F_N^e
    assert CohPowderLaw.rollingMoment(0.0, 10.0, 1e-5, 0.005, 2.0)[0] == pytest.approx(-1e-4)


@pytest.mark.parametrize("law", [ContactLaw(), ContactLaw(mur_over_a=0.005), ContactLaw.with_rolling_length(1.0), ContactLaw(cohesive=False, kappa=1e7)])
def test_time_step_rule_is_the_same_in_python_and_in_the_plugin(law):
    v = law.material_values()
    r_min = 0.25
    m_min = v["density"] * math.pi * r_min**2
    assert law.time_step(0.1, r_min) == pytest.approx(CohPowderLaw.timeStep(0.1, m_min, r_min, v["kn"], v["kt"], v["kr"]), rel=1e-12)


def test_large_rolling_stiffness_shrinks_the_time_step_several_times():
    plain, large = ContactLaw(), ContactLaw.with_rolling_length(1.0)  # K_R = K_N a^2
    ratio = plain.time_step(0.1, 0.25) / large.time_step(0.1, 0.25)
    assert ratio == pytest.approx(math.sqrt(32 / 3))  # 2 K_R / r_min^2 = 32 K_N against 3 K_T


@pytest.mark.parametrize("bad", [dict(e_n=0), dict(e_n=1.5), dict(mu=-1), dict(kappa=0), dict(d0_over_a=0), dict(mur_over_a=-0.1)])
def test_out_of_range_parameters_are_refused(bad):
    with pytest.raises(ParameterError):
        ContactLaw(**bad)


@pytest.mark.parametrize("bad", [dict(eN=0.0), dict(eN=1.2), dict(kn=-1.0), dict(d0=0.0), dict(muR=-1.0), dict(density=0.0)])
def test_the_material_refuses_out_of_range_values(bad):
    from yade.wrapper import CohPowderMat

    with pytest.raises(Exception, match="CohPowderMat"):
        CohPowderMat(**bad)
