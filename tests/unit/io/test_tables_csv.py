"""CSV tables (geardyn.io.tables): the marker line, the header, one line per row, readable
by pandas with comments skipped, and known again as geardyn's own table (kind_of)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from geardyn.io.outputs import Target, claim, kind_of
from geardyn.io.tables import write_csv

ROWS = [{"omega": 1.0, "period": 1, "motion": "no impact"},
        {"omega": 1.2, "period": 2, "motion": "single-sided"}]


def test_a_table_is_the_marker_the_header_and_one_line_per_row(tmp_path):
    path = write_csv(tmp_path / "t.csv", ROWS)
    assert path == tmp_path / "t.csv"
    assert path.read_text(encoding="utf-8") == ("# geardyn_kind=table\n"
                                                "omega,period,motion\n"
                                                "1.0,1,no impact\n"
                                                "1.2,2,single-sided\n")
    table = pd.read_csv(path, comment="#")                  # as the module docstring says
    assert list(table.columns) == ["omega", "period", "motion"]
    np.testing.assert_array_equal(table["omega"], [1.0, 1.2])
    np.testing.assert_array_equal(table["period"], [1, 2])


def test_an_empty_table_is_the_marker_and_an_empty_header(tmp_path):
    path = write_csv(tmp_path / "t.csv", [])
    assert path.read_text(encoding="utf-8") == "# geardyn_kind=table\n\n"
    assert kind_of(path) == "table"


def test_a_table_of_geardyns_is_known_as_one_and_replaced_only_then(tmp_path):
    ours = write_csv(tmp_path / "t.csv", ROWS)
    assert kind_of(ours) == "table"
    with claim(Target(ours, "table"), overwrite=True):         # geardyn's own table: may be replaced
        write_csv(ours, ROWS[:1])
    assert kind_of(ours) == "table" and ours.read_text(encoding="utf-8").count("\n") == 3
    mine = tmp_path / "mine.csv"
    mine.write_text("omega,period\n1.0,1\n", encoding="utf-8")
    latin = tmp_path / "latin.csv"
    latin.write_bytes("# r\xe9sultats\n1,2\n".encode("latin-1"))     # not UTF-8: not ours either
    assert kind_of(mine) is None and kind_of(latin) is None
