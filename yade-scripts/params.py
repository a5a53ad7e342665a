"""Physical parameters of the study, with the paper's values as defaults.

Gilabert, Roux & Castellanos, Phys. Rev. E 78, 031305 (2008): Table I for the
contact law (section II B).  Plain Python (no YADE), so that tests and analyses
can use it too.

Reduced units: a = diameter of the largest disk, m = mass of a disk of diameter
a, F0 = adhesion; time unit T0 = sqrt(a m / F0).  A cohesionless material has
F0 = 0; its force unit is then a K_N / kappa, i.e. K_N keeps the value it has in
the cohesive material and pressures are quoted as P / K_N (section II D 2).
Disks have unit thickness: a disk of diameter d has mass m (d/a)^2 and moment
of inertia (mass) d^2 / 8 about z.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

#: mass per unit area that gives m = 1 to a disk of diameter a = 1
DENSITY = 4.0 / math.pi

#: default safety factor c of the time-step rule dt = c sqrt(m_min / K_max); the
#: plugin's CohPowderGuard refuses c above its maxSafety (0.3).  At c = 0.1 a
#: binary collision restitutes e_N within 5% for e_N = 0.015 (tests/test_two_disks.py).
DT_SAFETY = 0.1


def damping_ratio(e: float) -> float:
    """Damping ratio zeta of the linear oscillator of restitution e: e = exp(-pi zeta / sqrt(1 - zeta^2)),
    zeta = -ln(e) / sqrt(pi^2 + ln^2 e); the same operations as the plugin's CohPowderLaw.dampingRatio."""
    ln_e = math.log(e)
    return -ln_e / math.sqrt(math.pi * math.pi + ln_e * ln_e)


class ParameterError(ValueError):
    """A parameter is unknown or out of its range."""


def _check(condition: bool, message: str) -> None:
    if not condition:
        raise ParameterError(message)


