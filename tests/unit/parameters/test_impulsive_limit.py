"""Where an impact is an impact: the impulsive approximation against the resolved contact on
an oscillator whose answer is known, which sets ``parameters.impacts.IMPULSIVE_LIMIT``.

The oscillator: a unit mass on a unit spring (natural period T0 = 2 pi) whose equilibrium
touches a stop at x = 0. Taken as impulsive, every impact at the stop reverses the velocity
at once and the motion repeats every half period, pi (the free half swing of a linear
oscillator does not depend on its amplitude). With the resolved contact, the Hertz line
contact F = K (-x)^(10/9) (Lankarani-Nikravesh hysteresis for the restitution e, the law of
the energy method, paper 3.2) acts while x < 0 beside the spring, so each cycle lasts pi plus
the contact time: the two part by the impact duration over pi, i.e. twice the impact's
share of the natural period. A 5 % difference of period is where they part: twice the
limit 0.025. The cycle is integrated here with scipy's solve_ivp (an independent check);
the impact duration beside it is geardyn's integration of the contact law alone
(:func:`geardyn.physics.impact.energy_impact_history`; the energy method's closed form,
which Tables 2-5 print, is 3 % shorter for n = 10/9)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from geardyn.parameters.impacts import IMPULSIVE_LIMIT, ImpactTimescales
from geardyn.physics.contact import ContactLaw
from geardyn.physics.impact import energy_impact_history

T0 = 2.0 * math.pi
V = 1.0            # the approach velocity (m/s, unit mass and spring)


def _law(share: float, restitution: float) -> ContactLaw:
    """The Hertz line contact whose impact at V lasts ``share`` of T0 (its duration scales
    as K^(-1/(n+1)) at a given mass and velocity)."""
    n = 10.0 / 9.0
    unit = law_time(ContactLaw(1.0, n, restitution))
    return ContactLaw((unit / (share * T0)) ** (n + 1.0), n, restitution)


def _resolved_cycle(law: ContactLaw) -> float:
    """The time from one exit of the contact to the next of the oscillator with the resolved
    contact (solve_ivp, DOP853 at rtol 1e-11), starting at the exit with velocity V."""
    n, k, e = law.exponent, law.stiffness, law.restitution
    chi = 3.0 * (1.0 - e * e) / 4.0                          # Lankarani-Nikravesh, v0 = V

    def rhs(_, y):
        x, v = y
        contact = k * (-x) ** n * (1.0 + chi * (-v) / V) if x < 0.0 else 0.0
        return [v, -x + contact]

    def exit_(_, y):
        return y[0]

    exit_.direction = 1.0
    # skip the start, which sits on the exit: the second upward crossing of x = 0 closes the cycle
    sol = solve_ivp(rhs, (1e-9, 4.0 * T0), [V * 1e-9, V], method="DOP853", rtol=1e-11, atol=1e-14,
                    events=exit_, max_step=min(0.05, law_time(law) / 50.0))
    return float(sol.t_events[0][0])


def law_time(law: ContactLaw) -> float:
    """The duration of the impact of the contact law alone at V (unit mass)."""
    return energy_impact_history(law, 1.0, V, samples=4000).result.duration


@pytest.mark.parametrize("restitution", [1.0, 0.9])
@pytest.mark.parametrize("share", [0.005, 0.0125, IMPULSIVE_LIMIT, 0.05, 0.1])
def test_the_resolved_cycle_outlasts_the_impulsive_one_by_the_impact(share, restitution):
    law = _law(share, restitution)
    assert law_time(law) == pytest.approx(share * T0, rel=1e-6)
    cycle = _resolved_cycle(law)
    # the impulsive cycle is pi; the resolved one adds the contact time, which the spring
    # beside the contact shortens a little (it stiffens the contact) but never lengthens
    assert pi_plus(share * T0 * 0.97) <= cycle <= pi_plus(share * T0 * 1.0001)


def pi_plus(duration: float) -> float:
    return math.pi + duration


def test_the_two_part_at_the_limit():
    # the relative difference of the cycle, (resolved - pi) / pi, crosses 5 % at the limit
    differences = {share: (_resolved_cycle(_law(share, 1.0)) - math.pi) / math.pi
                   for share in (IMPULSIVE_LIMIT / 2.0, IMPULSIVE_LIMIT, 2.0 * IMPULSIVE_LIMIT)}
    assert differences[IMPULSIVE_LIMIT / 2.0] < 0.026
    assert 0.047 < differences[IMPULSIVE_LIMIT] <= 0.05
    assert differences[2.0 * IMPULSIVE_LIMIT] > 0.095


def test_timescales_call_an_impact_impulsive_up_to_the_limit_only():
    natural = 100e-6
    at_limit = ImpactTimescales({"a": IMPULSIVE_LIMIT * natural, "b": 1e-7}, natural, 1e-3)
    beyond = ImpactTimescales({"a": 1e-7, "b": IMPULSIVE_LIMIT * natural * 1.001}, natural, 1e-3)
    assert at_limit.impulsive and not beyond.impulsive
    record = beyond.record()
    assert record["over_natural_period"]["b"] == pytest.approx(IMPULSIVE_LIMIT * 1.001, rel=1e-12)
    assert record["over_mesh_period"]["a"] == pytest.approx(1e-4, rel=1e-12)
    assert record["natural_period_us"] == pytest.approx(100.0) and record["mesh_period_us"] == pytest.approx(1000.0)
    assert record["impulsive"] is False and record["impulsive_limit"] == IMPULSIVE_LIMIT
    assert np.isclose(record["over_natural_period"]["a"], 1e-3)
