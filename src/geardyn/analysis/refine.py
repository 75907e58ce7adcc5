"""A transition of a sweep located between its two grid values by bisection.

A transition of :func:`~geardyn.analysis.sweep.transitions` lies between two neighbouring
values of the sweep whose attractors differ in the feature of its kind: the period, the
boundary impacts per cycle, the zone of the boundary impacts, or (a jump) the position of
the attractor. Each bisection step runs the value in the middle exactly as the sweep ran
its values (the same start, periods and tolerances) and keeps the half whose ends still
differ, until the bracket is narrower than the tolerance. This assumes one change inside
the bracket; where the middle shows a third state (a window narrower than the grid), the
bisection stops there and says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.sweep import PERIOD_KINDS, SweepResult, impact_zone, sweep
from geardyn.dynamics.simulate import Model
from geardyn.parameters.dimensionless import DimensionlessParameters

#: The kinds whose two sides differ in a discrete feature (a jump's side is the nearer position).
DISCRETE_KINDS = PERIOD_KINDS | {"boundary impacts per cycle", "boundary impact zone"}


@dataclass(frozen=True)
class Located:
    """A refined transition: ``value`` the middle of the final bracket [``low``, ``high``],
    ``steps`` the bisection steps run, ``exact`` False when a third state stopped them."""

    value: float
    low: float
    high: float
    steps: int
    exact: bool


def _feature(r: SweepResult, kind: str):
    """What distinguishes the two sides of a transition of ``kind`` at the single value of ``r``."""
    if kind in PERIOD_KINDS:
        return int(r.period[0])
    if kind == "boundary impacts per cycle":
        return round(float(r.impacts_per_period[0]) * max(int(r.period[0]), 1))
    if kind == "boundary impact zone":
        return impact_zone(float(r.double_zone_share[0]))
    return float(r.poincare[0][0, 0])


def locate(model: Model, base: DimensionlessParameters, result: SweepResult, transition: dict, transient: int,
           samples: int, tolerance: float = 1e-4, **options) -> Located:
    """Bisect ``transition`` (one of ``transitions(result)``) to a bracket narrower than
    ``tolerance`` (in the swept parameter); ``options`` as the sweep's (x0, integration)."""
    values = np.sort(result.values)
    value, kind = transition["value"], transition["kind"]
    low, high = float(values[values < value].max()), float(values[values > value].min())

    def run(v: float) -> SweepResult:
        return sweep(model, base, result.vary, [v], transient=transient, samples=samples, **options)[0]

    left, right = _feature(run(low), kind), _feature(run(high), kind)
    steps = 0
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        here = _feature(run(mid), kind)
        steps += 1
        if kind not in DISCRETE_KINDS:          # a jump
            if not all(math.isfinite(f) for f in (here, left, right)):
                return Located(mid, low, high, steps, False)
            near_left = abs(here - left) <= abs(here - right)
        elif here in (left, right) and left != right:
            near_left = here == left
        else:
            return Located(mid, low, high, steps, False)
        if near_left:
            low, left = mid, here
        else:
            high, right = mid, here
    return Located(0.5 * (low + high), low, high, steps, True)