@dataclass(frozen=True)
class ContactLaw:
    """The contact law of section II B in the paper's dimensionless form (Table I).

    mu            Coulomb friction coefficient, on the elastic normal force only.
    e_n           normal restitution coefficient without adhesion, in (0, 1].
    kappa         stiffness parameter a K_N / F0.
    kt_over_kn    K_T / K_N.
    d0_over_a     adhesion range D0 / a.
    kr_over_kn_a2 rolling stiffness K_R / (K_N a^2) (used only if mur_over_a > 0).
    mur_over_a    rolling friction length mu_R / a; 0 = no rolling resistance,
                  the paper's RR value is 0.005 (l = a/100, mu_R = mu l).
    cohesive      False for the cohesionless material (F0 = 0).
    """

    mu: float = 0.5
    e_n: float = 0.015
    kappa: float = 1e5
    kt_over_kn: float = 1.0
    d0_over_a: float = 1e-3
    kr_over_kn_a2: float = 1e-4
    mur_over_a: float = 0.0
    cohesive: bool = True

    def __post_init__(self) -> None:
        _check(self.mu >= 0, f"mu must be >= 0, got {self.mu}")
        _check(0 < self.e_n <= 1, f"e_n must be in (0, 1], got {self.e_n}")
        _check(self.kappa > 0, f"kappa must be > 0, got {self.kappa}")
        _check(self.kt_over_kn >= 0, f"kt_over_kn must be >= 0, got {self.kt_over_kn}")
        _check(0 < self.d0_over_a < 0.1, f"d0_over_a must be in (0, 0.1), got {self.d0_over_a}")
        _check(self.kr_over_kn_a2 >= 0, f"kr_over_kn_a2 must be >= 0, got {self.kr_over_kn_a2}")
        _check(0 <= self.mur_over_a <= 1, f"mur_over_a must be in [0, 1], got {self.mur_over_a}")
        _check(isinstance(self.cohesive, bool), f"cohesive must be True or False, got {self.cohesive!r}")

    @classmethod
    def with_rolling_length(cls, l_over_a: float, **kw) -> "ContactLaw":
        """RR from a surface length l (section II B): mu_R = mu l, K_R = K_N l^2."""
        mu = kw.pop("mu", cls.mu)
        return cls(mu=mu, mur_over_a=mu * l_over_a, kr_over_kn_a2=l_over_a**2, **kw)

    @property
    def rolling(self) -> bool:
        return self.mur_over_a > 0 and self.kr_over_kn_a2 > 0

    # values in reduced units (a = m = F0 = 1), as CohPowderMat takes them
    @property
    def kn(self) -> float:
        return self.kappa

    @property
    def f0(self) -> float:
        return 1.0 if self.cohesive else 0.0

    def material_values(self) -> dict:
        """Attributes of CohPowderMat, in reduced units."""
        return dict(
            kn=self.kn,
            kt=self.kt_over_kn * self.kn,
            mu=self.mu,
            f0=self.f0,
            d0=self.d0_over_a,
            eN=self.e_n,
            kr=self.kr_over_kn_a2 * self.kn if self.rolling else 0.0,
            muR=self.mur_over_a if self.rolling else 0.0,
            density=DENSITY,
        )

    def detection_factor(self, r_min: float) -> float:
        """Bo1/Ig2 enlargement so that every pair with gap below D0 interacts.

        Two disks of radii r1, r2 >= r_min interact when their distance is below
        f (r1 + r2), i.e. for gaps below (f - 1)(r1 + r2) >= 2 (f - 1) r_min; f is
        1 + D0 / (2 r_min), rounded up by one part in 10^6.  Without adhesion
        nothing beyond contact is detected (f = 1).
        """
        if not self.cohesive:
            return 1.0
        return (1.0 + self.d0_over_a / (2.0 * r_min)) * (1.0 + 1e-6)

    def time_step(self, safety: float = DT_SAFETY, r_min: float = 0.25) -> float:
        """dt = safety * sqrt(m_min / K_max), K_max = max(K_N, 3 K_T, 2 K_R / r_min^2).

        r_min defaults to a/4, the smallest radius of diameters uniform in [a/2, a].

        m_min = DENSITY pi r_min^2 is the mass of the smallest disk.  Same rule as
        CohPowderLaw.timeStep in the plugin (written again here so that it can
        be used without YADE; a test checks that both agree).
        """
        _check(safety > 0, f"time-step safety factor must be > 0, got {safety}")
        v = self.material_values()
        m_min = DENSITY * math.pi * r_min**2
        k_max = max(v["kn"], 3.0 * v["kt"], 2.0 * v["kr"] / r_min**2)
        return safety * math.sqrt(m_min / k_max)

    def velocity_scale(self) -> float:
        """V* = sqrt(F0 D0) (Eq. 3), in a / T0."""
        return math.sqrt(self.f0 * self.d0_over_a)


PREPARATIONS = ("type1", "type2", "cohesionless")


@dataclass(frozen=True)
class Preparation:
    """How the initial equilibrated sample is made (section II C, Table II).

    kind            type1: velocities zeroed, pressure control started;
                    type2: Maxwellian velocities, aggregation in a fixed cell first;
                    cohesionless: F0 = 0, compressed to P/K_N = first_pressure.
    n               number of disks (Table II: 1400, 5600, 10976).
    seed            seed of the random fluid and velocities.
    phi_i           solid fraction of the initial hard-disk fluid.
    v0_over_vstar   type 2 only: mean quadratic velocity V0 over V* = sqrt(F0 D0) (Eq. 3).
    first_pressure  the lowest pressure: P* = a P / F0 (cohesive), P / K_N (cohesionless);
                    None means the paper's value (0.01, or 1e-5 without cohesion).
    """

    kind: str = "type2"
    n: int = 1400
    seed: int = 1
    phi_i: float = 0.36
    v0_over_vstar: float = 9.5
    first_pressure: float | None = None

    def __post_init__(self) -> None:
        _check(self.kind in PREPARATIONS, f"kind must be one of {', '.join(PREPARATIONS)}, got {self.kind!r}")
        _check(isinstance(self.n, int) and self.n >= 2, f"n must be an integer >= 2, got {self.n!r}")
        _check(isinstance(self.seed, int) and self.seed >= 0, f"seed must be an integer >= 0, got {self.seed!r}")
        _check(0 < self.phi_i < 0.5, f"phi_i must be in (0, 0.5), got {self.phi_i}")
        _check(self.v0_over_vstar > 0, f"v0_over_vstar must be > 0, got {self.v0_over_vstar}")
        if self.first_pressure is None:
            object.__setattr__(self, "first_pressure", 1e-5 if self.kind == "cohesionless" else 0.01)
        _check(self.first_pressure > 0, f"first_pressure must be > 0, got {self.first_pressure}")


