"""A sample's study as an explicit list of stages, saved and resumed (run inside yade).

A stage starts from the saved state of its parent stage and ends in an
equilibrated state (section II D 1), which is saved three ways, in this order:
  checkpoints/<stage>.yade.gz  YADE's binary save, to resume from (not committed);
  states/<stage>.npz           the engine-free state file the analyses read;
  states/<stage>.history.npz   for the recorded loading stage only (Loading.history_at):
                               its contact list every history_interval (history.py);
  summary.csv                  one row: pressure, Phi, coordination, the four
                               residuals, steps, simulated and wall time, provenance.
The folder also holds parameters.json (the row's parameters), stages.json (the
planned stages, so that a report can tell missing ones) and, after a stage that
failed (diverged, or not equilibrated within its time), failure.json with the
message (removed once that stage succeeds), and, while a stage with pauses
(Loading.pause_interval > 0, pause.py) runs, its last pause,
checkpoints/<stage>.pause.yade.gz, the same pause as a state file with the
pause's record and the stage's settings in its meta data, pauses/<stage>.npz
(committed), and progress.json (the stage, its steps and time so far, as of that
pause), all removed when the stage ends.
A stage is done when its summary row exists.  Every stage, resumed or not, starts
by loading its parent's checkpoint, so an interrupted and resumed study takes the
same steps as an uninterrupted one (bitwise on one thread); a stage that paused
resumes from its pause instead, on the same trajectory.  Where the checkpoint
is missing (another machine: checkpoints are not committed) or unreadable (a build
whose plugin classes differ), the parent's state file is rebuilt into a scene
instead (restore.py): the same equilibrium, not the same bits, so the stage then
follows another trajectory; its summary row says where it started (`start`).
A pause whose checkpoint is missing or unreadable is rebuilt likewise from its
state file (`start` is then "pause state file").
A branch (Loading.branch_of) reads the stages it shares with another sample from
that sample's folder and runs only the others: its summary and stages.json hold
these alone, and its first stage starts from the other sample's state.

Pressures: `pressure` is reduced, a P / F0 (force unit a K_N / kappa without
adhesion), compression positive; the summary also gives P* and P / K_N.
"""
from __future__ import annotations

import csv
import functools
import hashlib
import json
import math
import os
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from yade import O

import compression
import export
import measure
import pause
import preparation
import restore
import scene
from params import pressure_ladder
from table import Row, newer_parameters, parameters

ROOT = Path(__file__).resolve().parents[1]


def sample_folder(table, row: Row) -> Path:
    """Where a table row's study lives: results/<table name>/<row description>/."""
    return ROOT / "results" / Path(table).stem / row.description


SUMMARY_COLUMNS = (
    "stage", "parent", "branch", "pressure", "p_star", "p_over_kn", "f0", "phi", "z", "z_contacts", "n_distant",
    "res_force", "res_moment", "res_stress", "res_kinetic", "f1", "equilibrated",
    "steps", "sim_time", "wall_time_s", "cpu_s", "check_wall_s", "max_rate_over_limit", "iter", "cell_l1", "cell_l2",
    "git", "plugin", "yade", "threads", "engine", "start",
)


@dataclass(frozen=True)
class Stage:
    """One step of the study: `action` turns the parent's state into this stage's state."""

    name: str
    parent: str | None
    branch: str  # prep, load, unload, tamp, reload
    action: Callable[[pause.Pauses], object]  # returns the final Residuals, or None when the stage has no equilibrium


#: the loading parameters that only the stages after a branch point use (p_max: where the loading stops; the shared
#: stages are the same name, pressure included, after the same parent): a branch (Loading.branch_of) may differ from
#: the sample it shares its first stages with in these alone
BRANCH_FREE = ("program", "p_max", "unload_from", "tamped_pressure", "tamp_fractions", "branch_of", "pause_interval", "max_stage_time")


class StudyError(RuntimeError):
    """The study cannot go on (bad results folder, diverged or unequilibrated stage)."""


# --- the programs ---------------------------------------------------------------------------

