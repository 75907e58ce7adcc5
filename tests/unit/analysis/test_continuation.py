"""Pseudo-arclength continuation of periodic orbits with located bifurcations
(geardyn.analysis.continuation, issue 13).

References:
- The damped linear oscillator (tests/unit/analysis/test_orbits.py): along omega every point
  of the branch is the analytic orbit D + F + Re(X e^(i w t)), X = eps w^2 / (1 - w^2 + i xi w),
  always stable, no bifurcation.
- Consistency with the sweeps: on Case 2 with the force law and shared damping, a sweep of
  the damping (41 values over [0.1, 0.6], measured) goes from period-1 to period-2 between
  xi = 0.2125 and 0.225; the continued period-1 branch locates the period-doubling inside
  that bracket, with a multiplier at -1 there. Before it, the branch folds twice (an S: a
  stable, an unstable and a stable part coexist between the folds, measured xi 0.4204 and
  0.4458); at each fold a multiplier is +1 and the parameter turns back.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from geardyn.analysis.continuation import ContinuationSettings, continuation
from geardyn.analysis.orbits import periodic_orbit
from geardyn.dynamics.models import (
    ImpactFreeModel,
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
)
from geardyn.dynamics.readings import ARGUED
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


def test_the_linear_oscillator_branch_is_the_analytic_orbit():
    model = ImpactModel(MeshExcitation(stiffness=StiffnessModel.SQUARE, stiffness_ratio=1.0, friction=False),
                        switching=False, damping_rule="uniform")
    p = DimensionlessParameters(load=5.0, omega=0.8, damping=0.3, error=0.12)
    branch = continuation(model, p, "omega", 0.8, 1.4, x0=(6.0, 0.0))
    w = branch.values
    assert w[0] == 0.8 and w[-1] >= 1.4 and np.all(np.diff(w) > 0)
    forced = p.error * w**2 / (1 - w**2 + 1j * p.damping * w)
    np.testing.assert_allclose(branch.points, np.column_stack([p.backlash + p.load + forced.real, -w * forced.imag]),
                               rtol=0, atol=1e-9)
    assert branch.stable.all() and branch.bifurcations == []


MODEL = ARGUED.models(table1_pair())["impact"]
CASE2 = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)


def test_the_period_doubling_lies_inside_the_sweeps_bracket():
    branch = continuation(MODEL, CASE2, "damping", 0.3, 0.2)
    assert [b.kind for b in branch.bifurcations] == ["period-doubling"] and branch.end.startswith("left")
    pd = branch.bifurcations[0]
    assert 0.2125 < pd.value < 0.225
    orbit = periodic_orbit(MODEL, dataclasses.replace(CASE2, damping=pd.value), x0=pd.point)
    assert orbit.converged and abs(orbit.multipliers[0] + 1.0) < 1e-5
    assert branch.stable[branch.values > pd.value].all() and not branch.stable[branch.values < pd.value].any()


def test_the_branch_folds_where_a_multiplier_is_one_and_turns_back():
    """From xi = 0.4 up: the stable branch folds at xi = 0.4464 (measured) and comes back
    unstable; the multiplier through +1 is located there."""
    branch = continuation(MODEL, CASE2, "damping", 0.4, 0.5)
    folds = [b for b in branch.bifurcations if b.kind == "fold"]
    assert len(folds) == 1 and folds[0].value == pytest.approx(0.4464, abs=1e-3)
    top = int(np.argmax(branch.values))
    assert branch.values[top] <= folds[0].value + 1e-6 and branch.values[-1] < branch.values[top]
    assert branch.stable[:top].all() and not branch.stable[top + 2:].any()
    orbit = periodic_orbit(MODEL, dataclasses.replace(CASE2, damping=folds[0].value), x0=folds[0].point)
    assert abs(orbit.multipliers[0] - 1.0) < 1e-2


def test_a_change_of_the_impact_sequence_is_located_and_passed():
    """From xi = 0.5 down the stable branch meets, at xi = 0.37687 (measured, with the annulus
    coupling of docs/model.md 4.4; 0.43615 with the former half-plane one), the point where
    the force law's impact turns from an entry into a rebound (F_max passes F_d): the map is
    discontinuous there, the step collapses, and beyond it the orbit that rebounds is
    unstable (a multiplier 1.93). Before issue 13's passes the branch ended there."""
    branch = continuation(MODEL, CASE2, "damping", 0.5, 0.2)
    (change,) = branch.bifurcations
    assert change.kind == "impact-sequence change" and change.value == pytest.approx(0.37687, abs=1e-4)
    assert change.stable_before and not change.stable_after and branch.passes >= 1
    assert branch.stable[branch.values > change.value].all() and not branch.stable[branch.values < change.value].any()
    before = periodic_orbit(MODEL, dataclasses.replace(CASE2, damping=change.value + 1e-6), x0=change.point)
    after = periodic_orbit(MODEL, dataclasses.replace(CASE2, damping=change.value - 1e-6), x0=branch.points[-1])
    assert before.converged and after.converged and before.signature != after.signature


