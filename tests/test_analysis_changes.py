"""Contact changes (Table IV, Fig. 28), x22, the non-affine displacement field (Fig. 27), Z2 (Eq. 15),
Eq. 8 and the bootstrap of Eq. 11, on hand-built inputs whose answers are known."""
import numpy as np
import pytest

import consolidation
import contacts
import coordination
import displacement
import forces
from state import State
from synthetic import lattice_state


def test_table_iv_counts_maintained_destroyed_and_created_contacts():
    a = lattice_state()
    m = len(a.ids)
    lost = np.zeros(m, bool)
    lost[[3, 10, 11]] = True
    b_arrays = dict(a.arrays)
    b_arrays["contact"] = ~lost  # three contacts open (distant pairs now)...
    extra = np.array([[0, 7], [1, 8]])  # ...and two new ones appear
    for k, v in dict(ids=extra, contact=np.ones(2, bool)).items():
        b_arrays[k] = np.concatenate([b_arrays[k], v])
    b_arrays["cell"] = a.cell * 0.99
    c = contacts.changes(a, State(b_arrays, {}))
    assert (c["n_initial"], c["maintained"], c["destroyed"], c["created"]) == (m, m - 3, 3, 2)
    assert c["destroyed_frac"] == pytest.approx(3 / m)
    assert c["d_phi_pct"] == pytest.approx(100 * (1 / 0.99**2 - 1))
    assert c["d_z_pct"] == pytest.approx(100 * ((m - 1) / m - 1))
    # the pair's order in the file does not matter
    swapped = dict(a.arrays, ids=a.ids[:, ::-1].copy())
    assert contacts.changes(a, State(swapped, {}))["maintained"] == m


def test_history_rates_are_relative_to_the_previous_record(tmp_path):
    path = tmp_path / "h.npz"
    # record 0: contacts (0,1), (1,2), (2,3), (3,4); record 1: (1,2) lost, (0,2) gained; record 2: (0,2) and (2,3) lost
    rec = np.array([0, 0, 0, 0, 1, 1, 2, 2])
    ids = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [0, 2], [1, 2], [0, 2], [2, 3]])
    created = np.array([1, 1, 1, 1, 1, 0, 0, 0], bool)
    np.savez(path, event_record=rec, event_ids=ids, event_created=created, n_contacts=np.array([4, 4, 2]),
             t=np.array([0.0, 0.16, 0.32]), phi=np.array([0.5, 0.51, 0.52]))
    df = contacts.history_rates(path)
    assert list(df.gained) == [1, 0] and list(df.lost) == [1, 2]
    assert list(df.x_plus) == [0.25, 0.0] and list(df.x_minus) == [0.25, 0.5]
    assert df.rel_density.iloc[-1] == pytest.approx(0.04)


def test_x22_counts_contacts_between_two_coordinated_disks():
    ring = lattice_state(n_side=4)
    keep = np.zeros(len(ring.ids), bool)
    keep[0::2] = True  # only the x bonds: closed rows, every disk 2-coordinated
    assert contacts.x22(State(dict(ring.arrays, contact=keep), {})) == 1.0
    assert contacts.x22(ring) == 0.0  # square lattice: z = 4 everywhere


def test_the_affine_part_of_a_homogeneous_compression_is_removed_exactly():
    rng = np.random.default_rng(1)
    a = lattice_state(n_side=6, jitter=rng.uniform(-0.2, 0.2, (36, 2)))
    f = np.array([0.97, 0.95])
    u = rng.normal(0, 0.05, (36, 2))
    u -= u.mean(axis=0)
    shift = np.array([0.3, -0.2])  # a rigid translation means nothing in a periodic cell
    b = State(dict(a.arrays, cell=a.cell * f, pos=(a.pos * f + u + shift) % (a.cell * f)), {})
    d = displacement.fields(a, b)
    assert np.allclose(d["nonaffine"], u, atol=1e-12)  # disks crossing the boundary included
    assert d["rms_affine"] == pytest.approx(np.sqrt(((a.pos * (f - 1)) ** 2).sum(axis=1).mean()))


def test_z2_is_one_for_equal_normal_forces_and_the_second_moment_ratio_otherwise():
    s = lattice_state(n_side=4)
    assert forces.z2_tilde(s, 1.0, 0.0) == pytest.approx(1.0)
    m = len(s.ids)
    fn = np.where(np.arange(m) % 2 == 0, 1.0, 3.0)
    ft = np.full(m, 0.5)
    gamma = np.full(m, 0.01)
    s = lattice_state(n_side=4, fn=fn, ft=ft, gamma=gamma)
    expected = (np.mean(fn**2) + 0.25 / 0.5 + 1e-4 / 1e-4) / 4.0
    assert forces.z2_tilde(s, 0.5, 1e-4) == pytest.approx(expected)
    parts = forces.z2_parts(s, 0.5, 1e-4)  # <F_N> = 2: each term over 4
    assert parts == pytest.approx(dict(normal=5.0 / 4.0, tangential=0.5 / 4.0, rolling=1.0 / 4.0))
    assert forces.z2_parts(s, 0.5, 0.0)["rolling"] == 0.0  # no RR: no rolling term


