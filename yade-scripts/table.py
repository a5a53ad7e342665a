"""Parameter tables for yade-batch, checked before anything runs (plain Python; no YADE).

The format is yade-batch's (yade.utils.readParamsFromTable): '#' starts a comment,
the first non-blank line names the columns, each further line is one run, values
are Python expressions (strings quoted: 'type2').  A column 'description' names
the run; columns starting with '!' are environment settings, not parameters.
Every other column must be a parameter of ContactLaw, Preparation or Loading.
"""
from __future__ import annotations

import ast
import dataclasses
import json
import math
import re
from pathlib import Path

from typing import NamedTuple

from params import ContactLaw, Loading, ParameterError, Preparation, check_consistent

PARAMETER_CLASSES = (ContactLaw, Preparation, Loading)
KNOWN = {f.name: cls for cls in PARAMETER_CLASSES for f in dataclasses.fields(cls)}


class TableError(ValueError):
    """A table row that cannot run, with its line and column."""


class Row(NamedTuple):
    law: ContactLaw
    prep: Preparation
    loading: Loading
    description: str


def parameters(row: Row) -> dict:
    """A row's parameters as its sample's parameters.json holds them: its description and its law, preparation and
    loading parameters, every one of them (defaults included)."""
    return dict(description=row.description, law=dataclasses.asdict(row.law), preparation=dataclasses.asdict(row.prep),
                loading=dataclasses.asdict(row.loading))


def law_and_loading(p: dict, **loading) -> tuple[ContactLaw, Loading]:
    """The contact law and the loading of parameters `p` as `parameters` gives them and JSON gives them back (a
    parameters.json, a state file's meta data), with the Loading fields in `loading` replaced; ParameterError if `p`
    carries none, or carries a name or value these classes refuse."""
    try:
        return ContactLaw(**p["law"]), Loading(**{**p["loading"], **loading})
    except KeyError as e:
        raise ParameterError(f"no {e.args[0]!r} parameters in {sorted(p)}") from None
    except TypeError as e:  # a name the dataclass does not have
        raise ParameterError(str(e)) from None


def newer_parameters(theirs: dict, mine: dict, row: Row) -> list[str] | None:
    """Compare a folder's parameters.json with this row's parameters.

    Returns the names this version has and the folder lacks, if every one of them is
    at its default (a parameter added to the code since the run started, whose default
    keeps the old behaviour); None if the parameters differ otherwise.
    """
    mine = json.loads(json.dumps(mine))
    sections = dict(law=row.law, preparation=row.prep, loading=row.loading)
    added = []
    for key, value in mine.items():
        if key not in sections:
            if theirs.get(key) != value:
                return None
            continue
        old = theirs.get(key, {})
        defaults = {f.name: f.default for f in dataclasses.fields(sections[key])}
        for name, v in value.items():
            if name in old:
                if old[name] != v:
                    return None
            elif defaults.get(name, dataclasses.MISSING) is not dataclasses.MISSING and json.loads(json.dumps(defaults[name])) == v:
                added.append(f"{key}.{name}")
            else:
                return None
        if set(old) - set(value):
            return None
    return None if set(theirs) - set(mine) else added


def cell_value(text: str):
    """The value a table cell's text stands for (a Python literal, or an expression in math's names)."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        # yade-batch evaluates cells with math's names (e.g. 10**(1/8), pi)
        return eval(text, {"__builtins__": {}}, dict(vars(math)))  # noqa: S307 - the user's own table


def read_rows(path) -> list[tuple[int, dict]]:
    """(line number, {column: text}) for each run of the table."""
    path = Path(path)
    if not path.is_file():
        raise TableError(f"no parameter table {path}")
    lines = [re.sub(r"\s*#.*", "", l).strip() for l in path.read_text().splitlines()]
    numbered = [(k + 1, l) for k, l in enumerate(lines) if l]
    if not numbered:
        raise TableError(f"{path}: empty table")
    (head_line, head), body = numbered[0], numbered[1:]
    columns = head.split()
    rows = []
    for line, text in body:
        cells = text.split()
        if len(cells) != len(columns):
            raise TableError(f"{path}:{line}: {len(cells)} values for {len(columns)} columns ({' '.join(columns)})")
        rows.append((line, dict(zip(columns, cells))))
    return rows


def parse_row(cells: dict, where: str = "row") -> Row:
    """The parameter objects of one row; TableError naming the column on any problem."""
    values = {cls: {} for cls in PARAMETER_CLASSES}
    for column, text in cells.items():
        if column == "description" or column.startswith("!"):
            continue
        if column not in KNOWN:
            raise TableError(f"{where}, column {column!r}: unknown parameter; known: {', '.join(sorted(KNOWN))}")
        try:
            values[KNOWN[column]][column] = cell_value(text)
        except Exception as e:
            raise TableError(f"{where}, column {column!r}: cannot read value {text!r} ({e})") from None
    built = []
    for cls in PARAMETER_CLASSES:
        try:
            built.append(cls(**values[cls]))
        except ParameterError as e:
            column = next((c for c in values[cls] if str(e).startswith(c + " ")), "?")
            raise TableError(f"{where}, column {column!r}: {e}") from None
    law, prep, loading = built
    try:
        check_consistent(law, prep, loading)
    except ParameterError as e:
        raise TableError(f"{where}: inconsistent parameters: {e}") from None
    description = cells.get("description") or default_description(cells)
    if not re.fullmatch(r"[A-Za-z0-9_.+=-]+", description):
        raise TableError(f"{where}, column 'description': {description!r} is not a usable directory name")
    return Row(law, prep, loading, description)


def default_description(cells: dict) -> str:
    """The run's name when the table has no description column: its assignments, file-name safe."""
    text = "_".join(f"{c}={t}" for c, t in cells.items() if not c.startswith("!"))
    return re.sub(r"[^A-Za-z0-9_.+=-]", "", text) or "default"


def numbered_rows(path) -> dict[int, Row]:
    """Every row of the table by its line (yade-batch's YADE_BATCH=table:line), or a TableError on the first bad
    one (before anything runs)."""
    rows, line_of = {}, {}
    for line, cells in read_rows(path):
        row = parse_row(cells, f"{path}:{line}")
        if row.description in line_of:
            raise TableError(f"{path}:{line}: description {row.description!r} already used on line {line_of[row.description]}")
        rows[line], line_of[row.description] = row, line
    return rows


def check_table(path) -> list[Row]:
    """Every row of the table, or a TableError on the first bad one (before anything runs)."""
    return list(numbered_rows(path).values())


def rows_or_exit(path, line: int) -> tuple[Row, list[Row]]:
    """For an entry script: the run on line `line` and every row of its table, once the whole table is checked (a bad
    row anywhere stops every job); a bad table or a line with no run ends the process with its error, before any
    simulation."""
    try:
        rows = numbered_rows(path)
    except TableError as e:
        raise SystemExit(f"error: {e}") from None
    if line not in rows:
        raise SystemExit(f"error: {path}:{line}: no run on this line")
    return rows[line], list(rows.values())


def row_or_exit(path, line: int) -> Row:
    """rows_or_exit's run alone."""
    return rows_or_exit(path, line)[0]


if __name__ == "__main__":
    import sys

    try:
        for p in sys.argv[1:]:
            print(f"{p}: {len(check_table(p))} runs, all valid")
    except TableError as e:
        sys.exit(f"error: {e}")
