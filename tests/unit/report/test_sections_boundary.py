"""The report section builders of Table 6 (report.boundary) on the built-in
pair: each row holds the number it names beside the paper number of the row it names, with the stated tolerance; each
check says what its evidence shows. References: report_section_helpers.py."""

from __future__ import annotations

import math

import numpy as np
import pytest
from report_section_helpers import (
    PUB,
    assert_presentable,
    by_quantity,
    checks_of,
)

from geardyn.dynamics.models import ImpactModel
from geardyn.parameters.calibration import calibrate
from geardyn.parameters.dimensionless import DimensionlessParameters

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


# --- boundary impacts (Table 6) --------------------------------------------------------


def test_table6_rows_and_checks_are_the_boundary_statistics(pair):
    from geardyn.analysis.boundary import (
        boundary_impact_statistics,
        boundary_sweep,
        suppression_threshold,
    )
    from geardyn.report import boundary as b6

    s = b6.boundary_section(pair, quick=True)
    assert_presentable(s)
    e = calibrate(pair).restitution
    t6 = PUB["table6"]
    rows = by_quantity(s)
    assert len(s.rows) == 16 + 2 + 2 + 2 + 4 and len(s.checks) == 8
    assert all(r.paper is None and r.table == "Table 6" for r in s.rows)          # the paper gives no numbers
    assert all(c.claim for c in s.checks)                                         # each a statement of Table 6
    stats = {p: boundary_impact_statistics(ImpactModel(), DimensionlessParameters(
        load=p[0], omega=p[1], damping=0.1, error=0.2, backlash=1.0, restitution=e), periods=100, transient=300)
        for p in (b6.LIGHT_FAST, b6.HEAVY_SLOW)}
    for key, name in b6.NAMES.items():
        for (f, w), st in stats.items():
            assert rows[f"{name}: largest F_max at F = {f:g}, omega = {w:g} (xi 0.1, eps 0.2)"].ours == st[key]["force_max"]
            assert rows[f"{name}: impacts per period at F = {f:g}, omega = {w:g}"].ours == st[key]["per_period"]
        hi, lo = stats[b6.LIGHT_FAST][key], stats[b6.HEAVY_SLOW][key]
        ratio = hi["force_max"] / lo["force_max"] if lo["force_max"] > 0 else math.inf
        statement = f"Table 6, {name}: {t6['conditions'][0]} -> {t6[f'tooth_{key}'][0]}"
        assert checks_of(s)[statement] == (hi["count"] > 0 and ratio >= b6.SIGNIFICANT)
    load = boundary_sweep(ImpactModel(), DimensionlessParameters(backlash=1.0, restitution=e, **b6.LOAD_BASE), "load",
                          np.linspace(*b6.LOAD_RANGE, 26), periods=100, transient=300)
    for key, name in b6.NAMES.items():
        th = suppression_threshold(load, key)
        row = next(r for r in s.rows if r.quantity.startswith(f"{name}: critical load"))
        assert row.ours == th[1] or (math.isnan(row.ours) and (th is None or not math.isfinite(th[0])))
        statement = f"Table 6, {name}: {t6['conditions'][1]} -> {t6[f'tooth_{key}'][1]}"
        assert checks_of(s)[statement] == (th is not None and math.isfinite(th[0]))
        if th is not None and math.isfinite(th[0]):
            evidence = next(c.evidence for c in s.checks if c.statement == statement)
            assert evidence.startswith(f"impacts at {int((load[key]['count'] > 0).sum())} of 26 loads")
    error = boundary_sweep(ImpactModel(), DimensionlessParameters(backlash=1.0, restitution=e, **b6.ERROR_BASE),
                           "error", np.linspace(*b6.ERROR_RANGE, 21), periods=100, transient=300)
    quarter = error.values <= 0.1 + 1e-12, error.values >= 0.3 - 1e-12          # 6 values each
    assert [int(q.sum()) for q in quarter] == [6, 6]
    small, large = rows["tooth surface: largest F_max at eps <= 0.1 (F 0.1, omega 1.2, xi 0.1)"], \
        rows["tooth surface: largest F_max at eps >= 0.3"]
    assert (small.ours, large.ours) == tuple(float(error["surface"]["force_max"][q].max()) for q in quarter)
    back = error["back"]["per_period"]
    first = rows["tooth back: smallest transmission error with back impacts (F 0.1, omega 1.2, xi 0.1)"]
    assert (first.ours, first.unit) == (float(error.values[back > 0].min()), "eps")
    assert rows["tooth back: impacts per period at eps >= 0.3 (mean)"].ours == float(back[quarter[1]].mean())
    assert checks_of(s)[f"Table 6, tooth surface: {t6['conditions'][2]} -> {t6['tooth_surface'][2]}"] == (
        large.ours > 0 and small.ours <= 0.5 * large.ours)
    for key, name in b6.NAMES.items():
        rs = [r.ours for r in s.rows if r.quantity.startswith(f"{name}: Pearson r")]
        assert len(rs) == 2 and all(-1 <= r <= 1 for r in rs if math.isfinite(r))
        statement = f"Table 6, {name}: {t6['conditions'][3]} -> {t6[f'tooth_{key}'][3]}"
        assert checks_of(s)[statement] == all(math.isfinite(r) and r > 0 for r in rs)
    assert len(s.figures) == 1


