"""Pauses: checkpoints inside a stage, so that a stage longer than a working session resumes where it stopped.

With Loading.pause_interval > 0, the loop of a stage (compression.run_checking, through equilibrate or
preparation.aggregate) pauses every pause_interval inertial times, counted from its start, at the first
equilibrium check at or after each multiple.  A pause

  1. saves the scene, the loop's own state with it (in O.tags: the iteration the loop started at, the next pause,
     whether the quench viscosities are on, the stage's records), to checkpoints/<stage>.pause.yade.gz, replaced
     whole or not at all;
  2. reloads the scene from that file, so that a run interrupted after the pause and resumed by rerunning the study
     follows the same trajectory as one that went on: the reload detects the contacts anew, which changes the
     interactions' order and the last bits of the force sums; pause_interval is therefore a numerical parameter
     recorded with the run, like the time step;
  3. stops the run (Paused) if its wall-time budget is spent.

The study (study.py) also writes each pause as an engine-free state file, pauses/<stage>.npz, which is
committed: on another machine, or with a build that cannot read the checkpoint, the stage resumes from a
scene rebuilt from it (restore.py), not on the same bits but in the same state; the record's step numbers
then count in the new scene (`shifted`).

When the stage ends, its pause is removed.  A stage that records its contact history (history_at) does not
pause: the record lives in memory.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from yade import O

import scene


class Paused(Exception):
    """The run stopped at a pause or between two stages because its wall-time budget was spent; rerun to resume."""


#: the tag of O.tags that holds a pause's record (JSON); empty outside a pause
TAG = "pause"

#: the keys of a record's loop state that hold step numbers (O.iter), not step counts: compression.run_checking's
#: "start", compression.equilibrate's "quench_step"
ITERATION_KEYS = ("start", "quench_step")


class Pauses:
    """The pauses of one stage: where they are saved, the state to resume from, the wall-time budget.

    checkpoint: the pause's file (<stage>.pause.yade.gz); None: never pause.
    resume: the loop state saved by the last pause, for the stage's first loop (None: the stage starts anew).
    deadline: time.time() after which a pause stops the run.
    study_state: what the study adds to each pause's record (called at each pause).
    saved: called with the record once a pause is saved (the study writes its progress file).
    """

    def __init__(self, checkpoint: Path | None = None, resume: dict | None = None, deadline: float = float("inf"),
                 study_state=dict, saved=lambda record: None):
        self.checkpoint, self.deadline, self.study_state, self.saved = checkpoint, deadline, study_state, saved
        self._resume = resume
        self.count = 0  # pauses made in this process

    @property
    def active(self) -> bool:
        return self.checkpoint is not None

    @property
    def resuming(self) -> bool:
        """The stage resumes from a pause: its set-up (building the scene, setting the pressure) is in the scene."""
        return self._resume is not None

    def resumed(self, what: str) -> dict | None:
        """The saved state of the loop `what`, once (None when the stage starts anew)."""
        state, self._resume = self._resume, None
        if state is not None and state["what"] != what:
            raise RuntimeError(f"the pause {self.checkpoint} was saved in the loop {state['what']!r}, not in {what!r}: "
                               f"remove it to restart the stage")
        return state

    def pause(self, loop_state: dict) -> None:
        """Save the scene with the loop's state, reload it, stop if the wall-time budget is spent."""
        record = dict(loop=loop_state, study=self.study_state())
        save(self.checkpoint, record)
        self.saved(record)
        load(self.checkpoint)
        self.count += 1
        if time.time() >= self.deadline:
            raise Paused(f"paused at iteration {O.iter}")


#: the default for loops run outside a study: no pauses
NONE = Pauses()


def save(checkpoint: Path, record: dict) -> None:
    """The scene with record in its tags, to checkpoint, replaced whole (a kill leaves the previous pause)."""
    O.tags[TAG] = json.dumps(record)
    scene.save(checkpoint)
    clear()


def clear() -> None:
    """No pause record in the scene (only the pause's own file carries one)."""
    O.tags[TAG] = ""


def load(checkpoint: Path) -> dict:
    """Load the scene of a pause; returns its record."""
    O.load(str(checkpoint))
    record = json.loads(O.tags[TAG])
    clear()
    return record


def remove(checkpoint: Path) -> None:
    """Remove a stage's pause (once the stage has ended)."""
    checkpoint.unlink(missing_ok=True)


def shifted(record: dict, d_iter: int, d_time: float) -> dict:
    """The record of a pause for a scene whose step count and time run d_iter and d_time ahead of the paused
    scene's (a scene rebuilt from the pause's state file counts anew): the loop's step numbers (ITERATION_KEYS)
    and the study's start of the stage (iter0, time0) moved with them."""
    loop = {k: (v + d_iter if k in ITERATION_KEYS else v) for k, v in record["loop"].items()}
    study = dict(record["study"], iter0=record["study"]["iter0"] + d_iter, time0=record["study"]["time0"] + d_time)
    return dict(record, loop=loop, study=study)
