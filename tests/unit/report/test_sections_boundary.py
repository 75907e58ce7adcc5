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
    small, large = rows["tooth surface: largest F_max at eps <= 0.1 (F 0.1, omega 1.2, xi 0.1)"], \
        rows["tooth surface: largest F_max at eps >= 0.3"]
    assert checks_of(s)[f"Table 6, tooth surface: {t6['conditions'][2]} -> {t6['tooth_surface'][2]}"] == (
        large.ours > 0 and small.ours <= 0.5 * large.ours)
    for key, name in b6.NAMES.items():
        rs = [r.ours for r in s.rows if r.quantity.startswith(f"{name}: Pearson r")]
        assert len(rs) == 2 and all(-1 <= r <= 1 for r in rs if math.isfinite(r))
        statement = f"Table 6, {name}: {t6['conditions'][3]} -> {t6[f'tooth_{key}'][3]}"
        assert checks_of(s)[statement] == all(math.isfinite(r) and r > 0 for r in rs)
    assert len(s.figures) == 1