def _name(k: int, branch: str, p_display: float) -> str:
    return f"{k:02d}-{branch}-p{p_display:.4g}"


def stages(row: Row, folder: Path = Path(".")) -> list[Stage]:
    """The explicit stage list of a table row (section II C-D, Loading's docstring);
    `folder` is the study's folder (the recorded stage writes its history there)."""
    law, prep, loading = row.law, row.prep, row.loading
    unit = 1.0 if law.cohesive else law.kappa  # reduced pressure per unit of the displayed one
    ladder = pressure_ladder(prep.first_pressure, loading.highest_pressure(prep), loading.p_factor)
    eq = lambda p_display, label: (lambda pauses: compression.equilibrate(p_display * unit, loading, label, pauses=pauses))  # noqa: E731
    history_path = lambda name: folder / "states" / f"{name}.history.npz"  # noqa: E731
    out: list[Stage] = []

    def add(name, branch, action):
        out.append(Stage(name, out[-1].name if out else None, branch, action))

    first = _name(0, "load", ladder[0])
    if prep.kind == "type2":
        def build_and_aggregate(pauses):
            if not pauses.resuming:
                rng = preparation.fluid_scene(law, prep, loading)
                preparation.maxwellian(prep.v0_over_vstar * law.velocity_scale(), rng)
            preparation.aggregate(loading, pauses=pauses)
        add("prep-aggregated", "prep", build_and_aggregate)
        add("prep-p0", "prep",
            lambda pauses: compression.equilibrate(0.0, loading, "P = 0", max_time=loading.p0_time, strict=False, pauses=pauses))
        add(first, "load", eq(ladder[0], first))
    else:
        def build_and_compress(pauses):
            if not pauses.resuming:
                preparation.fluid_scene(law, prep, loading)
            return eq(ladder[0], first)(pauses)
        add(first, "load", build_and_compress)
    if loading.program == "preparation":
        return out
    p_history = loading.history_pressure(prep)
    for k, p in enumerate(ladder[1:], start=1):
        name = _name(k, "load", p)
        if p_history and abs(p / p_history - 1) < 1e-3:
            add(name, "load", (lambda pauses, p=p, name=name: compression.equilibrate(p * unit, loading, name, history_to=history_path(name))))
        else:
            add(name, "load", eq(p, name))
    top = len(ladder) - 1
    if loading.program == "loading":
        return out
    if loading.program == "consolidation":
        for k, p in enumerate(reversed(ladder[:-1]), start=top + 1):
            add(_name(k, "unload", p), "unload", eq(p, _name(k, "unload", p)))
    elif loading.program == "moist_tamping":
        p_top = ladder[-1]

        def adhesion_to(fraction, label):
            def action(pauses):
                if not pauses.resuming:
                    set_adhesion(fraction * law.f0)
                return compression.equilibrate(p_top, loading, label, pauses=pauses)
            return action
        k = top + 1
        for fraction in loading.tamp_fractions:  # a gradual removal (not in the paper), then F0 = 0
            add(f"{k:02d}-tamp-f0x{fraction:g}", "tamp", adhesion_to(fraction, f"F0 = {fraction:g} F0_initial"))
            k += 1
        add(f"{k:02d}-tamp-f0off", "tamp", adhesion_to(0.0, "F0 = 0"))
        # from here P / K_N: the same ratio steps down to tamped_pressure
        rungs = [q / law.kappa for q in pressure_ladder(loading.tamped_pressure * law.kappa, p_top, loading.p_factor)]
        down = [q for q in reversed(rungs) if q < p_top / law.kappa * (1 - 1e-3)]
        for k, q in enumerate(down, start=k + 1):
            add(_name(k, "tamp", q), "tamp",
                (lambda pauses, q=q, k=k: compression.equilibrate(q * law.kappa, loading, _name(k, "tamp", q), pauses=pauses)))
    elif loading.program == "reload":
        for j, p_c in enumerate(loading.unload_from):
            i_c = min(range(len(ladder)), key=lambda i: abs(ladder[i] / p_c - 1))
            parent = _name(i_c, "load", ladder[i_c])
            branch = f"u{j}"
            rungs = list(reversed(ladder[:i_c]))
            if j == len(loading.unload_from) - 1:
                rungs += ladder[1:]  # reloaded back up to p_max
            prev = parent
            for s, p in enumerate(rungs):
                name = f"{branch}-{s:02d}-p{p:.4g}"
                out.append(Stage(name, prev, branch, eq(p, name)))
                prev = name
    return out


