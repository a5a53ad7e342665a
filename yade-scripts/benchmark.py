"""Speed of the engine, as ratios measured side by side in one run (issue 6).  Run by yade:

    yade -n -j1 -x yade-scripts/benchmark.py [STATE.npz] [--steps S] [--out FOLDER]     (make bench)

From an equilibrated cohesionless state file (default: the study's free-s1 sample at
P / K_N = 1e-5), a scene is rebuilt (positions, radii, velocities, cell; contacts are
re-detected, so tangential forces restart from zero: the cost per step is what is
measured, not the trajectory) and stepped under the cell controller at the state's
pressure, as in the study.  Measured, each case alternated with its reference
three times (medians):
  - the plugin law against YADE's Law2_ScGeom_FrictPhys_CundallStrack on the same packing, both under
    YADE's InteractionLoop;
  - the plugin's engines (InteractionLoop2D, DiagonalStressCb, PeriStressController2D, NewtonIntegrator2D)
    against YADE's stock InteractionLoop, PeriTriaxController and NewtonIntegrator, at N and 4 N;
  - the plugin's one-pass interaction loop (InteractionLoop2D) against YADE's InteractionLoop, the other
    engines the plugin's, at N and 4 N;
  - the one-pass loop skipping the far pairs (InteractionLoop2D.skipFarPairs, the default) against the same loop
    visiting every interaction, at N and 4 N;
  - the plugin scene with the quench's local damping (Loading.quench_local_damping, on NewtonIntegrator2D's
    planar path) against none;
  - the plugin's cell controller (PeriStressController2D, its stress summed during the interaction
    loop by DiagonalStressCb) against YADE's PeriTriaxController (the same equations and trajectory,
    its own pass over the interactions) in the same scene;
  - N, 4 N and 8 N (the state tiled 1, 2 x 2, 4 x 2 times; 1400, 5600, 11200 from the
    default state): steps and contact updates per second;
  - the 4 N packing with its disks added in tile order, shuffled, or along a Morton curve: whether the
    order of the disks in memory matters;
  - one against two OpenMP threads, and two runs side by side against one (subprocesses), at N and 4 N,
    and a 4 N run beside an N run (the study's two lanes) against alone;
  - the share of an equilibrium check and of a state export in the time of a check interval;
  - LAMMPS (Debian's lammps: gran/hooke/history, fix enforce2d) on the same packing at the
    same time step and stiffness, at N, 4 N and 8 N, if its `lmp` is installed.
Writes FOLDER/benchmark.json and benchmark.md (default results/benchmark).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import numpy as np  # noqa: E402
from yade import O  # noqa: E402
from yade.wrapper import (  # noqa: E402
    Bo1_Sphere_Aabb,
    DiagonalStressCb,
    ForceResetter,
    FrictMat,
    Ig2_Sphere_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    InteractionLoop2D,
    Ip2_FrictMat_FrictMat_FrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack,
    NewtonIntegrator2D,
)

import compression  # noqa: E402
import export  # noqa: E402
import measure  # noqa: E402
import scene  # noqa: E402
from params import Loading  # noqa: E402
from preparation import R_MIN  # noqa: E402
from study import ROOT, git_revision, plugin_build, yade_version  # noqa: E402
from table import law_and_loading  # noqa: E402

DEFAULT_STATE = ROOT / "results" / "series-n1400" / "free-s1" / "states" / "00-load-p1e-05.npz"


def load_state(path: Path) -> dict:
    if not path.is_file():
        raise SystemExit(f"error: no state file {path} (run the study's free-s1 sample first, or give a cohesionless state)")
    with np.load(path) as z:
        s = {k: z[k] for k in ("pos", "radius", "vel", "cell")}
        s["meta"] = json.loads(str(z["meta"]))
    if s["meta"]["law"]["cohesive"]:
        raise SystemExit(f"error: {path} is cohesive; the benchmark compares laws on a cohesionless packing")
    return s


def tiled(s: dict, nx: int, ny: int) -> dict:
    """The periodic packing repeated nx x ny times (an equilibrium state stays one)."""
    shifts = [(i * s["cell"][0], j * s["cell"][1]) for i in range(nx) for j in range(ny)]
    return dict(pos=np.concatenate([s["pos"] + d for d in shifts]), radius=np.tile(s["radius"], nx * ny), vel=np.tile(s["vel"], (nx * ny, 1)),
                cell=s["cell"] * (nx, ny), meta=s["meta"])


def reordered(s: dict, order: np.ndarray) -> dict:
    """The same packing with its disks in another order (the order they are added to the scene, hence in memory)."""
    return dict(s, pos=s["pos"][order], radius=s["radius"][order], vel=s["vel"][order])


def morton_order(pos: np.ndarray, cell, bits: int = 10) -> np.ndarray:
    """The disks' order along a Morton (Z) curve over the cell: neighbours in space mostly near in the order."""
    q = np.clip((pos / np.asarray(cell, float) % 1.0 * (1 << bits)).astype(np.int64), 0, (1 << bits) - 1)
    key = np.zeros(len(pos), np.int64)
    for b in range(bits):  # interleave the bits of the x and y cells
        key |= ((q[:, 0] >> b) & 1) << (2 * b) | ((q[:, 1] >> b) & 1) << (2 * b + 1)
    return np.argsort(key, kind="stable")


