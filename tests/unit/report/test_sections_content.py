"""What the report's sections set beside the paper's numbers, read back from the sections
themselves (report.boundary, report.dynamics, report.impacts, report.meshing,
report.bifurcation): the runs each section asks for, the counts its rows and evidence
name, the columns of its tables, the marks of its figures, and the words of its text.
Where the real section would take minutes, the runs are small fakes with hand-known
answers. References: report_section_helpers.py."""

from __future__ import annotations

import inspect
import math
import re
from types import SimpleNamespace

import numpy as np
import pytest
from report_section_helpers import (
    ALPHA,
    PB,
    PUB,
    R1,
    R2,
    RB1,
    RB2,
    M,
    assert_presentable,
    by_quantity,
    sweep_result,
)

from geardyn.analysis import boundary as analysis_boundary
from geardyn.dynamics.readings import Reading
from geardyn.parameters.paper import PAPER_POWER_W
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import switching_impacts
from geardyn.report import bifurcation as bif
from geardyn.report import boundary as b6
from geardyn.report import dynamics as dyn
from geardyn.report import impacts as imp
from geardyn.report import meshing as msh
from geardyn.report.comparison import EXPLAINED_IN, Row, Section

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

PNG = b"\x89PNG\r\n\x1a\n"
#: Three or more all-capital words in a row: shouted text, not an acronym ("ISO 6336-1").
SHOUTED = re.compile(r"\b[A-Z]{2,}\b(?:\W+\b[A-Z]{2,}\b){2,}")


def assert_prose(text: str) -> None:
    """A paragraph of the report: no shouted words, every sentence begins with a capital
    (a lower-case letter right after a full stop is a sentence begun in lower case)."""
    assert not SHOUTED.search(text), SHOUTED.search(text).group()
    assert not re.search(r"\.\s+[a-z]", text), re.search(r"\.\s+[a-z].{0,30}", text).group()


def assert_table(table) -> None:
    """A table of the report: a caption, lower-case column names (as every table of the
    report writes them), each row one cell per column."""
    assert table.caption and table.caption[0].isupper()
    for h in table.header:
        assert isinstance(h, str) and h and (h[0].islower() or h[0].isdigit()), h
        assert not h.isupper() and "XX" not in h, h
    assert all(len(r) == len(table.header) for r in table.rows)


def column(table, name: str) -> list[str]:
    """The cells of the column named ``name``."""
    i = table.header.index(name)
    return [r[i] for r in table.rows]


# --- Table 6 (report.boundary) on fake runs ---------------------------------------------


