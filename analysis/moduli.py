"""Elastic moduli of an equilibrated periodic state from its stiffness matrix (section II D 3, Eqs. 6, 14, 16).

K U = F_ext (Eq. 6) with zero forces and moments on the disks and the stress increments
(Delta sigma_1, Delta sigma_2) = (1, 0), then (0, 1), on the strains gives the compliance
S_ab = eps_a / Delta sigma_b; for a (statistically) isotropic sample, with S symmetrised,
B = (C11 + C12) / 2 = 1 / (2 (S11 + S12)) and G = (C11 - C12) / 2 = 1 / (2 (S11 - S12)).

Floppy modes that do not couple to the strains are eliminated before solving:
  - disks outside the largest cluster of bonded disks (rattlers and loose clusters: their
    rigid motions are free);
  - without rolling stiffness, disks with fewer than two contacts, recursively (a disk
    on one contact turns and swings freely about it);
  - the rigid translation of the whole packing (one disk's translation is held).
These eliminations are not complete: without RR a chain of three or more 2-contact
disks is floppy (3 dofs per disk, 2 constraints per contact).  A matrix still singular
is solved with a small regularisation of the disks' dofs at two strengths; the result
stands if the strains do not depend on it, and a mechanism that couples to the strains
(its strain grows as 1 / regularisation) is reported as MechanismError, never turned
into a number.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as spla

import stiffness


class MechanismError(RuntimeError):
    """The network has a mechanism that couples to the strains: no finite moduli."""


@dataclass(frozen=True)
class Moduli:
    compliance: np.ndarray  # S (2 x 2), symmetrised
    stiffness: np.ndarray  # C = S^-1
    bulk: float  # B
    shear: float  # G
    n_kept: int  # disks in the solved network
    strains: np.ndarray  # (2, 2): column b = strains under the unit stress increment b


def floppy_disks(b: stiffness.Bonds, n: int) -> np.ndarray:
    """Disks to eliminate (see the module docstring)."""
    keep = np.ones(n, bool)
    rolling = bool((b.kr > 0).any())
    contact = (b.kn > 0) & (b.kt > 0)
    while True:
        alive = keep[b.ids[:, 0]] & keep[b.ids[:, 1]]
        graph = sp.coo_matrix((np.ones(alive.sum()), (b.ids[alive, 0], b.ids[alive, 1])), shape=(n, n))
        _, label = csgraph.connected_components(graph, directed=False)
        largest = np.bincount(label[keep]).argmax() if keep.any() else 0
        new_keep = keep & (label == largest)
        if not rolling:
            count = np.bincount(b.ids[alive & contact].ravel(), minlength=n)
            new_keep &= count >= 2
        if (new_keep == keep).all():
            return ~keep
        keep = new_keep


def _unit_responses(b: stiffness.Bonds, n: int, cell, geometric: bool, pivot_tol: float):
    """Factor the reduced matrix and solve for the two unit stress increments.

    Returns (U (3N + 2, 2) with zeros on eliminated dofs, bonds kept, mask of kept bonds, disks kept)."""
    removed = floppy_disks(b, n)
    kept = np.flatnonzero(~removed)
    if len(kept) < 2:
        raise MechanismError("fewer than two disks in a rigid cluster")
    inside = ~(removed[b.ids[:, 0]] | removed[b.ids[:, 1]])  # bonds of eliminated disks also leave the strain block
    bonds = b.subset(inside)
    k = stiffness.assemble(bonds, n, periodic=True, geometric=geometric)
    dofs = np.concatenate([np.ravel(np.column_stack([3 * kept, 3 * kept + 1, 3 * kept + 2])), [3 * n, 3 * n + 1]])
    dofs = dofs[2:]  # hold the first kept disk's translation (the rigid translation)
    kk = sp.csc_matrix(k[dofs][:, dofs])
    rhs = np.zeros((len(dofs), 2))
    rhs[-2, 0] = rhs[-1, 1] = float(cell[0] * cell[1])  # work of a unit stress increment: A Delta sigma eps
    try:
        lu = _factor(kk)
        pivots = np.abs(lu.U.diagonal())
    except MechanismError:  # exactly singular
        lu, pivots = None, np.array([0.0, 1.0])
    if lu is not None and pivots.min() >= pivot_tol * pivots.max():
        x = lu.solve(rhs)
    else:
        x = _regularised_solve(kk, rhs, pivots)
    u = np.zeros((3 * n + 2, 2))
    u[dofs] = x
    return u, bonds, inside, kept


def _factor(kk):
    """LU of the symmetric matrix: a symmetric ordering and diagonal pivots keep the fill-in small
    (N = 5600: 0.2 s and 0.8 M factor entries, against 15 s and 22 M with SuperLU's defaults)."""
    try:
        return spla.splu(kk, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))
    except RuntimeError as e:
        raise MechanismError(f"singular stiffness matrix ({e})") from None


