"""The finding of "Where Table 7 lies" (report.table7_map) on hand-made counts per damping
(no sweep run): the best damping, the dampings that tie with it, and the rows of a
placement where the sequence lies nowhere."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.dynamics.readings import Reading
from geardyn.report import table7_map as t7

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


def _map(dampings, within, rows=9, reading=Reading()):
    n, omegas = len(dampings), np.linspace(0.5, 2.5, 3)
    return t7.PlacementMap(reading, np.asarray(dampings, float), omegas, np.ones((n, 3)), np.zeros((n, 3)),
                           np.asarray(within), np.asarray(within), rows)


def test_the_finding_names_every_damping_that_ties_with_the_best():
    """2 rows within 5 % at xi = 0.1, 0.2 and 0.4, none at the printed 0.15: best at the smaller,
    0.1, and as many at 0.2 and at 0.4, both named."""
    text = t7._finding("here", _map((0.1, 0.15, 0.2, 0.4), (2, 0, 2, 2)), 0.15)
    assert text == ("here: best at xi = 0.1 with 2 of 9 rows within 5 %, as many at xi = 0.2, 0.4 "
                    "(at the printed xi = 0.15: 0 of 9)")
    one = t7._finding("here", _map((0.1, 0.15, 0.2), (1, 3, 3)), 0.15)
    assert "best at xi = 0.15 with 3 of 9" in one and ", as many at xi = 0.2 (" in one
    alone = t7._finding("here", _map((0.1, 0.15, 0.2), (1, 3, 2)), 0.15)
    assert "as many" not in alone and alone.endswith("(at the printed xi = 0.15: 3 of 9)")


def test_a_placement_where_the_sequence_lies_nowhere_has_no_damping_and_no_rows(pair, monkeypatch):
    """The reading's placement has no row within 5 % at any damping: its best damping is NaN
    and its rows within 5 % there 0 (as its finding says: nowhere, 0); the other placement's
    best is the smaller of the two dampings with 3 rows."""
    dampings = (0.1, 0.15, 0.2)
    counts = {False: (0, 0, 0), True: (1, 3, 3)}         # by damping_in_backlash: the default reading has False

    def placement_map(pair, reading, grid, num, transient, samples, executor=None):
        assert tuple(grid) == dampings
        return _map(grid, counts[reading.damping_in_backlash], reading=reading)

    monkeypatch.setattr(t7, "DAMPINGS", {True: dampings, False: dampings})
    monkeypatch.setattr(t7, "placement_map", placement_map)
    monkeypatch.setattr(t7, "table7_map_figure", lambda *args, **kwargs: None)
    monkeypatch.setattr(t7, "png_bytes", lambda figure: b"\x89PNG\r\n\x1a\n")
    s = t7.table7_map_section(pair, True, Reading(), None)
    rows = {r.quantity: r.ours for r in s.rows}
    mine, other = (next(row for row in s.tables[0].rows if which in row[0]) for which in ("the reading's", "the other"))
    assert mine[1:] == ["nowhere", "0", "0 of 9"] and other[1:] == ["0.15", "3 of 9", "3 of 9"]
    assert math.isnan(rows[f"{mine[0]}: damping with the most impact-system rows within 5 %"])
    assert rows[f"{mine[0]}: impact-system rows within 5 % at that damping"] == 0.0
    assert rows[f"{other[0]}: damping with the most impact-system rows within 5 %"] == 0.15
    assert rows[f"{other[0]}: impact-system rows within 5 % at that damping"] == 3.0
    assert "the sequence lies nowhere on the grid" in s.text and "as many at xi = 0.2" in s.text
