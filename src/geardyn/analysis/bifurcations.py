"""The bifurcations that a continuation locates on a branch of periodic orbits
(:mod:`geardyn.analysis.continuation`): their kinds, the record of a located one, and their
location by bisection between two points of the branch.

Smooth bifurcations are told by the Floquet multipliers that cross the unit circle (a test
function of M changes sign: :func:`test_functions`), non-smooth (discontinuity-induced)
ones by a change of the orbit's impact signature
(:func:`~geardyn.analysis.orbits.impact_signature`). The locating functions work on the
continuation's problem (its map ``fmap``, ``evaluate``, ``orbit``, ``correct`` and
``settings``).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.orbits import MapPoint, multipliers


class BifurcationKind(enum.StrEnum):
    """What happens at a located bifurcation. Smooth: ``PERIOD_DOUBLING`` (a multiplier
    through -1), ``FOLD`` (through +1), ``NEIMARK_SACKER`` (a complex pair through the unit
    circle). Non-smooth: ``GRAZING`` (an impact appears or vanishes with a vanishing approach
    speed, or a crossing of x = +-D appears), ``IMPACT_COUNT_CHANGE`` (an impact appears at a
    finite speed: a discontinuous map), ``IMPACT_SEQUENCE_CHANGE`` (the number of impacts
    stays and an outcome changes). The values are the words records and files hold."""

    PERIOD_DOUBLING = "period-doubling"
    FOLD = "fold"
    NEIMARK_SACKER = "Neimark-Sacker"
    GRAZING = "grazing"
    IMPACT_COUNT_CHANGE = "impact-count change"
    IMPACT_SEQUENCE_CHANGE = "impact-sequence change"


#: The smooth kinds, by the multipliers that cross the unit circle (-1, +1, a complex pair),
#: and those of them located in the parameter itself (the branch does not turn there).
SMOOTH_KINDS = (BifurcationKind.PERIOD_DOUBLING, BifurcationKind.FOLD, BifurcationKind.NEIMARK_SACKER)
IN_PARAMETER = frozenset({BifurcationKind.PERIOD_DOUBLING, BifurcationKind.NEIMARK_SACKER})
#: The discontinuity-induced kinds, where the orbit's signature changes.
NON_SMOOTH_KINDS = (BifurcationKind.GRAZING, BifurcationKind.IMPACT_COUNT_CHANGE,
                    BifurcationKind.IMPACT_SEQUENCE_CHANGE)
#: An impact appears at a grazing when its approach speed is below this share of the orbit's fastest.
GRAZING_SPEED = 0.01
#: The most bisection steps of a location (the bracket halves each step: 2^-100 of any range).
MAX_BISECTIONS = 100


@dataclass(frozen=True)
class Bifurcation:
    """A located bifurcation: the parameter ``value``, its ``kind`` (a
    :class:`BifurcationKind` or its value), the orbit's ``period`` and ``point`` there; for a
    non-smooth one whether the orbit is ``stable`` on the side it came from and on the side
    it goes to (``stable_after``; None for smooth ones)."""

    value: float
    kind: BifurcationKind
    period: int
    point: tuple[float, float]
    stable_before: bool | None = None
    stable_after: bool | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", BifurcationKind(self.kind))

    def record(self) -> dict:
        return {"value": self.value, "kind": self.kind.value, "period": self.period, "point": list(self.point),
                "stable_before": self.stable_before, "stable_after": self.stable_after}


def test_functions(m: np.ndarray) -> dict[BifurcationKind, float]:
    """The test function of each of ``SMOOTH_KINDS`` at the monodromy ``m``: det(M + I),
    det(M - I), and det M - 1 = |mu|^2 - 1 while the multipliers are a complex pair (NaN
    otherwise: no sign change)."""
    det, trace = float(np.linalg.det(m)), float(np.trace(m))
    return {BifurcationKind.PERIOD_DOUBLING: det + trace + 1.0, BifurcationKind.FOLD: det - trace + 1.0,
            BifurcationKind.NEIMARK_SACKER: det - 1.0 if trace**2 < 4.0 * det else math.nan}


def _stable(m: np.ndarray) -> bool:
    return bool(np.all(np.abs(multipliers(m)) < 1.0))


def locate_crossing(problem, a: np.ndarray, b: np.ndarray, kind: BifurcationKind, test_a: float) -> Bifurcation:
    """The smooth bifurcation ``kind`` between the branch points ``a`` and ``b`` (u = (x, v, p);
    ``test_a`` its test function at ``a``), by bisection to the settings' ``locate_tol``. A
    period-doubling or Neimark-Sacker bifurcation is bisected in the parameter itself (the
    branch passes it without turning: each middle is an orbit found from the interpolated
    point); a fold, where the parameter turns back, along the secant of the branch, each
    middle corrected onto the branch across it (the bracket in the parameter for the first,
    in (x, v, p) for a fold). Where a correction fails the bracket stops there."""
    lo, hi = a.copy(), b.copy()
    width = (lambda: abs(hi[2] - lo[2])) if kind in IN_PARAMETER else (lambda: float(np.linalg.norm(hi - lo)))
    for _ in range(MAX_BISECTIONS):
        if width() <= problem.settings.locate_tol:
            break
        guess = 0.5 * (lo + hi)
        if kind in IN_PARAMETER:
            orbit = problem.orbit(guess[:2], float(guess[2]))
            ok = orbit is not None and orbit.converged
            mid, m = (np.array([*orbit.point, guess[2]]), orbit.monodromy) if ok else (guess, None)
        else:
            chord = hi - lo
            mid, point, ok, _ = problem.correct(guess, chord / np.linalg.norm(chord))
            m = point.jacobian
            ok = ok and np.linalg.norm(mid - guess) <= np.linalg.norm(chord)     # still this piece of the branch
        if not ok:
            break
        if test_functions(m)[kind] * test_a > 0.0:
            lo = mid
        else:
            hi = mid
    here = 0.5 * (lo + hi)
    return Bifurcation(value=float(here[2]), kind=kind, period=problem.fmap.period,
                       point=(float(here[0]), float(here[1])))


def locate_change(problem, a: np.ndarray, at_a: MapPoint, b: np.ndarray, at_b: MapPoint) -> Bifurcation:
    """The non-smooth bifurcation where the impact sequence of the branch point ``a`` (map
    point ``at_a``) turns into that of ``b``, by bisection in the parameter to the settings'
    ``locate_tol``: each middle is the orbit found from the nearer side's point, kept on the
    side whose sequence it has (an orbit not found counts for ``b``'s side)."""
    lo, hi, at_lo, at_hi = a.copy(), b.copy(), at_a, at_b
    for _ in range(MAX_BISECTIONS):
        if abs(hi[2] - lo[2]) <= problem.settings.locate_tol:
            break
        p = 0.5 * (lo[2] + hi[2])
        orbit = problem.orbit(lo[:2], p)
        if orbit is not None and orbit.converged and orbit.signature == at_a.signature:
            lo = np.array([*orbit.point, p])
            _, at_lo = problem.evaluate(lo)
            continue
        orbit = problem.orbit(hi[:2], p)
        if orbit is None or not orbit.converged:
            break
        hi = np.array([*orbit.point, p])
        _, at_hi = problem.evaluate(hi)
    kind = _change_kind(at_lo, at_hi)
    return Bifurcation(value=float(0.5 * (lo[2] + hi[2])), kind=kind, period=problem.fmap.period,
                       point=(float(lo[0]), float(lo[1])), stable_before=_stable(at_lo.jacobian),
                       stable_after=_stable(at_hi.jacobian))


def _change_kind(one: MapPoint, other: MapPoint) -> BifurcationKind:
    """Which of ``NON_SMOOTH_KINDS`` turns the signature of ``one`` into ``other``'s: a change
    of the kinks alone is a grazing (a crossing of x = +-D of a continuous flow can only
    appear tangentially)."""
    (impacts, kinks), (impacts_other, kinks_other) = one.signature, other.signature
    if impacts == impacts_other and kinks != kinks_other:
        return BifurcationKind.GRAZING
    if len(impacts) == len(impacts_other):
        return BifurcationKind.IMPACT_SEQUENCE_CHANGE
    more = one if len(impacts) > len(impacts_other) else other
    speeds = more.approach
    grazing = speeds.size > 0 and speeds.min() < GRAZING_SPEED * speeds.max()
    return BifurcationKind.GRAZING if grazing else BifurcationKind.IMPACT_COUNT_CHANGE
