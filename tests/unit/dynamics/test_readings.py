"""The readings of the paper's section 4.1 as options of the impact model (issue 11,
docs/model.md 7.3, geardyn.dynamics.codes).

References:
- Damping rules (reading 18): shared w_c = sum_c h_c L_c, per-pair w_c = w_f = sum of h_c
  over the pairs in their meshing windows, uniform 1 (codes.DampingRule). Without friction
  (h_c = 1) and switching pulses the model in permanent contact is
  x'' + kbar f(x) + xi w(phase) x' = F + eps omega^2 cos(omega tau), w = 2 in the
  double-tooth zone and 1 in the single for per-pair, 1 for shared and uniform; checked
  against an independent scipy solve_ivp (DOP853) integration of that equation.
- Boundary laws (readings 14, 15; codes.BoundaryLaw): which outcomes each law allows.
- Boundary restitution (reading 19): every rebound maps x' -> -e_b x' (closed-form free
  flights between the logged impacts, as in test_kernel).
- Pulse tails (reading 20): a pulse of width w > 1 - start (in periods) goes on in the
  next periods; in steady periodic motion the load of one phase is the sum of the
  half-sines started 0, 1, 2, ... periods earlier.
- Start state: static contact x = D + F / k_c(0) balances the load at tau = 0.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from geardyn.dynamics import _kernels as K
from geardyn.dynamics.codes import BoundaryLaw, DampingRule, ImpactKind, Pulses, PulseTime, StartState
from geardyn.dynamics.models import (
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
    contact_stiffness,
    pulse_rows,
    start_point,
    switching_pulses,
)
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters, scales
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.meshing import MeshGeometry

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

SQUARE = MeshExcitation(stiffness=StiffnessModel.SQUARE, friction=False)
CASE2 = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
BOUNDARY = (ImpactKind.SURFACE_BOUNDARY, ImpactKind.BACK_BOUNDARY)


def _contact_reference(p, kbar, weight, x0, periods):
    """Poincare points of x'' + kbar(phase) (x - D) + xi weight(phase) x' = F + eps w^2 cos(w t)
    by DOP853 (rtol 1e-12), piece by piece between the double- and single-tooth zones."""
    f = SQUARE.double_zone_fraction
    y = np.array(x0, dtype=float)
    out = [y.copy()]
    for k in range(periods):
        for a, b in ((0.0, f), (f, 1.0)):
            mid = 0.5 * (a + b)

            def rhs(t, s, mid=mid):
                return [s[1], p.load + p.error * p.omega**2 * math.cos(p.omega * t) - kbar(mid) * (s[0] - p.backlash)
                        - p.damping * weight(mid) * s[1]]

            y = solve_ivp(rhs, ((k + a) * p.period, (k + b) * p.period), y, method="DOP853", rtol=1e-12,
                          atol=1e-14).y[:, -1]
        out.append(y.copy())
    return np.array(out)


@pytest.mark.parametrize("rule, double_weight", [(DampingRule.PER_PAIR, 2.0), (DampingRule.SHARED, 1.0),
                                                 (DampingRule.UNIFORM, 1.0)])
def test_damping_rule_in_permanent_contact_against_solve_ivp(rule, double_weight):
    """F = 5 from x0 = (6, 0) keeps the teeth in contact; the Poincare points of 20 periods
    agree with the reference ODE to 1e-8 (measured 2.5e-12 / 3.5e-12). Against the other
    rule's weight each misses by 0.5 (measured), so the test tells the rules apart."""
    p = DimensionlessParameters(load=5.0, omega=1.2, damping=0.5, error=0.12)
    model = ImpactModel(SQUARE, switching=False, damping_rule=rule)
    tr = simulate(model, p, periods=20, transient=0, x0=(6.0, 0.0), integration=Integration(rtol=1e-12, atol=1e-14))
    f = SQUARE.double_zone_fraction
    single = 1.0 / (f * SQUARE.stiffness_ratio + 1.0 - f)

    def kbar(phase):
        return SQUARE.stiffness_ratio * single if phase < f else single

    def weight(phase):
        return double_weight if phase < f else 1.0

    ref = _contact_reference(p, kbar, weight, (6.0, 0.0), 20)
    assert np.all(tr.contact == K.SURFACE)
    np.testing.assert_allclose(tr.poincare, ref, rtol=0, atol=1e-8)