def build(s: dict, law_kind: str) -> None:
    """The scene of state s with the plugin law ('plugin'), the plugin law under YADE's
    PeriTriaxController ('plugin-yadecell') or under YADE's InteractionLoop ('plugin-yadeloop'), the plugin
    law with YADE's stock engines in place of the plugin's (InteractionLoop, PeriTriaxController and
    NewtonIntegrator: 'plugin-stock', the scene before the speed work), the plugin scene with the quench's local
    damping LOCAL_DAMPING ('plugin-damped'), the plugin scene with a loop that visits every interaction
    ('plugin-allpairs': InteractionLoop2D.skipFarPairs off) or YADE's linear law under
    YADE's InteractionLoop ('builtin')."""
    law, loading = law_and_loading(s["meta"])
    O.reset()
    scene.periodic_cell(*s["cell"])
    if law_kind in ("plugin", "plugin-yadecell", "plugin-yadeloop", "plugin-stock", "plugin-damped", "plugin-allpairs"):
        mat = scene.material(law)
        O.engines = scene.engines(law, R_MIN, extra=[compression.controller(loading)])
    else:
        # kn = 2 E r1 r2 / (r1 + r2): E = K_N gives K_N / 2 for two disks of diameter a (the cost, not the values, matters)
        mat = FrictMat(young=law.kn, poisson=law.kt_over_kn, frictionAngle=float(np.arctan(law.mu)), density=1.0)
        O.materials.append(mat)
        O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=scene.VERLET_DISTANCE),
                     InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()],
                                     callbacks=[DiagonalStressCb()]),  # the controller's stress summed as in the plugin's scene
                     compression.controller(loading), NewtonIntegrator2D(damping=0.0, gravity=(0, 0, 0))]
    for (x, y), r, (vx, vy) in zip(s["pos"], s["radius"], s["vel"]):
        b = O.bodies[scene.add_disk(float(x), float(y), float(r), mat)]
        b.state.vel = (float(vx), float(vy), 0.0)
    O.dt = law.time_step(loading.dt_safety, R_MIN)
    compression.set_pressure(s["meta"]["stage"]["pressure"], loading, f0=0.0)
    if law_kind in ("plugin-yadecell", "plugin-stock"):  # YADE's controller, set as the plugin's, which sums its own stress
        O.engines = [compression.reference_controller(e) if e.label == "triax" else e for e in O.engines]
        next(e for e in O.engines if isinstance(e, InteractionLoop)).callbacks = []
    if law_kind == "plugin-stock":  # and YADE's loop and integrator (the same trajectory: tests/test_interaction_loop_2d.py, test_newton_2d.py)
        scene.yade_engines()
    if law_kind == "plugin-yadeloop":  # YADE's loop with the same functors and callback
        O.engines = [scene.loop_like(e, InteractionLoop) if isinstance(e, InteractionLoop2D) else e for e in O.engines]
    if law_kind == "plugin-damped":
        compression.set_local_damping(LOCAL_DAMPING)
    if law_kind == "plugin-allpairs":
        next(e for e in O.engines if isinstance(e, InteractionLoop2D)).skipFarPairs = False
    compression.advance(50)  # contacts detected, collider warmed up


