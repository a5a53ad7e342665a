"""Two-disk scenes for the contact-law tests (inside the pytest process, which imports yade)."""
import math

from yade import O

import scene
from params import ContactLaw


#: time-step safety factor of the two-disk tests: a small fraction of the rule's
#: default, so that time discretisation stays well inside the tests' tolerances
SAFETY = 0.02


def pair(law: ContactLaw, gap: float, r1: float = 0.5, r2: float = 0.5, safety: float = SAFETY, fixed1: str = "", fixed2: str = "", **engine_kw):
    """Disk 1 at the origin, disk 2 on the x axis at perimeter gap `gap`; returns (id1, id2).

    The time step is `safety` times sqrt(m_min / K_max), a small fraction so that
    the analytical expectations are met to well within the tests' tolerances.
    The scene is new: O.reset() first.
    """
    O.reset()
    mat = scene.material(law)
    i1 = scene.add_disk(0.0, 0.0, r1, mat, fixed1)
    i2 = scene.add_disk(r1 + r2 + gap, 0.0, r2, mat, fixed2)
    O.engines = scene.engines(law, min(r1, r2), **engine_kw)
    O.dt = law.time_step(safety, min(r1, r2))
    return i1, i2


def gap(i1: int, i2: int) -> float:
    b1, b2 = O.bodies[i1], O.bodies[i2]
    return (b2.state.pos - b1.state.pos).norm() - b1.shape.radius - b2.shape.radius


def phys(i1: int, i2: int):
    """The CohPowderPhys of the pair, or None when they do not interact."""
    i = O.interactions[i1, i2] if O.interactions.has(i1, i2) else None
    return i.phys if (i is not None and i.isReal) else None


def reduced_mass(i1: int, i2: int) -> float:
    m1, m2 = O.bodies[i1].state.mass, O.bodies[i2].state.mass
    return m1 * m2 / (m1 + m2)


def steps(n: int) -> None:
    """n time steps, in this thread (scene.steps: O.run's worker thread costs more than a small scene's step)."""
    scene.steps(n)


def run_until(condition, max_steps: int) -> int:
    """Step until condition() holds; return the number of steps taken."""
    n = 0
    while not condition():
        if n >= max_steps:
            raise AssertionError(f"condition not reached in {max_steps} steps")
        O.step()
        n += 1
    return n


def potential_energy(p, law: ContactLaw) -> float:
    """Elastic + adhesive energy of one interaction, from its gap and stored forces.

    U(h) = K_N h^2 / 2 + F0 h - F0 D0 / 2 for h < 0, -F0 (D0 - h)^2 / (2 D0) for 0 <= h < D0, 0 beyond;
    plus T^2 / (2 K_T) and Gamma_R^2 / (2 K_R).
    """
    v = law.material_values()
    kn, f0, d0 = v["kn"], v["f0"], v["d0"]
    h = p.gap
    if h < 0:
        u = 0.5 * kn * h * h + f0 * h - 0.5 * f0 * d0
    elif h < d0:
        u = -f0 * (d0 - h) ** 2 / (2 * d0)
    else:
        u = 0.0
    if v["kt"] > 0:
        u += p.ft**2 / (2 * v["kt"])
    if v["kr"] > 0:
        u += p.rollingMoment**2 / (2 * v["kr"])
    return u


def kinetic_energy() -> float:
    return sum(0.5 * b.state.mass * b.state.vel.squaredNorm() + 0.5 * b.state.inertia[2] * b.state.angVel[2] ** 2 for b in O.bodies)


def potential_energy_at_rest(law: ContactLaw) -> float:
    """U at the equilibrium overlap h0 = -F0/K_N with no tangential or rolling load: -F0 D0/2 - F0^2/(2 K_N)."""
    f0, kn, d0 = law.f0, law.kn, law.d0_over_a
    return -0.5 * f0 * d0 - 0.5 * f0 * f0 / kn
