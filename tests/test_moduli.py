"""Elastic moduli from the stiffness matrix (section II D 3) against exact results:
a triangular lattice (affine response exact), straight chains (their compliances derived
here from the contact springs, compared with Eq. 18), floppy modes and a mechanism; and the cache of
moduli_table, which must keep its numbers exactly."""
import json

import numpy as np
import pandas as pd
import pytest
import scipy.sparse.linalg as spla

import moduli
import moduli_table
import stiffness
from synthetic import lattice_state, save


def triangular_bonds(nx=6, ny=6, d=1.0, kn=1e5, kt=1e5, kr=0.0):
    """A periodic triangular lattice of equal disks of diameter d (nx x ny, ny even): 3 bonds per disk."""
    h = d * np.sqrt(3) / 2
    pos = np.array([[(i + 0.5 * (j % 2)) * d, j * h] for j in range(ny) for i in range(nx)])
    ids, branch = [], []
    for j in range(ny):
        for i in range(nx):
            k = j * nx + i
            up = (j + 1) % ny
            # right, upper-right and upper-left neighbours
            right = j * nx + (i + 1) % nx
            if j % 2 == 0:
                ur, ul = up * nx + i, up * nx + (i - 1) % nx
            else:
                ur, ul = up * nx + (i + 1) % nx, up * nx + i
            for other, v in ((right, (d, 0.0)), (ur, (d / 2, h)), (ul, (-d / 2, h))):
                ids.append((k, other))
                branch.append(v)
    ids, branch = np.array(ids), np.array(branch)
    m = len(ids)
    b = stiffness.Bonds(ids=ids, branch=branch, normal=branch / d, r1=np.full(m, d / 2), r2=np.full(m, d / 2),
                        kn=np.full(m, kn), kt=np.full(m, kt), kr=np.full(m, kr), fn=np.ones(m))
    return b, pos, np.array([nx * d, ny * h])


@pytest.mark.parametrize("kt_over_kn,kr", [(1.0, 0.0), (0.5, 0.0), (0.2, 1e-4 * 1e5)])
def test_a_triangular_lattice_has_the_affine_moduli(kt_over_kn, kr):
    """Every disk is a centre of inversion: the affine field is exact, B = sqrt(3) K_N / 2, G = sqrt(3) (K_N + K_T) / 4."""
    kn = 1e5
    b, pos, cell = triangular_bonds(kt=kt_over_kn * kn, kr=kr)
    m = moduli.solve(b, len(pos), cell)
    assert m.bulk == pytest.approx(np.sqrt(3) * kn / 2, rel=1e-9)
    assert m.shear == pytest.approx(np.sqrt(3) * kn * (1 + kt_over_kn) / 4, rel=1e-9)
    # Eq. 14 is exact here: z = 6, Phi = pi / (2 sqrt 3), one diameter
    phi = np.pi / (2 * np.sqrt(3))
    assert moduli.voigt_bulk(6, phi, kn, [1.0]) == pytest.approx(m.bulk, rel=1e-12)
    assert moduli.reuss_bulk(6, phi, kn, [1.0], z2=1.0) == pytest.approx(m.bulk, rel=1e-12)  # equal forces, one diameter


def test_a_disk_without_bonds_and_a_loose_cluster_are_eliminated():
    b, pos, cell = triangular_bonds()
    n = len(pos)
    # two extra disks bonded to each other only (a loose pair) and one isolated disk
    extra = stiffness.Bonds(ids=np.vstack([b.ids, [[n, n + 1]]]), branch=np.vstack([b.branch, [[1.0, 0.0]]]),
                            normal=np.vstack([b.normal, [[1.0, 0.0]]]), r1=np.append(b.r1, 0.5), r2=np.append(b.r2, 0.5),
                            kn=np.append(b.kn, 1e5), kt=np.append(b.kt, 1e5), kr=np.append(b.kr, 0.0), fn=np.append(b.fn, 1.0))
    ref = moduli.solve(b, n, cell)
    m = moduli.solve(extra, n + 3, cell)
    assert m.n_kept == n
    assert m.bulk == pytest.approx(ref.bulk, rel=1e-10) and m.shear == pytest.approx(ref.shear, rel=1e-10)


