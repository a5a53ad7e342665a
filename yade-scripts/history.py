"""The contact list recorded during one stage at a fixed time interval (Fig. 28; run inside yade).

Section V A: "successive configurations separated by a fixed time interval
Delta t = 0.16 T0 are compared", during the loading step from P* = 0.177 to 0.237.
Storing every configuration would cost some 10 MB per stage; the figure needs only
the contact lists, so the recorder keeps the changes from one record to the next:

  t, iter, phi, n_contacts   (S,)  time [T0], step, solid fraction, contacts of each record
  event_record               (E,)  record at which a contact appears or disappears
  event_ids                  (E,2) its two disks (rows of the state file's per-disk arrays)
  event_created              (E,)  True: created since the previous record; False: lost
Record 0 is the stage's initial state: its events list the initial contacts.
A contact is an interaction with overlap (CohPowderPhys.isContact), not a distant attraction.
"""
from __future__ import annotations

import os

import numpy as np
from yade import O

import measure


def contact_set() -> set:
    index = {b.id: k for k, b in enumerate(measure.disks())}
    return {(index[i.id1], index[i.id2]) for i in O.interactions if i.isReal and i.phys.isContact}


class ContactHistory:
    """Call it every `every` steps (compression.equilibrate's hook); write() saves the record."""

    def __init__(self, every: int):
        self.every = every
        self.t, self.iter, self.phi, self.n_contacts = [], [], [], []
        self.events = []  # (record, i, j, created)
        self.previous: set = set()
        self()

    def __call__(self) -> None:
        k = len(self.t)
        now = contact_set()
        self.events += [(k, i, j, True) for i, j in sorted(now - self.previous)]
        self.events += [(k, i, j, False) for i, j in sorted(self.previous - now)]
        self.previous = now
        self.t.append(O.time)
        self.iter.append(O.iter)
        self.phi.append(measure.solid_fraction())
        self.n_contacts.append(len(now))

    def write(self, path) -> None:
        if self.iter[-1] != O.iter:
            self()  # the final (equilibrated) state
        ev = np.array(self.events, dtype=np.int64).reshape(-1, 4)
        tmp = f"{path}.part.npz"
        np.savez_compressed(tmp, t=np.array(self.t), iter=np.array(self.iter), phi=np.array(self.phi),
                            n_contacts=np.array(self.n_contacts), event_record=ev[:, 0], event_ids=ev[:, 1:3],
                            event_created=ev[:, 3].astype(bool), interval_steps=np.array(self.every))
        os.replace(tmp, path)
