"""The readings study (geardyn.report.readings) between its pieces: the quick stage-2 grid
keeps stage 1's choice, Table 8's period is scored on its claim, one task of the study is
scored from the sections it asks for at the report's sweep resolution (on stand-in
sections, hand-counted), the study's tables read like the report, and ``readings_run``
writes the Dataset and the figure it is given (on stand-in records, no model run)."""

from __future__ import annotations

import json
import re

import pytest
import xarray as xr

from geardyn.dynamics.readings import Reading
from geardyn.io.outputs import Target, kind_of
from geardyn.report import readings as rd
from geardyn.report.bifurcation import STUDIES
from geardyn.report.comparison import Check, Row, Section
from geardyn.report.settings import RESOLUTIONS

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

PNG = b"\x89PNG\r\n\x1a\n"
#: A stage-1 choice that differs from the default in all three shared readings.
SHARED = Reading(damping_in_backlash=True, stiffness="tvms", friction=False)


def test_the_quick_stage_2_grid_keeps_stage_1s_choice():
    """As in the full grid, every quick stage-2 reading carries stage 1's shared readings (its
    impact-free part is stage 1's choice): the six of QUICK2, the first the choice itself
    (the impact readings at their defaults)."""
    second = rd.stage2_grid(SHARED, quick=True)
    assert len(second) == len(rd.QUICK2) == 6
    assert all(r.part("impact-free") == SHARED for r in second)
    assert all((r.damping_in_backlash, r.stiffness, r.friction) == (True, SHARED.stiffness, False) for r in second)
    assert second[0] == SHARED
    assert rd.tasks_of(second, ("impact-free",)) == [("impact-free", SHARED)]    # stage 1's run, shared


def test_table_8s_period_is_scored_on_its_claim():
    """Table 8's period-8 at F = 0.0478 is a claim (topic "period"): confirmed of claims, our
    own checks and the other topics not counted."""
    s = [Section("table8", "", "", [Row("Table 8", "F1", 0.05, "load", 0.05, 0.05)],
                 [Check("Table 8: the impact-free system shows period-8 at F = 0.0478", True, "", topic="period"),
                  Check("Table 8: period-8 again", False, "", topic="period"),
                  Check("Case 1: period-1", True, "", topic="motion"),
                  Check("the sweep's two methods agree", True, "", claim=False, topic="period")])]
    assert rd._score(s, "Table 8 period") == (1, 2)
    assert rd._score(s, "Table 8") == (1, 1)


@pytest.fixture
def stand_ins(monkeypatch):
    """The sections one task asks for, as stand-ins that record their arguments: Cases 1-4
    (two motion claims, one right; one back contact claim, right), each of Tables 7-10 (two
    rows, one within 5 %; Table 8 also its period claim, confirmed) and the transient rows of
    sections 4.4 and 4.7 by each count of consecutive impacts."""
    seen = {"cases": [], "bifurcation": [], "transient": []}

    def cases_section(pair, transient, periods, reading, brief=False, systems=()):
        seen["cases"].append((transient, periods, brief, systems))
        return Section("cases", "", "", [], [
            Check("Case 1: period-1", True, f"{systems[0]}: period-1", topic="motion"),
            Check("Case 2: period-2", False, f"{systems[0]}: period-4", topic="motion"),
            Check("Case 3: back contact", True, "", topic="back contact"),
            Check("the two methods agree", True, "", claim=False)])

    def bifurcation_section(pair, key, num, transient, samples, workers, reading, brief=False, systems=()):
        seen["bifurcation"].append((key, num, transient, samples, workers, brief, systems))
        table = f"Table {key[5:]}"
        checks = [Check("Table 8: period-8 at F = 0.0478", True, "", topic="period")] if key == "table8" else []
        return Section(key, "", "", [Row(table, "in", 1.02, "omega", 1.0, 0.05),
                                     Row(table, "out", 2.0, "omega", 1.0, 0.05)], checks), {}

    def transient_runs(pair, periods, reading):
        seen["transient"].append(periods)
        return "runs"

    def transient_rows(pair, runs, consecutive):
        assert runs == "runs"
        hit = consecutive == "chatter"           # 4.4 within by chatter only; 4.7: 1 of 2 by chatter, 2 of 2 by cycles
        return [Row("4.4", "cycles", 1.0, "cycles", 1.0 if hit else 2.0, 0.1),
                Row("4.7", "impacts a", 1.0, "impacts", 1.0, 0.1),
                Row("4.7", "impacts b", 1.0, "impacts", 3.0 if hit else 1.0, 0.1)], []

    for name, f in (("cases_section", cases_section), ("bifurcation_section", bifurcation_section),
                    ("transient_runs", transient_runs), ("transient_rows", transient_rows)):
        monkeypatch.setattr(rd, name, f)
    return seen