def test_uniform_and_shared_damping_differ_only_through_friction():
    """Without friction sum_c L_c = 1, so the shared and uniform rules are one model (measured
    5e-13 apart over 120 periods of Case 2); with friction the shared weight sum_c h_c L_c
    moves the point of Case 2's period-1 orbit by 1.2e-4 (measured; 0.08 on the chaotic
    attractor of the stiffness before the adjacent-tooth coupling). The force law, so that
    the teeth mesh."""
    p = CASE2
    run = {"periods": 20, "transient": 100, "integration": Integration(rtol=1e-11, atol=1e-13)}
    force = BoundaryLaw.FORCE
    plain = [simulate(ImpactModel(SQUARE, damping_rule=r, boundary_law=force), p, **run).poincare
             for r in ("shared", "uniform")]
    np.testing.assert_allclose(plain[0], plain[1], rtol=0, atol=1e-7)
    rough = [simulate(ImpactModel(damping_rule=r, boundary_law=force), p, **run).poincare for r in ("shared", "uniform")]
    assert np.abs(rough[0] - rough[1]).max() > 3e-5


@pytest.mark.parametrize("law, allowed", [(BoundaryLaw.REBOUND, {K.REBOUND, K.STICK}),
                                          (BoundaryLaw.ABSORB, {K.ENTER}),
                                          (BoundaryLaw.FORCE, {K.REBOUND, K.ENTER, K.STICK})])
def test_boundary_laws_allow_only_their_outcomes(law, allowed):
    """Case 2 (boundary impacts every period): the impact oscillator's law never lets the
    teeth in by an impact, the absorbing law never rebounds, the force law does both."""
    tr = simulate(ImpactModel(boundary_law=law), CASE2, periods=30, transient=50)
    outcome = tr.impacts["outcome"][np.isin(tr.impacts["kind"], BOUNDARY)]
    assert outcome.size >= 20
    assert set(outcome.tolist()) <= allowed
    if law is BoundaryLaw.FORCE:
        assert {K.REBOUND, K.ENTER} <= set(outcome.tolist())


@pytest.mark.parametrize("e_boundary", [0.9, 0.3])
def test_boundary_restitution_maps_every_rebound(e_boundary):
    """With the impact oscillator's law (every impact a rebound) and no damping in the
    backlash, each flight from (+-D, -e_b v_in) is the closed-form free flight that reaches
    the next logged impact with its logged velocity (abs 1e-8; measured 1e-11), while the
    switching pulses keep the parameters' restitution (their peaks are unchanged)."""
    p = CASE2
    model = ImpactModel(boundary_law=BoundaryLaw.REBOUND, boundary_restitution=e_boundary, damping_in_backlash=False)
    tr = simulate(model, p, periods=20, transient=20, integration=Integration(rtol=1e-12, atol=1e-14))
    imp = tr.impacts
    b = np.isin(imp["kind"], BOUNDARY) & (imp["outcome"] == K.REBOUND)
    t, kind, v_in = imp["time"][b], imp["kind"][b], imp["velocity"][b]
    f, w, eps, d = p.load, p.omega, p.error, p.backlash
    checked = 0
    for i in range(len(t) - 1):
        x1 = d if kind[i] == ImpactKind.SURFACE_BOUNDARY else -d
        v1, s = -e_boundary * v_in[i], t[i + 1] - t[i]
        x = x1 + (v1 - eps * w * math.sin(w * t[i])) * s + 0.5 * f * s * s - eps * (math.cos(w * t[i + 1])
                                                                                   - math.cos(w * t[i]))
        v = v1 + f * s + eps * w * (math.sin(w * t[i + 1]) - math.sin(w * t[i]))
        if abs(abs(x) - d) < 1e-6:                      # consecutive rebounds (no contact phase between)
            assert v == pytest.approx(v_in[i + 1], abs=1e-8)
            checked += 1
    assert checked >= 10
    pulses = ImpactModel().kernel_arguments(p).pulses
    np.testing.assert_array_equal(model.kernel_arguments(p).pulses, pulses)


