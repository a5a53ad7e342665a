"""Parameter tables: good rows parse to the paper's parameters, bad rows are refused by line and column."""
import json

import pytest

from params import ContactLaw, Loading, ParameterError, Preparation
from table import Row, TableError, check_table, law_and_loading, parameters, rows_or_exit


def write(tmp_path, text):
    p = tmp_path / "study.table"
    p.write_text(text)
    return p


def test_a_table_parses_into_parameters_with_the_papers_defaults(tmp_path):
    p = write(tmp_path, """
# the main series, two rows
description kind      n    seed mur_over_a cohesive
t2RR        'type2'   400  1    0.005      True     # type 2 with RR
free        'cohesionless' 400 2 0        False
""")
    (law1, prep1, _, _), (law2, prep2, _, _) = check_table(p)
    assert law1 == ContactLaw(mur_over_a=0.005) and prep1 == Preparation(kind="type2", n=400, seed=1)
    assert prep1.first_pressure == 0.01 and prep1.v0_over_vstar == 9.5 and law1.kappa == 1e5
    assert not law2.cohesive and prep2.first_pressure == 1e-5


def test_values_may_be_expressions_as_in_yade_batch(tmp_path):
    p = write(tmp_path, "kind kappa\n'type1' 10**5\n")
    ((law, prep, _, _),) = check_table(p)
    assert law.kappa == 1e5 and prep.kind == "type1"


@pytest.mark.parametrize(
    "text,message",
    [
        ("kind kapa\n'type2' 1e5\n", r"study.table:2, column 'kapa': unknown parameter"),
        ("kind e_n\n'type2' 1.5\n", r"study.table:2, column 'e_n': e_n must be in \(0, 1\]"),
        ("kind n\n'type2' 400\n'type3' 400\n", r"study.table:3, column 'kind': kind must be one of"),
        ("kind n\n'type2' 400 7\n", r"study.table:2: 3 values for 2 columns"),
        ("kind cohesive\n'type1' False\n", r"study.table:2: inconsistent parameters: kind 'type1' needs cohesive = True"),
        ("kind seed\n'type2' [1\n", r"column 'seed': cannot read value"),
        ("# nothing\n", r"empty table"),
    ],
)
def test_a_bad_row_is_refused_naming_line_and_column(tmp_path, text, message):
    with pytest.raises(TableError, match=message):
        check_table(write(tmp_path, text))


def test_a_missing_table_is_a_clear_error(tmp_path):
    with pytest.raises(TableError, match="no parameter table"):
        check_table(tmp_path / "absent.table")


def test_an_entry_script_gets_its_row_by_line_and_the_whole_table_or_a_clear_exit(tmp_path):
    p = write(tmp_path, "# two runs\ndescription kind n\na 'type2' 400\n\nb 'type1' 200\n")
    row, rows = rows_or_exit(p, 5)
    assert row.description == "b" and row.prep.n == 200 and [r.description for r in rows] == ["a", "b"]
    for line in (1, 2, 4, 6):  # a comment, the header, a blank line, past the end
        with pytest.raises(SystemExit, match=rf"study.table:{line}: no run on this line"):
            rows_or_exit(p, line)
    p.write_text("description kind\na 'type2'\na 'type1'\n")
    with pytest.raises(SystemExit, match=r"study.table:3: description 'a' already used on line 2"):
        rows_or_exit(p, 2)  # a bad row elsewhere stops this row's job too


def test_a_rows_parameters_read_back_from_json_give_its_law_and_loading_and_bad_ones_are_refused():
    """What a state file's meta data holds (parameters, through JSON: tuples become lists) gives back the same
    law and loading, with any Loading field replaced on demand."""
    row = Row(ContactLaw(mur_over_a=0.05, kappa=1e4), Preparation(kind="type1", n=400),
              Loading(program="reload", p_max=1.0, unload_from=(0.1, 0.3), tamp_fractions=(0.5, 0.25), i_a=0.01), "r")
    meta = json.loads(json.dumps(dict(parameters(row), stage={"name": "01"})))
    assert meta["loading"]["unload_from"] == [0.1, 0.3]
    assert law_and_loading(meta) == (row.law, row.loading)
    law, loading = law_and_loading(meta, cell_mass=0.01, i_a=0.05)
    assert law == row.law and (loading.cell_mass, loading.i_a, loading.unload_from) == (0.01, 0.05, (0.1, 0.3))
    with pytest.raises(ParameterError, match="no 'law' parameters"):
        law_and_loading({"loading": meta["loading"]})
    with pytest.raises(ParameterError, match="cell_response"):
        law_and_loading(dict(meta, loading=dict(meta["loading"], cell_response=1.0)))  # a name Loading no longer has
    with pytest.raises(ParameterError, match="i_a must be in"):
        law_and_loading(meta, i_a=2.0)
