"""The stress-controlled periodic cell and the equilibration of one stage (run inside yade).

The plugin's PeriStressController2D drives the two in-plane cell lengths
(dynamic cell, an equation of motion for the strain rate), the out-of-plane
length stays fixed: the equations of YADE's PeriTriaxController with
dynCell=True, without the work that branch never uses (tests/test_cell_controller.py:
identical trajectories; `reference_controller` builds the YADE one).  Its goal is
YADE's 3D stress, tension positive: scene.yade_stress converts the 2D pressure
(force per unit length, compression positive).

Pressures here are reduced: p = a P / F0 with a = F0 = 1, K_N = kappa.  Without
adhesion the force unit stays a K_N / kappa, so P / K_N = p / kappa.

Strain-rate limit (Eqs. 4-5): eps_dot_max = I_a / T with T = sqrt(a m / F),
F = F0, or a P without adhesion (section II D 2).
Cell inertia (Parrinello-Rahman-like): the strain rate of each in-plane axis obeys
d(eps_dot)/dt = (sigma - P) / M_w (2D stresses; YADE's `mass` is M_w / L_z), with
M_w = Loading.cell_mass times the total mass of the disks.
"""
from __future__ import annotations

import math
import time

from yade import O
from yade.wrapper import CohPowderLaw, PeriStressController2D, PeriTriaxController

import history
import measure
import pause
import scene
from equilibrium import Residuals, Tolerances
from params import ContactLaw, Loading


class NotEquilibrated(RuntimeError):
    """A stage did not reach equilibrium within its time budget."""


def tolerances(loading: Loading) -> Tolerances:
    return Tolerances(loading.tol_force, loading.tol_moment, loading.tol_stress, loading.tol_kinetic)


def inertial_time(f0: float, p: float) -> float:
    """T = sqrt(a m / F) with F = F0, or a P without adhesion (a = m = 1)."""
    force = f0 if f0 > 0 else p
    if force <= 0:
        raise ValueError("no inertial time without adhesion and without pressure")
    return 1.0 / math.sqrt(force)


def controller(loading: Loading) -> PeriStressController2D:
    """The cell controller, x and y stress-controlled, z fixed; idle (dead) until set_pressure."""
    return PeriStressController2D(label="triax", goal=(0, 0), maxStrainRate=(0, 0), growDamping=loading.cell_damping, dead=True)


def reference_controller(c: PeriStressController2D) -> PeriTriaxController:
    """YADE's PeriTriaxController set as controller c (the same equations): the reference of tests and benchmark."""
    return PeriTriaxController(
        dynCell=True,
        stressMask=0b011,
        goal=(c.goal[0], c.goal[1], 0),
        maxStrainRate=(c.maxStrainRate[0], c.maxStrainRate[1], 1),
        mass=c.mass,
        growDamping=c.growDamping,
        relStressTol=-1,  # never "goal reached": the program, not doneHook, decides
        absStressTol=-1,
        dead=c.dead,
    )


def the_controller() -> PeriStressController2D:
    for e in O.engines:
        if isinstance(e, PeriStressController2D):
            return e
    raise RuntimeError("the scene has no PeriStressController2D")


def current_f0() -> float:
    return O.materials[0].f0


def set_pressure(p: float, loading: Loading, f0: float | None = None) -> None:
    """Impose the 2D pressure p on both axes, with the strain-rate limit of that pressure (Eqs. 4-5);
    f0: the adhesion, by default the material's."""
    f0 = current_f0() if f0 is None else f0
    t = inertial_time(f0, p)
    rate = loading.i_a / t
    m_wall = loading.cell_mass * sum(b.state.mass for b in O.bodies)
    c = the_controller()
    c.goal = (scene.yade_stress(p), scene.yade_stress(p))
    c.maxStrainRate = (rate, rate)
    c.mass = m_wall / O.cell.hSize[2, 2]
    c.dead = False


def set_viscosity(zeta_t: float, zeta_r: float, kr_viscous: float = 0.0) -> None:
    """Tangential and rolling contact viscosities of damping ratios zeta_t, zeta_r (0 = none),
    in the material and in every existing interaction, with the Ip2 functor's rule:
    c_T = 2 zeta_t sqrt(K_T m_red / 3), c_R = 2 zeta_r sqrt(k I_red), k = K_R, or,
    without rolling resistance, kr_viscous [F a / rad] (stored as CohPowderMat.kr, which
    is then no spring, only this scale)."""
    mat = O.materials[0]
    no_rr = mat.muR == 0
    k_mat = kr_viscous if no_rr else mat.kr
    if (mat.zetaT, mat.zetaR, mat.kr) == (zeta_t, zeta_r, k_mat):
        return
    mat.zetaT, mat.zetaR, mat.kr = zeta_t, zeta_r, k_mat
    for i in O.interactions:
        if not i.isReal:
            continue
        s1, s2 = O.bodies[i.id1].state, O.bodies[i.id2].state
        p = i.phys
        m_red = s1.mass * s2.mass / (s1.mass + s2.mass)
        i_red = s1.inertia[2] * s2.inertia[2] / (s1.inertia[2] + s2.inertia[2])
        k_roll = p.kr if p.kr > 0 else (kr_viscous if no_rr else 0.0)
        p.ct = CohPowderLaw.viscousCoefficient(zeta_t, m_red / 3, p.ks) if zeta_t > 0 else 0.0
        p.cr = CohPowderLaw.viscousCoefficient(zeta_r, i_red, k_roll) if zeta_r > 0 and k_roll > 0 else 0.0