def set_adhesion(f0: float) -> None:
    """Set F0 in the material and in every interaction (the moist-tamping experiment, section III E)."""
    O.materials[0].f0 = f0
    for i in O.interactions:
        if i.isReal:
            i.phys.f0 = f0


# --- provenance -----------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def git_revision() -> str:
    """The revision of the code this process runs: read once (the code is imported once; results
    committed meanwhile must not change it), '+dirty' if the code folders differ from it."""
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no", "--", *CODE], capture_output=True,
                               text=True).stdout.strip()
        return rev + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


#: the folders whose changes make a revision dirty (results/ is written by the runs themselves)
CODE = ("custom-law-cpp", "yade-scripts", "analysis", "Makefile")


#: the file in which custom-law-cpp/build-yade.sh stamps an install: "<revision> <sources hash>"
PLUGIN_STAMP = Path("share") / "cohesive-plugin-build"


def plugin_sources_hash(folder: Path = ROOT / "custom-law-cpp") -> str:
    """The hash build-yade.sh stamps: sha256 of the folder's *.cpp and *.hpp concatenated in name order (16 hex digits)."""
    h = hashlib.sha256()
    for f in sorted(list(folder.glob("*.cpp")) + list(folder.glob("*.hpp")), key=lambda f: f.name.encode()):
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def plugin_build_of(prefix: Path, folder: Path = ROOT / "custom-law-cpp") -> str:
    """The revision the plugin of the YADE install at `prefix` was built from, as build-yade.sh stamped it;
    '+stale' if the plugin sources in `folder` differ from the ones compiled in (the install needs `make yade`),
    'unstamped' for an install built before the stamp existed."""
    stamp = Path(prefix) / PLUGIN_STAMP
    if not stamp.is_file():
        return "unstamped"
    revision, sources = stamp.read_text().split()
    return revision + ("" if sources == plugin_sources_hash(folder) else "+stale")


@functools.lru_cache(maxsize=None)
def plugin_build() -> str:
    """plugin_build_of the running YADE, against this tree's plugin sources."""
    import yade.config
    return plugin_build_of(Path(yade.config.prefix))


def yade_version() -> str:
    import yade.config
    return str(yade.config.version)


def branch_mismatch(row: Row, source: Path) -> str | None:
    """None if a branch row (Loading.branch_of) has the parameters of the sample at `source` (its parameters.json) but
    for BRANCH_FREE, else what differs, as the end of a sentence whose subject is the source."""
    def common(p: dict) -> dict:
        return {**p, "description": "", "loading": {k: v for k, v in p.get("loading", {}).items() if k not in BRANCH_FREE}}
    theirs, mine = common(json.loads((source / "parameters.json").read_text())), common(parameters(row))
    if newer_parameters(theirs, mine, row) is not None:
        return None
    mine = json.loads(json.dumps(mine))
    differ = [f"{sec}.{k}" for sec in ("law", "preparation", "loading") for k in sorted(set(mine[sec]) | set(theirs.get(sec, {})))
              if mine[sec].get(k, "absent") != theirs.get(sec, {}).get(k, "absent")]
    return (f"has other parameters than this row ({', '.join(differ)}); a branch may differ from it only in "
            f"loading.{', loading.'.join(BRANCH_FREE)}")