def rate(steps: int) -> tuple[float, float]:
    """(steps per second, contact updates per second) over `steps` steps."""
    t = time.perf_counter()
    compression.advance(steps)
    dt = time.perf_counter() - t
    contacts = sum(1 for i in O.interactions if i.isReal)
    return steps / dt, steps * contacts / dt


def alternate(s_a, kind_a, s_b, kind_b, steps: int, rounds: int = 3):
    a, b = [], []
    for _ in range(rounds):
        build(s_a, kind_a)
        a.append(rate(steps))
        build(s_b, kind_b)
        b.append(rate(steps))
    med = lambda xs, k: statistics.median(x[k] for x in xs)  # noqa: E731
    return dict(a_steps_s=med(a, 0), a_updates_s=med(a, 1), b_steps_s=med(b, 0), b_updates_s=med(b, 1))


def engine_shares(s: dict, steps: int) -> dict:
    """Share of each engine in the time of a step (YADE's timing), on the plugin scene."""
    build(s, "plugin")
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    compression.advance(steps)
    times = {type(e).__name__: e.execTime for e in O.engines}
    O.timingEnabled = False
    total = sum(times.values())
    return {k: v / total for k, v in sorted(times.items(), key=lambda kv: -kv[1])}


def check_and_export_shares(s: dict, loading: Loading) -> dict:
    build(s, "plugin")
    interval = max(1, round(loading.check_interval * compression.inertial_time(0.0, s["meta"]["stage"]["pressure"]) / O.dt))
    t = time.perf_counter()
    compression.advance(min(interval, 5000))
    per_step = (time.perf_counter() - t) / min(interval, 5000)
    t = time.perf_counter()
    measure.remove_drift()
    measure.current_residuals(s["meta"]["stage"]["pressure"], 0.0)
    check = time.perf_counter() - t
    t = time.perf_counter()
    export.write("/tmp/benchmark-export.npz")
    exported = time.perf_counter() - t
    stage_s = float(s["meta"]["stage"]["wall_time_s"])  # the stage that wrote the state: one export per stage
    return dict(check_interval_steps=interval, check_share=check / (check + interval * per_step), export_s=exported,
                export_share_of_interval=exported / (interval * per_step), stage_s=stage_s, export_share_of_stage=exported / stage_s)


def yade_subprocess(threads: int, *args, stderr=subprocess.DEVNULL) -> subprocess.Popen:
    """The running script again, `yade -n -jT -x <script> ARGS` of the project's build with OMP_NUM_THREADS = T (fixed
    when YADE starts), its output piped for read_rate (stderr=subprocess.PIPE: its errors too, for read_rate's message;
    not with several subprocesses at once, whose logs could fill a pipe)."""
    return subprocess.Popen([str(ROOT / ".yade" / "install" / "bin" / "yade"), "-n", f"-j{threads}", "-x", os.path.abspath(sys.argv[0]),
                             *map(str, args)], stdout=subprocess.PIPE, stderr=stderr, text=True, env=dict(os.environ, OMP_NUM_THREADS=str(threads)))


def subprocess_rate(state: Path, threads: int, tiles: str, steps: int) -> subprocess.Popen:
    return yade_subprocess(threads, state, "--one", tiles, "--steps", steps)


def read_rate(proc: subprocess.Popen) -> float:
    """The steps per second a subprocess printed ('RATE <steps/s>'); RuntimeError, with its errors if piped, if none."""
    out, err = proc.communicate()
    for line in out.splitlines():
        if line.startswith("RATE "):
            return float(line.split()[1])
    raise RuntimeError("a benchmark subprocess gave no rate" + (f":\n{err[-2000:]}" if err else ""))