def test_pulse_rows_superpose_the_tails_of_earlier_periods():
    """A pulse (start s, width w periods, peak 1): the rows' sum at a phase equals the sum
    over j >= 0 of sin(pi (phase + j - s) / w) where 0 <= (phase + j - s) / w <= 1, to
    round-off; only the row of the pulse's own period starts (is logged) at s."""
    for start, width in ((0.0, 0.3), (0.6, 0.7), (0.595, 1.7), (0.0, 3.2)):
        rows = pulse_rows(np.array([[start, 0.0, 1.0, 0.0, 0.0]]), np.array([width]))
        phase = np.random.default_rng(5).uniform(0.0, 1.0, 500)
        got = np.zeros_like(phase)
        for a, b, origin, w, peak, *_ in rows:
            inside = (phase >= a) & (phase <= b)
            got[inside] += peak * np.sin(np.pi * (phase[inside] - origin) / w)
        expected = np.zeros_like(phase)
        for j in range(int(math.ceil(width)) + 2):
            local = (phase + j - start) / width
            expected += np.where((local >= 0) & (local <= 1), np.sin(np.pi * np.clip(local, 0, 1)), 0.0)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15)
        assert rows[:, 7].sum() == 1.0 and rows[rows[:, 7] == 1.0][0, 0] == start


def test_pulse_widths_in_both_time_bases():
    """reference: duration / mesh period at 1000 r/min (6e-4 to 8e-4 with e = 0.555);
    model: duration omega_n / (2 pi / omega), omega_n = sqrt(k_m / m_e) (docs/model.md 7.1)."""
    p = CASE2
    pulses = switching_pulses(SQUARE, p.restitution, ImpactModel().hysteresis)
    reference = ImpactModel(SQUARE).pulse_widths(p, pulses)
    period = MeshGeometry(SQUARE.pair).mesh_period(1000.0)
    np.testing.assert_allclose(reference, pulses[:, 1] / period, rtol=1e-15)
    assert np.all((reference > 5e-4) & (reference < 9e-4))
    own = ImpactModel(SQUARE, pulse_time=PulseTime.MODEL).pulse_widths(p, pulses)
    omega_n = scales(SQUARE.pair, 1e-4).natural_frequency
    np.testing.assert_allclose(own, pulses[:, 1] * omega_n * p.omega / (2 * math.pi), rtol=1e-12)
    assert np.all((own > 1.0) & (own < 2.5))             # about two mesh periods (reading 20)


def test_impact_stiffness_changes_only_the_pulse_durations():
    """ImpactModel.impact_stiffness (reading 17): K of the switching pulses, the mesh stiffness
    after the switch or the switching pair's own. The pulse peak (n f)^(n/(n+1)) dF does not
    depend on K and t ~ K^(-1/(2n)) (physics/switching.py), so at one restitution only the
    widths change, by (K_pair / K_mesh)^(-9/20) for n = 10/9; the phase table and the boundary
    numbers stay as they are."""
    from geardyn.physics.contact import ContactStiffness
    from geardyn.physics.switching import SWITCHES, impact_stiffness

    p = CASE2
    mesh, own = ImpactModel(SQUARE, impact_stiffness="mesh"), ImpactModel(SQUARE, impact_stiffness="pair")
    assert own.impact_stiffness is ContactStiffness.PAIR
    a, b = (switching_pulses(SQUARE, p.restitution, m.hysteresis, m.impact_stiffness) for m in (mesh, own))
    np.testing.assert_allclose(np.delete(a, 1, axis=1), np.delete(b, 1, axis=1), rtol=1e-14)       # round-off
    ratio = [(impact_stiffness(SQUARE.pair, instant, "pair") / impact_stiffness(SQUARE.pair, instant, "mesh"))
             ** (-9 / 20) for _, instant in SWITCHES]
    np.testing.assert_allclose(b[:, 1] / a[:, 1], ratio, rtol=1e-9)
    ka, kb = mesh.kernel_arguments(p), own.kernel_arguments(p)
    assert ka.numbers == kb.numbers and all(np.array_equal(x, y) for x, y in zip(ka.table, kb.table))
    with pytest.raises(InvalidParameter, match="impact_stiffness"):
        ImpactModel(impact_stiffness="zone")