def _fake_statistics(calls: list):
    """A stand-in for analysis.boundary.boundary_impact_statistics, taking its arguments with
    the real function's defaults and recording (periods, transient) of each run: one surface
    impact per run below F = 0.99, one back impact per run above eps = 0.35, each with
    collision force |v_in| = F + omega + eps and F_max twice that."""
    signature = inspect.signature(analysis_boundary.boundary_impact_statistics)

    def statistics(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        p, periods, transient = bound.arguments["params"], bound.arguments["periods"], bound.arguments["transient"]
        calls.append((periods, transient))
        v = p.load + p.omega + p.error
        out = {"periods": periods, "transient": transient, "status": 0}
        for b, n in (("surface", int(p.load < 0.99)), ("back", int(p.error > 0.35))):
            out[b] = {"count": n, "per_period": n / periods, "collision_mean": v * n, "collision_max": v * n,
                      "force_mean": 2 * v * n, "force_max": 2 * v * n, "time": np.zeros(n),
                      "collision": np.full(n, v), "force": np.full(n, 2 * v)}
        return out

    return statistics


@pytest.fixture(scope="module")
def table6_full(pair):
    """The full-resolution Table 6 section (101 loads, 81 errors, 81 frequencies) on the fake
    runs, with the (periods, transient) every run was asked for."""
    calls: list = []
    with pytest.MonkeyPatch.context() as mp:
        fake = _fake_statistics(calls)
        mp.setattr(analysis_boundary, "boundary_impact_statistics", fake)     # inside boundary_sweep
        mp.setattr(b6, "boundary_impact_statistics", fake)                    # the four points of row 1
        s = b6.boundary_section(pair, quick=False)
    return s, calls


def test_table6_every_run_has_the_periods_the_text_states(table6_full):
    """Full resolution: 500 transient + 200 sampled mesh periods at every point, row 1's four
    points as much as each value of the three sweeps (4 + 101 + 81 + 81 runs)."""
    s, calls = table6_full
    assert "500 transient + 200 sampled mesh periods" in s.text
    assert len(calls) == 4 + 101 + 81 + 81
    assert set(calls) == {(200, 500)}


def test_table6_a_boundary_never_struck_in_the_load_sweep_says_so(table6_full):
    """The load sweep runs at eps = 0.3: the fake's back impacts (eps > 0.35) never occur, so
    there is no critical load for the tooth back, and the evidence says why; the tooth surface
    is struck at the 40 loads 0, 0.025, ..., 0.975 of the 101 in [0, 2.5], the first free one 1."""
    s, _ = table6_full
    assert_presentable(s)
    t6 = PUB["table6"]
    back = next(c for c in s.checks if c.statement == f"Table 6, tooth back: {t6['conditions'][1]} -> {t6['tooth_back'][1]}")
    assert back.confirmed is False and back.evidence == "no impacts at any load of the sweep"
    assert math.isnan(next(r.ours for r in s.rows if r.quantity.startswith("tooth back: critical load")))
    surface = next(c for c in s.checks
                   if c.statement == f"Table 6, tooth surface: {t6['conditions'][1]} -> {t6['tooth_surface'][1]}")
    assert surface.confirmed is True
    assert surface.evidence.startswith("impacts at 40 of 101 loads, none from F = 1 to 2.5")
    assert next(r.ours for r in s.rows if r.quantity.startswith("tooth surface: critical load")) == pytest.approx(1.0)


def test_table6_correlation_rows_name_the_impacts_they_pool(table6_full):
    """Row 4's Pearson r is over every impact of a sweep: the fake gives the surface 40 impacts
    in the load sweep and 81 (one per frequency, F = 0.1) in the omega sweep, the back none;
    |v_in| and F_max are proportional, so r = 1 where there are impacts and NaN without."""
    s, _ = table6_full
    rows = by_quantity(s)
    load, omega = "load sweep (omega 1.2, xi 0.1, eps 0.3)", "omega sweep (F 0.1, xi 0.15, eps 0.2)"
    for name, n_load, n_omega in (("tooth surface", 40, 81), ("tooth back", 0, 0)):
        a = rows[f"{name}: Pearson r of collision force and F_max over the {load}, {n_load} impacts"]
        b = rows[f"{name}: Pearson r of collision force and F_max over the {omega}, {n_omega} impacts"]
        for r, n in ((a, n_load), (b, n_omega)):
            assert (r.ours == pytest.approx(1.0)) if n else math.isnan(r.ours)
    t6 = PUB["table6"]
    evidence = {c.statement: c.evidence for c in s.checks}
    surface = evidence[f"Table 6, tooth surface: {t6['conditions'][3]} -> {t6['tooth_surface'][3]}"]
    assert surface == f"r = 1 over 40 impacts at 40 values of the {load}; r = 1 over 81 impacts at 81 values of the {omega}"


def test_table6_largest_force_line_has_the_colour_of_the_forces():
    """In the figure the curve of the largest F_max per value is drawn in the colour of the
    F_max points it bounds, apart from the collision forces' colour."""
    from matplotlib.colors import to_rgba

    from geardyn.analysis.boundary import BoundarySweep

    values = np.array([0.0, 1.0])
    impacts = {b: {"index": np.array([0, 1]), "collision": np.array([0.5, 0.7]), "force": np.array([1.0, 1.4])}
               for b in ("surface", "back")}
    stats = {b: {"force_max": np.array([1.0, 1.4]), "count": np.array([1, 1])} for b in ("surface", "back")}
    sweep = BoundarySweep("load", values, np.zeros(2, int), stats, impacts, 10, 10)
    drawn = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(b6, "png_bytes", lambda fig: drawn.setdefault("fig", fig) and PNG)
        b6._figure(sweep, sweep, {"surface": None, "back": None})
    for ax in drawn["fig"].axes:
        collision, force, largest = ax.get_lines()[:3]
        assert to_rgba(largest.get_color()) == to_rgba(force.get_color()) != to_rgba(collision.get_color())


# --- Cases 1-4 and the transient (report.dynamics) ----------------------------------------


@pytest.fixture(scope="module")
def cases_by_damping(pair):
    """Cases 1-4, impact system only, a few periods (the words and tables, not the motion),
    with and without damping in the backlash (reading 16)."""
    return {flag: dyn.cases_section(pair, 2, 2, Reading(damping_in_backlash=flag), brief=True, systems=("impact",))
            for flag in (False, True)}


def test_cases_text_states_where_the_damping_acts(cases_by_damping):
    for flag, s in cases_by_damping.items():
        assert ("damping in every state" in s.text) == flag
        assert ("damping only while the teeth touch" in s.text) == (not flag)


def test_cases_text_states_the_back_contact_criterion_in_the_models_symbols(cases_by_damping):
    """Back contact is x < -D (dynamics.enters_back_contact), D the half backlash of the
    captions' "D = 1"; the paragraph is written in sentences."""
    for s in cases_by_damping.values():
        assert "spends time at x < -D" in s.text
        assert_prose(s.text)


def test_cases_table_column_ours_is_the_motion_each_check_judged(cases_by_damping):
    s = cases_by_damping[False]
    (table,) = s.tables
    assert_table(table)
    judged = [c.evidence for c in s.checks if c.topic == "motion"]
    assert len(judged) == 4 and column(table, "ours") == judged
    assert column(table, "model") == ["with impacts"] * 4
    assert column(table, "paper") == PUB["cases"]["motion"]


def _settling_run(periods: int, settle: int, period: int) -> np.ndarray:
    """Poincare points (periods, 2): 0.5 off the orbit before cycle ``settle``, then exactly on
    a period-``period`` orbit of distinct points (a circle of radius 0.3)."""
    phase = 2 * np.pi * (np.arange(periods) % period) / period
    points = np.column_stack([0.3 * np.cos(phase), 0.3 * np.sin(phase)])
    points[:settle] += 0.5
    return points


@pytest.fixture()
def fake_transient(monkeypatch):
    """transient_runs on fake runs: every simulate call gives the settling run of the
    requested length (settled at cycle 10 on a period-24 orbit); boundary_impacts hands the
    trajectory back."""
    asked = []

    def simulate(model, params, periods, transient, x0):
        asked.append((params.damping, periods, transient))
        return SimpleNamespace(poincare=_settling_run(periods, 10, 24))

    monkeypatch.setattr(dyn, "simulate", simulate)
    monkeypatch.setattr(dyn, "boundary_impacts", lambda tr: tr)
    return asked


def test_transient_steady_state_is_the_cycle_the_run_settles_at(pair, fake_transient):
    """A 60-period run that settles at cycle 10 on a period-24 orbit, held for 50 cycles (more
    than two full repetitions): the steady state is cycle 10. The period is looked for over the
    run's last half (30 points, at most 200), which can show a period of 24; the points before
    cycle 10 lie 0.5 off the orbit, far outside 1e-4 of it (scale 1 + 0.8), so none counts as
    settled."""
    runs = dyn.transient_runs(pair, 60)
    assert runs.steady == 10
    damping = PUB["damping_impacts"]["damping"]
    assert fake_transient == [(PUB["cases"]["damping"][0], 60, 0), (0.02, 60, 0), *((xi, 60, 0) for xi in damping)]


# --- Tables 2-5 (report.impacts) -----------------------------------------------------------


def test_table2_evidence_quotes_the_ratio_rows(pair):
    """The first two checks quote, as evidence, the energy / impulse ratios of the rows."""
    s = imp.table2_section(pair, brief=True)
    rows = by_quantity(s)
    evidence = [c.evidence for c in s.checks]
    for e, label in zip(evidence, ("energy / impulse peak force", "energy / impulse duration")):
        ratios = [rows[f"{label} at {v} m/s"].ours for v in (1, 2, 3, 4)]
        assert e == "ratios " + ", ".join(f"{r:.2f}" for r in ratios)
    # the peak force ratio is above 1 (energy higher), the duration ratio below (energy shorter)
    assert all(1 < float(x) for x in evidence[0][len("ratios "):].split(", "))
    assert all(0 < float(x) < 1 for x in evidence[1][len("ratios "):].split(", "))


def test_switching_peaks_are_judged_against_the_force_mutation(pair):
    """Conclusion 2: mesh-in and mesh-out peaks about 1.1, the double/single switches about 4
    times the force mutation |F_after - F_before| of the switch, at 1000 r/min."""
    s = imp.switching_section(pair, brief=True)
    reading = Reading()
    cal = reading.calibration(pair)
    cycle = switching_impacts(pair, OperatingPoint(1000.0, PAPER_POWER_W), cal.restitution, cal.law,
                              stiffness=reading.impact_stiffness, reading=reading.peak)
    ratio = {k: i.peak_force / abs(i.force_after - i.force_before) for k, i in cycle.impacts.items()}
    checks = {c.statement: c for c in s.checks}
    for statement, names, about in (("Mesh-in and mesh-out peaks are about 1.1 times the force mutation",
                                     ("mesh_in", "mesh_out"), 1.1),
                                    ("Double-to-single and single-to-double peaks are about 4 times the force "
                                     "mutation", ("double_to_single", "single_to_double"), 4.0)):
        c = checks[statement]
        assert c.evidence == ", ".join(f"{k} {ratio[k]:.2f}" for k in names)
        assert c.confirmed == all(abs(ratio[k] / about - 1) < 0.15 for k in names)


def test_switching_section_has_its_key_with_and_without_figure(pair, monkeypatch):
    """The report finds where a section's deviations are explained by its key (EXPLAINED_IN):
    the full section and the brief one of the readings study are the same "switching"."""
    monkeypatch.setattr(imp, "cycle_force", lambda pair, cycle: None)            # the figure's data: not needed
    monkeypatch.setattr(imp, "cycle_force_figure", lambda forces, instants: None)
    monkeypatch.setattr(imp, "png_bytes", lambda fig: PNG)
    full, brief = imp.switching_section(pair), imp.switching_section(pair, brief=True)
    assert full.key == brief.key == "switching" and full.key in EXPLAINED_IN
    assert len(full.figures) == 1 and not brief.figures


# --- friction (report.meshing) --------------------------------------------------------------


@pytest.fixture(scope="module")
def friction_drawn(pair):
    """The friction section at 50 samples, with what its figure was drawn from."""
    drawn = {}
    real = msh.friction_figure
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(msh, "friction_figure", lambda fp, marks: drawn.update(fp=fp, marks=marks) or real(fp, marks))
        s = msh.friction_section(pair, 50)
    return s, drawn["fp"], drawn["marks"]


def test_friction_profile_has_the_samples_asked_for(friction_drawn):
    """50 evenly spaced positions Mi..Mo (the ends are Mi and Mo themselves) and the exact
    points Mi, A, A, P, C, C, Mo (physics.friction): 50 - 2 + 7 = 55 positions; the rows
    read the same profile."""
    s, fp, _ = friction_drawn
    assert_presentable(s)
    assert_prose(s.text)
    assert fp.mu.size == 55
    rows = by_quantity(s)
    assert rows["largest mu"].ours == float(fp.mu.max())
    assert rows["mu at mesh-in"].ours == fp.mu_mesh_in


def test_friction_marks_are_the_key_points_as_phases_of_the_engagement(friction_drawn):
    """The figure marks Mi, A, P, C, Mo at (s - s_Mi) / (s_Mo - s_Mi): 0 at mesh-in, 1 at
    mesh-out, from the closed-form positions on the line of action."""
    _, fp, marks = friction_drawn
    mo = math.sqrt((R1 + M) ** 2 - RB1**2)
    mi = (R1 + R2) * math.sin(ALPHA) - math.sqrt((R2 + M) ** 2 - RB2**2)
    span = mo - mi
    want = {"Mi": 0.0, "A": (mo - PB - mi) / span, "P": (R1 * math.sin(ALPHA) - mi) / span, "C": PB / span, "Mo": 1.0}
    assert marks == pytest.approx(want, abs=1e-12)
    assert all(np.min(np.abs(fp.phase - v)) < 1e-12 for v in marks.values())     # on the profile's own phases


# --- Tables 7-10 (report.bifurcation) --------------------------------------------------------


def _t(value, kind, before, after):
    return {"value": value, "kind": kind, "from": before, "to": after}


def test_strict_rows_table_lists_each_match_under_its_column():
    """Table 8's rows against three transitions of ours: the impact system's 4 -> 2 at 0.0535
    can only be the paper's inverse period-doubling 4 -> 2 at 0.0538, the impact-free jump at
    0.07 its jump at 0.066; the impact-free period-doubling at 0.15 matches nothing."""
    found = {"impact": [_t(0.0535, "inverse period-doubling", "period-4", "period-2")],
             "impact-free": [_t(0.07, "jump", "period-1", "period-1"),
                             _t(0.15, "period-doubling", "period-1", "period-2")]}
    rows, table = bif._strict_rows("table8", "load", 0.2, found,
                                   lambda system, t: (t["value"] + 1e-4, "bisection"))
    assert_table(table)
    assert column(table, "system") == ["impact", "impact-free"]
    assert column(table, "paper value") == ["0.0538", "0.066"]
    assert column(table, "ours") == ["0.0536", "0.0701"]
    assert column(table, "kind") == ["inverse period-doubling", "jump"]
    assert column(table, "periods") == ["period-4 -> period-2", "period-1 -> period-1"]
    assert column(table, "located by") == ["bisection", "bisection"]
    t8 = PUB["table8"]
    assert [r.paper for r in rows[:len(t8["values"])]] == t8["values"]
    matched = {i: r.ours for i, r in enumerate(rows[:len(t8["values"])]) if math.isfinite(r.ours)}
    assert matched == {1: pytest.approx(0.0536), 3: pytest.approx(0.0701)}
    assert [(r.quantity, r.ours) for r in rows[len(t8["values"]):]] == [
        ("impact system: our transitions no paper row matches", 0.0),
        ("impact-free system: our transitions no paper row matches", 1.0)]


def test_damping_statement_quotes_the_periods_at_the_largest_damping(pair, monkeypatch):
    """4.7's evidence: the periods at the three largest of ten damping values, here 2, 4, 8."""
    loads = np.linspace(0.0, 0.2, 10)
    periodic = sweep_result("load", loads, [1] * 10, [-0.1] * 10)
    runs = {"table7": {"impact": sweep_result("omega", np.linspace(0.5, 2.5, 10), [1] * 10, [-0.1] * 10)},
            "table8": {"impact": periodic, "impact-free": periodic},
            "table9": {"impact": sweep_result("damping", np.linspace(0, 1, 10), [1] * 7 + [2, 4, 8], [-0.1] * 10)}}
    monkeypatch.setattr(bif, "sweep", lambda model, base, vary, values, **kw: [
        sweep_result(vary, values, [1] * len(values), [-0.1] * len(values))])
    s = bif.statement_checks(pair, runs, 10, 30, 12, 1)
    c = next(c for c in s.checks if c.statement == "4.7: at large damping the impact system is periodic")
    assert c.confirmed is True
    assert c.evidence == "periods at the largest damping values: [2, 4, 8]"


def test_transitions_table_counts_each_table_and_the_total():
    """Rows judged within 5 %, outside and missing per table; the last row sums Tables 7-10.
    Rows without a paper value (our unmatched counts) are not the paper's transitions."""
    def row(ours, paper=1.0, tolerance=0.05):
        return Row("Table", "q", ours, "load", paper, tolerance)

    sections = [Section("table7", "t", "x", [row(1.01), row(2.0), row(math.nan), Row("Table", "n", 3.0, "count")]),
                Section("table8", "t", "x", [row(0.99)]),
                Section("table9", "t", "x", []),
                Section("table10", "t", "x", [row(math.nan)])]
    table, within, total = bif.transitions_table(sections)
    assert_table(table)
    assert table.rows == [["Table 7", "3", "1", "1", "1"], ["Table 8", "1", "1", "0", "0"],
                          ["Table 9", "0", "0", "0", "0"], ["Table 10", "1", "0", "0", "1"],
                          ["Tables 7-10", "5", "2", "1", "2"]]
    assert (within, total) == (2, 5)