def test_table6_figure_draws_each_impact_and_the_critical_load(monkeypatch):
    """The figure of Table 6 on a synthetic sweep: per boundary (columns) and sweep (rows)
    the collision force and F_max of every impact, the largest F_max per value, the
    critical load where there is one (load sweep only), "no impacts" where none."""
    from matplotlib.text import Text

    from geardyn.analysis.boundary import BoundarySweep
    from geardyn.report import boundary as b6

    values = np.array([0.0, 1.0, 2.0])
    impacts = {"surface": {"index": np.array([0, 0, 1]), "collision": np.array([0.5, 0.7, 0.2]),
                           "force": np.array([1.0, 1.4, 0.4])},
               "back": {"index": np.zeros(0, int), "collision": np.zeros(0), "force": np.zeros(0)}}
    stats = {"surface": {"force_max": np.array([1.4, 0.4, 0.0]), "count": np.array([2, 1, 0])},
             "back": {"force_max": np.zeros(3), "count": np.zeros(3, int)}}
    sweep = BoundarySweep("load", values, np.zeros(3, int), stats, impacts, 10, 10)
    drawn = {}
    monkeypatch.setattr(b6, "png_bytes", lambda fig: drawn.setdefault("fig", fig) and b"\x89PNG\r\n\x1a\n")
    b6._figure(sweep, sweep, {"surface": (1.0, 2.0), "back": None})
    axes = np.array(drawn["fig"].axes).reshape(2, 2)
    for row, xlabel in enumerate(("load F", "transmission error eps")):
        for col, name in enumerate(("tooth surface", "tooth back")):
            ax = axes[row, col]
            assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == (xlabel, "dimensionless force",
                                                                           f"{name} boundary")
            lines = ax.get_lines()
            critical = row == 0 and col == 0
            assert len(lines) == 3 + critical
            collision, force, largest = lines[:3]
            np.testing.assert_array_equal(collision.get_xdata(), values[impacts[("surface", "back")[col]]["index"]])
            np.testing.assert_array_equal(force.get_ydata(), impacts[("surface", "back")[col]]["force"])
            np.testing.assert_array_equal(largest.get_ydata(), stats[("surface", "back")[col]]["force_max"])
            if critical:
                assert list(lines[3].get_xdata()) == [2.0, 2.0]
            notes = [t.get_text() for t in ax.get_children() if isinstance(t, Text) and t.get_text() == "no impacts"]
            assert notes == ([] if col == 0 else ["no impacts"])
            assert (ax.get_legend() is not None) == (row == 0 and col == 1)
