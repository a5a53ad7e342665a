"""One pressure step (loading or unloading), rerun from a saved equilibrium state with other values of a numerical
setting: how much does the step's collapse depend on it?  Run by yade:

    yade -n -x yade-scripts/one_step.py STATE --to P --set NAME=V1,V2,... [--with NAME=V,...] [--out FOLDER] [--states]

STATE is an engine-free state file of a study (results/<table>/<sample>/states/<stage>.npz):
its law and loading parameters are read from it.  For each value V of the Loading parameter
NAME (params.Loading; e.g. cell_mass), the scene is rebuilt from STATE (restore.py) and
equilibrated under the pressure P (the unit of the study's tables: P* with adhesion, P / K_N
without) exactly as a stage of the study is (compression.equilibrate), while the diagonal
2D stress (force per unit length, compression positive), Phi, the kinetic energy per grain
and the cell's strain rates are recorded every --sample inertial times.  --with holds other
Loading parameters at given values in every run (e.g. quench_time=5000: a compression slower
than the default quench_time is not quenched on the way).

With --states, each value's end state is also written, as a state file of the study (export.py), to
FOLDER/state-<V>.npz: its meta data has the state's description, law and preparation, the run's loading (the value
set), and the run's row (key one_step), so that the analyses read it as any state (its force distribution, say).

FOLDER (default results/one-step/<sample>-<stage>-<NAME>[-<HELD><V>...]/) receives trace-<V>.csv per value
(V to 10 digits; t in inertial times T from the start; sigma1, sigma2 in the scene's units,
a = m = 1 and F0 = 1 with adhesion) and runs.csv (not summary.csv: this is no study), one row
per value: the parameters held (--with), Phi before and after, the step's duration, the highest and lowest stress over P on
the way (the mean of the two axes), the largest kinetic energy per grain, the largest strain
rate over its limit, the residuals, git revision, the plugin's build revision, YADE version,
threads.  A value already in runs.csv is not rerun; every value is checked before any
simulation; a value whose step does not reach equilibrium stops the run with its reason, the
rows already written stay.
"""
import argparse
import csv
import dataclasses
import math
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

from yade import O  # noqa: E402

import compression  # noqa: E402
import export  # noqa: E402
import measure  # noqa: E402
import restore  # noqa: E402
from params import ContactLaw, Loading  # noqa: E402
from study import ROOT, append_row, git_revision, plugin_build, yade_version  # noqa: E402
from table import law_and_loading  # noqa: E402

TRACE_COLUMNS = ("t", "sigma1", "sigma2", "phi", "kinetic", "rate1", "rate2")


class Trace:
    """The stress, Phi, kinetic energy per grain and strain rates, every `every` steps
    (an equilibrate hook); times in inertial times T from the start, stresses 2D,
    compression positive."""

    def __init__(self, every: int, t_unit: float):
        self.every, self.t_unit, self.start, self.rows = every, t_unit, O.time, []

    def __call__(self) -> None:
        s = compression.the_controller().stress  # YADE's convention: 3D, tension positive
        lz = O.cell.hSize[2, 2]
        g = O.cell.velGrad
        self.rows.append(((O.time - self.start) / self.t_unit, -lz * s[0], -lz * s[1], measure.solid_fraction(),
                          measure.kinetic_energy_per_grain(), g[0, 0], g[1, 1]))


