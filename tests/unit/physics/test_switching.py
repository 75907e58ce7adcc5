"""Tooth switching impacts and the seven stages of a meshing cycle
(geardyn.physics.switching, paper 3.5, Tables 3-5).

References:
- Suddenly applied load Delta F on the contact spring K delta^n (module docstring,
  docs/model.md 6.7): the relative velocity peaks at the static deflection
  delta_s = (Delta F / K)^(1/n), (1/2) m v^2 = n/(n+1) Delta F delta_s; checked against an
  independent numerical integration of m x'' = Delta F - K x^n.
- Energy method at that velocity (impact.py docstring): peak / Delta F = (n f)^(n/(n+1)),
  f = 3 / (3 + 2 chi), independent of K.
- Paper 3.5, conclusion (2): the ranking double-to-single > single-to-double > mesh-in >
  mesh-out; 1/h scaling at constant power (800 W); the meshing stages last (eps - 1) T,
  (2 - eps) T, (eps - 1) T with T = 60 / (n z1) (paper README, Table 3); the share of the
  impact stages in the cycle grows with speed (Table 4).

Measured (Table 1, calibrated e = 0.555, LN, 800 W): coupled peaks times h at 1000 / 2000 /
4000 / 6000 r/min: mesh-in 98.50 / 98.46 / 98.41 / 98.39 N, double-to-single 201.96 /
201.80 / 201.70 / 201.66, single-to-double 201.54 / 201.58 / 201.59 / 201.58, mesh-out
98.24 / 98.24 / 98.25 / 98.25: spread at most 0.15% (brief's bound 2%, asserted 1%).
The mutations (and the impact peaks alone) spread by at most 0.32% (double-to-single).
The margin between double-to-single and single-to-double is small: 0.21% at 1000 r/min,
0.04% at 6000 r/min.
With the fix of the meshing_force one-sided-limit bug (see test_meshing_force.py) these
become: coupled spread 0.39%, mutation spread 0.80% (double-to-single, 52.29 -> 51.87 N
times h) and 0.88% (single-to-double), margin 1.2% / 0.45%; the tolerances below hold
for both states.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from geardyn.parameters.calibration import calibrate
from geardyn.physics.contact import ContactLaw, HysteresisLaw
from geardyn.physics.impact import energy_impact
from geardyn.physics.meshing import MeshGeometry
from geardyn.physics.meshing_force import meshing_force
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import (
    STAGES,
    SwitchingReading,
    approach_velocity,
    cycle_force,
    switching_impacts,
)

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

SPEEDS = (1000.0, 2000.0, 4000.0, 6000.0)  # paper Tables 3-5
POWER = 800.0
NAMES = ("mesh_in", "double_to_single", "single_to_double", "mesh_out")
IMPACT_STAGES = ("mesh_in_impact", "double_to_single_impact", "single_to_double_impact", "mesh_out_impact")
M_E = 3.855e-5  # docs/model.md: equivalent mass of Table 1 (kg)


@pytest.fixture(scope="module")
def restitution(pair):
    return calibrate(pair).restitution


@pytest.fixture(scope="module")
def cycles(pair, restitution):
    return {rpm: switching_impacts(pair, OperatingPoint(rpm, POWER), restitution) for rpm in SPEEDS}


# ---------------------------------------------------------------------------------------
# approach velocity and the impact peak
# ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("n", [10.0 / 9.0, 1.5, 1.0])
@pytest.mark.parametrize("df, k", [(51.7, 8.1e8), (25.9, 4.84e8), (3.0, 2e9)])
def test_approach_velocity_formula(n, df, k):
    """(1/2) m v^2 = n / (n+1) Delta F delta_s with delta_s = (Delta F / K)^(1/n)."""
    v = approach_velocity(df, k, n, M_E)
    delta_s = (df / k) ** (1 / n)
    assert 0.5 * M_E * v**2 == pytest.approx(n / (n + 1) * df * delta_s, rel=1e-14)


@pytest.mark.parametrize("n", [10.0 / 9.0, 1.5])
def test_approach_velocity_is_peak_of_step_response(n):
    """Integrate m x'' = Delta F - K x^n from rest (scipy DOP853, rtol 1e-11); the velocity
    at its maximum (x'' = 0) equals approach_velocity to 1e-6."""
    df, k, m = 51.7, 4.84e8, M_E
    delta_s = (df / k) ** (1 / n)
    v_scale = math.sqrt(df * delta_s / m)
    t_scale = delta_s / v_scale

    def rhs(_, y):
        return [y[1], (df - k * max(y[0], 0.0) ** n) / m]

    def acceleration_zero(_, y):
        return df - k * max(y[0], 0.0) ** n

    acceleration_zero.direction = -1
    sol = solve_ivp(rhs, (0.0, 20 * t_scale), [0.0, 0.0], method="DOP853", rtol=1e-11,
                    atol=[1e-13 * delta_s, 1e-13 * v_scale], events=acceleration_zero, dense_output=True)
    assert sol.success and len(sol.t_events[0]) >= 2
    x_peak, v_peak = sol.y_events[0][0]
    assert x_peak == pytest.approx(delta_s, rel=1e-8)
    assert v_peak == pytest.approx(approach_velocity(df, k, n, m), rel=1e-6)
    # undamped: every later pass through delta_s has the same speed, and it is the maximum
    np.testing.assert_allclose(sol.y_events[0][:, 1], v_peak, rtol=1e-8)
    v = sol.sol(np.linspace(0.0, sol.t[-1], 40001))[1]
    assert v_peak * (1 - 1e-5) <= v.max() <= v_peak * (1 + 1e-9)


@pytest.mark.parametrize("n", [10.0 / 9.0, 1.5, 1.0])
@pytest.mark.parametrize("law, e", [(HysteresisLaw.LANKARANI_NIKRAVESH, 0.555),
                                    (HysteresisLaw.FLORES, 0.8), (HysteresisLaw.HUNT_CROSSLEY, 1.0)])
def test_peak_over_mutation_independent_of_stiffness(n, law, e):
    """peak / Delta F = (n f)^(n/(n+1)), f = 3 / (3 + 2 chi); the same for two K to 1e-12."""
    df = 51.7
    ratios = []
    for k in (4.84e8, 8.1e9):
        contact = ContactLaw(k, n, e, law)
        imp = energy_impact(contact, M_E, approach_velocity(df, k, n, M_E))
        ratios.append(imp.peak_force / df)
    f = 3 / (3 + 2 * law.factor(e))
    assert ratios[0] == pytest.approx((n * f) ** (n / (n + 1)), rel=1e-12)
    assert ratios[1] == pytest.approx(ratios[0], rel=1e-12)


# ---------------------------------------------------------------------------------------
# Table 1 at the paper's operating points
# ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("rpm", SPEEDS)
def test_ranking_of_switching_peaks(cycles, rpm):
    """Paper 3.5, conclusion (2): double-to-single > single-to-double > mesh-in > mesh-out."""
    peaks = [cycles[rpm].impacts[name].peak_force for name in NAMES]
    mesh_in, d2s, s2d, mesh_out = peaks
    assert d2s > s2d > mesh_in > mesh_out


@pytest.mark.parametrize("rpm", SPEEDS[1:])
def test_inverse_speed_scaling_of_peaks(cycles, rpm):
    """Paper 3.5 / Table 5: peaks scale as 1/h. Measured spread at most 0.15% (0.39% once
    the meshing_force bug is fixed); asserted 1% (brief: 2%). The mutations and the impact
    peaks alone scale the same way up to friction: measured 0.32% (0.88% after the fix),
    asserted at the brief's 2%."""
    h = rpm / 1000.0
    for name in NAMES:
        ref, imp = cycles[1000.0].impacts[name], cycles[rpm].impacts[name]
        assert imp.peak_force * h == pytest.approx(ref.peak_force, rel=1e-2)
        assert imp.impact.peak_force * h == pytest.approx(ref.impact.peak_force, rel=2e-2)
        assert imp.mutation * h == pytest.approx(ref.mutation, rel=2e-2)


