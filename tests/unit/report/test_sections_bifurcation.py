"""The report section builders of Tables 7-10 (report.bifurcation) on the built-in
pair: each row holds the number it names beside the paper number of the row it names, with the stated tolerance; each
check says what its evidence shows. References: report_section_helpers.py."""

from __future__ import annotations

import math

import numpy as np
import pytest
from report_section_helpers import (
    PUB,
    assert_presentable,
)

from geardyn.analysis.sweep import SweepResult, transitions
from geardyn.report import bifurcation as bif
from geardyn.report.comparison import Section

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
    ("impact-free system: jump; boundary impact region shifts", bif.PERIOD_KINDS | {"jump", "boundary impact zone"}),
    ("impact-free system disengages; impact system keeps meshing", bif.ALL_KINDS),
])
def test_paper_transition_texts_map_to_our_kinds(text, kinds):
    assert bif._kinds(text) == kinds


def test_bifurcation_rows_pair_each_paper_value_with_our_nearest_transition(pair):
    s, runs = bif.bifurcation_section(pair, "table8", 6, 20, 10, 1)
    assert_presentable(s)
    assert len(s.figures) == 1 and all(r.table == "Table 8" for r in s.rows)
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


def _result(vary, values, period, tle):
    n = len(values)
    return SweepResult(vary=vary, values=np.asarray(values, float), poincare=np.zeros((n, 4, 2)),
                       period=np.asarray(period), tle=np.asarray(tle, float), status=np.zeros(n, int),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, np.nan),
                       state_fractions=np.zeros((n, 3)), direction="fixed")


def _statements(monkeypatch, pair, impact_chaos_until, free_chaos_until, heavy_chaotic, damping_tail_periodic,
                impact_chaos_from=0):
    """statement_checks on synthetic sweeps of 10 values: chaos (period -1, exponent 0.05)
    from and up to the given indices of the load sweep, period 1 elsewhere; the F = 0.3
    sweep it asks for is answered with or without a chaotic value."""
    loads = np.linspace(0.0, 0.2, 10)

    def load_sweep(until, start=0):
        chaos = [start <= i <= until for i in range(10)]
        return _result("load", loads, [-1 if c else 1 for c in chaos], [0.05 if c else -0.1 for c in chaos])

    damping = _result("damping", np.linspace(0, 1, 10), [1] * 9 + [1 if damping_tail_periodic else -1], [-0.1] * 10)
    runs = {"table7": {"impact": _result("omega", np.linspace(0.5, 2.5, 10), [-1] * 10, [0.05] * 10)},
            "table8": {"impact": load_sweep(impact_chaos_until, impact_chaos_from),
                       "impact-free": load_sweep(free_chaos_until)},
            "table9": {"impact": damping}}
    asked = {}

    def fake_sweep(model, base, vary, values, **kwargs):
        asked.update(base=base, vary=vary, values=values, **kwargs)
        chaotic = [heavy_chaotic and i == 3 for i in range(len(values))]
        return [_result(vary, values, [-1 if c else 1 for c in chaotic], [0.05 if c else -0.1 for c in chaotic])]

    monkeypatch.setattr(bif, "sweep", fake_sweep)
    s = bif.statement_checks(pair, runs, 10, 30, 12, 1)
    assert_presentable(s)
    assert s.key == "statements" and s.rows == []
    return [c.confirmed for c in s.checks], asked


def test_statements_are_confirmed_exactly_when_the_sweeps_show_them(monkeypatch, pair):
    confirmed, asked = _statements(monkeypatch, pair, 4, 1, False, True)
    assert confirmed == [True, True, True, True, True]
    assert asked["base"].load == 0.3 and asked["vary"] == "omega" and asked["lyapunov"] is True
    np.testing.assert_allclose(asked["values"], np.linspace(0.5, 2.5, 10))
    assert (asked["transient"], asked["samples"], asked["executor"]) == (30, 12, 1)
    # chaos left at the same load by both, a non-periodic damping tail, chaos at F = 0.3
    confirmed, _ = _statements(monkeypatch, pair, 1, 1, True, False)
    assert confirmed == [True, True, False, False, False]
    # chaos reaching into the last fifth of the load range: the impact system is not periodic there
    confirmed, _ = _statements(monkeypatch, pair, 8, 1, False, True)
    assert confirmed[0] is False and confirmed[2] is True
    # "from chaotic": chaos in the lowest third of the loads (values 0, 1, 2 of 10)
    assert _statements(monkeypatch, pair, 2, 1, False, True, impact_chaos_from=2)[0][0] is True
    assert _statements(monkeypatch, pair, 3, 1, False, True, impact_chaos_from=3)[0][0] is False


@pytest.mark.parametrize("quick, sizes", [(True, (40, 200, 60, 2)), (False, (160, 300, 100, 2))])
def test_the_four_tables_and_the_statements_at_the_mode_sizes(monkeypatch, pair, quick, sizes):
    calls = []
    monkeypatch.setattr(bif, "bifurcation_section",
                        lambda pair, key, *args: (calls.append((key, args)) or Section(key, key, ""), {key: key}))
    monkeypatch.setattr(bif, "statement_checks",
                        lambda pair, runs, *args: calls.append(("statements", args, runs)) or Section("s", "s", ""))
    sections = bif.bifurcation_sections(pair, quick)
    assert [s.key for s in sections] == ["table7", "table8", "table9", "table10", "s"]
    assert calls[:4] == [(key, sizes) for key in ("table7", "table8", "table9", "table10")]
    assert calls[4][1] == sizes and set(calls[4][2]) == {"table7", "table8", "table9", "table10"}