def lammps(s: dict, steps: int, folder: Path) -> dict | None:
    """Steps per second of LAMMPS on the same packing (gran/hooke/history, 2D), or None without `lmp`."""
    lmp = shutil.which("lmp") or shutil.which("lmp_serial")
    if lmp is None:
        return None
    law, loading = law_and_loading(s["meta"])
    dt = law.time_step(loading.dt_safety, R_MIN)
    folder.mkdir(parents=True, exist_ok=True)
    n = len(s["radius"])
    with open(folder / "lammps.data", "w") as f:
        f.write(f"disks\n\n{n} atoms\n1 atom types\n0 {s['cell'][0]} xlo xhi\n0 {s['cell'][1]} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k, ((x, y), r) in enumerate(zip(s["pos"], s["radius"]), start=1):
            # this LAMMPS sets m = rho 4/3 pi r^3 even in 2D: rho = 3 / (4 r) gives a disk's pi r^2
            f.write(f"{k} 1 {2 * r} {0.75 / r} {x} {y} 0\n")
    (folder / "in.bench").write_text(f"""units lj
dimension 2
atom_style sphere
boundary p p p
read_data lammps.data
pair_style gran/hooke/history {law.kn} {law.kt_over_kn * law.kn} 0.0 0.0 {law.mu} 0
pair_coeff * *
comm_modify vel yes
neighbor {scene.VERLET_DISTANCE} bin
neigh_modify delay 0
fix 1 all nve/sphere disc
fix 2 all enforce2d
timestep {dt}
compute touching all contact/atom
compute contacts all reduce sum c_touching
thermo_style custom step c_contacts
thermo_modify norm no
thermo {steps}
run 100
run {steps}
""")
    out = subprocess.run([lmp, "-in", "in.bench", "-log", "none", "-screen", "lammps.out"], cwd=folder, capture_output=True, text=True)
    text = (folder / "lammps.out").read_text() if (folder / "lammps.out").is_file() else out.stdout
    loops = [line for line in text.splitlines() if line.startswith("Loop time of")]
    if out.returncode != 0 or not loops:
        return dict(error=(out.stderr or text)[-500:])
    seconds = float(loops[-1].split()[3])
    lines = text.splitlines()
    last = lines[lines.index(loops[-1]) - 1].split()  # the thermo line of the last step: step, the sum over the disks of their contacts
    contacts = int(round(float(last[1]) / 2)) if len(last) == 2 else None
    return dict(steps_s=steps / seconds, contacts=contacts, version=lines[0] if lines else "")


#: the parts of the benchmark, in the order they run
PARTS = ("law", "cell", "loop", "far", "stock", "damping", "sizes", "order", "threads", "engines", "check", "lammps")

#: the local damping of the "damping" part (Loading.quench_local_damping, as the quench-zeta table's ld0.7 rows)
LOCAL_DAMPING = 0.7


def main(argv):
    p = argparse.ArgumentParser(prog="benchmark.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("state", nargs="?", default=str(DEFAULT_STATE))
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--out", default=str(ROOT / "results" / "benchmark"))
    p.add_argument("--only", help=f"comma-separated parts to measure ({','.join(PARTS)}); printed, no files written")
    p.add_argument("--one", help=argparse.SUPPRESS)  # internal: one plugin rate for a subprocess, tiles "NXxNY"
    a = p.parse_args(argv)
    state = Path(a.state)
    s = load_state(state)
    if a.one:
        nx, ny = (int(v) for v in a.one.split("x"))
        build(tiled(s, nx, ny), "plugin")
        print(f"RATE {rate(a.steps)[0]}", flush=True)
        return
    parts = set(a.only.split(",")) if a.only else set(PARTS)
    if parts - set(PARTS):
        raise SystemExit(f"error: --only takes some of {','.join(PARTS)}, not {','.join(sorted(parts - set(PARTS)))}")
    res = dict(state=str(state.relative_to(ROOT) if state.is_absolute() and ROOT in state.parents else state), steps=a.steps, git=git_revision(),
               plugin=plugin_build(), yade=yade_version(), yade_threads=int(O.numThreads), machine_cores=os.cpu_count(),
               date=time.strftime("%Y-%m-%d %H:%M"), n=len(s["radius"]), load_average=os.getloadavg()[0])
    if "law" in parts:
        print("plugin law against Law2_ScGeom_FrictPhys_CundallStrack under InteractionLoop, N = 1400 ...", flush=True)
        res["law"] = alternate(s, "plugin-yadeloop", s, "builtin", a.steps)
        res["law"]["cost_ratio"] = res["law"]["b_steps_s"] / res["law"]["a_steps_s"]
    if "cell" in parts:
        print("plugin cell controller against PeriTriaxController ...", flush=True)
        res["cell"] = alternate(s, "plugin", s, "plugin-yadecell", a.steps)
        res["cell"]["speedup"] = res["cell"]["a_steps_s"] / res["cell"]["b_steps_s"]
    for part, other, what in (("loop", "plugin-yadeloop", "InteractionLoop2D against InteractionLoop"),
                              ("far", "plugin-allpairs", "InteractionLoop2D skipping the far pairs against visiting every interaction"),
                              ("stock", "plugin-stock", "plugin engines against YADE's stock ones (InteractionLoop, PeriTriaxController, NewtonIntegrator)")):
        if part not in parts:
            continue
        print(what, "...", flush=True)
        res[part] = {}
        for nx, ny in ((1, 1), (2, 2)):
            t = tiled(s, nx, ny)
            r = alternate(t, "plugin", t, other, max(300, a.steps // (nx * ny)))
            r["speedup"] = r["a_steps_s"] / r["b_steps_s"]
            res[part][len(t["radius"])] = r
    if "damping" in parts:
        print(f"the quench's local damping {LOCAL_DAMPING} against none ...", flush=True)
        res["damping"] = alternate(s, "plugin", s, "plugin-damped", a.steps)
        res["damping"]["cost_ratio"] = res["damping"]["a_steps_s"] / res["damping"]["b_steps_s"]
    if "sizes" in parts:
        res["sizes"] = {}
        for nx, ny in ((1, 1), (2, 2), (4, 2)):
            t = tiled(s, nx, ny)
            build(t, "plugin")
            steps = max(300, a.steps // (nx * ny))
            sps, ups = rate(steps)
            res["sizes"][len(t["radius"])] = dict(steps_s=sps, contact_updates_s=ups)
            print(f"  N = {len(t['radius'])}: {sps:.0f} steps/s, {ups:.3g} contact updates/s", flush=True)
    if "order" in parts:
        print("the 4 N packing in tile order, shuffled and along a Morton curve ...", flush=True)
        t = tiled(s, 2, 2)
        orders = dict(tiles=np.arange(len(t["radius"])), shuffled=np.random.default_rng(1).permutation(len(t["radius"])),
                      morton=morton_order(t["pos"], t["cell"]))
        rates = {k: [] for k in orders}
        for _ in range(3):  # alternated rounds
            for k, o in orders.items():
                build(reordered(t, o), "plugin")
                rates[k].append(rate(max(300, a.steps // 4))[0])
        res["order"] = dict(n=len(t["radius"]), **{k: statistics.median(v) for k, v in rates.items()})
    if "threads" in parts:
        print("threads and side-by-side runs (subprocesses) ...", flush=True)
        one = read_rate(subprocess_rate(state, 1, "1x1", a.steps))
        two = read_rate(subprocess_rate(state, 2, "1x1", a.steps))
        big1 = read_rate(subprocess_rate(state, 1, "2x2", a.steps // 4))
        big2 = read_rate(subprocess_rate(state, 2, "2x2", a.steps // 4))
        pair = [subprocess_rate(state, 1, "1x1", a.steps) for _ in range(2)]
        side = [read_rate(q) for q in pair]
        big_pair = [subprocess_rate(state, 1, "2x2", a.steps // 4) for _ in range(2)]
        big_side = [read_rate(q) for q in big_pair]
        # 4 N beside N, as the study's two lanes run them: the N run has 16 times the steps, so that it outlasts the 4 N one
        mixed = [subprocess_rate(state, 1, "2x2", a.steps // 4), subprocess_rate(state, 1, "1x1", 4 * a.steps)]
        beside_small = read_rate(mixed[0])
        mixed[1].kill()
        mixed[1].wait()
        res["threads"] = dict(n1400_one=one, n1400_two=two, n1400_ratio=two / one, n5600_one=big1, n5600_two=big2, n5600_ratio=big2 / big1)  # N and 4 N
        res["side_by_side"] = dict(alone=one, each=side, throughput_ratio=sum(side) / one,
                                   n5600_alone=big1, n5600_each=big_side, n5600_throughput_ratio=sum(big_side) / big1,
                                   n5600_beside_n1400=beside_small, n5600_beside_n1400_ratio=beside_small / big1)
    if "engines" in parts:
        res["engines"] = engine_shares(s, a.steps)
    if "check" in parts:
        res["check_export"] = check_and_export_shares(s, law_and_loading(s["meta"])[1])
    if "lammps" in parts:
        res["lammps"] = lammps(s, a.steps * 5, Path(a.out) / "lammps")
        if res["lammps"] and "error" not in res["lammps"]:  # and at 4 N and 8 N, as the sizes part
            res["lammps_sizes"] = {}
            for nx, ny in ((2, 2), (4, 2)):
                t = tiled(s, nx, ny)
                res["lammps_sizes"][len(t["radius"])] = lammps(t, a.steps * 5 // (nx * ny), Path(a.out) / "lammps")
    if a.only:  # a partial run: printed, the committed figures left alone
        print(markdown(res))
        return
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmark.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "benchmark.md").write_text(markdown(res))
    print(markdown(res))


def markdown(r: dict) -> str:
    """The figures of r as a table; parts not measured are left out."""
    lines = [f"# Benchmark ({r['date']}, git {r['git']}, plugin built from {r.get('plugin', 'unrecorded')}, YADE {r['yade']}, "
             f"{r['machine_cores']} cores, load average {r['load_average']:.2f} at the start: other processes share the cores)", "",
             f"State: {r['state']}; {r['steps']} steps per measurement, medians of 3 alternated rounds.", "",
             "| measure | value |", "|---|---|"]
    law = r.get("law")
    if law:
        lines += [f"| plugin law under YADE's InteractionLoop, N = {r['n']} | {law['a_steps_s']:.0f} steps/s, {law['a_updates_s']:.3g} contact updates/s |",
                  f"| Law2_ScGeom_FrictPhys_CundallStrack, same packing, same loop | {law['b_steps_s']:.0f} steps/s |",
                  f"| cost of the plugin / built-in law (target <= 1.15) | {law['cost_ratio']:.3f} |"]
    if "damping" in r:
        lines.append(f"| cost of a step with the quench's local damping {LOCAL_DAMPING} / without | "
                     f"{r['damping']['cost_ratio']:.3f} ({r['damping']['b_steps_s']:.0f} against {r['damping']['a_steps_s']:.0f} steps/s) |")
    if "cell" in r:
        lines.append(f"| cell controller: PeriStressController2D / PeriTriaxController, steps per second | {r['cell']['speedup']:.3f} "
                     f"({r['cell']['a_steps_s']:.0f} against {r['cell']['b_steps_s']:.0f}) |")
    for n, v in r.get("loop", {}).items():
        lines.append(f"| N = {n}: InteractionLoop2D / YADE's InteractionLoop (the other engines the plugin's), steps per second | "
                     f"{v['speedup']:.3f} ({v['a_steps_s']:.0f} against {v['b_steps_s']:.0f}) |")
    for n, v in r.get("far", {}).items():
        lines.append(f"| N = {n}: InteractionLoop2D skipping the far pairs / visiting every interaction (skipFarPairs), steps per second | "
                     f"{v['speedup']:.3f} ({v['a_steps_s']:.0f} against {v['b_steps_s']:.0f}) |")
    for n, v in r.get("stock", {}).items():
        lines.append(f"| N = {n}: the plugin's engines (InteractionLoop2D, DiagonalStressCb, PeriStressController2D, NewtonIntegrator2D) / "
                     f"YADE's stock ones, steps per second | {v['speedup']:.3f} ({v['a_steps_s']:.0f} against {v['b_steps_s']:.0f}) |")
    for n, v in r.get("sizes", {}).items():
        lines.append(f"| N = {n} | {v['steps_s']:.0f} steps/s, {v['contact_updates_s']:.3g} contact updates/s |")
    if "order" in r:
        o = r["order"]
        lines.append(f"| N = {o['n']}, the disks in tile order / shuffled / along a Morton curve, steps per second | "
                     f"{o['tiles']:.0f} / {o['shuffled']:.0f} / {o['morton']:.0f} |")
    th, sb = r.get("threads"), r.get("side_by_side")
    if th:
        lines += [f"| 2 threads / 1, N = {r['n']} | {th['n1400_ratio']:.2f} ({th['n1400_two']:.0f} against {th['n1400_one']:.0f} steps/s) |",
                  f"| 2 threads / 1, N = {4 * r['n']} | {th['n5600_ratio']:.2f} ({th['n5600_two']:.0f} against {th['n5600_one']:.0f} steps/s) |",
                  f"| two runs side by side, total throughput / one alone, N = {r['n']} | {sb['throughput_ratio']:.2f} |"]
        if "n5600_throughput_ratio" in sb:
            lines += [f"| two runs side by side, total throughput / one alone, N = {4 * r['n']} | {sb['n5600_throughput_ratio']:.2f} |",
                      f"| N = {4 * r['n']} beside an N = {r['n']} run / alone, steps per second | {sb['n5600_beside_n1400_ratio']:.2f} "
                      f"({sb['n5600_beside_n1400']:.0f} against {sb['n5600_alone']:.0f}) |"]
    ce = r.get("check_export")
    if ce:
        lines += [f"| equilibrium check, share of a check interval ({ce['check_interval_steps']} steps) | {100 * ce['check_share']:.2f} % |",
                  f"| state export ({ce['export_s']:.3f} s, once per stage), share of the stage that wrote the state ({ce['stage_s']:.0f} s) | "
                  f"{100 * ce['export_share_of_stage']:.3f} % (of one check interval: {100 * ce['export_share_of_interval']:.2f} %) |"]
    if "engines" in r:
        lines.append("| where a step's time goes (YADE's engine timing) | " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in r["engines"].items() if v >= 0.005) + " |")
    if "lammps" in r:
        lm = r["lammps"]
        if lm is None:
            lines.append("| LAMMPS | not installed (apt-get install lammps) |")
        elif "error" in lm:
            lines.append(f"| LAMMPS | failed: {lm['error'][-200:]} |")
        else:
            mine = r.get("stock", {}).get(r["n"], {}).get("a_steps_s") or r.get("sizes", {}).get(r["n"], {}).get("steps_s")
            ours = f"; ours (the plugin's engines, {mine:.0f}) / LAMMPS = {mine / lm['steps_s']:.2f}" if mine else ""
            lines.append(f"| LAMMPS gran/hooke/history, same packing, dt, K_N | {lm['steps_s']:.0f} steps/s{ours} |")
            for n, v in r.get("lammps_sizes", {}).items():
                mine = r.get("sizes", {}).get(n, {}).get("steps_s")
                ours = f"; ours (the sizes part) / LAMMPS = {mine / v['steps_s']:.2f}" if mine and "steps_s" in v else ""
                lines.append(f"| LAMMPS, the packing tiled to N = {n} | " + (f"{v['steps_s']:.0f} steps/s{ours} |" if "steps_s" in v else "failed |"))
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # yade -x runs a script as __main__; an import only defines
    main(sys.argv[1:])