@pytest.mark.parametrize("rpm", SPEEDS)
def test_switching_impact_consistency(pair, cycles, restitution, rpm):
    """Each impact: mutation |after - before| (0 before Mi, 0 after Mo), the approach
    velocity of that mutation, the energy-method peak (n f)^(n/(n+1)) Delta F, and the
    coupled peak = loaded-side force + impact peak (docs/model.md 6.7)."""
    n = 10.0 / 9.0
    f = 3 / (3 + 2 * HysteresisLaw.LANKARANI_NIKRAVESH.factor(restitution))
    w = OperatingPoint(rpm, POWER).normal_load(pair)
    for name in NAMES:
        imp = cycles[rpm].impacts[name]
        assert imp.mutation == pytest.approx(abs(imp.force_after - imp.force_before), rel=1e-15)
        assert imp.mutation == pytest.approx(w / 3, rel=2.5e-2)  # 0->N/3, 2N/3->N, N->2N/3, N/3->0 (friction: +-1.3%)
        assert imp.contact.restitution == restitution
        v = approach_velocity(imp.mutation, imp.contact.stiffness, n, pair.equivalent_mass)
        assert imp.impact.velocity_in == pytest.approx(v, rel=1e-14)
        assert imp.impact.peak_force == pytest.approx((n * f) ** (n / (n + 1)) * imp.mutation, rel=1e-12)
        base = max(imp.force_before, imp.force_after)
        assert imp.peak_force == pytest.approx(base + imp.impact.peak_force, rel=1e-14)
    assert cycles[rpm].impacts["mesh_in"].force_before == 0.0
    assert cycles[rpm].impacts["mesh_out"].force_after == 0.0


