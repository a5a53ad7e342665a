"""The error-against-cost table on hand-built samples whose deviations and scatter are known."""
import json
import math

import numpy as np

import report_numerics as numerics
from params import ContactLaw, Preparation
from samples import load_samples
from test_report_structure import summary_row, write_sample

LADDER = [0.01 * 10 ** (k / 8) for k in range(18)]  # P* = 0.01 to 1.334, as the error-vs-time rows load


def test_a_deviation_is_resolved_only_beyond_twice_the_noise_floor_of_a_difference(tmp_path):
    """Three seeds per setting scattered by -s, 0, +s about a consolidation curve: the floor of a difference of means is
    s sqrt(2/3); a setting shifted by 10 s is resolved, one shifted by s / 4 is within noise."""
    s = 0.002
    shifts = {"dt0.05": 0.0, "ref": s / 4, "dt0.2": 10 * s}
    for setting, shift in shifts.items():
        for seed, offset in zip((21, 22, 23), (-s, 0.0, s)):
            phi = [1 / (2.0 - 0.1 * math.log(p / 0.01)) + offset + shift for p in LADDER]
            stages = [f"{k:02d}-load-p{p:.4g}" for k, p in enumerate(LADDER)]
            folder = tmp_path / "error-vs-time" / f"{setting}-s{seed}"
            write_sample(folder, ContactLaw(mur_over_a=0.005), Preparation(kind="type2", n=400, seed=seed),
                         [dict(summary_row(st, p, f), steps=1000) for st, p, f in zip(stages, LADDER, phi)], {})
            (folder / "stages.json").write_text(json.dumps([dict(stage=st) for st in stages]))
    lines = numerics.error_vs_time(load_samples(tmp_path), tmp_path)
    rows = {l.split(" | ")[1]: l for l in lines if l.startswith("| time step c |")}
    floor = s * math.sqrt(2 / 3)
    for setting, verdict in (("dt0.2", "resolved"), ("ref", "within noise"), ("dt0.05", "-")):
        cells = [c.strip() for c in rows[setting].strip("|").split("|")]
        deviation, floors = cells[7].split()  # Phi(P* = 1) - best, and its size in floors
        assert float(deviation) == np.round(shifts[setting], 4)
        assert float(floors.strip("()")) == np.round(shifts[setting] / floor, 1)
        assert ("Phi(1)" in cells[9]) == (verdict == "resolved")
    # paired by seed the offsets cancel: the shift, with no error
    assert "dt0.2 costs 1.00 times dt0.05's disk-steps (3 seeds); resolved: Phi(0.01) +0.0200 (12.2 floors)" in "\n".join(lines)
    assert "Phi(1) +0.0200 +- 0.0000" in "\n".join(lines)
    assert (tmp_path / "error_vs_time.png").is_file()
