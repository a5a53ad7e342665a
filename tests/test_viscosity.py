"""The optional tangential and rolling contact viscosities (not in the paper; used to reach equilibrium)."""
import math

import pytest
from yade import O, Vector3
from yade.wrapper import CohPowderLaw

import compression
import scene
import twodisks as td
from params import ContactLaw, damping_ratio

#: every test on both engines (conftest.each_engine)
pytestmark = pytest.mark.usefixtures("each_engine")


def bonded_pair(law, e_t=1.0, e_r=1.0, kr_viscous=0.0):
    """Two equal disks (r = 0.5) bonded at the equilibrium overlap, free (no cell control)."""
    scene.periodic_cell(8.0, 8.0)
    mat = scene.material(law)
    mat.zetaT, mat.zetaR = damping_ratio(e_t), damping_ratio(e_r)
    if kr_viscous:
        mat.kr = kr_viscous  # without RR: the rolling viscosity's scale
    scene.add_disk(3.0, 4.0, 0.5, mat)
    scene.add_disk(4.0 - 1.0 / law.kappa, 4.0, 0.5, mat)
    O.engines = scene.engines(law, 0.5)
    O.dt = law.time_step(0.02, 0.5)
    td.steps(1)
    return O.interactions[0, 1].phys


def relative_tangential_velocity():
    """du_t/dt at the contact point: v2 - v1 along t = e_z x n (n = x), minus the rotations' part."""
    s1, s2 = O.bodies[0].state, O.bodies[1].state
    return (s2.vel[1] - s1.vel[1]) - (0.5 * s1.angVel[2] + 0.5 * s2.angVel[2])


def swing_extrema(value, count, max_steps):
    """The first `count` successive extrema of value() (a function of the scene), stepping one step at a time, at most
    max_steps steps."""
    extrema, prev, rising = [], value(), None
    for _ in range(max_steps):
        td.steps(1)
        u = value()
        if rising is not None and (u > prev) != rising:
            extrema.append(prev)
        rising, prev = u > prev, u
        if len(extrema) == count:
            break
    return extrema


@pytest.mark.parametrize("e_t", [0.1, 0.5])
def test_a_tangential_oscillation_decays_by_e_t_every_half_period(e_t):
    """u_t of two disks is a 1D oscillator of mass m_red/3 (1/m + r^2/I = 3/m): successive extrema of du_t/dt scale by e_T."""
    phys = bonded_pair(ContactLaw(mu=100.0), e_t=e_t)  # no sliding
    O.bodies[1].state.vel = Vector3(0, 1e-4, 0)
    extrema = swing_extrema(relative_tangential_velocity, 3, 20000)
    ratios = [abs(b / a) for a, b in zip(extrema, extrema[1:])]
    # 0.097 for e_T = 0.1: the viscous force uses the half-step velocity (no extrapolation, unlike the normal one)
    assert ratios == pytest.approx([e_t, e_t], rel=0.05)
    m_red = O.bodies[0].state.mass / 2
    assert phys.ct == pytest.approx(CohPowderLaw.dampingCoefficient(e_t, m_red / 3, phys.ks))


def test_without_the_option_the_law_is_the_papers():
    phys = bonded_pair(ContactLaw(mur_over_a=0.005))
    assert phys.ct == 0 and phys.cr == 0
    O.bodies[1].state.vel = Vector3(0, 1e-4, 0)
    td.steps(500)
    assert phys.ftViscous == 0 and phys.rollingViscous == 0


def test_a_rolling_oscillation_is_damped_only_with_e_r():
    for e_r, damped in [(1.0, False), (0.1, True)]:
        O.reset()
        phys = bonded_pair(ContactLaw(mu=100.0, mur_over_a=0.005), e_r=e_r)
        O.bodies[0].state.angVel = Vector3(0, 0, -1e-3)  # pure rolling: no tangential slip at the contact
        O.bodies[1].state.angVel = Vector3(0, 0, 1e-3)
        td.steps(1)
        e0 = td.kinetic_energy()
        td.steps(20000)
        energy = td.kinetic_energy() + 0.5 * phys.rollingMoment**2 / phys.kr + 0.5 * phys.ft**2 / phys.ks
        assert (energy < 0.01 * e0) == damped


def test_set_viscosity_gives_existing_contacts_what_new_ones_get():
    law = ContactLaw(mur_over_a=0.005)
    bonded_pair(law)
    compression.set_viscosity(damping_ratio(0.1), damping_ratio(0.2))
    old = O.interactions[0, 1].phys
    O.reset()
    new = bonded_pair(law, e_t=0.1, e_r=0.2)
    assert (old.ct, old.cr) == pytest.approx((new.ct, new.cr), rel=1e-12) and old.ct > 0 and old.cr > 0


def test_without_rr_rolling_is_damped_only_by_the_rolling_viscosity_scale():
    """No rolling spring without RR: a pure rolling motion keeps its energy, unless CohPowderMat.kr gives the
    rolling viscosity a stiffness scale (then c_R = 2 zeta(e_R) sqrt(kr I_red), and still no spring)."""
    law = ContactLaw(mu=100.0)  # mu_R = 0
    for kr_viscous, damped in [(0.0, False), (10.0, True)]:
        O.reset()
        phys = bonded_pair(law, e_r=0.1, kr_viscous=kr_viscous)
        assert phys.kr == 0
        O.bodies[0].state.angVel = Vector3(0, 0, -1e-3)  # rolling without slip: nothing but the rolling viscosity acts
        O.bodies[1].state.angVel = Vector3(0, 0, 1e-3)
        td.steps(1)
        e0 = td.kinetic_energy()
        td.steps(20000)
        assert (td.kinetic_energy() < 0.01 * e0) == damped
        i_red = O.bodies[0].state.inertia[2] / 2
        assert phys.cr == pytest.approx(CohPowderLaw.dampingCoefficient(0.1, i_red, kr_viscous) if kr_viscous else 0.0)


