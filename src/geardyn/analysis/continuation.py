"""Pseudo-arclength continuation of periodic orbits in one parameter, with their bifurcations
located and the period-doubling cascade followed.

A k-periodic orbit solves G(x, p) = P^k(x; p) - x = 0 for a stroboscopic map
(:class:`~geardyn.analysis.orbits.StroboscopicMap`). Along the branch u = (x, v, p) each
step predicts u + ds t along the unit tangent t (the null vector of [M - I | dG/dp]) and
corrects by Newton on G(u) = 0 with t . (u - u_pred) = 0, the Jacobian
[[M - I, dG/dp], [t^T]] from the exact monodromy M at every iterate and dG/dp by a central
difference once per correction (a chord in p). The step grows after an easy correction and
is halved after a failed one, or after a correction that lands farther than one step from
its prediction (a jump to another piece of the branch).

Smooth bifurcations: between two points a test function changes sign: det(M + I) (a
multiplier through -1: period-doubling), det(M - I) (through +1: fold), det M - 1 while the
multipliers are a complex pair (the pair through the unit circle: Neimark-Sacker); each sign
change is located by bisection, to ``locate_tol`` in the parameter. In the gear maps the last
cannot happen (docs/model.md 8: |det M| < 1 with any damping or dissipative impact), in
other maps it can.

Non-smooth points: where a correction fails with the step below ``PASS_BELOW`` of the range,
the map is taken not to be smooth there, and the continuation tries to pass: an orbit a
little farther on (``PASS_STEPS``), from the last point or from its image under the map
there (an impact that crosses the section moves the section point from one side of the
impact to the other, and one application of the map carries it across). Where the
signature of the orbit (its impact sequence, :func:`~geardyn.analysis.orbits.impact_signature`,
and its crossings of x = +-D) differs on the two sides of a step or of a pass, the change is
located by bisection and reported: ``grazing`` where an impact appears or vanishes with a
vanishing approach speed, or a crossing appears; ``impact-count change`` where an impact
appears at a finite speed (a discontinuous map); ``impact-sequence change`` where the number
stays and an outcome changes (under the force law a rebound becomes an entry). Where no
orbit is found beyond and the step has shrunk to ``MIN_STEP``, the branch ends there and says
so (``Branch.end``).

Branch switching (:func:`cascade`): at a period-doubling of a period-k branch the period-2k
orbit is sought on either side, from the orbit's point displaced along the eigenvector of
the multiplier -1, and continued; so a cascade 1 -> 2 -> 4 -> 8 is followed to ``max_period``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.orbits import SHOOTING, GearMap, MapPoint, StroboscopicMap, multipliers, shoot
from geardyn.dynamics.simulate import Integration, Model, check_state
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter, check_count

#: The kinds of smooth bifurcation located (by the multipliers that cross the unit circle: -1,
#: +1, a complex pair) and the kinds bisected in the parameter itself (the branch does not turn).
KINDS = ("period-doubling", "fold", "Neimark-Sacker")
IN_PARAMETER = frozenset({"period-doubling", "Neimark-Sacker"})
#: The kinds of discontinuity-induced bifurcation, where the orbit's signature changes.
NON_SMOOTH_KINDS = ("grazing", "impact-count change", "impact-sequence change")
#: The arclength step below which a branch that finds no orbit beyond ends.
MIN_STEP = 1e-7
#: An impact appears at a grazing when its approach speed is below this share of the orbit's fastest.
GRAZING_SPEED = 0.01
#: The step, as a share of the parameter range, below which a failed correction tries a pass.
PASS_BELOW = 1e-4
#: The distances tried beyond a non-smooth point, as shares of the parameter range.
PASS_STEPS = (1e-6, 1e-5, 1e-4, 1e-3, 1e-2)
#: The most bisection steps of a location (the bracket halves each step: 2^-100 of any range).
MAX_BISECTIONS = 100
#: The most non-smooth points passed on one branch.
MAX_PASSES = 200


@dataclass(frozen=True)
class Bifurcation:
    """A located bifurcation: the parameter ``value``, its ``kind``, the orbit's ``period``
    and ``point`` there; for a non-smooth one whether the orbit is ``stable`` on the side it
    came from and on the side it goes to (``stable_after``; None for smooth ones)."""

    value: float
    kind: str
    period: int
    point: tuple[float, float]
    stable_before: bool | None = None
    stable_after: bool | None = None

    def record(self) -> dict:
        return {"value": self.value, "kind": self.kind, "period": self.period, "point": list(self.point),
                "stable_before": self.stable_before, "stable_after": self.stable_after}


@dataclass(frozen=True)
class Branch:
    """A continued branch: per point the parameter ``values``, the orbit ``points`` (n, 2),
    the Floquet ``multipliers`` (n, 2, complex) and ``stable``; the located ``bifurcations``;
    how it ``end``-ed; ``passes`` the non-smooth points it passed; ``parent`` the period of
    the branch it was switched from (None for the first) and the value where it ``rejoins``
    that branch (None if it does not)."""

    vary: str
    period: int
    values: np.ndarray
    points: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    bifurcations: list[Bifurcation]
    end: str
    passes: int = 0
    parent: int | None = None
    rejoins: float | None = None

    def record(self) -> dict:
        return {"vary": self.vary, "period": self.period, "values": self.values.tolist(),
                "points": self.points.tolist(),
                "multipliers": [[[float(m.real), float(m.imag)] for m in row] for row in self.multipliers],
                "stable": self.stable.tolist(), "bifurcations": [b.record() for b in self.bifurcations],
                "end": self.end, "passes": self.passes, "parent": self.parent, "rejoins": self.rejoins}


class _Problem:
    """G(u) = P^k(x; p) - x and its Jacobian for one map."""

    def __init__(self, fmap: StroboscopicMap, tol: float):
        self.fmap, self.tol = fmap, tol

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, MapPoint]:
        """G(u) and the map point at u = (x, v, p); G is NaN where the run failed or p left its range."""
        try:
            point = self.fmap(u[:2], float(u[2]))
        except InvalidParameter:
            point = MapPoint(np.full(2, np.nan), np.full((2, 2), np.nan), None)
        return (point.image - u[:2] if point.ok else np.full(2, np.nan)), point

    def jacobian(self, u: np.ndarray, m: np.ndarray, h: float = 1e-7) -> np.ndarray:
        """[M - I | dG/dp] (2, 3), dG/dp by a central difference of relative step ``h``."""
        dp = h * max(1.0, abs(u[2]))
        plus, _ = self.evaluate(np.array([u[0], u[1], u[2] + dp]))
        minus, _ = self.evaluate(np.array([u[0], u[1], u[2] - dp]))
        return np.column_stack([m - np.eye(2), (plus - minus) / (2 * dp)])

    def orbit(self, x: np.ndarray, p: float):
        """The fixed point near ``x`` at ``p`` (:func:`~geardyn.analysis.orbits.shoot`)."""
        try:
            return shoot(self.fmap, x, p, tol=self.tol)
        except InvalidParameter:
            return None


def _tangent(jac: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
    """The unit null vector of the (2, 3) Jacobian, oriented along ``previous`` (or +p)."""
    t = np.cross(jac[0], jac[1])
    t /= np.linalg.norm(t)
    ref = previous if previous is not None else np.array([0.0, 0.0, 1.0])
    return t if float(t @ ref) >= 0.0 else -t


def _correct(problem: _Problem, guess: np.ndarray, t: np.ndarray, iterations: int = 10):
    """Newton on (G(u), t . (u - guess)) = 0 from ``guess``, the exact M at every iterate and
    dG/dp from the first (a chord in p); (u, map point, converged, the last [M - I | dG/dp])."""
    tol = problem.tol
    u = guess.copy()
    dgdp, previous = None, math.inf
    for _ in range(iterations):
        g, point = problem.evaluate(u)
        size = float(np.linalg.norm(g))
        if not math.isfinite(size) or size > 2.0 * previous:
            return u, point, False, None
        if dgdp is None:
            dgdp = problem.jacobian(u, point.jacobian)[:, 2]
        jac = np.column_stack([point.jacobian - np.eye(2), dgdp])
        if size <= tol * (1.0 + np.linalg.norm(u[:2])) and abs(float(t @ (u - guess))) <= tol:
            return u, point, True, jac
        try:
            u = u - np.linalg.solve(np.vstack([jac, t]), np.concatenate([g, [float(t @ (u - guess))]]))
        except np.linalg.LinAlgError:
            return u, point, False, None
        previous = size
    g, point = problem.evaluate(u)
    ok = bool(np.all(np.isfinite(g)) and np.linalg.norm(g) <= tol * (1.0 + np.linalg.norm(u[:2])))
    return u, point, ok, None if not ok else np.column_stack([point.jacobian - np.eye(2), dgdp])


def _tests(m: np.ndarray) -> dict[str, float]:
    """The test function of each of ``KINDS``: det(M + I), det(M - I), and det M - 1 =
    |mu|^2 - 1 while the multipliers are a complex pair (NaN otherwise: no sign change)."""
    det, trace = float(np.linalg.det(m)), float(np.trace(m))
    return {"period-doubling": det + trace + 1.0, "fold": det - trace + 1.0,
            "Neimark-Sacker": det - 1.0 if trace**2 < 4.0 * det else math.nan}


def _stable(m: np.ndarray) -> bool:
    return bool(np.all(np.abs(multipliers(m)) < 1.0))


def _check_range(vary: str, start: float, stop: float, step: float | None, max_points: int) -> int:
    if vary not in {f.name for f in dataclasses.fields(DimensionlessParameters)}:
        raise InvalidParameter("vary", f"must be a field of DimensionlessParameters, got {vary!r}")
    for name, value in (("start", start), ("stop", stop), ("step", 1.0 if step is None else step)):
        if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise InvalidParameter(name, f"must be a finite number, got {value!r}")
    if step is not None and not step > 0.0:
        raise InvalidParameter("step", f"must be positive, got {step!r}")
    if start == stop:
        raise InvalidParameter("stop", "must differ from start")
    return check_count("max_points", max_points, 2, 10**6)


def continuation(model: Model, base: DimensionlessParameters, vary: str, start: float, stop: float, period: int = 1,
                 x0: tuple[float, float] | None = None, step: float | None = None, max_points: int = 2000,
                 tol: float = 1e-10, locate_tol: float = 1e-8, integration: Integration = SHOOTING) -> Branch:
    """The ``period``-periodic branch of a gear model from ``start`` towards ``stop`` in the
    parameter ``vary`` (its first orbit at ``start`` from ``x0`` or the settled state from
    rest), followed until it leaves [start, stop] (it may turn back at a fold), meets a
    non-smooth point it cannot pass, or has ``max_points``; every bifurcation on it located
    to ``locate_tol``; ``step`` the first arclength step (default 1 % of the range)."""
    max_points = _check_range(vary, start, stop, step, max_points)
    fmap = GearMap(model, base, vary, check_count("period", period, 1, 10**4), integration)
    x = fmap.settle(start, (0.0, 0.0), 300) if x0 is None else np.array(check_state(x0), dtype=float)
    return follow(fmap, vary, start, stop, x, step=step, max_points=max_points, tol=tol, locate_tol=locate_tol)


def follow(fmap: StroboscopicMap, vary: str, start: float, stop: float, x0: np.ndarray, step: float | None = None,
           max_points: int = 2000, tol: float = 1e-10, locate_tol: float = 1e-8,
           bounds: tuple[float, float] | None = None, parent: StroboscopicMap | None = None) -> Branch:
    """The branch of fixed points of any stroboscopic map ``fmap`` in its parameter (named
    ``vary``) from the orbit nearest ``x0`` at ``start`` towards ``stop`` (see
    :func:`continuation`), kept inside ``bounds`` (default [start, stop]). A branch switched
    from a ``parent`` map (the period-k map of a period-2k branch) ends where it rejoins the
    parent's branch: at a period-doubling of the parent, which is a fold of its own map."""
    problem = _Problem(fmap, tol)
    first = problem.orbit(np.asarray(x0, dtype=float), start)
    if first is None or not first.converged:
        raise InvalidParameter("x0", f"no period-{fmap.period} orbit found at {vary} = {start:g} to continue from")
    direction = 1.0 if stop > start else -1.0
    span = abs(stop - start)
    ds0 = step if step is not None else 0.01 * span
    ds = ds0
    u = np.array([*first.point, start])
    _, here = problem.evaluate(u)
    t = _tangent(problem.jacobian(u, here.jacobian), np.array([0.0, 0.0, direction]))
    values, points, mults = [start], [u[:2].copy()], [multipliers(here.jacobian)]
    found: list[Bifurcation] = []
    low, high = bounds if bounds is not None else (min(start, stop), max(start, stop))
    passes = 0
    end, rejoins = None, None
    while len(values) < max_points and low <= u[2] <= high:
        if len(values) > 3 and np.linalg.norm(u - np.array([*points[0], values[0]])) < ds:
            end = f"closed: back at its first point ({vary} = {values[0]:.8g})"
            break
        guess = u + ds * t
        new, there, ok, jac = _correct(problem, guess, t)
        passing = not ok or np.linalg.norm(new - guess) > ds
        if passing:
            passed = _pass(problem, u, t, span) if ds <= PASS_BELOW * span and passes < MAX_PASSES else None
            if passed is None:
                ds /= 2.0
                if ds > MIN_STEP:
                    continue
                end = (f"a non-smooth point of the map at {vary} = {u[2]:.8g} (a grazing impact or a change of the "
                       "impact sequence) with no orbit found beyond it: the branch ends there" if passes < MAX_PASSES
                       else f"the most non-smooth points passed ({MAX_PASSES}) at {vary} = {u[2]:.8g}")
                break
            passes += 1
            new, there = passed
            jac = problem.jacobian(new, there.jacobian)
        if there.signature != here.signature and here.signature is not None and there.signature is not None:
            change = _locate_change(problem, u, here, new, there, locate_tol)
            if not _known(change, found, locate_tol):
                found.append(change)
        else:
            crossed = [_locate(problem, u, new, kind, a, locate_tol) for kind in KINDS
                       for a, b in [(_tests(here.jacobian)[kind], _tests(there.jacobian)[kind])] if a * b < 0.0]
            joined = [c for c in crossed if c.kind == "fold" and parent is not None and _on(parent, c, tol)]
            found.extend(c for c in crossed if c not in joined and not _known(c, found, locate_tol))
            if joined:
                rejoins = joined[0].value
                end = f"rejoined the period-{parent.period} branch at its period-doubling at {vary} = {rejoins:.8g}"
                values.append(rejoins)
                points.append(np.array(joined[0].point))
                mults.append(multipliers(there.jacobian))
                break
        if not passing:
            t = _tangent(jac, t)
        else:                                       # passed: go on the way the parameter went
            t = _tangent(jac, np.array([0.0, 0.0, new[2] - u[2]]))
            ds = ds0 / 10.0
        u, here = new, there
        values.append(float(u[2]))
        points.append(u[:2].copy())
        mults.append(multipliers(here.jacobian))
        ds = min(ds * 1.5, 0.05 * span)
    if end is None:
        end = f"the most points ({max_points})" if len(values) >= max_points else \
            f"left [{low:g}, {high:g}] at {vary} = {u[2]:.8g}"
    mults_arr = np.array(mults)
    return Branch(vary=vary, period=fmap.period, values=np.array(values), points=np.array(points),
                  multipliers=mults_arr, stable=np.all(np.abs(mults_arr) < 1.0, axis=1), bifurcations=found, end=end,
                  passes=passes, parent=None if parent is None else parent.period, rejoins=rejoins)