def _regularised_solve(kk, rhs, pivots, rel_change: float = 1e-3):
    """Floppy modes the eliminations missed (without RR, chains of three or more 2-contact disks: 3 dofs per disk,
    2 constraints per contact): add eps to the disks' diagonal (not the strains') at two eps a decade apart.  If they
    do not couple to the strains, the strains do not depend on eps (to O(eps / the softest real stiffness)); if one
    does, its strain grows as 1 / eps: MechanismError."""
    scale = float(np.abs(kk.diagonal()).max())
    n_dofs = kk.shape[0]
    particles = np.ones(n_dofs)
    particles[-2:] = 0.0
    strains = []
    for eps in (1e-12 * scale, 1e-13 * scale):  # small against the soft real modes of loose states (tested to converge)
        x = _factor(sp.csc_matrix(kk + sp.diags(eps * particles))).solve(rhs)
        strains.append(x[-2:, :])
    change = np.abs(strains[1] - strains[0]).max() / np.abs(strains[1]).max()
    if not np.isfinite(change) or change > rel_change:
        raise MechanismError(f"a mechanism couples to the strains (singular matrix: smallest pivot {pivots.min():.2e} of {pivots.max():.2e}; "
                             f"the strains change by {change:.1e} with the regularisation)")
    return x


    u = np.zeros((3 * n + 2, 2))
    u[dofs] = lu.solve(rhs)
    return u, bonds, inside, kept


def solve(b: stiffness.Bonds, n: int, cell, geometric: bool = False, pivot_tol: float = 1e-11) -> Moduli:
    """Compliance and moduli of the periodic network of n disks in the cell (L1, L2)."""
    u, _, _, kept = _unit_responses(b, n, cell, geometric, pivot_tol)
    strains = u[-2:, :]
    s = 0.5 * (strains + strains.T)
    s11, s12 = 0.5 * (s[0, 0] + s[1, 1]), s[0, 1]
    sym = np.array([[s11, s12], [s12, s11]])
    if not np.all(np.isfinite(sym)) or s11 - abs(s12) <= 0:
        raise MechanismError(f"the compliance is not positive definite (S11 {s11:.3e}, S12 {s12:.3e})")
    return Moduli(compliance=sym, stiffness=np.linalg.inv(sym), bulk=1 / (2 * (s11 + s12)), shear=1 / (2 * (s11 - s12)),
                  n_kept=len(kept), strains=strains)


def pressure_step_energies(b: stiffness.Bonds, n: int, cell, geometric: bool = False, pivot_tol: float = 1e-11):
    """Elastic energy of each bond in the response to an isotropic pressure increment (Fig. 24).

    Returns (energies (M,), zero for eliminated bonds; force increments (M, 3): Delta N, Delta T, Delta Gamma)
    for a unit pressure increment (Delta sigma_1 = Delta sigma_2 = -1, tension positive)."""
    u, bonds, inside, _ = _unit_responses(b, n, cell, geometric, pivot_tol)
    bn, bt, br, _ = stiffness.deformation_rows(bonds, n, periodic=True)
    x = -(u[:, 0] + u[:, 1])
    dn, dt, dr = bn @ x, bt @ x, br @ x
    energy = np.zeros(len(b.ids))
    energy[inside] = 0.5 * (bonds.kn * dn**2 + bonds.kt * dt**2 + bonds.kr * dr**2)
    forces = np.zeros((len(b.ids), 3))
    forces[inside] = np.column_stack([-bonds.kn * dn, -bonds.kt * dt, -bonds.kr * dr])
    return energy, forces


def carrying_fraction(energies, share: float = 0.95) -> float:
    """Smallest fraction of the bonds that holds `share` of the elastic energy (Fig. 24: 46% loose with RR,
    about 65% dense, 68-70% cohesionless); bonds without energy (eliminated) do not count."""
    e = np.sort(np.asarray(energies, float))[::-1]
    e = e[e > 0]
    k = int(np.searchsorted(np.cumsum(e), share * e.sum())) + 1
    return k / len(e)


def of_state(state, kn: float, kt: float, kr: float, f0: float = 1.0, d0: float = 1e-3, geometric: bool = False) -> Moduli:
    """Moduli of a state file with the given spring constants (K_R its own parameter: Figs. 21b, 26)."""
    return solve(stiffness.bonds_of(state, kn, kt, kr, f0, d0), len(state.radius), state.cell, geometric)


def voigt_bulk(z: float, phi: float, kn: float, diameters) -> float:
    """B^V = z Phi (<d^2> + <d>^2) K_N / (4 pi <d^2>) (Eq. 14); 55 z Phi K_N / (112 pi) for d uniform in [a/2, a]."""
    d = np.asarray(diameters, float)
    return float(z * phi * ((d**2).mean() + d.mean() ** 2) * kn / (4 * np.pi * (d**2).mean()))


def reuss_bulk(z: float, phi: float, kn: float, diameters, z2: float) -> float:
    """B^R = z Phi <d>^2 K_N / (2 pi <d^2> Z2) (Eq. 16), Z2 of Eq. 15 (forces.z2_tilde)."""
    d = np.asarray(diameters, float)
    return float(z * phi * d.mean() ** 2 * kn / (2 * np.pi * (d**2).mean() * z2))
