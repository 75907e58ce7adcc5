"""The report section builders of Tables 7-10 (report.bifurcation) on the built-in
pair: each row holds the number it names beside the paper number of the row it names, with the stated tolerance; each
check says what its evidence shows. References: report_section_helpers.py."""

from __future__ import annotations

import math

import numpy as np
import pytest
from report_section_helpers import (
    PUB,
)

from geardyn.analysis.sweep import transitions
from geardyn.report import bifurcation as bif

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


# --- bifurcation -----------------------------------------------------------------------


@pytest.mark.parametrize("text, kinds", [
    ("period-doubling 1 -> 2", bif.PERIOD_KINDS),
    ("saddle-node to chaos", bif.PERIOD_KINDS),
    ("slight jump", bif.PERIOD_KINDS | {"jump"}),
    ("boundary impact region from double- to single-tooth zone", {"boundary impact zone"}),
    ("impact system: jump; boundary impact from single- to double-tooth zone", bif.PERIOD_KINDS | {"jump",
                                                                                                  "boundary impact zone"}),
    ("two impacts per cycle", {"boundary impacts per cycle"}),
    ("impact-free system disengages; impact system keeps meshing", bif.ALL_KINDS),
])
def test_paper_transition_texts_map_to_our_kinds(text, kinds):
    assert bif._kinds(text) == kinds


def test_bifurcation_rows_pair_each_paper_value_with_our_nearest_transition(pair):
    s, runs = bif.bifurcation_section(pair, "table8", 6, 20, 10, 1)
    table = PUB["table8"]
    found = transitions(runs["impact"])
    assert len(s.rows) == len(table["values"]) + 2
    for r, value, text in zip(s.rows, table["values"], table["transitions"]):
        ours = [t["value"] for t in found if t["kind"] in bif._kinds(text)]
        want = min(ours, key=lambda x: abs(x - value)) if ours else math.nan
        assert (r.table, r.paper, r.tolerance, r.unit) == ("Table 8", value, 0.10, "load")
        assert r.ours == want or (math.isnan(want) and math.isnan(r.ours))
        assert text in r.quantity
    impact, free = s.rows[-2:]
    assert (impact.ours, impact.paper) == (len(found), len(table["values"]))
    assert (free.ours, free.paper) == (len(transitions(runs["impact-free"])), None)
    np.testing.assert_allclose(runs["impact"].values, np.linspace(0.0, 0.2, 6))
    for c, r in zip(s.checks, runs.values()):
        periodic = r.period > 0
        assert c.confirmed == bool(np.all(r.tle[periodic] < 1e-3))