#: A fold of a period-2k branch is where it rejoins its period-k parent when Newton on the
#: parent's map from the fold's point finds an orbit this near (relative to 1 + |x|; the
#: two orbits part as the square root of the distance to the doubling, about 1e-4 at a fold
#: located to 1e-8) with a multiplier this near -1.
REJOIN_DISTANCE = 1e-2
REJOIN_MULTIPLIER = 1e-4


def _on(fmap: StroboscopicMap, b: Bifurcation, tol: float) -> bool:
    """Whether the fold ``b`` is a period-doubling of ``fmap`` (see ``REJOIN_DISTANCE``)."""
    x = np.array(b.point)
    orbit = shoot(fmap, x, b.value, tol=tol)
    return (orbit.converged and float(np.linalg.norm(np.asarray(orbit.point) - x)) <= REJOIN_DISTANCE * (1.0 + float(np.linalg.norm(x)))
            and float(np.min(np.abs(orbit.multipliers + 1.0))) <= REJOIN_MULTIPLIER)


def _pass(problem: _Problem, u: np.ndarray, t: np.ndarray, span: float):
    """An orbit a little beyond the non-smooth point at ``u`` in the direction the branch
    was going (``t``), from the last point or its image under the map there; (u, map point) or None."""
    sign = 1.0 if t[2] >= 0.0 else -1.0
    for share in PASS_STEPS:
        p = float(u[2] + sign * share * span)
        image, _ = problem.evaluate(np.array([*u[:2], p]))
        for guess in (u[:2], u[:2] + image):
            if not np.all(np.isfinite(guess)):
                continue
            orbit = problem.orbit(guess, p)
            if orbit is not None and orbit.converged:
                new = np.array([*orbit.point, p])
                _, there = problem.evaluate(new)
                if there.ok:
                    return new, there
    return None


