"""The stiffness matrix of a contact network (section II D 3, Eq. 6).

Degrees of freedom: per disk i the displacement u_i (2) and rotation theta_i (1),
then, for a periodic cell, the two strains eps_1, eps_2 of the cell (x -> (1 + eps) x,
extension positive): 3N + 2 in all.  For a bond c from disk i to disk j, with branch
vector l (from i to j's periodic image), unit normal n, t = e_z x n, and R_i, R_j the
distances from the centres to the contact point, the relative displacement of j's
contact point with respect to i's is

    delta = u_j - u_i + E l - (R_i theta_i + R_j theta_j) t,     E = diag(eps_1, eps_2)

and the elastic energy is W = 1/2 sum_c [k_n (delta.n)^2 + k_t (delta.t)^2 + k_r (theta_j - theta_i)^2],
so K = sum_c B_c^T diag(k_n, k_t, k_r) B_c.  Contacts have k_n = K_N, k_t = K_T, k_r = K_R
(with RR); distant attractions only k_n = -F0 / D0 (the attraction weakens as the gap opens).

Like the paper, the geometric (prestress) term is left out by default: it comes from the
rotation of a loaded bond, a transverse stiffness -N / |l| on the relative displacement
of the centres (N the normal force, compression positive); `geometric=True` adds it, so
that its effect on the moduli can be measured.  The work of the stress increments on
the strains is A sum_alpha Delta sigma_alpha eps_alpha (A = L1 L2, 2D stresses).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


@dataclass(frozen=True)
class Bonds:
    """The bonds of a network: arrays of length M (ids (M, 2), branch and normal (M, 2))."""

    ids: np.ndarray
    branch: np.ndarray
    normal: np.ndarray
    r1: np.ndarray
    r2: np.ndarray
    kn: np.ndarray
    kt: np.ndarray
    kr: np.ndarray
    fn: np.ndarray  # normal force, compression positive (used by the geometric term only)

    def subset(self, mask) -> "Bonds":
        return Bonds(**{f: getattr(self, f)[mask] for f in self.__dataclass_fields__})


def bonds_of(state, kn: float, kt: float, kr: float, f0: float = 1.0, d0: float = 1e-3) -> Bonds:
    """The bonds of a state file: contacts with K_N, K_T, K_R; distant attractions with -F0 / D0 only."""
    c = state.contact
    ids = state.ids
    return Bonds(ids=ids, branch=state.branch, normal=state.normal, r1=state.radius[ids[:, 0]], r2=state.radius[ids[:, 1]],
                 kn=np.where(c, kn, -f0 / d0), kt=np.where(c, kt, 0.0), kr=np.where(c, kr, 0.0), fn=state.fn)


def deformation_rows(b: Bonds, n_disks: int, periodic: bool):
    """The sparse matrices B_n, B_t, B_r (M x ndof) of delta.n, delta.t and theta_j - theta_i."""
    m = len(b.ids)
    ndof = 3 * n_disks + (2 if periodic else 0)
    i, j = b.ids[:, 0], b.ids[:, 1]
    n = b.normal
    t = np.column_stack([-n[:, 1], n[:, 0]])
    rows = np.arange(m)
    eps = 3 * n_disks

    def matrix(cols, vals):
        r = np.concatenate([rows] * len(cols))
        return sp.csr_matrix((np.concatenate(vals), (r, np.concatenate(cols))), shape=(m, ndof))

    def translation_and_strain(v):
        cols = [3 * j, 3 * j + 1, 3 * i, 3 * i + 1]
        vals = [v[:, 0], v[:, 1], -v[:, 0], -v[:, 1]]
        if periodic:
            cols += [np.full(m, eps), np.full(m, eps + 1)]
            vals += [b.branch[:, 0] * v[:, 0], b.branch[:, 1] * v[:, 1]]
        return cols, vals

    cols, vals = translation_and_strain(n)
    bn = matrix(cols, vals)
    cols, vals = translation_and_strain(t)
    bt_translation = matrix(cols, vals)
    bt = matrix(cols + [3 * i + 2, 3 * j + 2], vals + [-b.r1, -b.r2])
    br = matrix([3 * j + 2, 3 * i + 2], [np.ones(m), -np.ones(m)])
    return bn, bt, br, bt_translation


def assemble(b: Bonds, n_disks: int, periodic: bool = True, geometric: bool = False) -> sp.csr_matrix:
    """K (ndof x ndof, symmetric, sparse): sum of k B^T B over the bonds' three springs."""
    bn, bt, br, bt_translation = deformation_rows(b, n_disks, periodic)
    k = bn.T @ sp.diags(b.kn) @ bn + bt.T @ sp.diags(b.kt) @ bt + br.T @ sp.diags(b.kr) @ br
    if geometric:
        length = np.hypot(b.branch[:, 0], b.branch[:, 1])
        k = k + bt_translation.T @ sp.diags(-b.fn / length) @ bt_translation
    return sp.csr_matrix(k)


def tiled(b: Bonds, pos: np.ndarray, cell, nx: int, ny: int) -> tuple[Bonds, int, np.ndarray]:
    """The network repeated nx x ny times in a cell nx L1 x ny L2 (a periodic packing and its tiling have the
    same moduli): returns the bonds, the number of disks and the new cell.  pos: the disks' wrapped positions."""
    n, cell = len(pos), np.asarray(cell, float)
    shift = np.round((pos[b.ids[:, 0]] + b.branch - pos[b.ids[:, 1]]) / cell).astype(int)  # image of disk 2, in cells
    ids = []
    for tx in range(nx):
        for ty in range(ny):
            t2 = ((tx + shift[:, 0]) % nx) * ny + (ty + shift[:, 1]) % ny
            ids.append(np.column_stack([b.ids[:, 0] + (tx * ny + ty) * n, b.ids[:, 1] + t2 * n]))
    k = nx * ny
    fields = {f: np.tile(getattr(b, f), (k, 1) if getattr(b, f).ndim == 2 else k) for f in b.__dataclass_fields__ if f != "ids"}
    return Bonds(ids=np.vstack(ids), **fields), n * k, cell * (nx, ny)