def test_a_task_is_scored_from_the_report_sections_at_the_sweep_resolution(stand_ins):
    """The impact model's task: Tables 7-10 each swept at the report's quick sweep resolution
    (values, transient and sampled periods of RESOLUTIONS[True].sweep), brief, this model
    only; the cases at the cases' resolution; sections 4.4 and 4.7 by each count of the
    consecutive impacts (by hand from the stand-ins: chatter 4.4 1/1, 4.7 1/2; cycles 4.4 0/1,
    4.7 2/2)."""
    record = rd.dynamic_scores("impact", Reading(), True)
    res = RESOLUTIONS[True]
    assert record["error"] is None
    assert stand_ins["cases"] == [(*res.cases, True, ("impact",))]
    assert stand_ins["bifurcation"] == [(key, *res.sweep, None, True, ("impact",)) for key in STUDIES]
    assert stand_ins["transient"] == [res.transient]
    assert record["counts"] == {"chatter": {"4.4": (1, 1), "4.7": (1, 2)}, "cycles": {"4.4": (0, 1), "4.7": (2, 2)}}
    scores = record["scores"]
    assert list(scores) == list(rd.DYNAMIC_GROUPS)
    assert scores["Cases 1-4"] == (1, 2) and scores["back contact"] == (1, 1) and scores["Table 8 period"] == (1, 1)
    assert all(scores[f"Table {n}"] == (1, 2) for n in (7, 8, 9, 10))
    assert record["motions"] == ["impact: period-1", "impact: period-4"]


def test_the_impact_free_task_has_no_transient_counts(stand_ins):
    """Sections 4.4 and 4.7 are the impact model's: the impact-free task runs no transient."""
    record = rd.dynamic_scores("impact-free", Reading(), True)
    assert record["counts"] == {} and stand_ins["transient"] == []
    assert [c[-1] for c in stand_ins["bifurcation"]] == [("impact-free",)] * len(STUDIES)


def _record(label, reading, stage=2, **scores):
    scores = {**{g: [0, 4] for g in rd.GROUPS}, **scores}
    if stage == 1:
        scores = {g: v for g, v in scores.items() if g in rd.DYNAMIC_GROUPS}
    return {"reading": reading.record(), "label": label, "changes": reading.changes(), "stage": stage,
            "scores": scores, "by_system": {"impact-free": scores, "impact": scores}, "motions": [], "error": None,
            "elapsed_s": 0.0}


RECORDS = [_record("default", Reading(), stage=1),
           _record("default", Reading()),
           _record("boundary law force", Reading(boundary_law="force"), **{"Cases 1-4": [6, 8]})]


def test_the_study_tables_name_their_columns_like_the_report():
    """Both tables have the reading in their first column under the same name, one column
    per group named as the group, a cell per column; no header is shouted and the paper's
    tables are named with a capital, as the groups and the text name them."""
    stage1, stage2 = rd.readings_section(RECORDS, quick=True).tables
    assert stage1.header[1:] == list(rd.STAGE1_GROUPS) and stage2.header[1:-1] == list(rd.GROUPS)
    assert stage1.header[0] == stage2.header[0] == "reading"
    for table in (stage1, stage2):
        assert all(len(row) == len(table.header) for row in table.rows)
        for cell in table.header:
            assert not cell.isupper(), cell
            assert not re.search(r"\btables? \d", cell), cell
    assert "Tables 7-10" in stage2.header[-1]                  # the share of transition_share's tables


def test_readings_run_writes_the_dataset_of_its_mode_and_the_figure(monkeypatch, tmp_path):
    """With ``out`` the finished tasks are kept in NAME.chunks while the study runs and removed
    once the Dataset is written; the Dataset records the mode (quick), the chosen reading and
    the protocol; with ``plot`` the figure is written as a geardyn plot."""
    out, plot = Target(tmp_path / "readings.nc", "readings"), Target(tmp_path / "readings.png", "plot")
    studied = []

    def study(quick, executor=2, store=None, progress=None):
        studied.append((quick, executor, store))
        rd.open_store(store, quick)                             # the study's record folder, as the real one
        return RECORDS

    monkeypatch.setattr(rd, "study", study)
    outcome = rd.readings_run(True, executor=None, out=out, plot=plot)
    assert studied == [(True, None, out.chunks)] and not out.chunks.exists()
    assert outcome["chosen"]["label"] == "boundary law force" and outcome["stage1"]["label"] == "default"
    with xr.open_dataset(out.path) as back:
        options = json.loads(back.attrs["options"])
        assert list(back["reading"].values) == ["stage 1: default", "stage 2: default", "stage 2: boundary law force"]
        assert list(back["group"].values) == list(rd.GROUPS)
    assert options["quick"] is True and options["chosen"] == "boundary law force"
    assert options["protocol"]["selection"] == list(rd.SELECTION)
    assert kind_of(out.path) == "readings"
    assert kind_of(plot.path) == "plot" and plot.path.read_bytes().startswith(PNG)


def test_readings_run_without_targets_writes_nothing(monkeypatch, tmp_path):
    """Neither ``out`` nor ``plot``: the outcome only, no record folder, no file."""
    def study(quick, executor=2, store=None, progress=None):
        assert store is None                                    # nothing kept beside a result that is not written
        return RECORDS

    monkeypatch.setattr(rd, "study", study)
    monkeypatch.chdir(tmp_path)
    outcome = rd.readings_run(True, executor=None)
    assert outcome["chosen"]["label"] == "boundary law force" and outcome["goal_met"] == []
    assert list(tmp_path.iterdir()) == []