def _locate(problem: _Problem, a: np.ndarray, b: np.ndarray, kind: str, test_a: float,
            locate_tol: float) -> Bifurcation:
    """Bisection of the test function of ``kind`` between the branch points ``a`` and ``b``.
    A period-doubling or Neimark-Sacker bifurcation is bisected in the parameter itself (the
    branch passes it without turning: each middle is an orbit found from the interpolated
    point); a fold, where the parameter turns back, along the secant of the branch, each
    middle corrected onto the branch across it (the bracket in the parameter for the first,
    in (x, v, p) for a fold). Where a correction fails the bracket stops there."""
    lo, hi = a.copy(), b.copy()
    width = (lambda: abs(hi[2] - lo[2])) if kind in IN_PARAMETER else (lambda: float(np.linalg.norm(hi - lo)))
    for _ in range(MAX_BISECTIONS):
        if width() <= locate_tol:
            break
        guess = 0.5 * (lo + hi)
        if kind in IN_PARAMETER:
            orbit = problem.orbit(guess[:2], float(guess[2]))
            ok = orbit is not None and orbit.converged
            mid, m = (np.array([*orbit.point, guess[2]]), orbit.monodromy) if ok else (guess, None)
        else:
            chord = hi - lo
            mid, point, ok, _ = _correct(problem, guess, chord / np.linalg.norm(chord))
            m = point.jacobian
            ok = ok and np.linalg.norm(mid - guess) <= np.linalg.norm(chord)     # still this piece of the branch
        if not ok:
            break
        if _tests(m)[kind] * test_a > 0.0:
            lo = mid
        else:
            hi = mid
    here = 0.5 * (lo + hi)
    return Bifurcation(value=float(here[2]), kind=kind, period=problem.fmap.period,
                       point=(float(here[0]), float(here[1])))


