"""Rebuild a scene from its engine-free state file (run inside yade).

A study resumes from its YADE checkpoints, which stay on the machine that wrote
them (they are not committed, and a build whose plugin classes differ cannot read
them).  The state files are committed: from one of them, `scene_from_state`
rebuilds the same equilibrium on any machine and any build, so that a study
carries on from its last committed stage.

What is restored exactly: the cell, every disk (position, in the periodic image YADE
had it in where the file says so, radius, velocity, spin),
the memory of every contact (tangential force T, rolling moment Gamma_R and, in
state files that carry it, the gap rate of the dashpot), the material, and the
adhesion of the stage (F0 may have been switched off, section III E).  The cell
restarts at rest, so the velocities are the saved ones minus the cell's affine
field (`vel_fluctuation`); files older than that array give their velocities as
they are, whose affine part, L x with x unwrapped, then shows as a relative
velocity of the pairs across the periodic boundary (a kick of about the force
tolerance, which the stage's equilibration absorbs).  What is recomputed: the
geometry of the interactions, their constants (Ip2), their flags.
The rebuild takes one step with every disk held at rest (the forces are computed,
no disk moves), after which the memory is written back.  It is not bitwise the YADE
checkpoint (the geometry's previous normals start at rest, O.iter and O.time anew),
so the stage after it follows another trajectory than the one after the checkpoint
would; tests/test_study.py checks that the rebuilt state is the same equilibrium.

A stage's state file is an equilibrium: its cell restarts at rest.  A pause's state
file (study.py) is taken in the middle of a stage, and carries what the stage has set
in the scene (`scene_settings`: the cell's velocity gradient, the controller's goal,
rate limit and mass, the material's adhesion and viscosities); the rebuild puts them
back, the cell moving as it was (tests/test_pause.py: the rebuilt pause follows the
trajectory of the checkpoint's to within rounding for a while).
"""
from __future__ import annotations

import json

import numpy as np
from yade import Matrix3, O, Vector3

import compression
import preparation
import scene
from params import ContactLaw, Loading

#: arrays a state file must hold for a rebuild
NEEDED = ("cell", "out_of_plane", "pos", "vel", "radius", "spin", "ids", "ft", "rolling_moment", "contact")


class RestoreError(RuntimeError):
    """The state file cannot be turned back into a scene."""


def read(path) -> tuple[dict, dict]:
    """The arrays and the meta data of a state file; RestoreError if it is not one."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError) as e:
        raise RestoreError(f"cannot read the state file {path}: {e}") from None
    missing = [k for k in NEEDED if k not in arrays]
    if missing:
        raise RestoreError(f"{path} is not a state file: missing {', '.join(missing)}")
    meta = json.loads(str(arrays.pop("meta"))) if "meta" in arrays else {}
    return arrays, meta


#: the attributes of the material and of the cell controller that a stage sets (compression.set_pressure,
#: set_viscosity, study.set_adhesion) and scene_settings records
MATERIAL_SETTINGS = ("f0", "zetaT", "zetaR", "kr")
CONTROLLER_SETTINGS = ("goal", "maxStrainRate", "mass", "dead")


def scene_settings() -> dict:
    """What the current stage has set in the scene besides its disks and contacts, in plain values:
    the cell's velocity gradient, the controller's and the material's settings, the step count and time."""
    c, mat = compression.the_controller(), O.materials[0]
    plain = lambda v: [float(x) for x in v] if hasattr(v, "__len__") else v  # noqa: E731
    return dict(iter=O.iter, time=O.time, vel_grad=[[float(O.cell.velGrad[i, j]) for j in range(3)] for i in range(3)],
                controller={k: plain(getattr(c, k)) for k in CONTROLLER_SETTINGS},
                material={k: float(getattr(mat, k)) for k in MATERIAL_SETTINGS})