def test_a_mechanism_coupled_to_a_strain_is_reported_not_computed():
    """Horizontal chains only: nothing resists the vertical strain."""
    b, pos, cell = triangular_bonds()
    horizontal = np.abs(b.branch[:, 1]) < 1e-12
    sub = b.subset(horizontal)
    with pytest.raises(moduli.MechanismError):
        moduli.solve(sub, len(pos), cell)


def chain_bonds(n, radius=0.5, kn=1e5, kt=1e5, kr=10.0):
    m = n - 1
    ids = np.array([[k, k + 1] for k in range(m)])
    branch = np.tile([2 * radius, 0.0], (m, 1))
    return stiffness.Bonds(ids=ids, branch=branch, normal=np.tile([1.0, 0.0], (m, 1)), r1=np.full(m, radius), r2=np.full(m, radius),
                           kn=np.full(m, kn), kt=np.full(m, kt), kr=np.full(m, kr), fn=np.zeros(m))


def chain_compliance(n, radius, kn, kt, kr):
    """Disk 0 clamped; the effective contact at the chain's middle x_m = (n - 1) R: generalised
    displacements of disk n-1's material point at x_m under a force (F_x, F_y) applied there and a moment."""
    k = stiffness.assemble(chain_bonds(n, radius, kn, kt, kr), n, periodic=False).tocsc()[3:, 3:]
    lever = (n - 1) * radius - 2 * (n - 1) * radius  # x_m - x_{n-1}
    # loads at x_m transported to disk n-1's centre: a force F_y at x_m gives the moment F_y (x_m - x_{n-1})
    load = np.zeros((k.shape[0], 3))
    last = 3 * (n - 2)
    load[last, 0] = 1.0
    load[last + 1, 1] = 1.0
    load[last + 2, 1] = lever
    load[last + 2, 2] = 1.0
    u = spla.splu(k).solve(load)
    ux, uy, th = u[last], u[last + 1], u[last + 2]
    point_y = uy + th * lever  # transverse displacement of the material point at x_m
    return ux[0], point_y[1], th[2], point_y[2], th[1]


@pytest.mark.parametrize("n", [2, 3, 5, 10, 20])
def test_straight_chains_have_the_compliances_summed_over_their_contacts(n):
    """Each contact k carries the transmitted force T and the moment Gamma + T s_k, s_k = (n - 2k) R its distance
    to the middle; the complementary energy gives
      1/K_N^(n) = (n-1)/K_N,  1/K_R^(n) = (n-1)/K_R,  1/K_T^(n) = (n-1)/K_T + n (n-1) (n-2) R^2 / (3 K_R),
    and no coupling between force and moment about the middle (sum of s_k = 0).
    Eq. 18's normal and rolling lines agree; its tangential line, (n-1)(4n^2 - 11n + 6) R^2 / (3 K_R), does not
    (it is 3 times this at n = 3 and 4 times for long chains)."""
    r, kn, kt, kr = 0.5, 1e5, 3e4, 10.0
    cn, ct, cr, c_tr, c_rt = chain_compliance(n, r, kn, kt, kr)
    assert cn == pytest.approx((n - 1) / kn, rel=1e-9)
    assert cr == pytest.approx((n - 1) / kr, rel=1e-9)
    assert ct == pytest.approx((n - 1) / kt + n * (n - 1) * (n - 2) * r**2 / (3 * kr), rel=1e-9)
    assert abs(c_tr) < 1e-9 * cr and abs(c_rt) < 1e-9 * cr