def _locate_change(problem: _Problem, a: np.ndarray, at_a: MapPoint, b: np.ndarray, at_b: MapPoint,
                   locate_tol: float) -> Bifurcation:
    """The parameter where the impact sequence of ``a`` turns into that of ``b``, by bisection
    in the parameter: each middle is the orbit found from the nearer side's point, kept on
    the side whose sequence it has (an orbit not found counts for ``b``'s side)."""
    lo, hi, at_lo, at_hi = a.copy(), b.copy(), at_a, at_b
    for _ in range(MAX_BISECTIONS):
        if abs(hi[2] - lo[2]) <= locate_tol:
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


def _change_kind(one: MapPoint, other: MapPoint) -> str:
    """Which of ``NON_SMOOTH_KINDS`` turns the signature of ``one`` into ``other``'s: a change
    of the kinks alone is a grazing (a crossing of x = +-D of a continuous flow can only
    appear tangentially)."""
    (impacts, kinks), (impacts_other, kinks_other) = one.signature, other.signature
    if impacts == impacts_other and kinks != kinks_other:
        return "grazing"
    if len(impacts) == len(impacts_other):
        return "impact-sequence change"
    more = one if len(impacts) > len(impacts_other) else other
    speeds = more.approach
    grazing = speeds.size > 0 and speeds.min() < GRAZING_SPEED * speeds.max()
    return "grazing" if grazing else "impact-count change"