def check_branch_sources(table, rows: list[Row], folder_of) -> None:
    """Refuse a table whose branch rows (Loading.branch_of) have other parameters than their source samples, where
    those exist (folder_of(row): the row's folder, from which branch_of is resolved): StudyError naming the row, so
    that a bad row stops every job before any simulation, as table.check_table does for the rows themselves.  A source
    not there yet, or not finished, is refused by the branch's own job (Study._borrow)."""
    for row in rows:
        source = row.loading.branch_source(folder_of(row))
        if source is not None and (source / "parameters.json").is_file() and (differ := branch_mismatch(row, source)) is not None:
            raise StudyError(f"{table}: row {row.description!r}: branch_of {row.loading.branch_of!r} ({source}) {differ}")


def append_row(path: Path, row: dict, columns=()) -> None:
    """Append a row to a csv file (floats written exactly, by repr), `columns` first; a file written with other columns
    (by an older version) is rewritten with the union, its rows kept."""
    row = {k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()}
    old, columns = [], list(columns) + [k for k in row if k not in columns]
    if path.is_file():
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            old = list(reader)
            columns += [c for c in (reader.fieldnames or []) if c not in columns]
        if reader.fieldnames == columns:
            with open(path, "a", newline="") as f:
                csv.DictWriter(f, fieldnames=columns).writerow(row)
            return
    tmp = path.with_suffix(".part")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(old + [row])
    os.replace(tmp, path)


# --- the runner -----------------------------------------------------------------------------

