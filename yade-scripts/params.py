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

#: mass per unit area that gives m = 1 to a disk of diameter a = 1
DENSITY = 4.0 / math.pi

#: default safety factor c of the time-step rule dt = c sqrt(m_min / K_max); the
#: plugin's CohPowderGuard refuses c above its maxSafety (0.3).  At c = 0.1 a
#: binary collision restitutes e_N within 5% for e_N = 0.015 (tests/test_two_disks.py).
DT_SAFETY = 0.1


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


def check_consistent(law: ContactLaw, prep: Preparation) -> None:
    """Pairs of parameters that contradict each other."""
    if prep.kind == "cohesionless":
        _check(not law.cohesive, "kind 'cohesionless' needs cohesive = False")
    else:
        _check(law.cohesive, f"kind {prep.kind!r} needs cohesive = True (the cohesionless preparation is kind 'cohesionless')")
