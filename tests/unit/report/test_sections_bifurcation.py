"""The report section builders of Tables 7-10 (report.bifurcation) on the built-in
pair: each row holds the number it names beside the paper number of the row it names, with the stated tolerance; each
check says what its evidence shows. References: report_section_helpers.py."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from report_section_helpers import (
    PUB,
    assert_presentable,
    sweep_result,
)

from geardyn.analysis.sweep import (
    PERIOD_KINDS,
    TRANSITION_KINDS,
    transitions,
)
from geardyn.dynamics.readings import Reading
from geardyn.report import bifurcation as bif
from geardyn.report.alignment import WINDOW, align, read
from geardyn.report.comparison import Section

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


# --- bifurcation -----------------------------------------------------------------------


@pytest.mark.parametrize("text, kinds, before, after", [
    ("period-doubling 1 -> 2", PERIOD_KINDS, "period-1", "period-2"),
    ("saddle-node to chaos", PERIOD_KINDS, None, "non-periodic"),
    ("saddle-node: period-1 -> chaos", PERIOD_KINDS, "period-1", "non-periodic"),
    ("impact system: chaos -> period-4", PERIOD_KINDS, "non-periodic", "period-4"),
    ("saddle-node to period-6", PERIOD_KINDS, None, "period-6"),
    ("slight jump", PERIOD_KINDS | {"jump"}, None, None),
    ("boundary impact region from double- to single-tooth zone", {"boundary impact zone"}, None, None),
    ("impact system: jump; boundary impact from single- to double-tooth zone",
     PERIOD_KINDS | {"jump", "boundary impact zone"}, None, None),
    ("jump; two boundary impacts per cycle -> one", PERIOD_KINDS | {"jump", "boundary impacts per cycle"}, None, None),
    ("impact-free system: jump; boundary impact region shifts", PERIOD_KINDS | {"jump", "boundary impact zone"},
     None, None),
    ("impact-free system disengages; impact system keeps meshing", TRANSITION_KINDS, None, None),
])
def test_paper_transition_texts_are_read_as_kinds_and_periods(text, kinds, before, after):
    p = read(1.0, text)
    assert (p.kinds, p.before, p.after) == (kinds, before, after)
    assert p.system == ("impact-free" if text.startswith("impact-free system") else "impact")


def _t(value, kind="period-doubling", before="period-1", after="period-2"):
    return {"value": value, "kind": kind, "from": before, "to": after}


def test_alignment_is_monotone_one_to_one_and_leaves_rows_missing():
    """Each paper row at most one of ours and each of ours at most one row, in order; the
    most matches first (so a row is not taken by its nearest transition when that would
    leave another row without any), then the least distance; incompatible or too distant
    transitions are never matched."""
    rows = [read(1.0, "period-doubling 1 -> 2"), read(1.2, "period-doubling 2 -> 4"), read(1.4, "transition to chaos")]
    ours = [_t(1.01), _t(1.15, before="period-2", after="period-4"), _t(1.3, "to non-periodic", "period-4",
                                                                       "non-periodic")]
    assert align(rows, ours, span=2.0) == [0, 1, 2]
    # one transition between two rows of its kind: it goes to the nearer one, the other is missing
    twin = [read(1.0, "slight jump"), read(1.1, "slight jump")]
    assert align(twin, [_t(1.08, "jump", "period-1", "period-1")], span=2.0) == [None, 0]
    # the most matches beats the nearest match: 1.05 would be nearest for row 1, but row 0 needs it
    assert align(twin, [_t(1.05, "jump"), _t(1.5, "jump")], span=2.0) == [0, 1]
    # the periods named must agree; a transition beyond WINDOW of the span is not a match
    assert align([read(1.0, "period-doubling 1 -> 2")], [_t(1.0, before="period-2", after="period-4")], 2.0) == [None]
    assert align([read(1.0, "slight jump")], [_t(1.0 + 1.01 * WINDOW * 2.0, "jump")], 2.0) == [None]
    assert align([], ours, 2.0) == [] and align(rows, [], 2.0) == [None, None, None]


def _stepped(threshold, kind="period"):
    """A stand-in for analysis.sweep.sweep over one value: period 1 below the threshold and
    2 above it (or a jump of the first Poincare point there)."""
    def fake(model, base, vary, values, **kwargs):
        (v,) = values
        period = 1 if (v < threshold or kind != "period") else 2
        r = sweep_result(vary, [v], [period], [-0.1])
        x = v + (0.5 if v >= threshold else 0.0)
        return [dataclasses.replace(r, poincare=np.full((1, 4, 2), x))]
    return fake


@pytest.mark.parametrize("kind", ["period", "jump"])
def test_a_transition_is_located_by_bisection_to_the_tolerance(monkeypatch, kind):
    """analysis.refine.locate between the grid values 0.3 and 0.35 of a change at
    0.31415926: a bracket narrower than 1e-4 around it, in ceil(log2(0.05 / 1e-4)) = 9 steps."""
    from geardyn.analysis import refine

    monkeypatch.setattr(refine, "sweep", _stepped(0.31415926, kind))
    grid = sweep_result("omega", [0.25, 0.3, 0.35, 0.4], [1, 1, 2, 2], [-0.1] * 4)
    transition = {"value": 0.325, "kind": "period-doubling" if kind == "period" else "jump"}
    at = refine.locate(None, None, grid, transition, 10, 10)
    assert at.exact and at.steps == 9
    assert at.low <= 0.31415926 <= at.high and at.high - at.low <= 1e-4
    assert at.value == pytest.approx(0.31415926, abs=1e-4)


def test_bifurcation_rows_are_the_strict_alignment_located(pair):
    s, runs = bif.bifurcation_section(pair, "table8", 6, 20, 10, 1)
    assert_presentable(s)
    assert len(s.figures) == 1 and all(r.table == "Table 8" for r in s.rows)
    table = PUB["table8"]
    assert len(s.rows) == len(table["values"]) + 2
    spacing = 0.2 / 5
    matched = {"impact": 0, "impact-free": 0}
    for system in matched:
        found = transitions(runs[system])
        indices = [i for i, t in enumerate(table["transitions"]) if read(0, t).system == system]
        matches = align([read(table["values"][i], table["transitions"][i]) for i in indices], found, 0.2)
        for i, m in zip(indices, matches):
            r = s.rows[i]
            assert (r.paper, r.tolerance, r.unit) == (table["values"][i], 0.05, "load")
            text = table["transitions"][i]
            assert r.quantity == (text if text.startswith(f"{system} system") else f"{system} system: {text}")
            if m is None:
                assert math.isnan(r.ours)
            else:                          # located inside the bracket of its grid values
                assert abs(r.ours - found[m]["value"]) <= spacing / 2 + 1e-12
                matched[system] += 1
        extra = s.rows[len(table["values"]) + list(matched).index(system)]
        assert extra.ours == len(found) - matched[system] and extra.paper is None
    np.testing.assert_allclose(runs["impact"].values, np.linspace(0.0, 0.2, 6))
    period8 = [c for c in s.checks if c.claim]                        # Table 8's impact-free period-8 (row F1)
    assert [(c.topic, c.system) for c in period8] == [("period", "impact-free")]
    for c, r in zip([c for c in s.checks if not c.claim], runs.values()):
        periodic = r.period > 0
        assert c.confirmed == bool(np.all(r.tle[periodic] < 1e-3)) and c.claim is False


def _statements(monkeypatch, pair, impact_chaos_until, free_chaos_until, heavy_chaotic, damping_tail_periodic,
                impact_chaos_from=0):
    """statement_checks on synthetic sweeps of 10 values: chaos (period -1, exponent 0.05)
    from and up to the given indices of the load sweep, period 1 elsewhere; the F = 0.3
    sweep it asks for is answered with or without a chaotic value."""
    loads = np.linspace(0.0, 0.2, 10)

    def load_sweep(until, start=0):
        chaos = [start <= i <= until for i in range(10)]
        return sweep_result("load", loads, [-1 if c else 1 for c in chaos], [0.05 if c else -0.1 for c in chaos])

    damping = sweep_result("damping", np.linspace(0, 1, 10), [1] * 9 + [1 if damping_tail_periodic else -1], [-0.1] * 10)
    runs = {"table7": {"impact": sweep_result("omega", np.linspace(0.5, 2.5, 10), [-1] * 10, [0.05] * 10)},
            "table8": {"impact": load_sweep(impact_chaos_until, impact_chaos_from),
                       "impact-free": load_sweep(free_chaos_until)},
            "table9": {"impact": damping}}
    asked = {}

    def fake_sweep(model, base, vary, values, **kwargs):
        asked.update(base=base, vary=vary, values=values, **kwargs)
        chaotic = [heavy_chaotic and i == 3 for i in range(len(values))]
        return [sweep_result(vary, values, [-1 if c else 1 for c in chaotic], [0.05 if c else -0.1 for c in chaotic])]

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
    reading = Reading(boundary_law="rebound")
    sections = bif.bifurcation_sections(pair, quick, reading)
    assert [s.key for s in sections] == ["table7", "table8", "table9", "table10", "s"]
    assert calls[:4] == [(key, (*sizes, reading)) for key in ("table7", "table8", "table9", "table10")]
    assert calls[4][1] == (*sizes, reading) and set(calls[4][2]) == {"table7", "table8", "table9", "table10"}


def test_a_brief_section_has_the_same_rows_without_checks_or_figure(pair):
    """brief (the readings study): the strict rows alone, the same as the full section's."""
    full, _ = bif.bifurcation_section(pair, "table10", 5, 10, 6, None)
    brief, _ = bif.bifurcation_section(pair, "table10", 5, 10, 6, None, brief=True)
    assert [r.record() for r in brief.rows] == [r.record() for r in full.rows]
    assert not brief.checks and not brief.figures and full.checks and full.figures
