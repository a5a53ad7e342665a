"""Two disks with the plugin law inside YADE, against analytical expectations (section II B)."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from yade import O, Vector3

import twodisks as td
from params import ContactLaw

#: every test on both engines (conftest.each_engine)
pytestmark = pytest.mark.usefixtures("each_engine")


def test_force_gap_curve_in_a_scene_matches_the_law():
    law = ContactLaw()
    kn, f0, d0 = law.kn, law.f0, law.d0_over_a
    for h in [-2e-4, -5e-5, -1e-5, -1e-7, 1e-7, 2e-4, 5e-4, 9e-4]:
        i1, i2 = td.pair(law, h)
        td.steps(1)
        p = td.phys(i1, i2)
        assert p is not None, f"pair at gap {h} does not interact"
        assert p.gap == pytest.approx(h, rel=1e-6, abs=1e-13)
        expected = -kn * h - f0 if h < 0 else -f0 * (1 - h / d0)
        assert p.fn == pytest.approx(expected, rel=1e-6, abs=1e-9)
        assert p.isContact == (h < 0)
        # the force YADE's stress routines read is the same number along the normal
        assert p.normalForce.dot(Vector3(1, 0, 0)) == pytest.approx(p.fn)


@pytest.mark.parametrize("r1,r2", [(0.25, 0.25), (0.25, 0.5), (0.5, 0.5)])
def test_every_pair_closer_than_d0_interacts(r1, r2):
    law = ContactLaw()
    i1, i2 = td.pair(law, 0.999 * law.d0_over_a, r1=r1, r2=r2)  # detection factor from the smaller radius
    td.steps(1)
    p = td.phys(i1, i2)
    assert p is not None and not p.isContact
    assert p.fnAdhesive == pytest.approx(-law.f0 * 1e-3, rel=1e-3)


def test_free_pair_at_rest_settles_at_the_equilibrium_overlap_with_zero_force():
    law = ContactLaw()
    i1, i2 = td.pair(law, 0.0)
    td.steps(20000)
    p = td.phys(i1, i2)
    assert p.gap == pytest.approx(-law.f0 / law.kn, rel=1e-6)  # h0 = F0 / K_N
    assert abs(p.fn) < 1e-6 * law.f0
    assert p.fnElastic == pytest.approx(law.f0, rel=1e-6)


def collide_head_on(law, v_rel, start_gap, safety, max_steps=200000):
    """Approach at relative velocity v_rel from start_gap; relative velocity after the disks part."""
    i1, i2 = td.pair(law, start_gap, safety=safety)
    O.bodies[i1].state.vel = (v_rel / 2, 0, 0)
    O.bodies[i2].state.vel = (-v_rel / 2, 0, 0)
    td.run_until(lambda: td.gap(i1, i2) < 0, max_steps)
    td.run_until(lambda: td.gap(i1, i2) > 0, max_steps)
    return (O.bodies[i2].state.vel - O.bodies[i1].state.vel)[0]


# The collision is resolved to O(dt): the restitution converges to e_N as the step
# shrinks.  At 0.003 of the rule (omega dt ~ 2.5e-3) it is within 1%; the value at
# the study's default safety factor is printed (see the issue note).
@pytest.mark.parametrize("e_n", [0.015, 0.1, 0.5, 0.9])
def test_head_on_collision_without_adhesion_restitutes_e_n(e_n):
    law = ContactLaw(cohesive=False, e_n=e_n)
    v_after = collide_head_on(law, 0.1, 1e-5, safety=0.003)
    assert v_after / 0.1 == pytest.approx(e_n, rel=0.01)
    coarse = collide_head_on(law, 0.1, 1e-5, safety=0.1) / 0.1
    print(f"\ne_N = {e_n}: restitution {v_after / 0.1:.5f} at safety 0.003, {coarse:.5f} at the default 0.1")


def separation_outcome(law, v, safety=td.SAFETY, max_steps=400000):
    """From rest at the equilibrium overlap, push the unit-mass disks apart at relative velocity v.

    Returns True if they part (gap beyond D0, still separating), False if they turn back.
    """
    i1, i2 = td.pair(law, -law.f0 / law.kn, safety=safety)
    O.bodies[i1].state.vel = (-v / 2, 0, 0)
    O.bodies[i2].state.vel = (v / 2, 0, 0)
    for _ in range(max_steps // 50):
        td.steps(50)
        v_rel = (O.bodies[i2].state.vel - O.bodies[i1].state.vel)[0]
        if v_rel < 0:
            return False
        if td.gap(i1, i2) > 1.5 * law.d0_over_a:
            return True
    raise AssertionError("neither parted nor turned back")


def escape_velocity_without_damping(law):
    """V* sqrt(2) sqrt(1 + F0/(K_N D0)): Eq. 3 plus the elastic part of the barrier, for unit masses."""
    return law.velocity_scale() * math.sqrt(2) * math.sqrt(1 + law.f0 / (law.kn * law.d0_over_a))


def test_escape_velocity_of_a_bonded_pair_without_dashpot():
    law = ContactLaw(e_n=1.0)
    vc = escape_velocity_without_damping(law)
    assert separation_outcome(law, 1.05 * vc) is True
    assert separation_outcome(law, 0.95 * vc) is False


def bisect(parts, lo, hi, rel=2e-3):
    while hi - lo > rel * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if parts(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def ode_escape_velocity(law, m_red):
    """Independent estimate: integrate m_red h'' = F_N(h, h') for the relative coordinate (scipy)."""
    kn, f0, d0 = law.kn, law.f0, law.d0_over_a
    cn = 2 * (-math.log(law.e_n) / math.hypot(math.pi, math.log(law.e_n))) * math.sqrt(m_red * kn)

    def rhs(_, y):
        h, hd = y
        if h < 0:
            f = -kn * h - f0 - cn * hd
        elif h < d0:
            f = -f0 * (1 - h / d0)
        else:
            f = 0.0
        return [hd, f / m_red]

    def parts(v):
        turned = lambda t, y: y[1]
        turned.terminal, turned.direction = True, -1
        out = lambda t, y: y[0] - 1.5 * d0
        out.terminal = True
        s = solve_ivp(rhs, (0, 10), [-f0 / kn, v], events=[turned, out], max_step=1e-5, rtol=1e-10, atol=1e-14)
        return len(s.t_events[1]) > 0

    vc = escape_velocity_without_damping(law)
    return bisect(parts, vc, 3 * vc, rel=1e-4)


def test_dashpot_raises_the_escape_velocity_as_the_equation_of_motion_predicts():
    law = ContactLaw()  # e_N = 0.015
    vc = escape_velocity_without_damping(law)
    # the viscous phase (h from -F0/K_N to 0) lasts a few steps only at the default step: resolve it
    v_yade = bisect(lambda v: separation_outcome(law, v, safety=0.002), vc, 3 * vc)
    td.pair(law, 0.0)
    m_red = td.reduced_mass(0, 1)
    v_ode = ode_escape_velocity(law, m_red)
    print(f"\nescape velocity: no dashpot {vc:.5f}, e_N=0.015: YADE {v_yade:.5f}, ODE {v_ode:.5f}, raised by {v_yade / vc:.3f}")
    assert v_yade > 1.05 * vc  # the dashpot costs a real share of the barrier
    assert v_yade == pytest.approx(v_ode, rel=5e-3)


def drive_tangentially(law, normal_force, speed=1e-3, steps=600, gap=None):
    """Both disks held; disk 2 slides along +y at `speed`; returns the history of (T, F_N^e, sliding)."""
    h = -(normal_force + law.f0) / law.kn if gap is None else gap
    i1, i2 = td.pair(law, h, fixed1="xyZ", fixed2="xyZ")
    O.bodies[i2].state.vel = (0, speed, 0)
    hist = []
    for _ in range(steps):
        td.steps(1)
        p = td.phys(i1, i2)
        hist.append((p.ft, p.fnElastic, p.isSliding, p.rollingMoment))
    return np.array(hist, dtype=float)


@pytest.mark.parametrize("normal_force", [0.0, 2.0, 10.0])
def test_coulomb_threshold_is_mu_times_n_plus_f0(normal_force):
    law = ContactLaw(mur_over_a=0.005)
    speed = 1e-3
    dt = law.time_step(td.SAFETY, 0.5)
    steps = int(3 * law.mu * (normal_force + law.f0) / law.kn / (speed * dt)) + 10
    hist = drive_tangentially(law, normal_force, speed, steps=steps)
    t, fne, sliding = hist[:, 0], hist[:, 1], hist[:, 2].astype(bool)
    bound = law.mu * (normal_force + law.f0)
    assert fne[0] == pytest.approx(normal_force + law.f0, rel=1e-6)
    assert t[4] == pytest.approx(-law.kn * law.kt_over_kn * 5 * speed * dt, rel=1e-3)  # elastic, opposing the motion
    assert not sliding[: steps // 4].any() and sliding[-1]
    assert np.abs(t).max() == pytest.approx(bound, rel=1e-4)
    # while sliding, T sits on the Coulomb bound of the current elastic force (the overlap
    # shrinks by y^2 / 2d as disk 2 moves along y)
    assert t[sliding] == pytest.approx(-law.mu * fne[sliding], rel=1e-12)
    assert np.all(hist[:, 3] == 0)  # no rotation, no rolling moment


def drive_rotation(law, normal_force, spin=1e-2, steps=2000):
    h = -(normal_force + law.f0) / law.kn
    i1, i2 = td.pair(law, h, fixed1="xyZ", fixed2="xyZ")
    O.bodies[i2].state.angVel = (0, 0, spin)
    hist = []
    for _ in range(steps):
        td.steps(1)
        p = td.phys(i1, i2)
        hist.append((p.rollingMoment, p.isRolling, p.fnElastic))
    return np.array(hist, dtype=float), td.phys(i1, i2)


@pytest.mark.parametrize("normal_force,l_over_a", [(0.0, 0.01), (5.0, 0.01), (3.0, 1.0)])
def test_rolling_moment_saturates_at_mu_r_times_n_plus_f0(normal_force, l_over_a):
    law = ContactLaw.with_rolling_length(l_over_a)
    v = law.material_values()
    bound = v["muR"] * (normal_force + law.f0)
    spin = 1e-2
    steps = int(3 * bound / v["kr"] / (spin * law.time_step(td.SAFETY, 0.5))) + 10
    hist, p = drive_rotation(law, normal_force, spin, steps=steps)
    g, rolling = hist[:, 0], hist[:, 1].astype(bool)
    assert g[2] == pytest.approx(-v["kr"] * 3 * spin * O.dt, rel=1e-9)
    assert np.abs(g).max() == pytest.approx(bound, rel=1e-4)
    assert g[-1] == pytest.approx(-bound, rel=1e-4) and rolling[-1] and not rolling[: steps // 4].any()


def test_without_rolling_resistance_there_is_never_a_moment():
    law = ContactLaw()  # mu_R = 0
    hist, p = drive_rotation(law, 1.0, steps=500)
    assert p.kr == 0 and p.muR == 0
    assert np.all(hist[:, 0] == 0) and not hist[:, 1].any()


def test_distant_pair_carries_no_tangential_force_and_no_moment():
    law = ContactLaw(mur_over_a=0.005)
    hist = drive_tangentially(law, 0.0, steps=300, gap=0.5 * law.d0_over_a)
    assert np.all(hist[:, 0] == 0) and np.all(hist[:, 3] == 0) and np.all(hist[:, 1] == 0)
    p = td.phys(0, 1)
    assert not p.isContact and p.fnAdhesive == pytest.approx(-law.f0 * (1 - p.gap / law.d0_over_a))


def test_a_loaded_pair_rotated_rigidly_keeps_its_force_magnitudes():
    law = ContactLaw.with_rolling_length(0.01)
    i1, i2 = td.pair(law, -3e-5, r1=0.5, r2=0.3, fixed1="xyZ", fixed2="xyZ")
    # load it: shear and rolling from a small relative motion
    O.bodies[i2].state.vel = (0, 2e-3, 0)
    O.bodies[i2].state.angVel = (0, 0, 0.1)
    td.steps(10)
    p = td.phys(i1, i2)
    before = (p.fnElastic, p.ft, p.rollingMoment)
    assert abs(p.ft) > 0.01 and abs(p.rollingMoment) > 1e-4 and not p.isSliding and not p.isRolling
    # rigid rotation about the midpoint by 90 degrees in 400 steps, with rigid-body velocities
    b1, b2 = O.bodies[i1].state, O.bodies[i2].state
    x1, x2 = np.array(b1.pos), np.array(b2.pos)
    centre = 0.5 * (x1 + x2)
    omega = (math.pi / 2) / (400 * O.dt)
    for k in range(1, 401):
        a = k * omega * O.dt
        rot = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        for s, x in ((b1, x1), (b2, x2)):
            r = rot @ (x - centre)
            s.pos = Vector3(*(centre + r))
            s.vel = Vector3(-omega * r[1], omega * r[0], 0)
            s.angVel = Vector3(0, 0, omega)
        td.steps(1)
    p = td.phys(i1, i2)
    assert (p.fnElastic, p.ft, p.rollingMoment) == pytest.approx(before, rel=1e-9)
    assert p.fnViscous == pytest.approx(0, abs=1e-9)  # a rigid rotation does not change the gap
    # and the force vectors turned with the pair: the normal is now along y
    assert p.normalForce[1] == pytest.approx(p.fn, rel=1e-9)
    assert p.shearForce[0] == pytest.approx(-p.ft, rel=1e-9)


def energy_history(law, i1, i2, steps, stop_when_apart=False):
    """Total energy at each step: potential at the time t of the forces, kinetic energy
    averaged over the half steps t - dt/2 and t + dt/2 that surround it (leapfrog)."""
    energies, met = [], False
    kinetic_before = td.kinetic_energy()
    for _ in range(steps):
        O.step()
        p = td.phys(i1, i2)
        kinetic_after = td.kinetic_energy()
        energies.append(0.5 * (kinetic_before + kinetic_after) + (td.potential_energy(p, law) if p is not None else 0.0))
        kinetic_before = kinetic_after
        met |= p is not None and p.isContact
        if stop_when_apart and met and p is None:
            break
    return np.array(energies), met


# Leapfrog conserves a shadow energy: with the kinetic energy centred on the time of the
# forces the error is O((omega dt)^2), omega dt ~ 0.016 at the tests' safety factor 0.02;
# the adhesive branch's kink adds an O(dt) jump per crossing, a few 1e-4 here.
ENERGY_TOLERANCE = 2e-3


def test_energy_is_conserved_through_an_adhesive_collision_without_dashpot():
    law = ContactLaw(e_n=1.0)
    i1, i2 = td.pair(law, 2 * law.d0_over_a)  # out of range: no potential energy at the start
    v = 4 * escape_velocity_without_damping(law)
    O.bodies[i1].state.vel = (v / 2, 0, 0)
    O.bodies[i2].state.vel = (-v / 2, 0, 0)
    e0 = td.kinetic_energy()
    energies, met = energy_history(law, i1, i2, 100000, stop_when_apart=True)
    assert met and td.phys(i1, i2) is None
    drift = np.abs(energies - e0).max() / e0
    print(f"\nhead-on adhesive collision: max relative energy error {drift:.2e}")
    assert drift < ENERGY_TOLERANCE
    assert energies[-1] == pytest.approx(e0, rel=ENERGY_TOLERANCE)


def test_energy_is_conserved_in_a_bonded_pair_with_tangential_and_rolling_springs():
    law = ContactLaw(e_n=1.0, mu=100.0, mur_over_a=1.0, kr_over_kn_a2=1e-4)  # bounds far away: no sliding, no plastic rolling
    i1, i2 = td.pair(law, -law.f0 / law.kn, r1=0.5, r2=0.35)
    # a kick far below the normal well depth F0^2/(2 K_N): the contact never opens
    O.bodies[i2].state.vel = (0, 1e-3, 0)
    O.bodies[i2].state.angVel = (0, 0, 4e-3)
    kick = td.kinetic_energy()
    e0 = kick + td.potential_energy_at_rest(law)
    energies, _ = energy_history(law, i1, i2, 20000)
    p = td.phys(i1, i2)
    assert p.isContact and not p.isSliding and not p.isRolling
    assert abs(p.ft) > 1e-3 and abs(p.rollingMoment) > 1e-6  # the springs did work
    drift = np.abs(energies - e0).max() / kick  # relative to the energy put in, not to the well depth
    print(f"\nbonded pair: max energy error {drift:.2e} of the kick")
    assert drift < ENERGY_TOLERANCE


def test_stress_routine_reads_the_plugin_forces():
    from yade import utils

    law = ContactLaw(mur_over_a=0.005)
    i1, i2 = td.pair(law, -4e-5, fixed1="xyZ", fixed2="xyZ")
    O.bodies[i2].state.vel = (0, 1e-3, 0)
    td.steps(30)
    O.bodies[i2].state.vel = (0, 0, 0)  # one more step at rest: forces and positions of the same instant
    td.steps(1)
    p = td.phys(i1, i2)
    x1, x2 = np.array(O.bodies[i1].state.pos), np.array(O.bodies[i2].state.pos)
    branch = x2 - x1  # from 1 to 2
    n = branch / np.linalg.norm(branch)
    t = np.array([-n[1], n[0], 0])
    force_on_2 = p.fn * n + p.ft * t
    volume = 7.0
    paper = np.outer(force_on_2, branch) / volume  # Eq. 2: compression positive
    yade_stress = np.array(utils.getStress(volume))
    assert yade_stress == pytest.approx(-paper, rel=1e-9, abs=1e-12)  # YADE counts tension positive
