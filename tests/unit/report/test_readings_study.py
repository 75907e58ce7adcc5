"""The readings study (geardyn.report.readings, issue 12): the declared grid, the scoring of a
reading from the report's own rows and claims, the protocol that chooses on Cases 1-4, Table 9
and Table 2 alone, the goal, and a study that runs each dynamic reading once, in parallel or
not, and resumes from its record folder."""

from __future__ import annotations

import math

import pytest

from geardyn.dynamics.readings import Reading
from geardyn.report import readings as rd
from geardyn.report.comparison import Check, Row, Section

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


def test_the_declared_grid():
    """The factorial of K x boundary law x boundary restitution x damping rule (2 x 4 x 3 x 3),
    then 7 one-at-a-time variations of the readings argued before the study (force law,
    shared damping) with each K: 86 distinct readings, 82 dynamic runs (the two peak
    readings of each K share the dynamics of its base). The grid does not move with the
    default that the protocol chose on it."""
    grid = rd.declared_grid()
    assert len(grid) == 72 + 14 == len(set(grid))
    assert Reading() in grid[:72] and Reading(impact_stiffness="pair", boundary_law="absorb",
                                              boundary_restitution=0.95, damping_rule="uniform") in grid
    argued = {"boundary_law": "force", "damping_rule": "shared"}
    assert Reading(friction=False, **argued) in grid and Reading(impact_stiffness="pair", pulses="off", **argued) in grid
    assert Reading(friction=False) not in grid
    assert len(rd.dynamic_tasks(grid)) == 82
    quick = rd.declared_grid(quick=True)
    assert quick[0] == Reading() and len(quick) == 6 and set(quick) <= set(grid)
    assert len(rd.dynamic_tasks(quick)) == 6


def _sections():
    nan = math.nan
    return [Section("table9", "", "", [Row("Table 9", "a", 0.5, "xi", 0.5, 0.05), Row("Table 9", "b", 0.7, "xi", 0.5, 0.05),
                                        Row("Table 9", "missing", nan, "xi", 0.3, 0.05),
                                        Row("Table 9", "our extra transitions", 3.0, "count")]),
            Section("cases", "", "", [], [Check("Case 1: the impact system shows period-1", True, ""),
                                          Check("Case 1: the impact-free system shows period-1", False, ""),
                                          Check("the two methods agree", True, "", claim=False)]),
            Section("switching", "", "", [Row("Table 3", "x", 1.0, "us", 1.0, 0.2), Row("Table 5", "y", 2.0, "N", 1.0, 0.15),
                                          Row("Table 4", "shown only", 1.0, "%", 1.0)])]


def test_a_group_is_scored_on_the_papers_numbers_and_claims_only():
    """Within tolerance of judged: a missing row counts as judged and not within, a row without a
    paper value or a tolerance is not judged; Cases 1-4 count the paper's claims, never our checks."""
    s = _sections()
    assert rd._score(s, "Table 9") == (1, 3)
    assert rd._score(s, "Cases 1-4") == (1, 2)
    assert rd._score(s, "Tables 3-5") == (1, 2)
    assert rd._score(s, "Table 7") == (0, 0)


def _record(label, changes=(), **scores):
    base = {g: [0, 4] for g in rd.GROUPS}
    return {"label": label, "changes": dict.fromkeys(changes, "x"), "scores": {**base, **scores}}


def test_the_protocol_chooses_on_cases_table9_and_table2_only():
    """A reading better on every prediction is not chosen over one better on the selection;
    among equals on the selection the fewest changes win, then the grid's order."""
    predictions = {g: [4, 4] for g in rd.PREDICTIONS}
    records = [_record("default"),
               _record("best predictions", ["a"], **predictions, **{"Cases 1-4": [5, 8]}),
               _record("better cases", ["a", "b"], **{"Cases 1-4": [6, 8]}),
               _record("same cases, better Table 9", ["a", "b", "c"], **{"Cases 1-4": [6, 8], "Table 9": [3, 4]})]
    assert rd.choose(records)["label"] == "same cases, better Table 9"
    assert rd.choose(records[:3])["label"] == "better cases"
    tie = [_record("two changes", ["a", "b"], **{"Table 2": [9, 16]}), _record("one change", ["a"], **{"Table 2": [9, 16]})]
    assert rd.choose(tie)["label"] == "one change"
    assert rd.choose([_record("first"), _record("second")])["label"] == "first"


