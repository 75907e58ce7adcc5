"""A transition of a sweep located between its two grid values: by continuation of the
periodic orbits on either side, or by bisection of the sweep itself.

By continuation (:func:`window_branches`, :func:`by_continuation`): every window of
consecutive sweep values with one period k (up to ``MAX_PERIOD``) seeds the period-k orbit at
its middle value from the sweep's Poincare point, continued both ways to the grid values just
beyond the window (:func:`~geardyn.analysis.continuation.follow`). A transition takes the
value of a located bifurcation of a kind that can stand for it (``STANDS_FOR``) inside its
grid bracket, the nearest where there are several; where no branch reaches it, none.

By bisection (:func:`locate`): a transition of :func:`~geardyn.analysis.sweep.transitions`
lies between two neighbouring values of the sweep whose attractors differ in the feature of
its kind: the period, the boundary impacts per cycle, the zone of the boundary impacts, or
(a jump) the position of the attractor. Each bisection step runs the value in the middle
exactly as the sweep ran its values (the same start, periods and tolerances) and keeps the
half whose ends still differ, until the bracket is narrower than the tolerance. This assumes one change inside
the bracket; where the middle shows a third state (a window narrower than the grid), the
bisection stops there and says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.bifurcations import NON_SMOOTH_KINDS, Bifurcation, BifurcationKind
from geardyn.analysis.continuation import Branch, ContinuationSettings, follow
from geardyn.analysis.orbits import GearMap
from geardyn.analysis.sweep import PERIOD_KINDS, SweepResult, impact_zone, sweep
from geardyn.dynamics.simulate import Model
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter

#: The longest period whose windows are continued, and the most points of each branch.
MAX_PERIOD = 8
WINDOW_POINTS = 400
_WINDOW = ContinuationSettings(max_points=WINDOW_POINTS)
_DOUBLING = frozenset({BifurcationKind.PERIOD_DOUBLING})
_CHANGES = frozenset({BifurcationKind.FOLD, BifurcationKind.PERIOD_DOUBLING, *NON_SMOOTH_KINDS})
#: Which located bifurcations can stand for a sweep transition of each kind.
STANDS_FOR = {"period-doubling": _DOUBLING, "inverse period-doubling": _DOUBLING,
              "to non-periodic": _CHANGES, "to periodic": _CHANGES, "period change": _CHANGES,
              "jump": frozenset({BifurcationKind.FOLD, *NON_SMOOTH_KINDS}),
              "boundary impacts per cycle": frozenset(NON_SMOOTH_KINDS),
              "boundary impact zone": frozenset(NON_SMOOTH_KINDS)}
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


def _windows(result: SweepResult) -> list[tuple[int, int]]:
    """The windows of one period, as (first, last) indices into the sorted values."""
    period = result.period[np.argsort(result.values)]
    out, start = [], 0
    while start < len(period):
        stop = start
        while stop + 1 < len(period) and period[stop + 1] == period[start]:
            stop += 1
        out.append((start, stop))
        start = stop + 1
    return out


def _window_branches(model: Model, base: DimensionlessParameters, result: SweepResult, window: tuple[int, int],
                     max_period: int) -> list[Branch]:
    """The period-k orbit of one window seeded at its middle value from the sweep's Poincare
    point and continued both ways to the grid values just beyond it (none for a window
    without a period, or with one above ``max_period``); for an even k each branch ends where
    it rejoins the period-k/2 orbit (the period-doubling of that orbit, a fold of its own)."""
    order = np.argsort(result.values)
    values = result.values[order]
    start, stop = window
    k = int(result.period[order[start]])
    if not 1 <= k <= max_period:
        return []
    middle = (start + stop) // 2
    seed = float(values[middle])
    x0 = np.asarray(result.poincare[order[middle]][0], dtype=float)
    bounds = (float(values[max(start - 1, 0)]), float(values[min(stop + 1, len(values) - 1)]))
    fmap = GearMap(model, base, result.vary, k)
    parent = GearMap(model, base, result.vary, k // 2) if k % 2 == 0 else None
    branches = []
    for end in bounds:
        if end == seed:
            continue
        try:
            branches.append(follow(fmap, result.vary, seed, end, x0, _WINDOW, bounds, parent))
        except InvalidParameter:
            break                                   # the sweep's point is not on a period-k orbit here
    return branches


def window_branches(model: Model, base: DimensionlessParameters, result: SweepResult,
                    max_period: int = MAX_PERIOD) -> list[Branch]:
    """The branches continued from every window of one period k <= ``max_period`` of the
    sweep ``result``, each from the middle of its window to the grid values just beyond it."""
    return [b for w in _windows(result) for b in _window_branches(model, base, result, w, max_period)]


def adjacent_branches(model: Model, base: DimensionlessParameters, result: SweepResult, transition: dict,
                      max_period: int = MAX_PERIOD) -> list[Branch]:
    """The branches of the two windows on either side of ``transition`` alone (see
    :func:`window_branches`): what :func:`by_continuation` needs for one transition."""
    values = np.sort(result.values)
    below = int(np.searchsorted(values, transition["value"])) - 1
    return [b for w in _windows(result) if w[0] <= below + 1 and w[1] >= below
            for b in _window_branches(model, base, result, w, max_period)]


def by_continuation(result: SweepResult, transition: dict, branches: list[Branch]) -> Bifurcation | None:
    """The located bifurcation that stands for ``transition`` (one of ``transitions(result)``):
    of a kind of ``STANDS_FOR``, inside the transition's grid bracket, the nearest to it. A
    branch that rejoins its period-k/2 orbit gives that orbit's period-doubling there."""
    values = np.sort(result.values)
    value = transition["value"]
    low, high = float(values[values < value].max()), float(values[values > value].min())
    kinds = STANDS_FOR[transition["kind"]]
    located = [b for branch in branches for b in branch.bifurcations] + [
        Bifurcation(branch.rejoins, BifurcationKind.PERIOD_DOUBLING, branch.parent, tuple(map(float, branch.points[-1])))
        for branch in branches if branch.rejoins is not None]
    found = [b for b in located if b.kind in kinds and low <= b.value <= high]
    return min(found, key=lambda b: abs(b.value - value)) if found else None