def scene_from_state(path, law: ContactLaw, loading: Loading) -> dict:
    """Replace the current scene by the one saved in state file `path`, with the engines of
    the study (law, loading), and the settings of scene_settings where the file carries them
    (a pause's); returns the state's meta data."""
    s, meta = read(path)
    settings = meta.get("scene")
    # the centres where YADE had them: a pair across the boundary in one scene and not in the other would see,
    # in a moving cell, the shift of the images one step further on (the cell's strain rate times L times dt)
    pos = s["pos"] + s["image"] * s["cell"] if "image" in s else s["pos"]
    mat = preparation.disk_scene(law, loading, (*s["cell"], s["out_of_plane"]), pos, s["radius"])
    f0 = meta.get("stage", {}).get("f0")
    if f0 is not None:
        mat.f0 = float(f0)  # before the first step: Ip2 takes it from the material
    for name, value in (settings or {}).get("material", {}).items():
        setattr(mat, name, value)
    grad = Matrix3(*(x for row in settings["vel_grad"] for x in row)) if settings else Matrix3.Zero

    # one step with every disk held at rest: detection, geometry and forces; Newton, which applies a
    # velocity gradient set from Python (Cell.velGrad is deferred to Cell.nextVelGrad), takes the saved one
    # without a jump (prevVelGrad the same) and without moving a disk, so that the cell deforms with the
    # disks from the next step on
    blocked = [b.state.blockedDOFs for b in O.bodies]
    for b in O.bodies:
        b.state.blockedDOFs = "xyzXYZ"
    O.cell.velGrad = grad
    scene.integrator().prevVelGrad = grad
    scene.steps(1)
    for b, dofs, (vx, vy), w in zip(O.bodies, blocked, s.get("vel_fluctuation", s["vel"]), s["spin"]):
        b.state.blockedDOFs = dofs
        b.state.vel = Vector3(float(vx), float(vy), 0) + grad * b.state.pos  # YADE's affine field at the disk's position
        b.state.angVel = Vector3(0, 0, float(w))
    meta["restored"] = _write_memory(s, path)
    if settings:
        c = compression.the_controller()
        for name, value in settings["controller"].items():
            setattr(c, name, tuple(value) if isinstance(value, list) else value)
    return meta


def _write_memory(s: dict, path) -> dict:
    """T, Gamma_R (and the gap rate) of each saved interaction, into the rebuilt one.

    Forces act on the second disk: T along t = e_z x n is the same number when the
    two disks swap, Gamma_R about z changes sign, the gap rate n . (v2 - v1) not.
    The saved interactions are those of the forces of the last step, the saved
    positions one step later: a pair may touch or part in between (in a moving
    state), and then starts as a new contact, as it would have.  More than 1% of
    the saved contacts missing means the file is not this scene's: RestoreError.
    Returns the counts {restored, new, gone}."""
    saved = {(int(a), int(b)): k for k, (a, b) in enumerate(s["ids"])}
    gap_rate = s.get("gap_rate")
    found, new = set(), 0
    for i in O.interactions:
        if not i.isReal:
            continue
        k, sign = saved.get((i.id1, i.id2)), 1.0
        if k is None:
            k, sign = saved.get((i.id2, i.id1)), -1.0
        if k is None:
            new += 1
            continue
        found.add(k)
        p = i.phys
        p.ft = float(s["ft"][k])
        p.rollingMoment = sign * float(s["rolling_moment"][k])
        if gap_rate is not None:
            p.gapRate = float(gap_rate[k])
    gone = [k for k in range(len(s["ids"])) if k not in found and s["contact"][k]]
    if len(gone) > 0.01 * max(1, int(np.count_nonzero(s["contact"]))):
        a, b = s["ids"][gone[0]]
        raise RestoreError(f"{path}: {len(gone)} of its {int(np.count_nonzero(s['contact']))} contacts (disks {a} and {b} among them) "
                           f"are no interactions of the rebuilt scene: not a state of this study")
    return dict(restored=len(found), new=new, gone=len(gone))