def test_static_contact_start_balances_the_load():
    """StartState.CONTACT: x = D + F / k_c(0), x' = 0, so that at tau = 0 the meshing force
    k_c (x - D) equals F (square wave without friction and pulses: k_c = kbar(0))."""
    p = DimensionlessParameters(load=0.3, omega=1.2, damping=0.1, error=0.0)
    model = ImpactModel(SQUARE, switching=False)
    x0 = start_point(model, p, StartState.CONTACT)
    assert x0 == (p.backlash + p.load / contact_stiffness(model, 0.0), 0.0)
    tr = simulate(model, p, periods=1, transient=0, x0=x0)
    assert tr.force[0].sum() == pytest.approx(p.load, rel=1e-14)
    assert start_point(model, p, "rest") == (0.0, 0.0)


def test_model_time_pulses_slide_on_the_boundary():
    """--pulse-time model at Case 1: the overlapping pulses (about 1.2 F) push the teeth off
    the tooth surface while the load pushes them back, a Filippov slide on x = D: the
    kernel holds x = D, x' = 0 (counted as a stick) until the contact or the free motion
    lets go. Before the slide was integrated the run alternated entries and exits ever
    faster and ended at the step budget (2e7 steps). Measured: status ok, period 1,
    about one slide per period, 27,500 steps for 120 periods; every sample in a slide lies
    on D with x' = 0 exactly, and at the slide's samples the contact pushes outwards and the
    free motion inwards. Measured on the defaults before issue 23 (``readings.ISSUE12``)."""
    from geardyn.dynamics.readings import ISSUE12

    p = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, restitution=0.555)
    model = dataclasses.replace(ISSUE12.models(SQUARE.pair)["impact"], pulse_time=PulseTime.MODEL)
    tr = simulate(model, p, periods=20, transient=100, integration=Integration(max_steps=200_000))
    assert tr.status.name == "OK"
    assert tr.counts["chatter_sticks"] >= 100 and tr.counts["steps"] < 60_000
    np.testing.assert_allclose(tr.poincare[-1], tr.poincare[-2], rtol=0, atol=1e-9)     # period 1
    held = (tr.x == p.backlash) & (tr.v == 0.0)
    assert held.sum() >= 20                                       # samples inside the slides
    assert np.all(tr.contact[held] == K.SURFACE)
    # at a held sample the pulses exceed the pressing force F + eps omega^2 cos(omega tau) > 0
    pressing = p.load + p.error * p.omega**2 * np.cos(p.omega * tr.time[held])
    assert np.all(pressing > 0) and np.all(tr.force[held].sum(axis=1) > pressing)


# --- Reading: one value of every reading (geardyn.dynamics.readings) --------------------

def test_the_default_reading_builds_the_default_models():
    from geardyn.dynamics.models import ImpactFreeModel
    from geardyn.dynamics.readings import Reading
    from geardyn.parameters.calibration import calibrate

    pair = SQUARE.pair
    models = Reading().models(pair)
    assert models == {"impact": ImpactModel(MeshExcitation(pair=pair)), "impact-free": ImpactFreeModel(MeshExcitation(pair=pair))}
    assert Reading().restitution(pair) == calibrate(pair).restitution
    assert Reading().label == "default" and Reading().changes() == {}


