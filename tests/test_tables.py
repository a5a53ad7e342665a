"""The project's own parameter tables: every row valid, and every special row's scene accepted by the guard."""
import dataclasses
from pathlib import Path

import pytest
from yade import O

import preparation
import twodisks as td
from conftest import ROOT
from params import Loading
from table import check_table

TABLES = sorted((ROOT / "yade-scripts" / "tables").glob("*.table"))


@pytest.mark.parametrize("path", TABLES, ids=lambda p: p.name)
def test_the_projects_tables_are_valid(path):
    rows = check_table(path)
    assert rows and len({r.description for r in rows}) == len(rows)


SPECIAL = check_table(ROOT / "yade-scripts" / "tables" / "special-n1400.table")


@pytest.mark.parametrize("row", SPECIAL, ids=lambda r: r.description)
def test_each_special_sample_starts_at_small_size(row):
    """Its fluid, velocities and time step at N = 60 pass the guard and aggregate without diverging."""
    import dataclasses

    prep = dataclasses.replace(row.prep, n=60)
    rng = preparation.fluid_scene(row.law, prep, row.loading)
    preparation.maxwellian(prep.v0_over_vstar * row.law.velocity_scale(), rng)
    td.steps(2000)
    assert O.dt == pytest.approx(row.law.time_step(row.loading.dt_safety, preparation.R_MIN))
    assert sum(i.isReal for i in O.interactions) > 0


def test_the_first_compression_rows_are_the_gels_sample_but_for_the_compressions_rate():
    """first-compression.table reruns t2RR-large-ld's first compression from its gel (copied, `make first-compression`):
    each row must have that sample's parameters (results/special-n1400/t2RR-large-ld/parameters.json) but for I_a,
    quench_time and the program (preparation: up to P* = 0.01), or the copied gel is not its own."""
    import json

    from table import parameters

    gel = json.loads((ROOT / "results" / "special-n1400" / "t2RR-large-ld" / "parameters.json").read_text())
    for row in check_table(ROOT / "yade-scripts" / "tables" / "first-compression.table"):
        mine = json.loads(json.dumps(parameters(row)))
        # a parameter added since the gel ran counts at its default (as study.py takes it)
        default = json.loads(json.dumps({"loading": dataclasses.asdict(Loading())}))["loading"]
        differ = {(part, k) for part in ("law", "preparation", "loading") for k in mine[part]
                  if mine[part][k] != gel[part].get(k, default.get(k) if part == "loading" else None)}
        assert differ <= {("loading", "i_a"), ("loading", "quench_time"), ("loading", "program")}, (row.description, differ)
        assert row.loading.program == "preparation" and row.loading.quench_time > 1000