def test_set_viscosity_gives_existing_contacts_without_rr_what_new_ones_get():
    law = ContactLaw()
    bonded_pair(law)
    compression.set_viscosity(damping_ratio(0.1), damping_ratio(0.2), 10.0)
    old = O.interactions[0, 1].phys
    O.reset()
    new = bonded_pair(law, e_t=0.1, e_r=0.2, kr_viscous=10.0)
    assert (old.ct, old.cr) == pytest.approx((new.ct, new.cr), rel=1e-12) and old.cr > 0


def test_the_spin_of_a_disk_without_interactions_is_stopped_and_no_other():
    import measure

    law = ContactLaw()
    bonded_pair(law)
    lone = scene.add_disk(6.5, 6.5, 0.25, O.materials[0])
    td.steps(1)
    O.bodies[lone].state.angVel = Vector3(0, 0, 0.3)
    O.bodies[0].state.angVel = Vector3(0, 0, 0.2)
    assert measure.stop_free_spins() == 1
    assert O.bodies[lone].state.angVel[2] == 0 and O.bodies[0].state.angVel[2] == 0.2


def test_the_damping_ratio_is_the_plugins_and_gives_the_restitution():
    for e in (1e-3, 0.015, 0.1, 0.5, 0.9, 1.0):
        assert damping_ratio(e) == CohPowderLaw.dampingRatio(e)  # the same floating-point operations
        z = damping_ratio(e)
        assert math.exp(-math.pi * z / math.sqrt(1 - z * z)) == pytest.approx(e, rel=1e-12)
    assert CohPowderLaw.dampingCoefficient(0.1, 2.0, 3.0) == CohPowderLaw.viscousCoefficient(damping_ratio(0.1), 2.0, 3.0)


def test_an_overdamped_tangential_viscosity_stops_the_oscillation_without_a_swing():
    """zeta_T = 2 (Loading.quench_zeta): the tangential spring of a kicked bonded pair stretches once and
    relaxes without passing through zero, at the slow rate of an overdamped oscillator, omega (zeta - sqrt(zeta^2 - 1))."""
    law = ContactLaw(mu=100.0)
    phys = bonded_pair(law)
    compression.set_viscosity(2.0, 0.0)
    O.bodies[1].state.vel = Vector3(0, 1e-4, 0)
    td.steps(1)
    ft = []
    for _ in range(3000):  # down to 1e-6 of its largest: beyond, round-off
        td.steps(1)
        ft.append(phys.ft)
    assert all(f * ft[-1] > 0 for f in ft)  # no swing through zero
    m_t = O.bodies[0].state.mass / 2 / 3  # the tangential mass m_red / 3
    slow = math.sqrt(phys.ks / m_t) * (2.0 - math.sqrt(3.0))
    assert -math.log(ft[2999] / ft[999]) / (2000 * O.dt) == pytest.approx(slow, rel=0.02)


def normal_swing_extrema(law, d, count=4):
    """Successive extrema of the overlap's departure from equilibrium of a bonded pair kicked together, with Cundall's
    local damping d and no contact viscosity (e_n = e_t = e_r = 1)."""
    bonded_pair(law)
    compression.set_local_damping(d)
    O.bodies[0].state.vel = Vector3(5e-6, 0, 0)  # towards each other along the normal, the centre of mass at rest
    O.bodies[1].state.vel = Vector3(-5e-6, 0, 0)
    td.steps(1)
    i = O.interactions[0, 1]
    h_eq = 1.0 / law.kappa  # F0 / K_N, a = F0 = 1
    return swing_extrema(lambda: i.geom.penetrationDepth - h_eq, count, 200000)


@pytest.mark.parametrize("kappa", [1e4, 1e5])
def test_local_damping_takes_the_same_share_of_every_half_swing_whatever_its_frequency(kappa):
    """Loading.quench_local_damping d: each disk's acceleration is scaled by 1 - d while it speeds up and 1 + d while it
    slows down, so an oscillation's energy k x^2 / 2 gives a kinetic energy (1 - d) k x0^2 / 2 at the centre and the next
    extremum x1 = x0 sqrt((1 - d) / (1 + d)), at any stiffness (the contact viscosities take a share ~ the frequency)."""
    d = 0.2
    extrema = normal_swing_extrema(ContactLaw(kappa=kappa, e_n=1.0), d)
    ratios = [abs(b / a) for a, b in zip(extrema, extrema[1:])]
    assert ratios == pytest.approx([math.sqrt((1 - d) / (1 + d))] * 3, rel=0.01)
    O.reset()
    undamped = normal_swing_extrema(ContactLaw(kappa=kappa, e_n=1.0), 0.0)
    assert [abs(b / a) for a, b in zip(undamped, undamped[1:])] == pytest.approx([1.0] * 3, rel=1e-3)


def test_the_quench_switches_the_local_damping_and_the_viscosities_on_and_a_new_stage_off():
    from params import Loading

    law = ContactLaw(mur_over_a=0.005)
    phys = bonded_pair(law)
    newton = scene.integrator()
    loading = Loading(quench_local_damping=0.3)
    compression.quench(loading, True)
    assert newton.damping == 0.3 and phys.ct > 0 and phys.cr > 0
    compression.quench(loading, False)
    assert newton.damping == 0 and phys.ct == 0 and phys.cr == 0
    compression.quench(Loading(), True)  # the default: the viscosities alone
    assert newton.damping == 0 and phys.ct > 0