#: the engines that can step a scene (Loading.engine; yade-scripts/scene.py builds them)
ENGINES = ("flat", "yade")

PROGRAMS = ("preparation", "loading", "consolidation", "moist_tamping", "reload")

#: the paper's pressure step factor on loading (section II D 2)
P_FACTOR = 10 ** (1 / 8)


@dataclass(frozen=True)
class Loading:
    """The compression program after the preparation (section II D 2) and its numerics.

    program         preparation: only the initial equilibrated sample;
                    loading: pressure x p_factor per step from the first pressure up
                      to p_max, no unloading (the error-against-run-time series);
                    consolidation: pressure x p_factor per step from the first
                      pressure up to p_max, then the same steps down;
                    moist_tamping: up to p_max, then F0 set to zero, re-equilibrated,
                      and unloaded by the same steps to P / K_N = tamped_pressure
                      (section III E);
                    reload: up to p_max, with, from each pressure in unload_from,
                      a branch down to the first pressure; the last branch is
                      reloaded up to p_max (Fig. 13).
    p_max           highest pressure, same unit as Preparation.first_pressure; None:
                    the paper's 13.33 (P*) or 1.334e-3 (P / K_N, cohesionless).
    p_factor        pressure ratio of two successive steps (10^(1/8)).
    unload_from     reload only: pressures (on the loading ladder) where branches start.
    tamped_pressure moist_tamping only: the final P / K_N of the unloading.
    tamp_fractions  moist_tamping only: F0 / F0_initial of the states the adhesion goes
                      through on its way to zero, each equilibrated at p_max before the
                      next (decreasing, in (0, 1)); () sets F0 to zero at once, as the
                      paper does (section III E).  Not in the paper: whether a gradual
                      removal moves the packing less.
    branch_of       a sample whose stages this one shares, or "" for none: the stages
                      of this program that are also stages of that sample's (the same
                      name after the same parent: the loading of a moist_tamping or a
                      reload program and of a consolidation one) are read from its
                      folder, not run again, and must all be done there; only the
                      stages after them run in this row's folder.  Its parameters must
                      be this row's but for those of the stages that follow (program,
                      p_max, unload_from, tamped_pressure, tamp_fractions,
                      pause_interval, max_stage_time; study.BRANCH_FREE).
                      A folder, relative to the parent of this row's
                      (results/<table>/): a sample of the same table ('t2RR-s1'), of
                      another ('../series-n1400/t2RR-s1'), or absolute.
    i_a             inertia parameter I_a = eps_dot_max T0 (Eqs. 4-5), with a P in
                    place of F0 without adhesion (section II D 2).
    dt_safety       safety factor c of the time step dt = c sqrt(m_min / K_max).
    cell_mass       mass of the cell's equation of motion, in units of the total
                    mass of the disks (1: Parrinello and Rahman's usual choice, and
                    YADE's default).  The paper does not give it; it matters for
                    the samples the cell compresses from the fluid: at N = 200,
                    type 1 with RR, Phi = 0.641 for a cell 500 times lighter, 0.677
                    for about this one (the paper: 0.688 at N = 1400); cohesionless
                    at N = 400, 0.802 for this one, 0.808 for one 10 times heavier
                    (paper 0.811), and type 1 without RR 0.704, 0.698 (0.723)
                    (tables/cell-dynamics.table; 0.714 with this mass and
                    cell_damping = 0).  With this mass the compression
                    is limited by the cell's inertia (its acceleration falls as
                    1 / N), not by I_a: each stage's summary row has its largest
                    strain rate over the limit, max_rate_over_limit.  One loading
                    step from a common state collapses about twice as far with a
                    cell 100 times lighter (one_step.py; N = 300 and 1400), but a
                    whole loading from the gel gives the same curve within the
                    seeds' scatter, with 35% fewer steps, and a first compression
                    0.013-0.025 looser (N = 400, three seeds, error-vs-time.table).
                    The default stays 1 (README, "Decision"): it matches Tables
                    II-III at N = 1400, at the price of an I_a that cannot bind.
    cell_damping    growDamping of the cell's equation of motion (PeriStressController2D, as PeriTriaxController)
                    (the grains themselves are not damped).  Not in the paper; undamped (0), the direct
                    compressions end closer to Table II (N = 400: cohesionless 0.805, type 1 0.714 against
                    0.802, 0.704), type 2 +0.026 +- 0.013 denser, further from it (0.522 against
                    0.496, seed-to-seed spread 0.03-0.06; tables/cell-dynamics.table, README).
    e_t, e_r        restitutions of a tangential and a rolling contact viscosity
                    (CohPowderMat.zetaT, zetaR are their damping ratios), NOT in the
                    paper's law: 1 = none.  With the
                    normal viscosity alone the vibrations of loose networks that
                    change no gap (tangential, and rolling with RR) are not damped,
                    and equilibrium is not reached (N = 200, type 1 with RR: forces
                    100 times the tolerance after 150 T0).  They are switched on only
                    to end a stage, once the packing has stopped rearranging (kinetic
                    energy and stress within 10 tolerances, cell strain rate below
                    1% of its limit) or after
                    quench_time: used from the start, they make contacts stickier and
                    the type 1 packing looser (N = 200, RR: Phi 0.620 against 0.657).
                    Both vanish at rest: equilibrium states obey the paper's static law.
    kr_viscous      without rolling resistance, the stiffness scale K / (K_N a^2) of the
                    rolling viscosity (set as CohPowderMat.kr, which is then no spring;
                    with RR, K_R itself): the
                    paper's RR value 1e-4.  Without RR nothing else damps rolling: at
                    N = 1400, type 1 without RR, forces stayed about 110 tolerances for
                    100 T0 after the quench, the relative motion at the contacts being pure
                    rolling (rms 1.2e-4 a / T0, against 6e-8 of slip).  0: none.
    quench_zeta     damping ratio of both quench viscosities, in place of those of e_t and
                    e_r (None, the default: e_t = e_r = 0.1 give 0.59); above 1 they are
                    overdamped, which no restitution can say (N = 200, type 2 with RR, the
                    step P* 0.01 -> 0.0133: equilibrium after 16 T0 at 2 against 32 T0 at
                    0.59).
    quench_time     longest time, in inertial times, before e_t and e_r are switched on.
    quench_local_damping
                    Cundall's non-viscous damping (YADE's NewtonIntegrator.damping: each
                    component of a disk's acceleration scaled by 1 - d sign(a v), v its
                    velocity relative to the cell's affine field), switched on with the
                    quench viscosities, NOT in the paper; 0, the default: none.  It
                    vanishes at rest, as they do.  The contact viscosities damp a mode
                    in proportion to its frequency, which leaves a gel's slowest
                    collective modes (most likely its long arms bending) nearly
                    undamped; this one takes the same share of every mode's energy per
                    cycle (with the large RR: 4.4-5.6 times fewer steps to equilibrium
                    at d = 0.7, quench-zeta table).  In [0, 1).
    stop_free_spins at every equilibrium check, set to zero the spin of disks without any
                    interaction (measure.stop_free_spins): nothing damps it, it carries no
                    force, and in a cohesionless packing with RR (N = 1400) the spin of
                    254 contactless rattlers held the kinetic energy at 40 tolerances.
    tol_force, tol_moment, tol_stress, tol_kinetic
                    equilibrium tolerances of section II D 1, in units of F1,
                    F1 a, F1 / a, F1 a.
    check_interval  time between two equilibrium checks, in inertial times.
    max_stage_time  a stage that is not equilibrated after this many inertial
                    times stops the run (its last state is kept).
    aggregation_time type 2: longest free aggregation, in T0.
    history_at      the loading stage whose motion is recorded (Fig. 28, Table IV): its
                    pressure, on the loading ladder; None: the paper's step, P* from
                    0.177 to 0.2371, for cohesive samples, none for cohesionless ones;
                    0: none.
    history_interval time between two records of the contact list, in inertial times
                    (the paper's 0.16 T0).
    pause_interval  time between two pauses of a stage, in inertial times (T0 for the
                    aggregation); 0: none.  A pause saves the stage in the middle, so
                    that a stage longer than a working session (N = 5600) resumes
                    there; the run reloads what it saved and goes on, interrupted or
                    not, on the same trajectory.  Numerics, not physics: the reload
                    changes the last bits, as any other numerical choice (pause.py).
    p0_time         type 2: longest equilibration at P = 0, in T0.  The loose gel left
                    by aggregation is barely rigid: under pressure control at P = 0
                    it creeps (N = 200 with RR: Phi from 0.373 to 0.344 in 800 T0,
                    residuals within a few tolerances all along).  The paper sets
                    this intermediate state aside (section II C); the stage ends
                    equilibrated or at this budget, and its summary row says which.
    engine          which engines step the scene: "flat", the plugin's CohPowderEngine2D (the
                    whole step on flat arrays of its own, YADE's containers written when
                    Python reads them); "yade", the plugin's engines on YADE's containers
                    (InteractionLoop2D, NewtonIntegrator2D, YADE's collider).  The same law
                    and equations of motion, the contact forces summed in another order:
                    numerics, not physics (docs/engines.md).
    """

    program: str = "consolidation"
    p_max: float | None = None
    p_factor: float = P_FACTOR
    unload_from: tuple = ()
    tamped_pressure: float = 1e-5
    tamp_fractions: tuple = ()
    branch_of: str = ""
    i_a: float = 0.05
    dt_safety: float = DT_SAFETY
    cell_mass: float = 1.0
    cell_damping: float = 0.25
    e_t: float = 0.1
    e_r: float = 0.1
    quench_zeta: float | None = None
    kr_viscous: float = 1e-4
    stop_free_spins: bool = True
    quench_time: float = 1000.0
    quench_local_damping: float = 0.0
    tol_force: float = 1e-5
    tol_moment: float = 1e-5
    tol_stress: float = 1e-5
    tol_kinetic: float = 5e-8
    check_interval: float = 0.25
    max_stage_time: float = 5000.0
    aggregation_time: float = 5000.0
    p0_time: float = 100.0
    history_at: float | None = None
    history_interval: float = 0.16
    pause_interval: float = 0.0
    engine: str = "flat"

    def __post_init__(self) -> None:
        _check(self.program in PROGRAMS, f"program must be one of {', '.join(PROGRAMS)}, got {self.program!r}")
        _check(self.p_max is None or self.p_max > 0, f"p_max must be > 0, got {self.p_max}")
        _check(self.p_factor > 1, f"p_factor must be > 1, got {self.p_factor}")
        _check(isinstance(self.unload_from, (tuple, list)) and all(p > 0 for p in self.unload_from),
               f"unload_from must be a tuple of pressures > 0, got {self.unload_from!r}")
        object.__setattr__(self, "unload_from", tuple(self.unload_from))
        _check(self.tamped_pressure > 0, f"tamped_pressure must be > 0, got {self.tamped_pressure}")
        fractions = self.tamp_fractions
        _check(isinstance(fractions, (tuple, list)) and all(isinstance(f, (int, float)) and 0 < f < 1 for f in fractions)
               and all(a > b for a, b in zip(fractions, fractions[1:])),
               f"tamp_fractions must be a decreasing tuple of fractions in (0, 1), got {fractions!r}")
        object.__setattr__(self, "tamp_fractions", tuple(float(f) for f in fractions))
        _check(isinstance(self.branch_of, str), f"branch_of must be a folder name (a string), got {self.branch_of!r}")
        _check(0 < self.i_a <= 1, f"i_a must be in (0, 1], got {self.i_a}")
        _check(0 < self.dt_safety <= 0.3, f"dt_safety must be in (0, 0.3] (the guard's limit), got {self.dt_safety}")
        _check(self.cell_mass > 0, f"cell_mass must be > 0, got {self.cell_mass}")
        _check(0 <= self.cell_damping < 1, f"cell_damping must be in [0, 1), got {self.cell_damping}")
        _check(0 < self.e_t <= 1, f"e_t must be in (0, 1], got {self.e_t}")
        _check(0 < self.e_r <= 1, f"e_r must be in (0, 1], got {self.e_r}")
        _check(self.quench_zeta is None or self.quench_zeta > 0, f"quench_zeta must be > 0 (or None), got {self.quench_zeta}")
        _check(self.kr_viscous >= 0, f"kr_viscous must be >= 0, got {self.kr_viscous}")
        _check(0 <= self.quench_local_damping < 1, f"quench_local_damping must be in [0, 1), got {self.quench_local_damping}")
        _check(isinstance(self.stop_free_spins, bool), f"stop_free_spins must be True or False, got {self.stop_free_spins!r}")
        _check(self.history_at is None or self.history_at >= 0, f"history_at must be >= 0, got {self.history_at}")
        _check(self.pause_interval >= 0, f"pause_interval must be >= 0 (0: no pauses), got {self.pause_interval}")
        _check(self.engine in ENGINES, f"engine must be one of {', '.join(ENGINES)}, got {self.engine!r}")
        for name in ("history_interval", "tol_force", "tol_moment", "tol_stress", "tol_kinetic", "check_interval", "max_stage_time", "aggregation_time", "p0_time", "quench_time"):
            _check(getattr(self, name) > 0, f"{name} must be > 0, got {getattr(self, name)}")

    def quench_damping(self) -> tuple[float, float]:
        """(zeta_T, zeta_R) of the quench viscosities: quench_zeta, or the damping ratios of e_t, e_r."""
        if self.quench_zeta is not None:
            return self.quench_zeta, self.quench_zeta
        return damping_ratio(self.e_t), damping_ratio(self.e_r)

    def history_pressure(self, prep: Preparation) -> float | None:
        """The pressure of the recorded loading stage (history_at), None for none."""
        if self.history_at is None:
            return None if prep.kind == "cohesionless" else 0.01 * P_FACTOR**11
        return self.history_at or None

    def branch_source(self, folder) -> Path | None:
        """The folder of the sample this one branches from (branch_of, relative to the parent of the row's
        `folder`), resolved; None for a row that is no branch."""
        return (Path(folder).parent / self.branch_of).resolve() if self.branch_of else None

    def highest_pressure(self, prep: Preparation) -> float:
        if self.p_max is not None:
            return self.p_max
        return 1.334e-3 if prep.kind == "cohesionless" else 13.33


