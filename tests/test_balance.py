"""A state's equilibrium recomputed from its file (analysis/balance.py) on hand-built states whose loads are known."""
import numpy as np
import pytest

import balance
from state import State
from synthetic import lattice_state

N_SIDE = 6  # a 6 x 6 square lattice of unit disks, 72 contacts


def lattice(fn=1.0, ft_x=0.0, gamma_x=0.0, meta=None, **arrays) -> State:
    """The lattice with normal force fn on every contact, and a tangential force ft_x and rolling moment gamma_x on
    the contacts along x (those come first in each disk's pair of rows), at rest, no gap."""
    m = 2 * N_SIDE**2
    along_x = np.arange(m) % 2 == 0
    s = lattice_state(N_SIDE, fn=np.full(m, fn), ft=np.where(along_x, ft_x, 0.0), gamma=np.where(along_x, gamma_x, 0.0))
    rest = dict(gap=np.zeros(m), rolling_viscous=np.zeros(m), vel=np.zeros((N_SIDE**2, 2)), spin=np.zeros(N_SIDE**2))
    return State({**s.arrays, **rest, **arrays}, meta or {})


def test_the_stress_of_a_square_lattice_is_its_contact_force_over_its_spacing():
    """Eq. 2 on a square lattice of spacing a with normal force N on every contact: sigma = N / a on both axes, no
    shear; a tangential force T on the contacts along x adds sigma_yx = T / a only (F along y, branch along x)."""
    assert balance.stress_tensor(lattice(fn=0.3)) == pytest.approx(np.diag([0.3, 0.3]), abs=1e-15)
    assert balance.stress_tensor(lattice(fn=0.3, ft_x=0.02)) == pytest.approx(np.array([[0.3, 0.0], [0.02, 0.3]]), abs=1e-15)


def test_the_net_moments_are_the_tangential_forces_lever_arms_and_the_rolling_moments_cancel():
    """T on every contact along x: each disk (radius 1/2) is the first disk of one and the second of another, and takes
    -T/2 from each, -T in all; its net force is zero.  A rolling moment Gamma on the same contacts gives +Gamma to the
    second disk and -Gamma to the first: no net moment.  The moments' sum is minus the area times the stress's
    antisymmetric part (sigma_yx - sigma_xy): angular momentum is balanced."""
    s = lattice(ft_x=0.02, gamma_x=0.005)
    assert balance.net_moments(s) == pytest.approx(np.full(N_SIDE**2, -0.02), abs=1e-15)
    assert balance.net_moments(lattice(gamma_x=0.005)) == pytest.approx(np.zeros(N_SIDE**2), abs=1e-15)
    assert s.net_forces() == pytest.approx(np.zeros((N_SIDE**2, 2)), abs=1e-15)
    sigma = balance.stress_tensor(s)
    assert balance.net_moments(s).sum() == pytest.approx(-N_SIDE**2 * (sigma[1, 0] - sigma[0, 1]), abs=1e-13)
    # an overlap h moves the contact point to r + h/2 from each centre: arms 1/2 - 0.005
    overlapped = lattice(ft_x=0.02, gap=np.full(2 * N_SIDE**2, -0.01))
    assert balance.net_moments(overlapped) == pytest.approx(np.full(N_SIDE**2, -2 * 0.02 * (0.5 - 0.005)), abs=1e-15)


def test_the_kinetic_energy_counts_a_unit_disks_mass_as_one_and_its_inertia_as_an_eighth():
    """A disk of diameter a has the mass m = 1 (the unit) and the inertia m a^2 / 8 of a disk: velocity (3, 4) and spin 4
    give 25/2 + 1; the others at rest; per grain."""
    vel, spin = np.zeros((N_SIDE**2, 2)), np.zeros(N_SIDE**2)
    vel[7], spin[7] = (3.0, 4.0), 4.0
    assert balance.kinetic_energy_per_grain(lattice(vel=vel, spin=spin)) == pytest.approx(13.5 / N_SIDE**2, rel=1e-14)
    # relative to the cell's affine field when the file has it
    fluctuation = np.zeros((N_SIDE**2, 2))
    assert balance.kinetic_energy_per_grain(lattice(vel=vel, spin=spin, vel_fluctuation=fluctuation)) == pytest.approx(
        1.0 / N_SIDE**2, rel=1e-14)


def test_the_residuals_are_over_the_samples_tolerances_in_units_of_f1():
    """The lattice at sigma = 2 under P = 2 (1 + 1e-6): F1 = max(F0, P a) = P with F0 = 1, stress residual 2e-6 over the
    tolerance 1e-5 F1; F1 = F0 = 3 with F0 = 3; a net force of 1e-5 on one disk (a contact force changed) over
    tol_force F1."""
    loading = dict(tol_force=1e-5, tol_moment=1e-5, tol_stress=1e-5, tol_kinetic=5e-8)
    s = lattice(fn=2.0, meta=dict(stage=dict(pressure=2.0 * (1 + 1e-6), f0=1.0), loading=loading))
    q = balance.ratios(s)
    assert q["stress"] == pytest.approx(2e-6 / (1e-5 * 2.0 * (1 + 1e-6)), rel=1e-8)
    assert q["force"] == q["moment"] == q["kinetic"] == 0
    s3 = lattice(fn=2.0, meta=dict(stage=dict(pressure=2.0, f0=3.0), loading=loading))
    assert balance.residuals(s3, 2.0, 3.0).f1 == 3.0 and balance.ratios(s3)["stress"] == pytest.approx(0, abs=1e-9)
    fn = np.full(2 * N_SIDE**2, 2.0)
    fn[0] += 1e-5  # disk 0 pushed by 1e-5 more along -x, its neighbour along +x
    pushed = State({**s.arrays, "fn_elastic": fn}, s.meta)
    assert balance.ratios(pushed)["force"] == pytest.approx(1e-5 / (1e-5 * 2.0 * (1 + 1e-6)), rel=1e-8)