def cascade(model: Model, base: DimensionlessParameters, vary: str, start: float, stop: float, period: int = 1,
            x0: tuple[float, float] | None = None, max_period: int = 16, step: float | None = None,
            max_points: int = 2000, tol: float = 1e-10, locate_tol: float = 1e-8,
            integration: Integration = SHOOTING) -> list[Branch]:
    """The ``period``-periodic branch (:func:`continuation`) and, at each of its
    period-doublings, the doubled branch switched onto and followed in turn, up to the
    period ``max_period``: the first branch first, then in the order found."""
    max_period = check_count("max_period", max_period, 1, 10**4)
    first = continuation(model, base, vary, start, stop, period, x0, step, max_points, tol, locate_tol, integration)
    branches, queue = [first], [first]
    low, high = min(start, stop), max(start, stop)
    while queue:
        branch = queue.pop(0)
        if 2 * branch.period > max_period:
            continue
        fmap = GearMap(model, base, vary, 2 * branch.period, integration)
        for pd in (b for b in branch.bifurcations if b.kind == "period-doubling"):
            if any(other.parent == branch.period and other.rejoins is not None
                   and _near(other.rejoins, pd.value, locate_tol) for other in branches):
                continue                            # the doubled branch of another doubling ends here
            doubled = _switch(fmap, branch, pd, low, high, step, max_points, tol, locate_tol)
            if doubled is not None and not any(_same(doubled, other, locate_tol) for other in branches):
                branches.append(doubled)
                queue.append(doubled)
    return branches


