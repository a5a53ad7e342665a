"""Off-lattice 2D aggregates of equal disks with a prescribed fractal dimension, for validating d_F estimators.

Tunable-dimension cluster-cluster aggregation (Filippov, Zurita and Rosner, J. Colloid Interface Sci. 229, 261
(2000)), written for 2D: clusters of equal size are stuck together in pairs, level after level, and at every
merge the distance Gamma between the two centres of mass is chosen so that the new cluster obeys

    N = k_f (R_g / r)^d_F        (R_g: radius of gyration of the disk centres, r: disk radius)

exactly, from the parallel-axis theorem N R_g^2 = N1 R_g1^2 + N2 R_g2^2 + (N1 N2 / N) Gamma^2.  The second cluster
is turned by a random angle and moved round the circle of radius Gamma about the first one's centre of mass until
its nearest disk just touches the first cluster (gap zero, no overlap).  The level-0 clusters are touching pairs.
The mass-radius relation holds by construction over every level, so d_F is the aggregate's mass dimension; the
box-counting dimension and the scattering slope are independent measurements of it.
"""
import numpy as np
from scipy.spatial import cKDTree

RADIUS = 0.5  # disks of diameter a = 1


def _gyration2(x: np.ndarray) -> float:
    return float(((x - x.mean(axis=0)) ** 2).sum(axis=1).mean())


def _gap(a_tree: cKDTree, b: np.ndarray) -> float:
    """Smallest surface gap between the disks of a (tree of centres) and those of b; inf beyond one diameter."""
    return float(a_tree.query(b, k=1, distance_upper_bound=4 * RADIUS)[0].min() - 2 * RADIUS)


def _stick(a: np.ndarray, b: np.ndarray, gamma: float, rng, tries: int = 200, scan: int = 180) -> np.ndarray | None:
    """b (centred on its centre of mass) placed at distance gamma from a's centre of mass, touching a."""
    tree = cKDTree(a)
    ca = a.mean(axis=0)
    for _ in range(tries):
        t = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        bb = b @ rot.T
        start = rng.uniform(0, 2 * np.pi)
        angles = start + np.linspace(0, 2 * np.pi, scan, endpoint=False)

        def placed(theta):
            return bb + ca + gamma * np.array([np.cos(theta), np.sin(theta)])

        # the gap at every angle of the scan, in one query of the tree
        shifted = bb[None, :, :] + (ca + gamma * np.column_stack([np.cos(angles), np.sin(angles)]))[:, None, :]
        d = tree.query(shifted.reshape(-1, 2), k=1, distance_upper_bound=4 * RADIUS)[0]
        gaps = d.reshape(scan, -1).min(axis=1) - 2 * RADIUS
        # a change of sign of the gap along the circle: from apart (> 0) to overlapping (< 0)
        for i in np.flatnonzero((gaps > 0) & (np.roll(gaps, -1) < 0)):
            lo, hi = angles[i], angles[i] + 2 * np.pi / scan
            for _ in range(60):  # bisection on the angle down to contact
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if _gap(tree, placed(mid)) > 0 else (lo, mid)
            out = placed(lo)
            if _gap(tree, out) >= -1e-9:
                return out
    return None


def aggregate(levels: int, d_f: float, k_f: float, rng) -> np.ndarray:
    """Centres of 2^(levels + 1) touching disks of radius RADIUS forming one cluster of mass dimension d_f."""
    clusters = []
    for _ in range(2 ** levels):
        t = rng.uniform(0, 2 * np.pi)
        half = RADIUS * np.array([np.cos(t), np.sin(t)])
        clusters.append(np.array([-half, half]))
    while len(clusters) > 1:
        merged = []
        for a, b in zip(clusters[::2], clusters[1::2]):
            n1, n2 = len(a), len(b)
            n = n1 + n2
            rg2 = RADIUS**2 * (n / k_f) ** (2 / d_f)
            gamma2 = (n * rg2 - n1 * _gyration2(a) - n2 * _gyration2(b)) * n / (n1 * n2)
            if gamma2 <= 0:
                raise ValueError(f"k_f = {k_f}, d_F = {d_f}: no merge distance for clusters of {n1} disks")
            c = _stick(a, b - b.mean(axis=0), np.sqrt(gamma2), rng)
            if c is None:
                raise ValueError(f"k_f = {k_f}, d_F = {d_f}: clusters of {n1} disks cannot touch at distance {np.sqrt(gamma2):.3g}")
            merged.append(np.vstack([a, c]))
        clusters = merged
    return clusters[0]
