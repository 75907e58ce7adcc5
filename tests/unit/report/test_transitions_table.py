"""The table of the paper's transitions of Tables 7-10 (geardyn.report.bifurcation.
transitions_table) read as a reader of the report reads it: by its column names.

Reference (by hand): the caption names the three kinds of row counted, "within 5 %,
outside, missing", and the table has a column for each under that name, after "table" and
"transitions". With Table 7 holding one row within 5 % (1.01 against 1.0), one outside
(2.0 against 1.0) and one missing (no number of ours), Table 8 two missing and Table 10
one within, the columns read: Table 7 3 / 1 / 1 / 1, Table 8 2 / 0 / 0 / 2, Table 10
1 / 1 / 0 / 0, and the total row 6 / 2 / 1 / 3.
"""

from __future__ import annotations

import math

from geardyn.report import bifurcation as bif
from geardyn.report.comparison import Row, Section


def _row(ours: float) -> Row:
    return Row("Table", "a transition", ours, "omega", 1.0, 0.05)


SECTIONS = [Section("table7", "t", "x", [_row(1.01), _row(2.0), _row(math.nan)]),
            Section("table8", "t", "x", [_row(math.nan), _row(math.nan)]),
            Section("table9", "t", "x", []),
            Section("table10", "t", "x", [_row(0.99)])]


def _columns():
    table, _, _ = bif.transitions_table(SECTIONS)
    return table, {row[0]: dict(zip(table.header, row)) for row in table.rows}


def test_the_columns_are_the_categories_the_caption_names():
    table, _ = _columns()
    categories = table.caption.rsplit(": ", 1)[1].split(", ")
    assert categories == ["within 5 %", "outside", "missing"]
    assert table.header == ["table", "transitions", *categories]
    assert all(name == name.lower() for name in table.header)
    assert all(len(row) == len(table.header) for row in table.rows)


def test_each_count_is_under_its_column_name():
    _, by_table = _columns()
    read = {key: (c["transitions"], c["within 5 %"], c["outside"], c["missing"]) for key, c in by_table.items()}
    assert read == {"Table 7": ("3", "1", "1", "1"), "Table 8": ("2", "0", "0", "2"), "Table 9": ("0", "0", "0", "0"),
                    "Table 10": ("1", "1", "0", "0"), "Tables 7-10": ("6", "2", "1", "3")}