def _near(a: float, b: float, locate_tol: float) -> bool:
    """Two located values that are one (to 1e3 ``locate_tol``, relative above 1)."""
    return abs(a - b) <= 1e3 * locate_tol * (1.0 + abs(a))


def _same(one: Branch, other: Branch, locate_tol: float) -> bool:
    """Whether two branches of one period are one: they share a located bifurcation (a branch
    found again from another of its section points, or from its other end)."""
    return one.period == other.period and any(_known(a, other.bifurcations, locate_tol) for a in one.bifurcations)


def _known(b: Bifurcation, found: list[Bifurcation], locate_tol: float) -> bool:
    """Whether a bifurcation of the kind and value of ``b`` is among ``found``."""
    return any(b.kind == f.kind and _near(b.value, f.value, locate_tol) for f in found)


def _switch(fmap: GearMap, branch: Branch, pd: Bifurcation, low: float, high: float, step: float | None,
            max_points: int, tol: float, locate_tol: float) -> Branch | None:
    """The period-2k branch born at the period-doubling ``pd`` of the period-k ``branch``:
    its orbit sought a little to either side of ``pd``, from ``pd``'s point displaced along the
    eigenvector of the multiplier -1, and followed away from ``pd`` to the end of the range."""
    single = GearMap(fmap.model, fmap.base, fmap.vary, branch.period, fmap.integration)
    problem = _Problem(fmap, tol)
    at = single(np.array(pd.point), pd.value)
    if not at.ok:
        return None
    values, vectors = np.linalg.eig(at.jacobian)
    v = np.real(vectors[:, int(np.argmin(np.abs(values + 1.0)))])
    span = high - low
    x = np.array(pd.point)
    for share in (1e-4, 1e-3, 1e-2):
        for side in (1.0, -1.0):
            p = pd.value + side * share * span
            if not low <= p <= high:
                continue
            for amplitude in (1e-3, 1e-2, 5e-2):
                orbit = problem.orbit(x + amplitude * (1.0 + np.linalg.norm(x)) * v, p)
                if orbit is None or not orbit.converged:
                    continue
                back = single(np.array(orbit.point), p)
                if back.ok and np.linalg.norm(back.image - np.array(orbit.point)) > 1e3 * tol * (1 + np.linalg.norm(x)):
                    stop = high if side > 0 else low
                    try:
                        return follow(fmap, branch.vary, p, stop, np.array(orbit.point), step=step,
                                      max_points=max_points, tol=tol, locate_tol=locate_tol, bounds=(low, high),
                                      parent=single)
                    except InvalidParameter:
                        return None
    return None