def pressure_ladder(first: float, last: float, factor: float = P_FACTOR) -> list[float]:
    """first, first f, first f^2, ... up to last (included when within 0.1% of a rung).

    The paper's rungs: 0.01 10^(k/8) up to 13.33 (k = 25), 1e-5 10^(k/8) up to 1.334e-3.
    """
    _check(0 < first <= last, f"need 0 < first <= last pressure, got {first}, {last}")
    rungs = []
    k = 0
    while first * factor**k <= last * 1.001:
        rungs.append(first * factor**k)
        k += 1
    return rungs


def check_consistent(law: ContactLaw, prep: Preparation, loading: Loading | None = None) -> None:
    """Pairs of parameters that contradict each other."""
    if loading is not None:
        p_max = loading.highest_pressure(prep)
        _check(p_max >= prep.first_pressure, f"p_max ({p_max}) is below first_pressure ({prep.first_pressure})")
        _check(loading.program != "moist_tamping" or law.cohesive, "program 'moist_tamping' needs a cohesive material")
        _check(loading.program == "reload" or not loading.unload_from, "unload_from is only used by program 'reload'")
        _check(loading.program == "moist_tamping" or not loading.tamp_fractions, "tamp_fractions is only used by program 'moist_tamping'")
        ladder = pressure_ladder(prep.first_pressure, p_max, loading.p_factor)
        for p in loading.unload_from:
            _check(any(abs(p / q - 1) < 1e-3 for q in ladder),
                   f"unload_from pressure {p} is not on the loading ladder ({', '.join(f'{q:.4g}' for q in ladder)})")
        _check(loading.program != "reload" or loading.unload_from, "program 'reload' needs unload_from")
        p_h = loading.history_at
        _check(not p_h or any(abs(p_h / q - 1) < 1e-3 for q in ladder[1:]),
               f"history_at pressure {p_h} is not above the first on the loading ladder ({', '.join(f'{q:.4g}' for q in ladder)})")
    if prep.kind == "cohesionless":
        _check(not law.cohesive, "kind 'cohesionless' needs cohesive = False")
    else:
        _check(law.cohesive, f"kind {prep.kind!r} needs cohesive = True (the cohesionless preparation is kind 'cohesionless')")