def test_the_energy_of_a_pressure_step_is_clapeyrons_and_shared_equally_by_a_lattice():
    """Sum of the bond energies = A / (2 B) for a unit pressure step (Clapeyron); every bond of the lattice
    takes the same share, so 95% of the energy needs 95% of the bonds (Fig. 24's measure)."""
    b, pos, cell = triangular_bonds(kt=0.5e5)
    m = moduli.solve(b, len(pos), cell)
    energy, forces = moduli.pressure_step_energies(b, len(pos), cell)
    assert energy.sum() == pytest.approx(cell[0] * cell[1] / (2 * m.bulk), rel=1e-9)
    assert np.allclose(energy, energy[0], rtol=1e-8)
    assert moduli.carrying_fraction(energy) == pytest.approx(np.ceil(0.95 * len(energy)) / len(energy))
    # the normal force increments balance the pressure step: Delta P = (1 / 2A) sum Delta N l (Eq. 2)
    assert (forces[:, 0] * 1.0).sum() / (2 * cell[0] * cell[1]) == pytest.approx(1.0, rel=1e-9)
    assert moduli.carrying_fraction([1.0, 1.0, 18.0, 0.0]) == pytest.approx(2 / 3)  # 19 of 20 needs the 18 and a 1; the 0 does not count


def test_a_floppy_loop_the_eliminations_miss_leaves_the_lattice_moduli_alone():
    """Without RR, a loop of three 2-contact disks hung on one lattice disk has a floppy mode (9 dofs, 8 constraints)
    that the eliminations keep; it couples to nothing, so the regularised solve gives the lattice's moduli."""
    b, pos, cell = triangular_bonds()
    n = len(pos)
    loop_ids = np.array([[0, n], [n, n + 1], [n + 1, n + 2], [n + 2, 0]])
    loop_branch = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    m = len(loop_ids)
    loop = stiffness.Bonds(ids=loop_ids, branch=loop_branch, normal=loop_branch, r1=np.full(m, 0.5), r2=np.full(m, 0.5),
                           kn=np.full(m, 1e5), kt=np.full(m, 1e5), kr=np.zeros(m), fn=np.ones(m))
    both = stiffness.Bonds(**{f: np.concatenate([getattr(b, f), getattr(loop, f)]) for f in b.__dataclass_fields__})
    assert not moduli.floppy_disks(both, n + 3).any()  # every disk has two contacts or more
    ref = moduli.solve(b, n, cell)
    m_loop = moduli.solve(both, n + 3, cell)
    assert m_loop.bulk == pytest.approx(ref.bulk, rel=1e-6) and m_loop.shear == pytest.approx(ref.shear, rel=1e-6)


def test_the_moduli_cache_keeps_its_rows_exactly_when_a_stage_is_added(tmp_path):
    """moduli_table.update computes only the new stage's row and writes every earlier row back as it read it, to the
    last digit: a cached number read back and written again is the same number (no churn in results/)."""
    law = dict(cohesive=True, d0_over_a=0.001, e_n=0.015, kappa=1e5, kr_over_kn_a2=1e-4, kt_over_kn=1.0, mu=0.5, mur_over_a=0.005)
    (tmp_path / "parameters.json").write_text(json.dumps(dict(law=law)))
    (tmp_path / "states").mkdir()
    rows = []
    rng = np.random.default_rng(3)
    for k, (stage, p) in enumerate((("00-load-p0.01", 0.01), ("01-load-p0.01334", 0.0133352143216332))):
        s = lattice_state(n_side=6, spacing=0.97 + 0.01 * k, cell=[6.1, 6.1], fn=rng.uniform(0.5, 1.5, 72), ft=rng.uniform(-0.1, 0.1, 72))
        save(s, tmp_path / "states" / f"{stage}.npz")
        rows.append(dict(stage=stage, branch="load", pressure=p, p_star=p, p_over_kn=p / law["kappa"]))
        pd.DataFrame(rows).to_csv(tmp_path / "summary.csv", index=False)
        table = moduli_table.update(tmp_path)
        text = (tmp_path / "moduli.csv").read_text().splitlines()
        if k == 0:
            first = text
    assert len(table) == 2 and text[:2] == first  # the header and the first stage's row, unchanged
    assert np.isfinite(table.phi).all() and table.phi.iloc[0] != table.phi.iloc[1]
    cached = pd.read_csv(tmp_path / "moduli.csv", dtype={"key": str}, float_precision="round_trip")
    assert cached.phi.tolist() == table.phi.tolist()  # what the report reads is what was computed