def test_eq8_fit_recovers_its_parameters_from_noisy_data():
    rng = np.random.default_rng(3)
    p = 1e-5 * 10 ** (np.arange(17) / 8)
    z = coordination.eq8(p, 3.03, 3.5, 0.34) + rng.normal(0, 0.002, p.size)
    f = coordination.fit_eq8(p, z)
    assert f["z0_star"] == pytest.approx(3.03, abs=4 * f["z0_star_err"] + 1e-3)
    assert f["beta"] == pytest.approx(0.34, abs=4 * f["beta_err"])
    assert f["beta_err"] < 0.05


def test_eq7_is_linear_elasticity_of_the_cell_area():
    # a 2D body of bulk modulus B: dA/A = -dP/B at fixed mass, so dPhi/Phi = dP/B to first order
    phi_r, p_r, b = 0.8, 1.0, 1000.0
    dp = 1e-3
    area_ratio = 1 - dp / b
    assert consolidation.eq7(p_r + dp, phi_r, p_r, b) == pytest.approx(phi_r / area_ratio, rel=1e-11)
    assert consolidation.recovered_share(0.80, 0.81, 0.801) == pytest.approx(0.9)


def test_the_bootstrap_over_samples_brackets_the_truth():
    rng = np.random.default_rng(5)
    p = 0.0237 * 10 ** (np.arange(23) / 8)
    truth = dict(phi0=0.469, lam=0.349, alpha=1.19, p1=0.271)
    curves = []
    for _ in range(4):  # sample-to-sample scatter of 1/Phi about 0.01, as the paper's
        y = consolidation.eq11(p, truth["phi0"], truth["lam"], truth["alpha"], truth["p1"], 0.0237) + rng.normal(0, 0.01) + rng.normal(0, 0.003, p.size)
        curves.append((p, 1 / y))
    b = consolidation.bootstrap_eq11(curves, 0.0237, n_resamples=60)
    assert b["resamples"] >= 50
    assert b["fit"].lam == pytest.approx(truth["lam"], abs=max(4 * b["errors"]["lam"], 0.01))
    assert 0 < b["errors"]["phi0"] < 0.05
    with pytest.raises(ValueError, match="at least two samples"):
        consolidation.bootstrap_eq11(curves[:1], 0.0237)


def test_the_bridges_of_a_contact_graph_are_the_edges_on_no_loop():
    """A triangle with a two-edge tail, a square, a disk alone and a pair joined twice: only the tail's edges are
    bridges, whatever the order of the edges; a long chain is all bridges, and closed into a ring none."""
    ids = np.array([[0, 1], [1, 2], [2, 0], [2, 3], [3, 4], [5, 6], [6, 7], [7, 8], [8, 5], [10, 11], [11, 10]])
    b = contacts.bridges(ids, 12)
    assert b.tolist() == [False, False, False, True, True, False, False, False, False, False, False]
    perm = np.random.default_rng(1).permutation(len(ids))
    assert (contacts.bridges(ids[perm][:, ::-1], 12) == b[perm]).all()
    chain = np.column_stack([np.arange(999), np.arange(1, 1000)])
    assert contacts.bridges(chain, 1000).all()
    assert not contacts.bridges(np.vstack([chain, [[999, 0]]]), 1000).any()


def test_isolated_disks_are_found_with_their_gap_across_the_periodic_boundary():
    """Three disks in a 10 x 10 cell: 0 and 1 interact; 2 has none, its nearest perimeter 0.25 away through the
    boundary (x = 9.8 against disk 0 at x = 0.5: 0.7 apart, radii 0.2 and 0.25), moving at 0.05."""
    s = State(dict(pos=np.array([[0.5, 5.0], [1.0, 5.0], [9.8, 5.0]]), radius=np.array([0.25, 0.25, 0.2]), cell=np.array([10.0, 10.0]),
                   vel=np.array([[0.0, 0.0], [0.0, 0.0], [0.03, -0.04]]), ids=np.array([[0, 1]])), {})
    free = coordination.isolated(s)
    assert free["ids"].tolist() == [2]
    assert free["gap"][0] == pytest.approx(0.7 - 0.25 - 0.2) and free["diameter"][0] == 0.4 and free["speed"][0] == pytest.approx(0.05)
