"""The project's own parameter tables: every row valid, and every special row's scene accepted by the guard."""
from pathlib import Path

import pytest
from yade import O

import preparation
import twodisks as td
from conftest import ROOT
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