def test_continuation_refuses_what_it_cannot_do():
    model = ARGUED.models(table1_pair())["impact"]
    p = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
    for kwargs, field in (({"vary": "speed"}, "vary"), ({"stop": 0.5}, "stop"), ({"start": float("nan")}, "start"),
                          ({"start": True}, "start")):
        args = {"vary": "damping", "start": 0.5, "stop": 0.4, **kwargs}
        with pytest.raises(InvalidParameter) as info:
            continuation(model, p, args.pop("vary"), args.pop("start"), args.pop("stop"))
        assert info.value.field == field


@pytest.mark.parametrize("settings, field", [
    ({"step": -0.01}, "step"), ({"step": float("nan")}, "step"), ({"step": True}, "step"), ({"tol": 0.0}, "tol"),
    ({"locate_tol": -1e-8}, "locate_tol"), ({"max_points": 1}, "max_points"), ({"max_points": 2.5}, "max_points"),
    ({"corrector_iterations": 0}, "corrector_iterations"), ({"growth": float("inf")}, "growth"),
    ({"max_step": 0}, "max_step"), ({"min_step": "1e-7"}, "min_step"),
])
def test_settings_refuse_what_cannot_be_a_setting(settings, field):
    with pytest.raises(InvalidParameter) as info:
        ContinuationSettings(**settings)
    assert info.value.field == field


def test_the_default_settings_are_the_documented_numbers():
    assert ContinuationSettings() == ContinuationSettings(step=None, growth=1.5, max_step=0.05, min_step=1e-7,
                                                          max_points=2000, tol=1e-10, corrector_iterations=10,
                                                          locate_tol=1e-8)


class _Focus:
    """x -> c + r(p) R(theta) (x - c), r = 0.9 + p: a fixed point c whose complex pair of
    multipliers r e^(+-i theta) leaves the unit circle at p = 0.1 (Neimark-Sacker)."""

    period = 1
    centre = np.array([0.3, -0.2])

    def __call__(self, x, p):
        from geardyn.analysis.orbits import MapPoint
        from geardyn.dynamics.codes import Status

        a = (0.9 + p) * np.array([[np.cos(1.0), -np.sin(1.0)], [np.sin(1.0), np.cos(1.0)]])
        return MapPoint(self.centre + a @ (np.asarray(x) - self.centre), a, Status.OK)


def test_a_complex_pair_through_the_unit_circle_is_a_neimark_sacker_bifurcation():
    from geardyn.analysis.continuation import follow

    branch = follow(_Focus(), "p", -0.2, 0.3, np.zeros(2), ContinuationSettings(step=0.01))
    (ns,) = branch.bifurcations
    assert ns.kind == "Neimark-Sacker" and ns.value == pytest.approx(0.1, abs=1e-8)
    np.testing.assert_allclose(branch.points, np.tile(_Focus.centre, (branch.values.size, 1)), atol=1e-10)
    assert branch.stable[branch.values < 0.1].all() and not branch.stable[branch.values > 0.1].any()


#: The impact-free model before issue 23 (the potential-energy stiffness, no friction factor, the damping in the
#: backlash) on the stiffness without the adjacent-tooth coupling: the cascade below was measured on it.
CASCADE_MODEL = ImpactFreeModel(MeshExcitation(stiffness=StiffnessModel.TVMS, coupling=False, friction=False),
                                damping_in_backlash=True)


def test_the_cascade_is_followed_from_period_one_to_eight():
    """The impact-free model at Table 7's parameters (F 0.1, xi 0.15, eps 0.2) over omega,
    on the stiffness without the adjacent-tooth coupling: the period-1 orbit doubles at
    0.79637, the doubled orbit at 0.86063, the period-4 one at 0.88381 (measured), each
    branch switched onto at its parent's doubling; at every located doubling the orbit of
    that period has a multiplier at -1, and the doublings come closer (the cascade's
    intervals shrink). With the coupling the cascade is cut by a grazing of the period-4
    orbit (doublings at 0.79687 and 0.88781, grazing at 0.89549), so this test of the
    switching onto doubled branches uses the stiffness on which the cascade is clean. Measured
    on the impact-free model before issue 23 (``CASCADE_MODEL``: damping in the backlash, no
    friction factor)."""
    from geardyn.analysis.continuation import cascade
    from geardyn.analysis.orbits import GearMap, shoot

    model, base = CASCADE_MODEL, DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2)
    branches = cascade(model, base, "omega", 0.7, 0.9, max_period=8)
    assert {b.period for b in branches} == {1, 2, 4, 8}
    assert all(b.parent == b.period // 2 for b in branches if b.period > 1)
    first = {}
    for b in branches:
        for pd in (f for f in b.bifurcations if f.kind == "period-doubling"):
            first[b.period] = min(first.get(b.period, math.inf), pd.value)
            orbit = shoot(GearMap(model, base, "omega", b.period), np.array(pd.point), pd.value)
            assert orbit.converged and np.min(np.abs(orbit.multipliers + 1.0)) < 1e-5
    assert [first[k] for k in (1, 2, 4)] == pytest.approx([0.79637, 0.86063, 0.88381], abs=1e-5)
    assert first[2] - first[1] > first[4] - first[2] > first[8] - first[4] > 0
