"""Engine-free state files: what the analyses read, without YADE (run inside yade).

One compressed .npz per state; analysis/state.py reads it back.  Arrays, in
reduced units (a, m, F0), forces on the second disk of a pair, normal forces
positive in compression:
  cell            (2,)  L1, L2
  out_of_plane    ()    Lz of the YADE cell (for stress conversions)
  pos, vel        (N,2) disk centres (wrapped into the cell) and velocities
  image           (N,2) int: the periodic image of each centre in YADE's scene, which does not wrap
                        (there, pos + image * cell; restore.py needs it for a moving cell, absent in older files)
  vel_fluctuation (N,2) velocities minus the cell's affine field L x (x unwrapped; restore.py
                        needs it, absent in older files)
  radius, spin    (N,)  radii, angular velocities about z
  force, moment   (N,2), (N,) net force and moment of the last step
  ids             (M,2) rows (in the per-disk arrays) of the two disks of each interaction, in YADE's order
  branch          (M,2) centre of id2's image minus centre of id1 (periodic shift included)
  normal          (M,2) unit normal from id1 to id2
  gap             (M,)  gap between perimeters (< 0: overlap)
  fn_elastic, fn_adhesive, fn_viscous, ft, rolling_moment  (M,)
  ft_viscous, rolling_viscous  (M,)  the optional tangential and rolling viscosities (0 at rest)
  sliding, rolling, contact  (M,) bool; contact False means a distant attraction
  gap_rate        (M,)  the dashpot's last relative normal velocity (memory of the law;
                        restore.py needs it, the analyses do not; absent in older files)
  meta            ()    JSON text: parameters and provenance given by the caller
"""
from __future__ import annotations

import json
import os

import numpy as np
from yade import O

import measure


def collect(meta: dict | None = None) -> dict:
    """The arrays of the current scene (every body is a disk in this study)."""
    h = np.array(O.cell.hSize)
    cell = np.array([h[0, 0], h[1, 1]])
    bodies = [b for b in O.bodies if b is not None]
    index = {b.id: k for k, b in enumerate(bodies)}
    pos = np.array([[b.state.pos[0], b.state.pos[1]] for b in bodies]).reshape(-1, 2)
    image = np.floor(pos / cell)  # the periodic image of each centre: YADE does not wrap them into the cell
    rows = []
    for i in O.interactions:
        if not i.isReal:
            continue
        p = i.phys
        x1 = np.array(O.bodies[i.id1].state.pos)
        x2 = np.array(O.bodies[i.id2].state.pos) + h @ np.array(i.cellDist)
        n = i.geom.normal
        rows.append((i.id1, i.id2, *(x2 - x1)[:2], n[0], n[1], p.gap, p.fnElastic, p.fnAdhesive, p.fnViscous, p.ft, p.rollingMoment,
                     p.isSliding, p.isRolling, p.isContact, p.ftViscous, p.rollingViscous, p.gapRate))
    r = np.array(rows, dtype=float).reshape(-1, 18)
    force, moment = measure.net_loads([b.id for b in bodies])
    grad = O.cell.velGrad
    fluct = [b.state.vel - grad * b.state.pos for b in bodies]  # unwrapped positions, as YADE's affine field
    return dict(
        cell=cell,
        out_of_plane=np.array(h[2, 2]),
        pos=pos - image * cell,
        image=image.astype(np.int32),
        vel=np.array([[b.state.vel[0], b.state.vel[1]] for b in bodies]).reshape(-1, 2),
        vel_fluctuation=np.array([[u[0], u[1]] for u in fluct]).reshape(-1, 2),
        radius=np.array([b.shape.radius for b in bodies]),
        spin=np.array([b.state.angVel[2] for b in bodies]),
        force=force,
        moment=moment,
        ids=np.array([[index[int(a)], index[int(b)]] for a, b in r[:, :2]], dtype=np.int64).reshape(-1, 2),
        branch=r[:, 2:4],
        normal=r[:, 4:6],
        gap=r[:, 6],
        fn_elastic=r[:, 7],
        fn_adhesive=r[:, 8],
        fn_viscous=r[:, 9],
        ft=r[:, 10],
        rolling_moment=r[:, 11],
        sliding=r[:, 12].astype(bool),
        rolling=r[:, 13].astype(bool),
        contact=r[:, 14].astype(bool),
        ft_viscous=r[:, 15],
        rolling_viscous=r[:, 16],
        gap_rate=r[:, 17],
        meta=np.array(json.dumps(meta or {}, sort_keys=True)),
    )


def write(path, meta: dict | None = None) -> None:
    """Write the current scene's state file (compressed .npz), atomically."""
    arrays = collect(meta)
    tmp = f"{path}.part.npz"
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)