def set_local_damping(d: float) -> None:
    """Cundall's non-viscous damping d of the integrator (Loading.quench_local_damping): NewtonIntegrator.damping, or
    CohPowderEngine2D.damping, which both apply it as YADE's NewtonIntegrator does (tests/test_newton_2d.py)."""
    scene.integrator().damping = d


def quench(loading: Loading, on: bool) -> None:
    """The quench's dampers (Loading: quench_damping's viscosities and quench_local_damping) on, or off: the paper's law."""
    if on:
        set_viscosity(*loading.quench_damping(), loading.kr_viscous * O.materials[0].kn)
        set_local_damping(loading.quench_local_damping)
    else:
        set_viscosity(0.0, 0.0)
        set_local_damping(0.0)


def fix_cell() -> None:
    the_controller().dead = True
    O.cell.velGrad = ((0, 0, 0), (0, 0, 0), (0, 0, 0))


def advance(steps: int, hook=None) -> None:
    """`steps` time steps in this thread (scene.steps: O.run(n, True) costs about 40 ms per call, the hand-over to
    YADE's worker thread, more than a small scene's thousand steps).
    hook: an object with `every` (steps) and a call, made after each step at which
    O.iter is a multiple of hook.every (history.ContactHistory)."""
    if hook is None:
        scene.steps(steps)
        return
    end = O.iter + steps
    while O.iter < end:
        scene.steps(min(end - O.iter, hook.every - O.iter % hook.every))
        if O.iter % hook.every == 0:
            hook()


#: a solid fraction no packing of the study's disks reaches: in the plane they fill at most about 0.91 with the
#: overlaps of a stiff contact (aP / K_N = 1.3e-3 a at the paper's highest pressure); above this, contacts are going
#: undetected or the cell is collapsing, and the stage stops (its last saved state kept)
MAX_SOLID_FRACTION = 0.95

#: wall time spent in the checks of run_checking since the last reset [s] (the study reports it per stage)
check_time = {"s": 0.0}

#: the largest in-plane cell strain rate |eps_dot| seen at the checks of equilibrate since the last reset,
#: and the strain-rate limit then (the study reports their ratio per stage: is I_a the binding limit?)
strain_rate = {"max": 0.0, "limit": 0.0}


def reset_stage_records() -> None:
    """Start check_time and strain_rate anew (at the start of a stage)."""
    check_time["s"] = 0.0
    strain_rate.update(max=0.0, limit=0.0)


def max_rate_over_limit() -> float:
    """The largest strain rate since reset_stage_records over its limit (NaN if no check ran)."""
    return strain_rate["max"] / strain_rate["limit"] if strain_rate["limit"] > 0 else math.nan


def run_checking(check, interval_steps: int, max_steps: int, what: str, progress=None, strict: bool = True, hook=None,
                 pauses: pause.Pauses = pause.NONE, pause_steps: int = 0, state: dict | None = None):
    """Run in chunks of interval_steps until check() is true; then, or at max_steps when not strict, return.

    check() returns (done, result); result is returned.  Strict: NotEquilibrated at max_steps.
    hook: see advance.
    pauses, pause_steps: pause (pause.py) at the first check at or after every pause_steps steps of the loop
    (0: never); state: the caller's own state, a dict of plain values saved with each pause (the loop adds its
    own, "what", "start" and "next_pause"), or the state resumed from the last one (see resumed).
    """
    state = {} if state is None else state
    state.setdefault("what", what)
    state.setdefault("start", O.iter)
    state.setdefault("next_pause", pause_steps)
    start = state["start"]
    while True:
        advance(interval_steps, hook)
        t = time.time()
        phi = measure.solid_fraction()
        if phi > MAX_SOLID_FRACTION:
            raise RuntimeError(f"{what}: solid fraction {phi:.3f} above {MAX_SOLID_FRACTION} at iteration {O.iter}: the disks pass "
                               "through each other (contacts not detected) or the cell collapsed")
        done, result = check()
        check_time["s"] += time.time() - t
        if done:
            return result
        if progress:
            progress()
        if O.iter - start >= max_steps:
            if strict:
                raise NotEquilibrated(f"{what}: not reached after {O.iter - start} steps")
            return result
        if pauses.active and pause_steps > 0 and O.iter - start >= state["next_pause"]:
            while O.iter - start >= state["next_pause"]:
                state["next_pause"] += pause_steps
            pauses.pause(dict(state, check_time=check_time["s"], strain_rate=dict(strain_rate)))