class Study:
    """The stages of one table row, run into folder `out` and resumed from it."""

    def __init__(self, row: Row, out: Path, log=print):
        self.row, self.out, self.log = row, Path(out), log
        self.stages = stages(row, self.out)
        self.by_name = {s.name: s for s in self.stages}
        self.summary = self.out / "summary.csv"
        self.source = row.loading.branch_source(self.out)
        self.borrowed: set[str] = set()  # the stages read from self.source (_borrow)
        git_revision()  # read now, when this process's code is imported
        if plugin_build().endswith("+stale"):
            log(f"WARNING: the plugin compiled into this YADE ({plugin_build()}) was built from other sources than "
                f"{ROOT / 'custom-law-cpp'}: run `make yade`; the summary records the plugin's build revision")

    def _folder(self, name: str) -> Path:
        return self.source if name in self.borrowed else self.out

    def checkpoint(self, name: str) -> Path:
        return self._folder(name) / "checkpoints" / f"{name}.yade.gz"

    def pause_file(self, name: str) -> Path:
        return self.out / "checkpoints" / f"{name}.pause.yade.gz"

    def pause_state(self, name: str) -> Path:
        return self.out / "pauses" / f"{name}.npz"

    def state_file(self, name: str) -> Path:
        return self._folder(name) / "states" / f"{name}.npz"

    def done(self, summary: Path | None = None) -> dict:
        """{stage: summary row} of the stages already done (in this folder, or in `summary`)."""
        summary = summary or self.summary
        if not summary.is_file():
            return {}
        with open(summary, newline="") as f:
            return {r["stage"]: r for r in csv.DictReader(f)}

    @property
    def own_stages(self) -> list[Stage]:
        """The stages this folder runs: all but those borrowed from the sample it branches from."""
        return [s for s in self.stages if s.name not in self.borrowed]

    def _borrow(self) -> None:
        """Find the stages shared with the sample this one branches from (Loading.branch_of), or refuse: no sample there,
        other parameters, or shared stages not all done there."""
        if self.source is None:
            return
        src, what = self.source, f"branch_of {self.row.loading.branch_of!r} ({self.source})"
        if not ((src / "parameters.json").is_file() and (src / "stages.json").is_file()):
            raise StudyError(f"{what}: no sample there (no parameters.json and stages.json)")
        if (differ := branch_mismatch(self.row, src)) is not None:
            raise StudyError(f"{what} {differ}")
        plan = {s["stage"]: s["parent"] for s in json.loads((src / "stages.json").read_text())}
        shared: list[str] = []
        for s in self.stages:  # a chain from the first stage: the same name after the same (shared) parent
            if s.name not in plan or plan[s.name] != s.parent or not (s.parent is None or s.parent in shared):
                break
            shared.append(s.name)
        if not shared:
            raise StudyError(f"{what} shares no stage with this row's program (its first is {next(iter(plan), 'none')})")
        done = self.done(src / "summary.csv")
        missing = [n for n in shared if n not in done]
        if missing:
            raise StudyError(f"{what}: the {len(shared)} stages this row shares with it are not all done there ({len(missing)} "
                             f"missing, from {missing[0]}): run that sample up to {shared[-1]} first")
        self.borrowed = set(shared)

    def _claim_folder(self) -> None:
        """Refuse a folder that holds a run with other parameters; record this run's parameters."""
        (self.out / "checkpoints").mkdir(parents=True, exist_ok=True)
        (self.out / "states").mkdir(exist_ok=True)
        params_file = self.out / "parameters.json"
        mine = parameters(self.row)
        if params_file.is_file():
            theirs = json.loads(params_file.read_text())
            added = newer_parameters(theirs, mine, self.row)
            if added is None:
                raise StudyError(f"{self.out} holds a run with other parameters ({params_file}); use another folder or remove it")
            if added:
                self.log(f"{params_file}: parameters added since this run started, at their defaults: {', '.join(added)}")
                params_file.write_text(json.dumps(mine, indent=1, sort_keys=True) + "\n")
        else:
            params_file.write_text(json.dumps(mine, indent=1, sort_keys=True) + "\n")
        plan = [dict(stage=s.name, parent=s.parent, branch=s.branch, **({"parent_from": self.row.loading.branch_of} if s.parent in self.borrowed else {}))
                for s in self.own_stages]
        (self.out / "stages.json").write_text(json.dumps(plan, indent=1) + "\n")

    def run(self, until: str | None = None, deadline: float = math.inf) -> None:
        """Run every stage not yet done (up to and including `until`).

        deadline (time.time()): pause.Paused at the first pause or stage end after it (a run makes one
        pause or stage at least)."""
        self._borrow()
        if until in self.borrowed:
            raise StudyError(f"--until {until}: that stage is read from the sample this one branches from ({self.source}), not run here")
        self._claim_folder()
        if self.borrowed:
            self.log(f"{self.row.description}: branch of {self.source}: its stages {self.stages[0].name} to "
                     f"{self.stages[len(self.borrowed) - 1].name} are read from there")
        done = self.done()
        for stage in self.own_stages:
            if stage.name in done:
                continue
            if stage.parent is not None and not (self.checkpoint(stage.parent).is_file() or self.state_file(stage.parent).is_file()):
                raise StudyError(f"stage {stage.name}: the state of its parent stage {stage.parent} is missing "
                                 f"(neither {self.checkpoint(stage.parent)} nor {self.state_file(stage.parent)})")
            try:
                self._run_stage(stage, deadline)
            except StudyError as e:
                (self.out / "failure.json").write_text(json.dumps(dict(stage=stage.name, message=str(e), git=git_revision(),
                                                                      date=time.strftime("%Y-%m-%d %H:%M")), indent=1) + "\n")
                raise
            (self.out / "failure.json").unlink(missing_ok=True)
            if stage.name == until:
                break
            if time.time() >= deadline and stage is not self.stages[-1]:
                raise pause.Paused(f"stopped after stage {stage.name}: its wall-time budget is spent; rerun to go on")
        own = self.own_stages
        self.log(f"{self.row.description}: all {len(own)} stages done" if len(self.done()) == len(own)
                 else f"{self.row.description}: stopped after {until}")

    def _start_from(self, stage: Stage) -> str:
        """Load the parent's checkpoint, or rebuild its state file; returns which ("" for the first stage)."""
        if stage.parent is None:
            return ""
        checkpoint, state_file = self.checkpoint(stage.parent), self.state_file(stage.parent)
        why = f"no checkpoint {checkpoint}"
        if checkpoint.is_file():
            try:
                O.load(str(checkpoint))
                for change in scene.use_engines(self.row.law, self.row.loading.engine, preparation.R_MIN):
                    self.log(f"  {checkpoint.name}: {change}")
                return "checkpoint"
            except RuntimeError as e:  # YADE's binary archives follow the classes' layout
                why = (f"cannot load the checkpoint of {stage.parent} ({e}): it was written by a build of YADE or of the "
                       f"plugin whose classes differ from this one")
        if not state_file.is_file():
            raise StudyError(f"stage {stage.name}: {why}, and no state file {state_file} to rebuild it from; rerun "
                             f"{stage.parent} (remove its row from {self.summary}) or use the build that wrote it")
        try:
            counts = restore.scene_from_state(state_file, self.row.law, self.row.loading)["restored"]
        except restore.RestoreError as e:
            raise StudyError(f"stage {stage.name}: {why}; {e}") from None
        self.log(f"  {why}: rebuilt from its state file {state_file.name} ({counts['restored']} interactions restored, "
                 f"{counts['new']} new, {counts['gone']} contacts gone)")
        return "state file"

    def _run_stage(self, stage: Stage, deadline: float = math.inf) -> None:
        self.log(f"{self.row.description}: stage {stage.name} (from {stage.parent or 'the initial fluid'})")
        pause_file = self.pause_file(stage.name)
        record = self._resume_pause(stage)
        if record is not None:
            start, iter0, time0, wall_before = (record["study"][k] for k in ("start", "iter0", "time0", "wall_s"))
            cpu_before = record["study"].get("cpu_s", math.nan)  # absent from the pauses of older revisions
            resume = record["loop"]
            self.log(f"  resumed from its pause at iteration {O.iter} ({O.iter - iter0} steps, {wall_before:.0f} s in)")
        else:
            start, resume = self._start_from(stage), None
            iter0, time0, wall_before, cpu_before = O.iter, O.time, 0.0, 0.0
            self.progress_file.unlink(missing_ok=True)  # an earlier attempt's, whose pause is gone: the stage starts anew
        wall0, cpu0 = time.time(), time.process_time()
        compression.reset_stage_records()
        study_state = lambda: dict(start=start, iter0=iter0, time0=time0, wall_s=wall_before + time.time() - wall0,  # noqa: E731
                                   cpu_s=cpu_before + time.process_time() - cpu0)
        pauses = pause.Pauses(pause_file if self.row.loading.pause_interval > 0 else None, resume, deadline, study_state,
                              saved=lambda record: self._paused(stage, record))
        try:
            res = stage.action(pauses)
        except compression.NotEquilibrated as e:
            raise StudyError(f"stage {stage.name}: {e}; the last saved state is {self._last_saved(stage)}") from None
        except pause.Paused as e:
            raise pause.Paused(f"stage {stage.name} {e}; rerun to resume it") from None
        except RuntimeError as e:
            raise StudyError(f"stage {stage.name} stopped: {e}; the last saved state is {self._last_saved(stage)}") from None
        wall = wall_before + time.time() - wall0
        row = self._summary_row(stage, res, O.iter - iter0, O.time - time0, wall)
        row["start"] = start
        row["cpu_s"] = round(cpu_before + time.process_time() - cpu0, 2)  # the process's CPU time, every thread's
        scene.save(self.checkpoint(stage.name))
        export.write(self.state_file(stage.name), meta=dict(parameters(self.row), stage=row))
        self._append(row)
        pause.remove(pause_file)
        self.pause_state(stage.name).unlink(missing_ok=True)
        self.progress_file.unlink(missing_ok=True)
        self.log(f"  done in {wall:.0f} s, {row['steps']} steps: Phi = {row['phi']:.4f}, z = {row['z']:.3f}"
                 + (f", {pauses.count} pauses" if pauses.count else ""))

    @property
    def progress_file(self) -> Path:
        return self.out / "progress.json"

    def _resume_pause(self, stage: Stage) -> dict | None:
        """The record of the stage's last pause, its scene loaded from the pause's checkpoint or, where that is
        missing or unreadable, rebuilt from the pause's state file; None if the stage has no pause."""
        checkpoint, state_file = self.pause_file(stage.name), self.pause_state(stage.name)
        why = f"no checkpoint {checkpoint}"
        if checkpoint.is_file():
            try:
                return pause.load(checkpoint)
            except (RuntimeError, KeyError, ValueError) as e:
                why = f"cannot resume from its pause {checkpoint} ({e})"
                if not state_file.is_file():
                    raise StudyError(f"stage {stage.name}: {why}, and no state file {state_file}: remove it to run the stage "
                                     f"again from {stage.parent or 'the start'}") from None
        if not state_file.is_file():
            return None
        try:
            meta = restore.scene_from_state(state_file, self.row.law, self.row.loading)
            record = meta["pause"]
            settings = meta["scene"]
        except (restore.RestoreError, KeyError) as e:
            raise StudyError(f"stage {stage.name}: {why}, and its pause's state file {state_file} cannot be rebuilt ({e!r}): "
                             f"remove it to run the stage again from {stage.parent or 'the start'}") from None
        counts = meta["restored"]
        self.log(f"  {why}: the pause rebuilt from its state file {state_file.name} ({counts['restored']} interactions restored, "
                 f"{counts['new']} new, {counts['gone']} contacts gone)")
        record = pause.shifted(record, O.iter - settings["iter"], O.time - settings["time"])
        record["study"]["start"] = "pause state file"
        return record

    def _paused(self, stage: Stage, record: dict) -> None:
        """A pause was saved: its state file (pauses/<stage>.npz) and progress.json (both committed; the report reads
        progress.json)."""
        self.pause_state(stage.name).parent.mkdir(exist_ok=True)
        export.write(self.pause_state(stage.name), meta=dict(parameters(self.row), pause=record, scene=restore.scene_settings()))
        self._write_progress(stage, record)

    def _write_progress(self, stage: Stage, record: dict) -> None:
        """progress.json: the stage under way, as of its last pause."""
        study = record["study"]
        progress = dict(stage=stage.name, iter=O.iter, steps=O.iter - study["iter0"], sim_time=O.time - study["time0"],
                        wall_time_s=round(study["wall_s"], 1), phi=measure.solid_fraction(), loop=record["loop"]["what"],
                        date=time.strftime("%Y-%m-%d %H:%M"), git=git_revision())
        tmp = self.progress_file.with_suffix(".part")
        tmp.write_text(json.dumps(progress, indent=1) + "\n")
        os.replace(tmp, self.progress_file)

    def _last_saved(self, stage: Stage) -> str:
        if self.pause_file(stage.name).is_file() or self.pause_state(stage.name).is_file():
            return f"the pause of {stage.name}"
        return str(stage.parent) if stage.parent else "none (the study's first stage: it starts again from its beginning)"

    def _summary_row(self, stage, res, steps, sim_time, wall) -> dict:
        c = compression.the_controller()
        f0 = compression.current_f0()
        pressure = -c.goal[0] * O.cell.hSize[2, 2] if not c.dead else 0.0
        h = O.cell.hSize
        row = dict(stage=stage.name, parent=stage.parent or "", branch=stage.branch, pressure=pressure,
                   p_star=pressure / f0 if f0 > 0 else math.nan, p_over_kn=pressure / O.materials[0].kn, f0=f0,
                   phi=measure.solid_fraction(), **measure.coordination(),
                   steps=steps, sim_time=sim_time, wall_time_s=round(wall, 2), check_wall_s=round(compression.check_time["s"], 2),
                   max_rate_over_limit=compression.max_rate_over_limit(), iter=O.iter, cell_l1=h[0, 0], cell_l2=h[1, 1],
                   git=git_revision(), plugin=plugin_build(), yade=yade_version(), threads=int(O.numThreads),
                   engine=self.row.loading.engine)
        if res is None:
            row.update(res_force=math.nan, res_moment=math.nan, res_stress=math.nan, res_kinetic=math.nan, f1=math.nan, equilibrated="")
        else:
            row.update(res_force=res.force, res_moment=res.moment, res_stress=res.stress, res_kinetic=res.kinetic, f1=res.f1,
                       equilibrated=res.equilibrated(compression.tolerances(self.row.loading)))
        return row

    def _append(self, row: dict) -> None:
        append_row(self.summary, row, SUMMARY_COLUMNS)