@pytest.mark.parametrize("rpm", SPEEDS)
def test_stage_durations(pair, cycles, rpm):
    """Seven stages in order; meshing stages (eps - 1) T, (2 - eps) T, (eps - 1) T with
    T = 60 / (n z1) (paper README / Table 3, 1000 r/min: 1700 and 1157 us); impact stages
    the energy-method durations; percentages of the sum add up to 100."""
    cyc = cycles[rpm]
    assert tuple(cyc.stage_durations) == STAGES
    period = 60.0 / (rpm * pair.pinion.teeth)
    eps = pair.contact_ratio
    d = cyc.stage_durations
    assert d["double_mesh_in"] == pytest.approx((eps - 1) * period, rel=1e-14)
    assert d["single_mesh"] == pytest.approx((2 - eps) * period, rel=1e-14)
    assert d["double_mesh_out"] == pytest.approx((eps - 1) * period, rel=1e-14)
    for stage, name in zip(IMPACT_STAGES, NAMES):
        assert d[stage] == cyc.impacts[name].impact.duration
    pct = cyc.stage_percentages
    assert sum(pct.values()) == pytest.approx(100.0, abs=1e-12)
    total = sum(d.values())
    for stage in STAGES:
        assert pct[stage] == pytest.approx(100 * d[stage] / total, rel=1e-14)
    if rpm == 1000.0:
        assert d["double_mesh_in"] * 1e6 == pytest.approx(1700.0, abs=0.5)
        assert d["single_mesh"] * 1e6 == pytest.approx(1157.0, abs=0.5)


def test_impact_share_grows_with_speed(cycles):
    """Paper 3.5 / Table 4: the impact stages take a growing share of the cycle as the speed
    rises (their durations grow slightly, h^(1/20) for n = 10/9, while the meshing stages
    shrink as 1/h); the meshing stages' shares shrink."""
    pct = [cycles[rpm].stage_percentages for rpm in SPEEDS]
    for stage in IMPACT_STAGES:
        values = [p[stage] for p in pct]
        assert all(b > a for a, b in zip(values, values[1:])), stage
    for stage in ("double_mesh_in", "single_mesh", "double_mesh_out"):
        values = [p[stage] for p in pct]
        assert all(b < a for a, b in zip(values, values[1:])), stage
    # durations of the impacts: Delta F ~ 1/h, so t ~ Delta F^((1-n)/(2n)) = h^(1/20) (n = 10/9)
    for stage in IMPACT_STAGES:
        ratio = cycles[6000.0].stage_durations[stage] / cycles[1000.0].stage_durations[stage]
        assert ratio == pytest.approx(6.0 ** (1 / 20), rel=5e-3)


def test_pulse_reading_is_impact_alone(pair, restitution, cycles):
    """SwitchingReading.PULSE: the peak is the impact force alone (no dynamic base)."""
    pulse = switching_impacts(pair, OperatingPoint(1000.0, POWER), restitution, reading=SwitchingReading.PULSE)
    coupled = cycles[1000.0]
    for name in NAMES:
        assert pulse.impacts[name].peak_force == pulse.impacts[name].impact.peak_force
        assert pulse.impacts[name].impact == coupled.impacts[name].impact
        assert pulse.impacts[name].peak_force < coupled.impacts[name].peak_force


# ---------------------------------------------------------------------------------------
# coupled force over one engagement
# ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def cycle_1000(pair, cycles):
    return cycle_force(pair, cycles[1000.0])


def _instants(pair, rpm):
    pos = MeshGeometry(pair).positions
    op = OperatingPoint(rpm, POWER)
    speed = op.pinion_speed * pair.tooth(pair.pinion).base_radius
    return {name: (pos[inst] - pos["Mi"]) / speed
            for name, inst in zip(NAMES, ("Mi", "A", "C", "Mo"))}