def test_the_goal_needs_every_case_and_seventy_percent_of_the_transitions():
    judged = {"Table 7": [10, 13], "Table 8": [4, 6], "Table 9": [3, 4], "Table 10": [3, 5]}    # 20 of 28: 71 %
    assert rd.transition_share(_record("r", **judged)) == pytest.approx(20 / 28)
    assert rd.meets_goal(_record("r", **judged, **{"Cases 1-4": [8, 8]}))
    assert not rd.meets_goal(_record("r", **judged, **{"Cases 1-4": [7, 8]}))
    assert not rd.meets_goal(_record("r", **{**judged, "Table 10": [2, 5]}, **{"Cases 1-4": [8, 8]}))


def _fake_dynamic(calls):
    def dynamic_scores(reading, quick):
        calls.append(reading)
        return {"scores": {g: [len(reading.changes()), 4] for g in rd.DYNAMIC_GROUPS}, "motions": [reading.label],
                "error": None, "elapsed_s": 0.0}
    return dynamic_scores


def test_a_study_runs_each_dynamic_reading_once_and_resumes(monkeypatch, tmp_path):
    calls = []
    monkeypatch.setattr(rd, "dynamic_scores", _fake_dynamic(calls))
    grid = [Reading(), Reading(peak="unshared"), Reading(boundary_law="force")]
    progress = []
    records = rd.study(True, grid, executor=None, store=tmp_path / "s.chunks", progress=lambda *a: progress.append(a))
    assert calls == [Reading(), Reading(boundary_law="force")]          # the peak reading shares the dynamics
    assert progress == [(0, 2), (1, 2), (2, 2)]
    assert [r["label"] for r in records] == ["default", "peak unshared", "boundary law force"]
    assert records[1]["scores"]["Cases 1-4"] == records[0]["scores"]["Cases 1-4"]
    assert records[1]["scores"]["Tables 3-5"] != records[0]["scores"]["Tables 3-5"]    # Table 5 reads the peak
    assert records[2]["scores"]["Table 9"] == [1, 4] and records[2]["motions"] == ["boundary law force"]
    calls.clear()
    again = rd.study(True, grid, executor=None, store=tmp_path / "s.chunks")
    assert calls == [] and again == records                             # resumed: nothing run twice


def test_a_reading_the_model_refuses_is_a_failed_record_not_a_crash(monkeypatch):
    from geardyn.physics.errors import InvalidParameter

    def refuse(*args, **kwargs):
        raise InvalidParameter("restitution", "the switching impact pulses would last too long")

    monkeypatch.setattr(rd, "cases_section", refuse)
    record = rd.dynamic_scores(Reading(), True)
    assert record["error"] == "restitution: the switching impact pulses would last too long"
    assert all(score == (0, 0) for score in record["scores"].values())


def test_the_section_states_the_choice_the_goal_and_every_reading(monkeypatch):
    records = [{**_record("default"), "reading": Reading().record()},
               {**_record("boundary law force", ["boundary_law"], **{"Cases 1-4": [6, 8]}),
                "reading": Reading(boundary_law="force").record()}]
    s = rd.readings_section(records, quick=True)
    assert "Chosen: boundary law force (not the default" in s.text and "met by 0 reading(s)" in s.text
    assert "Chosen: default (the default" in rd.readings_section(records[:1], quick=True).text
    assert [row[0] for row in s.tables[0].rows] == ["boundary law force", "default"]
    assert s.tables[0].rows[0][1 + rd.GROUPS.index("Cases 1-4")] == "6/8"
    assert [c.claim for c in s.checks] == [False] and not s.checks[0].confirmed
    assert s.rows == [] and len(s.figures) == 1
