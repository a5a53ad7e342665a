"""The compression programs of section II D 2 as explicit stage lists, and their parameters."""
import math

import pytest

from params import ContactLaw, Loading, ParameterError, Preparation, check_consistent, pressure_ladder
from study import stages
from table import Row


def names(law=ContactLaw(), prep=Preparation(), loading=Loading()):
    return [(s.name, s.parent, s.branch) for s in stages(Row(law, prep, loading, "x"))]


def test_the_papers_ladder_has_eight_steps_per_decade_up_to_13_33():
    ladder = pressure_ladder(0.01, 13.33)
    assert len(ladder) == 26 and ladder[0] == 0.01
    assert ladder[-1] == pytest.approx(13.335, rel=1e-4)
    assert all(b / a == pytest.approx(10 ** (1 / 8)) for a, b in zip(ladder, ladder[1:]))
    free = pressure_ladder(1e-5, 1.334e-3)
    assert len(free) == 18 and free[-1] == pytest.approx(1.3335e-3, rel=1e-4)


def test_type2_consolidation_aggregates_then_goes_up_and_back_down_the_same_steps():
    st = names()
    assert [s[0] for s in st[:3]] == ["prep-aggregated", "prep-p0", "00-load-p0.01"]
    loads = [s for s in st if s[2] == "load"]
    unloads = [s for s in st if s[2] == "unload"]
    assert len(loads) == 26 and len(unloads) == 25
    assert loads[-1][0] == "25-load-p13.34" and unloads[-1][0] == "50-unload-p0.01"
    assert [s[0].split("-p")[1] for s in unloads] == [s[0].split("-p")[1] for s in reversed(loads[:-1])]
    for (name, parent, _), (prev, _, _) in zip(st[1:], st):
        assert parent == prev  # a chain: each stage starts from the one before


def test_type1_and_cohesionless_go_straight_to_the_first_pressure():
    assert names(prep=Preparation(kind="type1"), loading=Loading(program="preparation")) == [("00-load-p0.01", None, "load")]
    free = names(ContactLaw(cohesive=False), Preparation(kind="cohesionless"))
    assert free[0] == ("00-load-p1e-05", None, "load") and free[17][0] == "17-load-p0.001334"
    assert free[-1][0] == "34-unload-p1e-05"


def test_moist_tamping_switches_adhesion_off_at_the_top_and_unloads_to_p_over_kn_1e_5():
    st = names(loading=Loading(program="moist_tamping"))
    tamp = [s for s in st if s[2] == "tamp"]
    assert tamp[0][0] == "26-tamp-f0off" and tamp[0][1] == "25-load-p13.34"
    # 13.33 F0/a = 1.333e-4 K_N: nine steps of 10^(1/8) down to 1e-5 K_N
    assert [s[0] for s in tamp[1:]][-1] == "35-tamp-p1e-05" and len(tamp) == 10


def test_reload_branches_leave_the_loading_curve_and_the_last_one_comes_back():
    lo = Loading(program="reload", unload_from=(0.1, 1.0))
    ladder = pressure_ladder(0.01, 13.33)
    st = names(loading=lo)
    u0 = [s for s in st if s[2] == "u0"]
    u1 = [s for s in st if s[2] == "u1"]
    i01 = min(range(26), key=lambda i: abs(ladder[i] - 0.1))
    assert u0[0][1] == f"{i01:02d}-load-p{ladder[i01]:.4g}" and u0[-1][0].endswith("-p0.01") and len(u0) == i01
    assert u1[-1][0].endswith("-p13.34")  # reloaded to p_max
    assert len(u1) == 16 + 25


@pytest.mark.parametrize(
    "kw,message",
    [
        (dict(program="shear"), "program must be one of"),
        (dict(i_a=0), r"i_a must be in \(0, 1\]"),
        (dict(dt_safety=0.5), "dt_safety must be in"),
        (dict(e_t=0), r"e_t must be in \(0, 1\]"),
        (dict(unload_from=(-1,)), "unload_from must be"),
        (dict(tamp_fractions=(0.2, 0.5)), "tamp_fractions must be a decreasing tuple"),
        (dict(tamp_fractions=(1.0,)), "tamp_fractions must be a decreasing tuple"),
        (dict(tamp_fractions=(0.5, 0.0)), "tamp_fractions must be a decreasing tuple"),
        (dict(p_factor=1.0), "p_factor must be > 1"),
        (dict(history_at=-0.1), "history_at must be >= 0"),
        (dict(kr_viscous=-1.0), "kr_viscous must be >= 0"),
        (dict(history_interval=0), "history_interval must be > 0"),
    ],
)
def test_bad_loading_parameters_are_refused(kw, message):
    with pytest.raises(ParameterError, match=message):
        Loading(**kw)


@pytest.mark.parametrize(
    "law,prep,loading,message",
    [
        (ContactLaw(), Preparation(), Loading(p_max=0.001), "below first_pressure"),
        (ContactLaw(cohesive=False), Preparation(kind="cohesionless"), Loading(program="moist_tamping"), "needs a cohesive material"),
        (ContactLaw(), Preparation(), Loading(program="reload"), "needs unload_from"),
        (ContactLaw(), Preparation(), Loading(program="reload", unload_from=(0.5,)), "not on the loading ladder"),
        (ContactLaw(), Preparation(), Loading(unload_from=(0.1,)), "only used by program 'reload'"),
        (ContactLaw(), Preparation(), Loading(tamp_fractions=(0.5,)), "only used by program 'moist_tamping'"),
        (ContactLaw(), Preparation(), Loading(history_at=0.2), "history_at pressure 0.2 is not above the first"),
        (ContactLaw(), Preparation(), Loading(history_at=0.01), "history_at pressure 0.01 is not above the first"),
    ],
)
def test_inconsistent_programs_are_refused(law, prep, loading, message):
    with pytest.raises(ParameterError, match=message):
        check_consistent(law, prep, loading)


def test_strain_rate_limit_and_cell_mass_follow_eqs_4_5():
    import compression
    assert compression.inertial_time(1.0, 0.01) == 1.0  # T0 with adhesion
    assert compression.inertial_time(0.0, 4.0) == 0.5  # sqrt(a m / (a P)) without
    with pytest.raises(ValueError):
        compression.inertial_time(0.0, 0.0)
    assert math.isclose(Loading().i_a, 0.05)


def test_the_recorded_stage_is_the_papers_step_from_0_177_to_0_237_with_cohesion_only():
    assert Loading().history_pressure(Preparation()) == pytest.approx(0.2371, rel=1e-3)
    assert Loading().history_pressure(Preparation(kind="cohesionless")) is None
    assert Loading(history_at=0).history_pressure(Preparation()) is None


def test_the_loading_program_stops_at_the_top():
    got = names(loading=Loading(program="loading", p_max=1.334))
    assert got[-1][0] == "17-load-p1.334" and all(b in ("prep", "load") for _, _, b in got)
