"""The runs under results/: one folder per table row of yade-scripts/tables/ (yade-scripts/study.py writes them).

Each sample folder holds parameters.json, summary.csv (one row per finished stage)
and states/<stage>.npz; a branch (Loading.branch_of) holds only the stages it does
not share with its source sample.  `load_samples` gathers them into one pandas table, with
the parameters that tell the paper's cases apart (kind, RR or not).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "yade-scripts"))
from params import ContactLaw, Loading, Preparation  # noqa: E402  (plain Python: the parameters and their defaults)
from table import Row, newer_parameters  # noqa: E402  (plain Python: a table's rows and their parameters)
from table import parameters as row_parameters  # noqa: E402

#: the paper's sample size (Table II, the consolidation series): the report compares with the paper at it
PAPER_N = 1400

#: the study's parameter tables, one per folder of results/
TABLES = Path(__file__).resolve().parents[1] / "yade-scripts" / "tables"


def case_of(params: dict) -> dict:
    """The parameters that tell the paper's cases apart; main_prep: prepared as the paper's main series (Table II:
    V0/V* and the first pressure at their defaults), which the pooled figures and tables take alone (the special
    samples of section III C, other V0/V* or first pressures, are not pooled with them)."""
    law, prep = params["law"], params["preparation"]
    rr = law["mur_over_a"] > 0 and law["kr_over_kn_a2"] > 0
    paper = Preparation(kind=prep["kind"])  # the first pressure's default depends on the kind (absent: an older run, at it)
    main = prep["v0_over_vstar"] == paper.v0_over_vstar and prep.get("first_pressure", paper.first_pressure) == paper.first_pressure
    return dict(kind=prep["kind"], rr=rr, mur_over_a=law["mur_over_a"], n=prep["n"], seed=prep["seed"],
                program=params["loading"]["program"], v0_over_vstar=prep["v0_over_vstar"], main_prep=main)


def parameters(folder) -> dict:
    """A sample's parameters.json: its description and its law, preparation and loading parameters."""
    return json.loads((Path(folder) / "parameters.json").read_text())


#: a sample folder's note that another sample replaces it (its reason, one line): the report counts no work left for it
SUPERSEDED = "superseded.txt"


def superseded(folder) -> str | None:
    """Why another sample replaces this one (the folder's superseded.txt), None if nothing does."""
    f = Path(folder) / SUPERSEDED
    return f.read_text().strip() if f.is_file() else None


def law_of(folder) -> dict:
    """The contact law's parameters of a sample (params.ContactLaw's fields)."""
    return parameters(folder)["law"]


def source_of(folder, params: dict) -> str:
    """The folder of the sample a branch shares its first stages with (Loading.branch_source), "" for a sample that is
    no branch."""
    source = Loading(branch_of=params["loading"].get("branch_of", "")).branch_source(folder)
    return str(source) if source else ""


def load_samples(root) -> pd.DataFrame:
    """Every stage row of every sample under root (results/<study>/<sample>/summary.csv); `source`: see source_of.

    `sample` is the folder's name, which the report's tables and figures group by; a name that two studies share
    becomes <study>/<sample> in both, so that their samples stay apart (in_file_name: how figure files write it).
    A folder with stages copied into it (as the quench-zeta rows start) but not run yet has no parameters.json: it is
    left out, with a warning."""
    frames = []
    for summary in sorted(Path(root).glob("*/*/summary.csv")):
        folder = summary.parent
        if not (folder / "parameters.json").is_file():
            print(f"warning: {folder}: a summary.csv without parameters.json (not run yet): left out", file=sys.stderr)
            continue
        params = parameters(folder)
        df = pd.read_csv(summary)
        for k, v in case_of(params).items():
            df[k] = v
        df["study"], df["sample"] = folder.parent.name, folder.name
        df["folder"] = str(folder)
        df["source"] = source_of(folder, params)
        frames.append(df)
    if not frames:
        return pd.DataFrame()
    df = pd.concat(frames, ignore_index=True)
    shared = df.groupby("sample").study.nunique()
    shared = df["sample"].isin(shared[shared > 1].index)
    df.loc[shared, "sample"] = df.study[shared] + "/" + df["sample"][shared]
    return df


def in_file_name(sample: str) -> str:
    """A sample's name (load_samples' `sample`) as it goes into a figure's file name: <study>/<sample> as <study>-<sample>."""
    return sample.replace("/", "-")


def planned_stages(folder) -> list[str] | None:
    """Names of the planned stages of the sample's program, in order (stages.json), or None."""
    p = Path(folder) / "stages.json"
    return [s["stage"] for s in json.loads(p.read_text())] if p.is_file() else None


def twin(row: Row, folders) -> Path | None:
    """The first of `folders` (sample folders with a parameters.json and a stages.json) whose sample is the table
    row's but for its description and seed (a parameter added to the code since it ran counts at its default:
    table.newer_parameters): a row not started yet will run its program, stage for stage.  None if there is none."""
    mine = row_parameters(row)
    for folder in map(Path, folders):
        if not ((folder / "parameters.json").is_file() and (folder / "stages.json").is_file()):
            continue
        theirs = parameters(folder)
        theirs = {**theirs, "description": row.description, "preparation": {**theirs["preparation"], "seed": row.prep.seed}}
        if newer_parameters(theirs, mine, row) is not None:
            return folder
    return None


def expected_stages(folder) -> int | None:
    """Number of planned stages of the sample's program (stages.json), or None."""
    names = planned_stages(folder)
    return None if names is None else len(names)


#: numerical settings that must be at their defaults for a sample to be pooled with the main series (steps against N,
#: Fig. 5, the agitation table) or to serve as a reference of the work left (report_work)
DEFAULT_NUMERICS = ("dt_safety", "i_a", "cell_mass", "cell_damping", "tol_force", "tol_moment", "tol_stress", "tol_kinetic",
                    "check_interval", "e_t", "e_r", "quench_zeta", "quench_local_damping", "p_factor")


def default_numerics(params: dict, free: tuple = ()) -> bool:
    """Whether a sample's parameters (parameters.json) have kappa at the paper's value and every numerical setting
    (DEFAULT_NUMERICS) at its default but those in `free`; a setting added since the sample ran is at its default
    (study.py accepts it only there)."""
    loading0 = Loading()
    return (params["law"]["kappa"] == ContactLaw().kappa
            and all(params["loading"].get(k, getattr(loading0, k)) == getattr(loading0, k) for k in DEFAULT_NUMERICS if k not in free))


def main_series_numerics(params: dict, free: tuple = ()) -> bool:
    """Whether a sample's parameters (parameters.json) are the main series' for type 2 with RR: mu_R/a = 0.005, the
    main series' preparation (case_of's main_prep: V0/V*, first pressure), default_numerics(params, free)."""
    return (params["preparation"]["kind"] == "type2" and params["law"]["mur_over_a"] == 0.005 and case_of(params)["main_prep"]
            and default_numerics(params, free))


def main_series_samples(df: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """(sample, its stage rows) of every type 2 sample with the main series' RR and numerics (main_series_numerics), in
    study and sample order; branches left out (Loading.branch_of: their loading is their source's)."""
    sel = df[(df.kind == "type2") & (df.mur_over_a == 0.005) & (df.source == "")] if len(df) else df
    return [(sample, g) for (_, sample), g in sel.groupby(["study", "sample"]) if main_series_numerics(parameters(g.folder.iloc[0]))] if len(sel) else []
