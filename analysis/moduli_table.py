"""Elastic moduli of every saved state of a sample, cached in <sample>/moduli.csv (section V B).

    /usr/bin/python3 analysis/moduli_table.py SAMPLE_FOLDER...     (make moduli; report.py calls update)

One row per (stage, K_R used): B, G (units of K_N), the Voigt and Reuss estimates
(Eqs. 14, 16) and Z2 (Eq. 15), z* and x0, the fraction of contacts holding 95% of
the energy of a pressure step (Fig. 24), the relative change of B when the
geometric term is included, and the solve time.  A state whose network has a
mechanism gets its message instead of numbers.  Rows are recomputed when the state
file changes (its CRC-32 is the key).
K_R: the sample's own, and, for mu_R/a = 0.05 (Fig. 26), also 1e-2, 1e-3, 1e-4 K_N a^2.
"""
from __future__ import annotations

import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import coordination  # noqa: E402
import forces  # noqa: E402
import moduli  # noqa: E402
import state as state_file  # noqa: E402
import stiffness  # noqa: E402
from samples import law_of  # noqa: E402

FIG26_KR = {0.05: (1e-2, 1e-3, 1e-4)}


def kr_values(law: dict) -> list[float]:
    if law["mur_over_a"] <= 0:
        return [0.0]
    return sorted({law["kr_over_kn_a2"], *FIG26_KR.get(law["mur_over_a"], ())}, reverse=True)


def stiffnesses(law: dict, kr_over_kn_a2: float) -> tuple[float, float, float, float]:
    """K_N, K_T, K_R and F0 of a sample's law (its parameters.json "law"), K_R = kr_over_kn_a2 K_N a^2; a = F0 = 1."""
    kn = law["kappa"]
    return kn, law["kt_over_kn"] * kn, kr_over_kn_a2 * kn, 1.0 if law["cohesive"] else 0.0


def row_for(s, summary_row: dict, law: dict, kr_over_kn_a2: float) -> dict:
    kn, kt, kr, f0 = stiffnesses(law, kr_over_kn_a2)
    f1 = max(f0, summary_row["pressure"])
    phi = np.pi * (s.radius**2).sum() / (s.cell[0] * s.cell[1])
    z = coordination.split(s, f1)["z"]
    bb = coordination.backbone(s, f1)
    z2 = forces.z2_tilde(s, law["kt_over_kn"], kr_over_kn_a2)
    out = dict(kr_over_kn_a2=kr_over_kn_a2, phi=phi, z=z, z_star=bb["z_star"], x0=bb["x0"], z2=z2,
               b_voigt=moduli.voigt_bulk(z, phi, kn, 2 * s.radius) / kn, b_reuss=moduli.reuss_bulk(z, phi, kn, 2 * s.radius, z2) / kn)
    t = time.time()
    try:
        b = stiffness.bonds_of(s, kn, kt, kr, f0, law["d0_over_a"])
        m = moduli.solve(b, len(s.radius), s.cell)
        out.update(solve_s=time.time() - t, bulk=m.bulk / kn, shear=m.shear / kn, n_kept=m.n_kept, mechanism="")
        energy, _ = moduli.pressure_step_energies(b, len(s.radius), s.cell)
        out["carrying_95"] = moduli.carrying_fraction(energy)
        out["geometric_rel"] = moduli.solve(b, len(s.radius), s.cell, geometric=True).bulk / m.bulk - 1
    except moduli.MechanismError as e:
        out.update(solve_s=time.time() - t, bulk=np.nan, shear=np.nan, n_kept=0, mechanism=str(e), carrying_95=np.nan, geometric_rel=np.nan)
    return out


def update(folder) -> pd.DataFrame:
    """Compute the rows missing from <folder>/moduli.csv; return the table."""
    folder = Path(folder)
    law = law_of(folder)
    summary = pd.read_csv(folder / "summary.csv")
    cache = folder / "moduli.csv"
    # round_trip: a cached number read back is the number written, so rewriting the cache leaves its old rows unchanged
    old = pd.read_csv(cache, dtype={"key": str}, float_precision="round_trip") if cache.is_file() else pd.DataFrame()
    rows, changed = [], False
    for _, r in summary.iterrows():
        path = folder / "states" / f"{r.stage}.npz"
        if not path.is_file() or r.stage == "prep-aggregated":  # a gas, not an equilibrium state
            continue
        key = f"{zlib.crc32(path.read_bytes()):08x}"
        for kr in kr_values(law):
            hit = old[(old.stage == r.stage) & (old.key == key) & np.isclose(old.kr_over_kn_a2, kr)] if len(old) else old
            if len(hit):
                rows.append(hit.iloc[0].to_dict())
                continue
            rows.append(dict(stage=r.stage, branch=r.branch, pressure=r.pressure, p_star=r.p_star, p_over_kn=r.p_over_kn, key=key,
                             **row_for(state_file.load(path), r.to_dict(), law, kr)))
            changed = True
    table = pd.DataFrame(rows)
    if changed or (len(old) != len(table)):
        table.to_csv(cache, index=False)
    return table


if __name__ == "__main__":
    for f in sys.argv[1:]:
        t = update(f)
        print(f"{f}: {len(t)} rows")