@pytest.mark.parametrize("changes, field, value", [
    ({"impact_stiffness": "mesh"}, "impact_stiffness", "mesh"),
    ({"boundary_law": "force"}, "boundary_law", BoundaryLaw.FORCE),
    ({"boundary_restitution": 0.5}, "boundary_restitution", 0.5),
    ({"damping_rule": "per-pair"}, "damping_rule", DampingRule.PER_PAIR),
    ({"pulses": "model"}, "pulse_time", PulseTime.MODEL),
    ({"pulses": "off"}, "switching", False),
])
def test_each_reading_reaches_its_part_of_the_impact_model_and_nothing_else(changes, field, value):
    """Each choice changes one field of the impact model (and K also the calibration);
    the impact-free model is the same for every choice of the impact model alone."""
    from geardyn.dynamics.readings import Reading

    pair = SQUARE.pair
    default, changed = Reading().models(pair), Reading(**changes).models(pair)
    assert getattr(changed["impact"], field) == value
    assert changed["impact"] == dataclasses.replace(default["impact"], **{field: getattr(changed["impact"], field)})
    assert changed["impact-free"] == default["impact-free"]
    assert Reading(**changes).label == ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in changes.items())


def test_excitation_start_and_peak_readings():
    """friction and stiffness shape the excitation of both models; the start state picks the
    initial state; the peak reading (Table 5's) leaves both models as they are; K = pair
    calibrates the restitution anew (e = 0.955 for Table 1)."""
    from geardyn.dynamics.readings import Reading

    pair = SQUARE.pair
    models = Reading(friction=False, stiffness="square").models(pair)
    assert models["impact"].excitation == models["impact-free"].excitation == MeshExcitation(
        pair=pair, stiffness=StiffnessModel.SQUARE, friction=False)
    assert Reading(peak="pulse").models(pair) == Reading().models(pair)
    p = DimensionlessParameters(load=0.3, omega=1.2, damping=0.1, error=0.1)
    model = Reading().models(pair)["impact"]
    assert Reading(start="contact").start_state(model, p) == start_point(model, p, StartState.CONTACT)
    assert Reading().start_state(model, p) == (0.0, 0.0)
    assert Reading().restitution(pair) == pytest.approx(0.955, abs=5e-4)              # K pair, the default
    assert Reading(impact_stiffness="mesh").restitution(pair) == pytest.approx(0.555, abs=5e-4)
    assert Reading().parameters(pair, load=0.1, omega=1.0, damping=0.1, error=0.2).backlash == 1.0


def test_the_pulses_reading_is_its_word():
    """``pulses`` given by its word or as a ``Pulses`` is one reading; its record and label hold the word."""
    from geardyn.dynamics.readings import Reading

    off = Reading(pulses="off")
    assert off.pulses is Pulses.OFF and off == Reading(pulses=Pulses.OFF) and Reading().pulses is Pulses.REFERENCE
    assert type(off.record()["pulses"]) is str and off.record()["pulses"] == "off" and off.label == "pulses off"
    assert [p.pulse_time for p in Pulses] == [PulseTime.REFERENCE, PulseTime.MODEL, None]


@pytest.mark.parametrize("changes, field", [({"impact_stiffness": "palmgren"}, "impact_stiffness"),
                                            ({"pulses": "sometimes"}, "pulses"), ({"friction": 1}, "friction"),
                                            ({"boundary_restitution": 1.5}, "boundary_restitution"),
                                            ({"peak": "highest"}, "peak"), ({"start": "moving"}, "start"),
                                            ({"damping_in_backlash": "off"}, "damping_in_backlash"),
                                            ({"consecutive": "impacts"}, "consecutive")])
def test_a_reading_refuses_what_it_cannot_be(changes, field):
    from geardyn.dynamics.readings import Reading

    with pytest.raises(InvalidParameter) as info:
        Reading(**changes)
    assert info.value.field == field