def test_cycle_force_peaks_at_impacts(pair, cycles, cycle_1000):
    """Near each instant (within its impact duration) the coupled force peaks at that
    impact's peak_force: 1e-9 relative (the pulse is scaled to the closed-form peak; the
    brief's bound is 1%)."""
    cf = cycle_1000
    t0 = _instants(pair, 1000.0)
    for name in NAMES:
        imp = cycles[1000.0].impacts[name]
        window = (cf.time >= t0[name]) & (cf.time <= t0[name] + imp.impact.duration)
        assert window.sum() > 50
        assert cf.coupled[window].max() == pytest.approx(imp.peak_force, rel=1e-9)
        base = imp.peak_force - imp.impact.peak_force
        inner = (cf.time > t0[name]) & (cf.time < t0[name] + imp.impact.duration)
        assert np.all(cf.coupled[inner] >= base * (1 - 1e-12))


def test_cycle_force_between_impacts_is_meshing_force(pair, cycles, cycle_1000):
    """Outside the impact windows the coupled force is the dynamic meshing force, which is
    meshing_force's pair force at s = s_Mi + r_b1 omega_1 t."""
    cf = cycle_1000
    t0 = _instants(pair, 1000.0)
    outside = cf.time <= t0["mesh_out"]
    for name in NAMES:
        dur = cycles[1000.0].impacts[name].impact.duration
        outside &= ~((cf.time >= t0[name] - 1e-12) & (cf.time <= t0[name] + dur * (1 + 1e-9)))
    assert outside.sum() > 3000
    op = OperatingPoint(1000.0, POWER)
    pos = MeshGeometry(pair).positions
    s = pos["Mi"] + op.pinion_speed * pair.tooth(pair.pinion).base_radius * cf.time[outside]
    expected = meshing_force(pair, op, s).pair_force
    np.testing.assert_allclose(cf.dynamic[outside], expected, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(cf.coupled[outside], cf.dynamic[outside])
    assert np.all(np.diff(cf.time) > 0)


def test_contact_coefficient_of_each_switch_by_reading(pair, restitution, cycles):
    """K of each switching impact (ContactStiffness.MESH, the default): the mesh stiffness
    just after the switch, at phase 0 (the double zone) after Mi and C, at eps - 1 (the
    single zone) after A and Mo (module docstring); ContactStiffness.PAIR: the switching
    pair's own series stiffness at the instant: at A the pair is alone, so it is the mesh
    stiffness there, and without coupling the pairs at Mi and C together are the mesh
    stiffness at phase 0 (pairs in parallel); ContactStiffness.PALMGREN:
    Palmgren's coefficient for every switch. The peaks do not depend on K (test above),
    the durations do: t ~ (m / K)^(1/(n+1)) v^((1-n)/(1+n)) (Johnson 1985, 11.4) with
    v ~ K^(-1/(2n)) from the step load (delta_s = (dF / K)^(1/n)) gives t ~ K^(-1/(2n))
    at a given mutation."""
    from geardyn.physics.contact import ContactStiffness, palmgren_coefficient
    from geardyn.physics.mesh_stiffness import stiffness_at

    f = MeshGeometry(pair).double_zone_fraction
    double, single = stiffness_at(pair, np.array([0.0, f]))
    after = {"Mi": double, "C": double, "A": single, "Mo": single}
    assert after["A"] < 0.75 * after["Mi"]                         # one pair against two
    cycle = cycles[1000.0]
    for imp in cycle.impacts.values():
        assert imp.contact.stiffness == pytest.approx(after[imp.instant], rel=1e-12), imp.name
    own = switching_impacts(pair, OperatingPoint(1000.0, POWER), restitution, stiffness=ContactStiffness.PAIR)
    k = {imp.instant: imp.contact.stiffness for imp in own.impacts.values()}
    assert k["A"] == pytest.approx(single, rel=1e-12)              # the pair alone is the mesh there
    assert k["Mi"] + k["C"] == pytest.approx(float(stiffness_at(pair, np.array([0.0]), coupling=False)[0]), rel=1e-12)
    assert 3.5e8 < k["Mi"] < 3.8e8                                 # issue 12: about 3.6e8 N/m at mesh-in
    palmgren = switching_impacts(pair, OperatingPoint(1000.0, POWER), restitution,
                                 stiffness=ContactStiffness.PALMGREN)
    k = palmgren_coefficient(pair, 10.0 / 9.0)
    for name, imp in palmgren.impacts.items():
        assert imp.contact.stiffness == k
        ratio = imp.impact.duration / cycle.impacts[name].impact.duration
        assert ratio == pytest.approx((k / cycle.impacts[name].contact.stiffness) ** (-9 / 20), rel=1e-6)
