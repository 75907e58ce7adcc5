"""The report's section builders (``geardyn.report.*``) on the built-in pair: each row
holds the number it names, beside the paper number of the row it names, with the stated
tolerance; each check says what its evidence shows (issue 10: these were reached only by
the reproduce run).

References:
- Involute geometry of Table 1 (m = 5 mm, alpha = 20 deg, z = 21 / 26, full-depth teeth,
  standard centre distance), from the textbook closed forms (e.g. Litvin & Fuentes,
  Gear Geometry and Applied Theory, 2004, ch. 10): r = m z / 2, r_b = r cos alpha,
  r_a = r + m; contact ratio (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin alpha) /
  (pi m cos alpha); along the line of action from the pinion's base tangent point:
  Mo = sqrt(ra1^2 - rb1^2), Mi = a sin alpha - sqrt(ra2^2 - rb2^2), P = r1 sin alpha,
  A = Mo - p_b, C = Mi + p_b (p_b = pi m cos alpha); equivalent mass
  I1 I2 / (I1 rb2^2 + I2 rb1^2); double- and single-tooth durations per mesh period
  (eps - 1) T and (2 - eps) T with T = 60 / (n z1) (paper 3.5).
- Hertz impact without damping (the impulse method, n = 3/2; Johnson, Contact Mechanics,
  1985, 11.4): peak force ~ v^(6/5), duration ~ v^(-1/5), exactly.
- The seven stages of a meshing cycle make the whole cycle: Table 4 = 100 x Table 3 / sum;
  its meshing stages are the zones (eps - 1) T, (2 - eps) T, (eps - 1) T.
- At constant power the load, and with it every switching force, scales as 1 / n (paper 3.5).
- The paper's numbers: ``geardyn.parameters.published`` (the one data file).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.analysis.lyapunov import compare_lyapunov
from geardyn.analysis.sweep import transitions
from geardyn.dynamics.models import ImpactFreeModel, ImpactModel
from geardyn.dynamics.simulate import simulate
from geardyn.dynamics.steady_state import (
    boundary_impacts,
    detect_period,
    steady_state_cycles,
)
from geardyn.parameters.calibration import calibrate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.parameters.published import published
from geardyn.physics.friction import friction_along_engagement
from geardyn.physics.load_sharing import load_sharing
from geardyn.physics.mesh_stiffness import mesh_stiffness
from geardyn.report import bifurcation as bif
from geardyn.report.dynamics import cases_section, transient_section
from geardyn.report.impacts import switching_section, table2_section
from geardyn.report.meshing import (
    friction_section,
    geometry_section,
    load_sharing_section,
    stiffness_section,
)

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

PUB = published()
M, ALPHA, Z1, Z2 = 5e-3, math.radians(20.0), 21, 26
R1, R2 = M * Z1 / 2, M * Z2 / 2
RB1, RB2 = R1 * math.cos(ALPHA), R2 * math.cos(ALPHA)
PB = math.pi * M * math.cos(ALPHA)
EPS = (math.sqrt((R1 + M) ** 2 - RB1**2) + math.sqrt((R2 + M) ** 2 - RB2**2) - (R1 + R2) * math.sin(ALPHA)) / PB


@pytest.fixture(scope="module")
def pair():
    return table1_pair()


def _by_quantity(section):
    rows = {r.quantity: r for r in section.rows}
    assert len(rows) == len(section.rows), "two rows of a section share a label"
    return rows


def _checks(section):
    return {c.statement: c.confirmed for c in section.checks}


# --- geometry ------------------------------------------------------------------------


def test_geometry_rows_are_the_closed_forms(pair):
    s = geometry_section(pair)
    rows = _by_quantity(s)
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
    rows = _by_quantity(s)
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
    assert _checks(s) == {
        "With the coupling of adjacent teeth the double-tooth stiffness decreases noticeably": (d0 - d1) / d0 > 0.02,
        "With the coupling of adjacent teeth the single-tooth stiffness is unchanged": abs(s1 - s0) / s0 < 0.005}
    assert len(s.figures) == 2


def test_load_sharing_rows_are_the_stiffness_rule(pair):
    s = load_sharing_section(pair, 200)
    prop = load_sharing(pair, samples=200, rule="stiffness")
    double = prop.phase < EPS - 1
    rows = _by_quantity(s)
    assert rows["stiffness rule: entering pair share at mesh-in"].ours == prop.shares[0, 0]
    assert rows["stiffness rule: entering pair share at the end of the double zone"].ours == prop.shares[0, double][-1]
    assert 0.0 < prop.shares[0, 0] < 0.5 < prop.shares[0, double][-1] < 1.0      # entering pair takes over
    assert list(_checks(s).values()) == [True]                                  # the shares sum to 1


def test_friction_rows_and_checks(pair):
    s = friction_section(pair, 201)
    fp = friction_along_engagement(pair, speed_rpm=1000.0, power_W=800.0, samples=201)
    rows = _by_quantity(s)
    assert rows["mu at mesh-in"].ours == fp.mu_mesh_in and rows["mu at mesh-out"].ours == fp.mu_mesh_out
    assert rows["mu at the pitch point"].ours == fp.mu_pitch == 0.0
    assert rows["largest mu"].ours == fp.mu.max()
    assert "1000 r/min, 800 W" in s.title
    assert all(_checks(s).values()) and len(s.checks) == 3


# --- impacts ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def table2(pair):
    return table2_section(pair)


def test_table2_pairs_each_of_our_numbers_with_its_paper_number(table2):
    t2 = PUB["table2"]
    rows = _by_quantity(table2)
    for label, key, tol in (("energy method peak force", "energy_peak_force_N", 0.05),
                            ("energy method duration", "energy_duration_us", 0.05),
                            ("impulse method peak force", "impulse_peak_force_N", 0.10),
                            ("impulse method duration", "impulse_duration_us", 0.10)):
        for v, paper in zip(t2["velocity_m_per_s"], t2[key]):
            r = rows[f"{label} at {v:g} m/s"]
            assert (r.table, r.paper, r.tolerance) == ("Table 2", paper, tol)


def test_table2_calibrated_cells_are_exact_and_impulse_method_follows_hertz(table2):
    rows = _by_quantity(table2)
    # one number each is fitted (docs/model.md 6): those two cells show 0 %
    assert rows["energy method peak force at 1 m/s"].deviation == pytest.approx(0.0, abs=1e-9)
    assert rows["impulse method duration at 1 m/s"].deviation == pytest.approx(0.0, abs=1e-9)
    for v in (2, 3, 4):
        f = rows[f"impulse force / its value at 1 m/s at {v} m/s"]
        t = rows[f"impulse duration / its value at 1 m/s at {v} m/s"]
        assert f.ours == pytest.approx(v**1.2, rel=1e-6)
        assert t.ours == pytest.approx(v**-0.2, rel=1e-6)
        assert f.ours == pytest.approx(rows[f"impulse method peak force at {v} m/s"].ours
                                       / rows["impulse method peak force at 1 m/s"].ours, rel=1e-12)
        assert f.tolerance == 0.01 and f.table == "Table 2 ratios"
        e = rows[f"energy force / its value at 1 m/s at {v} m/s"]
        assert e.paper == pytest.approx(PUB["table2"]["energy_peak_force_N"][v - 1] / 54.39, rel=1e-12)
    for v in (1, 2, 3, 4):
        r = rows[f"energy / impulse peak force at {v} m/s"]
        assert r.ours == pytest.approx(rows[f"energy method peak force at {v} m/s"].ours
                                       / rows[f"impulse method peak force at {v} m/s"].ours, rel=1e-12)
        assert r.tolerance is None
        d = rows[f"energy / impulse duration at {v} m/s"]
        assert d.ours == pytest.approx(rows[f"energy method duration at {v} m/s"].ours
                                       / rows[f"impulse method duration at {v} m/s"].ours, rel=1e-12)
    assert len(table2.rows) == 16 + 12 + 8


def test_table2_checks_state_what_the_rows_show(table2):
    rows = _by_quantity(table2)

    def col(label):
        return np.array([rows[f"{label} at {v} m/s"].ours for v in (1, 2, 3, 4)])

    fe, fi = col("energy method peak force"), col("impulse method peak force")
    te, ti = col("energy method duration"), col("impulse method duration")
    assert list(_checks(table2).values()) == [bool(np.all(fe > fi)), bool(np.all(te < ti)),
                                              bool(np.all(np.diff(fe) > 0) and np.all(np.diff(ti) < 0)
                                                   and np.all(np.diff(fi) > 0) and np.all(np.diff(te) < 0))]
    assert list(_checks(table2).values()) == [True, True, True]


@pytest.fixture(scope="module")
def switching(pair):
    return switching_section(pair)


def test_switching_rows_pair_the_paper_tables(switching):
    pub = PUB
    columns = {"mesh in impact": "mesh_in_impact", "double mesh in": "double_mesh", "double to single impact":
               "double_to_single_impact", "single mesh": "single_mesh", "single to double impact":
               "single_to_double_impact", "double mesh out": "double_mesh", "mesh out impact": "mesh_out_impact"}
    speeds = pub["table3"]["speed_rpm"]
    t3 = [r for r in switching.rows if r.table == "Table 3"]
    t4 = [r for r in switching.rows if r.table == "Table 4"]
    t5 = [r for r in switching.rows if r.table == "Table 5"]
    assert len(t3) == len(t4) == 7 * len(speeds) and len(t5) == 4 * len(speeds)
    for k, (stage, column) in enumerate(columns.items()):
        tol = 0.20 if stage.endswith("impact") else 0.01
        for i in range(len(speeds)):
            r3, r4 = t3[k * len(speeds) + i], t4[k * len(speeds) + i]
            assert r3.quantity == r4.quantity == f"{stage} at {speeds[i]:g} r/min"
            assert (r3.paper, r3.unit, r3.tolerance) == (pub["table3"][f"{column}_us"][i], "us", tol)
            assert (r4.paper, r4.unit, r4.tolerance) == (pub["table4"][f"{column}_pct"][i], "%", tol)
    for k, name in enumerate(("mesh_in", "double_to_single", "single_to_double", "mesh_out")):
        for i in range(len(speeds)):
            r = t5[k * len(speeds) + i]
            assert r.quantity == f"{name.replace('_', ' ')} peak force at {speeds[i]:g} r/min"
            assert (r.paper, r.unit, r.tolerance) == (pub["table5"][f"{name}_N"][i], "N", 0.15)


def test_switching_stages_make_the_cycle_and_forces_scale_as_one_over_speed(switching):
    speeds = PUB["table3"]["speed_rpm"]
    t3 = np.array([r.ours for r in switching.rows if r.table == "Table 3"]).reshape(7, len(speeds))
    t4 = np.array([r.ours for r in switching.rows if r.table == "Table 4"]).reshape(7, len(speeds))
    t5 = np.array([r.ours for r in switching.rows if r.table == "Table 5"]).reshape(4, len(speeds))
    period_us = np.array([60 / (n * Z1) * 1e6 for n in speeds])
    # the meshing stages are the geometric zones of one tooth pair's engagement, eps T in all
    np.testing.assert_allclose(t3[[1, 5]], np.outer([1, 1], (EPS - 1) * period_us), rtol=1e-9)
    np.testing.assert_allclose(t3[3], (2 - EPS) * period_us, rtol=1e-9)
    assert np.all((t3[[0, 2, 4, 6]] > 0.5) & (t3[[0, 2, 4, 6]] < 5))     # microseconds (Table 3: about 1 us)
    np.testing.assert_allclose(t4, 100 * t3 / t3.sum(axis=0), rtol=1e-9)
    np.testing.assert_allclose(t5 * np.array(speeds) / speeds[0], t5[:, :1].repeat(len(speeds), axis=1), rtol=0.02)
    checks = _checks(switching)
    order = list(np.argsort(-t5[:, 0]))
    assert checks["Peak forces rank double-to-single > single-to-double > mesh-in > mesh-out (conclusion 2)"] == (
        order == [1, 2, 0, 3])
    impact_share = t4[[0, 2, 4, 6]].sum(axis=0)
    assert checks["The impact stages' share of the meshing cycle grows with speed"] == bool(
        np.all(np.diff(impact_share) > 0))
    assert checks["When the speed grows by h at constant power the switching forces fall to 1/h (within 2%)"]
    assert len(switching.checks) == 5 and len(switching.figures) == 1


# --- dynamics --------------------------------------------------------------------------


def _case(i: int, e: float) -> DimensionlessParameters:
    c = PUB["cases"]
    return DimensionlessParameters(load=c["load"][i], omega=c["omega"][i], damping=c["damping"][i],
                                   error=c["error"][i], backlash=c["backlash"][i], restitution=e)


def test_cases_rows_are_the_runs_of_the_paper_parameters(pair):
    transient, periods = 20, 10
    s = cases_section(pair, transient, periods)
    e = calibrate(pair).restitution
    assert len(s.rows) == 4 * 2 * 3 and len(s.checks) == 4 * 3 and len(s.figures) == 4
    i = 1                                                     # Case 2: F 0.08, xi 0.5, eps 0.12
    rows = {r.quantity: r for r in s.rows if r.table == "Case 2"}
    for label, model in (("with impacts", ImpactModel()), ("impact-free", ImpactFreeModel())):
        tr = simulate(model, _case(i, e), periods=periods, transient=transient)
        period = detect_period(tr.poincare[transient:])
        assert rows[f"{label}: detected period (paper: period-2 with disengagement)"].ours == float(period or 0)
        both = compare_lyapunov(model, _case(i, e), periods=periods, transient=transient)
        assert rows[f"{label}: top Lyapunov exponent, two trajectories"].ours == pytest.approx(both.benettin, rel=1e-12)
        assert rows[f"{label}: top Lyapunov exponent, saltation matrices"].ours == pytest.approx(both.saltation,
                                                                                                   rel=1e-12)
    assert "F = 0.08, omega = 1.2, xi = 0.5, eps = 0.12, D = 1" in s.figures[1].caption
    assert f"e = {e:.4f}" in s.text and "20 transient + 10 sampled" in s.text


def test_transient_rows_are_the_steady_state_of_case_1(pair):
    periods = 60
    s = transient_section(pair, periods)
    e = calibrate(pair).restitution
    tr = simulate(ImpactModel(), _case(0, e), periods=periods, transient=0)
    steady = steady_state_cycles(tr.poincare, detect_period(tr.poincare[-30:]), tol=1e-4)
    t = PUB["transient"]
    rows = _by_quantity(s)
    r = rows["meshing cycles to the steady state (Case 1, impact system)"]
    assert (r.ours, r.paper) == (float(steady or 0), t["steady_state_cycles"])
    assert rows["pinion rotations to the steady state"].ours == pytest.approx((steady or 0) / Z1)
    assert rows["pinion rotations to the steady state"].paper == t["pinion_rotations"]
    r = rows["consecutive tooth surface boundary impacts in the transient"]
    assert (r.ours, r.paper) == (float(boundary_impacts(tr).longest_run["surface"]), t["consecutive_surface_impacts"])
    d = PUB["damping_impacts"]
    runs = [rows[f"consecutive surface boundary impacts at xi = {xi:g}"] for xi in d["damping"]]
    assert [r.paper for r in runs] == d["consecutive_impacts"]
    base = DimensionlessParameters(load=0.08, omega=1.2, damping=d["damping"][2], error=0.2, restitution=e)
    run = simulate(ImpactModel(), base, periods=periods, transient=0)
    assert runs[2].ours == boundary_impacts(run).longest_run["surface"]
    counts = [r.ours for r in runs]
    assert list(_checks(s).values())[1] == bool(np.all(np.diff(counts) <= 0) and counts[0] > counts[-1])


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


# --- boundary impacts (Table 6) --------------------------------------------------------


def test_table6_rows_and_checks_are_the_boundary_statistics(pair):
    from geardyn.analysis.boundary import (
        boundary_impact_statistics,
        boundary_sweep,
        suppression_threshold,
    )
    from geardyn.report import boundary as b6

    s = b6.boundary_section(pair, quick=True)
    e = calibrate(pair).restitution
    t6 = PUB["table6"]
    rows = _by_quantity(s)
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
        assert _checks(s)[statement] == (hi["count"] > 0 and ratio >= b6.SIGNIFICANT)
    load = boundary_sweep(ImpactModel(), DimensionlessParameters(backlash=1.0, restitution=e, **b6.LOAD_BASE), "load",
                          np.linspace(*b6.LOAD_RANGE, 26), periods=100, transient=300)
    for key, name in b6.NAMES.items():
        th = suppression_threshold(load, key)
        row = next(r for r in s.rows if r.quantity.startswith(f"{name}: critical load"))
        assert row.ours == th[1] or (math.isnan(row.ours) and (th is None or not math.isfinite(th[0])))
        statement = f"Table 6, {name}: {t6['conditions'][1]} -> {t6[f'tooth_{key}'][1]}"
        assert _checks(s)[statement] == (th is not None and math.isfinite(th[0]))
    small, large = rows["tooth surface: largest F_max at eps <= 0.1 (F 0.1, omega 1.2, xi 0.1)"], \
        rows["tooth surface: largest F_max at eps >= 0.3"]
    assert _checks(s)[f"Table 6, tooth surface: {t6['conditions'][2]} -> {t6['tooth_surface'][2]}"] == (
        large.ours > 0 and small.ours <= 0.5 * large.ours)
    for key, name in b6.NAMES.items():
        rs = [r.ours for r in s.rows if r.quantity.startswith(f"{name}: Pearson r")]
        assert len(rs) == 2 and all(-1 <= r <= 1 for r in rs if math.isfinite(r))
        statement = f"Table 6, {name}: {t6['conditions'][3]} -> {t6[f'tooth_{key}'][3]}"
        assert _checks(s)[statement] == all(math.isfinite(r) and r > 0 for r in rs)
    assert len(s.figures) == 1