def arguments(argv):
    p = argparse.ArgumentParser(prog="one_step.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("state", type=Path, help="state file of a study (states/<stage>.npz)")
    p.add_argument("--to", type=float, required=True, help="the pressure of the step, in the study's unit")
    p.add_argument("--set", required=True, help="NAME=V1,V2,...: a Loading parameter and its values")
    p.add_argument("--with", dest="held", default="", help="NAME=V,NAME=V,...: other Loading parameters held at V in every run")
    p.add_argument("--sample", type=float, default=0.05, help="time between two trace rows, in inertial times (0.05)")
    p.add_argument("--out", type=Path, help="output folder")
    p.add_argument("--states", action="store_true", help="also write each value's end state, FOLDER/state-<V>.npz")
    return p.parse_args(argv)


def settings(state: Path, assignment: str, held: str = "") -> tuple[dict, ContactLaw, str, dict, list]:
    """The state's meta data, its law, the setting's name, the parameters held (name -> value) and the Loading of each
    value; errors before any simulation."""
    if not state.is_file():
        sys.exit(f"error: no state file {state}")
    try:
        _, meta = restore.read(state)
    except restore.RestoreError as e:
        sys.exit(f"error: {e}")
    if "law" not in meta or "loading" not in meta:
        sys.exit(f"error: {state} carries no study parameters (law, loading) in its meta data")
    name, _, values = assignment.partition("=")
    fields = {f.name for f in dataclasses.fields(Loading)}
    if name not in fields:
        sys.exit(f"error: --set: {name!r} is no Loading parameter (one of {', '.join(sorted(fields))})")
    fixed = {}
    for item in filter(None, held.split(",")):
        key, _, value = item.partition("=")
        if key not in fields or key == name:
            sys.exit(f"error: --with: {key!r} is no Loading parameter other than --set's {name!r}")
        try:
            fixed[key] = float(value)
        except ValueError:
            sys.exit(f"error: --with {item}: {value!r} is no number")
    try:
        law, _ = law_and_loading(meta)
        loadings = [(float(v), law_and_loading(meta, **fixed, **{name: float(v)})[1]) for v in values.split(",")]
    except ValueError as e:  # a value that is no number, or a ParameterError
        sys.exit(f"error: --set {assignment} --with {held}: {e}")
    return meta, law, name, fixed, loadings


def run_one(state: Path, law: ContactLaw, loading: Loading, p: float, sample: float) -> tuple[dict, list]:
    restore.scene_from_state(state, law, loading)
    phi0, wall0, iter0, time0 = measure.solid_fraction(), time.time(), O.iter, O.time
    compression.reset_stage_records()
    t_unit = compression.inertial_time(compression.current_f0(), p)
    trace = Trace(max(1, round(sample * t_unit / O.dt)), t_unit)
    res = compression.equilibrate(p, loading, f"to {p:.4g}", hook=trace)
    stress = [0.5 * (r[1] + r[2]) / p for r in trace.rows]
    row = dict(phi_start=phi0, phi=measure.solid_fraction(), duration=(O.time - time0) / t_unit, steps=O.iter - iter0,
               wall_time_s=round(time.time() - wall0, 2), peak_stress_over_p=max(stress, default=math.nan),
               lowest_stress_over_p=min(stress, default=math.nan), max_kinetic=max((r[4] for r in trace.rows), default=math.nan),
               max_rate_over_limit=compression.max_rate_over_limit(), **measure.coordination(),
               res_force=res.force, res_moment=res.moment, res_stress=res.stress, res_kinetic=res.kinetic,
               equilibrated=res.equilibrated(compression.tolerances(loading)))
    return row, trace.rows


def main(argv):
    a = arguments(argv)
    meta, law, name, fixed, loadings = settings(a.state, a.set, a.held)
    if not a.to > 0:
        sys.exit(f"error: --to must be a pressure > 0, got {a.to}")
    p = a.to * (1.0 if law.cohesive else law.kappa)  # reduced units, as study.stages
    held = "".join(f"-{k}{v:g}" for k, v in fixed.items())
    out = a.out or ROOT / "results" / "one-step" / f"{meta.get('description', 'state')}-{a.state.stem}-{name}{held}"
    out.mkdir(parents=True, exist_ok=True)
    runs = out / "runs.csv"
    done = set()
    if runs.is_file():
        with open(runs, newline="") as f:
            done = {float(r["value"]) for r in csv.DictReader(f)}
    state = a.state.resolve()
    source = dict(state=str(state.relative_to(ROOT)) if state.is_relative_to(ROOT) else str(state),
                  stage=meta.get("stage", {}).get("stage", a.state.stem),
                  p_from=meta.get("stage", {}).get("p_star" if law.cohesive else "p_over_kn", math.nan), p_to=a.to, setting=name,
                  held=" ".join(f"{k}={v:g}" for k, v in fixed.items()))
    for value, loading in loadings:
        if value in done:
            print(f"{name} = {value:.10g}: in {runs} already")
            continue
        print(f"{a.state.name} -> {a.to:g}, {name} = {value:.10g}", flush=True)
        try:
            row, rows = run_one(a.state, law, loading, p, a.sample)
        except (compression.NotEquilibrated, RuntimeError) as e:
            sys.exit(f"error: {name} = {value:.10g}: {e}")
        with open(out / f"trace-{value:.10g}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(TRACE_COLUMNS)
            w.writerows(rows)
        row = dict(source, value=value, **row, git=git_revision(), plugin=plugin_build(), yade=yade_version(), threads=int(O.numThreads))
        if a.states:
            export.write(out / f"state-{value:.10g}.npz", meta=dict(description=meta.get("description", ""), law=dataclasses.asdict(law),
                                                                    preparation=meta.get("preparation", {}),
                                                                    loading=dataclasses.asdict(loading), one_step=row))
        append_row(runs, row)
        print(f"  Phi {row['phi_start']:.4f} -> {row['phi']:.4f} in {row['duration']:.1f} T ({row['wall_time_s']:.0f} s), "
              f"stress/P from {row['lowest_stress_over_p']:.2f} to {row['peak_stress_over_p']:.2f}", flush=True)


if __name__ == "__main__":  # yade -x runs a script as __main__; an import only defines
    main(sys.argv[1:])