def resumed(pauses: pause.Pauses, what: str) -> dict | None:
    """The state of the loop `what` saved by the pause the stage resumes from, with this module's stage records
    (check_time, strain_rate) restored; None when the stage starts anew."""
    state = pauses.resumed(what)
    if state is None:
        return None
    check_time["s"] = state.pop("check_time")
    strain_rate.update(state.pop("strain_rate"))
    return state


class Progress:
    """One line every `every` seconds of wall time: what the run is doing and how far it is."""

    def __init__(self, label: str, every: float = 30.0):
        self.label, self.every, self.last = label, every, time.time()
        self.start_iter, self.start_wall = O.iter, time.time()

    def __call__(self, text: str = "") -> None:
        now = time.time()
        if now - self.last >= self.every:
            self.last = now
            rate = (O.iter - self.start_iter) / max(now - self.start_wall, 1e-9)
            print(f"  [{self.label}] t = {O.time:.1f} T0, Phi = {measure.solid_fraction():.4f}, {rate:.0f} steps/s {text}", flush=True)


def quenchable(ratios: dict, strain_rate: float, rate_limit: float) -> bool:
    """The packing has stopped rearranging: kinetic energy and stress both within 10 tolerances,
    and the cell nearly at rest (strain rate below 1% of its limit: the stress of a moving
    cell may pass through the goal)."""
    return ratios["kinetic"] < 10 and ratios["stress"] < 10 and strain_rate < 0.01 * rate_limit


def equilibrate(p: float, loading: Loading, label: str = "", max_time: float | None = None, strict: bool = True,
                history_to=None, hook=None, pauses: pause.Pauses = pause.NONE) -> Residuals:
    """Impose p and run until the four criteria of section II D 1 hold (checked every check_interval).

    Two phases: the paper's law (normal viscosity only) while the packing rearranges,
    then, once it has stopped (quenchable) or after loading.quench_time, the tangential
    and rolling viscosities (Loading.quench_damping) damp the elastic vibrations it
    leaves undamped.

    max_time (inertial times; default loading.max_stage_time): NotEquilibrated then, or,
    when not strict, the residuals at that time.
    history_to: a path; the contact list is then recorded every loading.history_interval
    inertial times and written there at the end (history.ContactHistory, Fig. 28).
    hook: an object with `every` (steps) and a call, made every `every` steps (see advance;
    one_step.Trace records the stress); not with history_to.
    pauses: pause every loading.pause_interval inertial times (pause.py), or resume from the last
    pause; not with hook or history_to (what they record lives in memory).
    """
    if hook is not None and history_to is not None:
        raise ValueError("equilibrate: give hook or history_to, not both")
    what = f"equilibrium at p = {p:.6g}"
    state = resumed(pauses, what)
    if state is None:
        set_pressure(p, loading)
    tol = tolerances(loading)
    f0 = current_f0()
    t = inertial_time(f0, p)
    rate_limit = loading.i_a / t  # set_pressure's limit
    interval = max(1, round(loading.check_interval * t / O.dt))
    max_steps = round((loading.max_stage_time if max_time is None else max_time) * t / O.dt)
    progress = Progress(label or f"p = {p:.4g}")
    if state is None:
        state = {"quench_step": O.iter + round(loading.quench_time * t / O.dt), "quenched": False}
    quench(loading, state["quenched"])  # the paper's law while the packing rearranges; a resumed pause as it was
    last = {}

    def check():
        measure.remove_drift()
        if loading.stop_free_spins:
            measure.stop_free_spins()
        r = measure.current_residuals(p, f0)
        last["r"] = r
        rate = max(abs(O.cell.velGrad[0, 0]), abs(O.cell.velGrad[1, 1]))
        if rate >= strain_rate["max"]:
            strain_rate.update(max=rate, limit=rate_limit)
        if not state["quenched"] and (quenchable(r.ratios(tol), rate, rate_limit) or O.iter >= state["quench_step"]):
            quench(loading, True)
            state["quenched"] = True
        return r.equilibrated(tol), r

    def report():
        ratios = last["r"].ratios(tol)
        progress("residual/tolerance: " + ", ".join(f"{k} {v:.2g}" for k, v in ratios.items())
                 + (", quenched" if state["quenched"] else ""))

    if history_to is not None:
        hook = history.ContactHistory(max(1, round(loading.history_interval * t / O.dt)))
    pause_steps = round(loading.pause_interval * t / O.dt) if hook is None else 0
    result = run_checking(check, interval, max_steps, what, report, strict, hook, pauses, pause_steps, state)
    if history_to is not None:
        hook.write(history_to)
    return result
