"""The report section builders of geometry, stiffness, load sharing and friction (report.meshing) on the built-in
pair: each row holds the number it names beside the paper number of the row it names, with the stated tolerance; each
check says what its evidence shows. References: report_section_helpers.py."""

from __future__ import annotations

import math

import pytest
from report_section_helpers import (
    ALPHA,
    EPS,
    PB,
    PUB,
    R1,
    R2,
    RB1,
    RB2,
    Z1,
    M,
    assert_presentable,
    by_quantity,
    checks_of,
)

from geardyn.physics.friction import friction_along_engagement
from geardyn.physics.load_sharing import load_sharing
from geardyn.physics.mesh_stiffness import mesh_stiffness
from geardyn.report.meshing import (
    friction_section,
    geometry_section,
    load_sharing_section,
    stiffness_section,
)

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


# --- geometry ------------------------------------------------------------------------


def test_geometry_rows_are_the_closed_forms(pair):
    s = geometry_section(pair)
    assert_presentable(s)
    assert s.figures == [] and s.checks == []
    rows = by_quantity(s)
    cr = rows["contact ratio"]
    assert (cr.table, cr.ours, cr.paper, cr.unit) == ("Table 1", pytest.approx(EPS, rel=1e-12), 1.595, "1")
    assert cr.tolerance == pytest.approx(0.001 / 1.595) and cr.within
    mo = math.sqrt((R1 + M) ** 2 - RB1**2)
    mi = (R1 + R2) * math.sin(ALPHA) - math.sqrt((R2 + M) ** 2 - RB2**2)
    for name, mm in {"Mi": mi, "A": mo - PB, "P": R1 * math.sin(ALPHA), "C": mi + PB, "Mo": mo}.items():
        r = rows[f"position of {name} on the line of action"]
        assert (r.ours, r.unit, r.paper) == (pytest.approx(mm * 1e3, rel=1e-12), "mm", None)
    assert rows["base pitch"].ours == pytest.approx(PB * 1e3, rel=1e-12)
    i1, i2 = 0.21e-6, 0.26e-6
    assert rows["equivalent mass on the line of action"].ours == pytest.approx(i1 * i2 / (i1 * RB2**2 + i2 * RB1**2),
                                                                                rel=1e-12)
    t3 = PUB["table3"]
    for i, n in enumerate(t3["speed_rpm"]):
        period_us = 60 / (n * Z1) * 1e6
        for zone, factor, key in (("double", EPS - 1, "double_mesh_us"), ("single", 2 - EPS, "single_mesh_us")):
            r = rows[f"{zone}-tooth meshing at {n} r/min"]
            assert (r.table, r.unit, r.paper, r.tolerance) == ("Table 3", "us", t3[key][i], 0.01)
            assert r.ours == pytest.approx(factor * period_us, rel=1e-12)
    assert len(s.rows) == 1 + 5 + 2 + 2 * len(t3["speed_rpm"])

# --- stiffness, load sharing, friction --------------------------------------------------


def test_stiffness_rows_are_the_zone_means(pair):
    s = stiffness_section(pair, 200)
    assert_presentable(s)
    rows = by_quantity(s)
    for coupling, tag in ((False, "no coupling"), (True, "with coupling")):
        mean, double, single = mesh_stiffness(pair, samples=200, coupling=coupling).zone_means()
        assert rows[f"mean mesh stiffness, {tag}"].ours == pytest.approx(mean, rel=1e-12)
        assert rows[f"double-zone mean, {tag}"].ours == pytest.approx(double, rel=1e-12)
        assert rows[f"single-zone mean, {tag}"].ours == pytest.approx(single, rel=1e-12)
    d0, d1 = rows["double-zone mean, no coupling"].ours, rows["double-zone mean, with coupling"].ours
    s0, s1 = rows["single-zone mean, no coupling"].ours, rows["single-zone mean, with coupling"].ours
    assert rows["double-zone change by coupling"].ours == pytest.approx(100 * (d1 - d0) / d0, rel=1e-12)
    assert rows["single-zone change by coupling"].ours == pytest.approx(100 * (s1 - s0) / s0, rel=1e-12)
    iso = rows["ISO 6336-1 mean mesh stiffness"].ours
    assert rows["our mean (with coupling) / ISO 6336-1"].ours == pytest.approx(
        rows["mean mesh stiffness, with coupling"].ours / iso, rel=1e-12)
    # c_gamma_alpha is per mm of the narrower face (45 mm) in N/(mm um) = 1e9 N/m^2
    assert iso == pytest.approx(rows["ISO 6336-1 c_gamma_alpha (per mm face width)"].ours * 45e-3 * 1e9, rel=1e-12)
    assert rows["single-pair stiffness per face width, single-zone mean"].ours == pytest.approx(s0 / 45 / 1e6, rel=1e-12)
    assert all(r.paper is None and r.unit for r in s.rows)
    assert checks_of(s) == {
        "With the coupling of adjacent teeth the double-tooth stiffness decreases noticeably": (d0 - d1) / d0 > 0.02,
        "With the coupling of adjacent teeth the single-tooth stiffness is unchanged": abs(s1 - s0) / s0 < 0.005}
    assert all(c.claim for c in s.checks)                                          # both stated in 2.3
    assert [c.evidence for c in s.checks] == [f"double-zone mean {100 * (d1 - d0) / d0:+.2f}%",
                                              f"single-zone mean {100 * (s1 - s0) / s0:+.3f}%"]
    assert len(s.figures) == 2


def test_load_sharing_rows_are_the_stiffness_rule(pair):
    s = load_sharing_section(pair, 200)
    assert_presentable(s)
    assert len(s.figures) == 1
    prop = load_sharing(pair, samples=200, rule="stiffness")
    double = prop.phase < EPS - 1
    rows = by_quantity(s)
    assert rows["stiffness rule: entering pair share at mesh-in"].ours == prop.shares[0, 0]
    assert rows["stiffness rule: entering pair share at the end of the double zone"].ours == prop.shares[0, double][-1]
    assert 0.0 < prop.shares[0, 0] < 0.5 < prop.shares[0, double][-1] < 1.0      # entering pair takes over
    assert list(checks_of(s).values()) == [True]                                  # the shares sum to 1
    assert [c.claim for c in s.checks] == [False]                  # our own check: the paper states no such thing


def test_friction_rows_andchecks_of(pair):
    s = friction_section(pair, 201)
    assert_presentable(s)
    assert len(s.figures) == 1
    fp = friction_along_engagement(pair, speed_rpm=1000.0, power_W=800.0, samples=201)
    rows = by_quantity(s)
    assert rows["mu at mesh-in"].ours == fp.mu_mesh_in and rows["mu at mesh-out"].ours == fp.mu_mesh_out
    assert rows["mu at the pitch point"].ours == fp.mu_pitch == 0.0
    assert rows["largest mu"].ours == fp.mu.max()
    assert "1000 r/min, 800 W" in s.title
    assert all(checks_of(s).values()) and len(s.checks) == 3
    assert all(c.claim for c in s.checks)                                          # all three stated in 2.4
