"""Pseudo-arclength continuation of a periodic orbit in one parameter, with its period-doubling
and fold bifurcations located (issue 13, begun).

A k-periodic orbit solves G(x, p) = P^k(x; p) - x = 0 (:mod:`geardyn.analysis.orbits`). Along
the branch u = (x, v, p) each step predicts u + ds t along the unit tangent t (the null
vector of [M - I | dG/dp]) and corrects by Newton on G(u) = 0 with t . (u - u_pred) = 0, the
Jacobian [[M - I, dG/dp], [t^T]] from the exact monodromy M and a central difference in p.
The step grows after an easy correction and is halved after a failed one, or after a
correction that lands farther than one step from its prediction (a jump to another piece
of the branch). Where the step collapses the branch meets a non-smooth point of the map
(a grazing impact or a change of the impact sequence), and the continuation ends there and
says so (``Branch.end``). Between two
points the test functions det(M + I) (a multiplier through -1: period-doubling) and
det(M - I) (through +1: fold) change sign; each sign change is located by bisection along
the secant of the branch, corrected onto it, to ``tol`` in the parameter.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.orbits import SHOOTING, multipliers, periodic_orbit, stroboscopic_map
from geardyn.dynamics.codes import Status
from geardyn.dynamics.simulate import Integration, Model
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter, check_count

#: The kinds of bifurcation located, by the multiplier that crosses the unit circle.
KINDS = {"period-doubling": -1.0, "fold": 1.0}
#: The arclength step below which the branch is taken to have met a non-smooth point.
MIN_STEP = 1e-7


@dataclass(frozen=True)
class Bifurcation:
    """A located bifurcation: the parameter ``value``, its ``kind``, the orbit's ``period``
    and ``point`` there."""

    value: float
    kind: str
    period: int
    point: tuple[float, float]

    def record(self) -> dict:
        return {"value": self.value, "kind": self.kind, "period": self.period, "point": list(self.point)}


@dataclass(frozen=True)
class Branch:
    """A continued branch: per point the parameter ``values``, the orbit ``points`` (n, 2),
    the Floquet ``multipliers`` (n, 2, complex) and ``stable``; the located ``bifurcations``."""

    vary: str
    period: int
    values: np.ndarray
    points: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    bifurcations: list[Bifurcation]
    end: str

    def record(self) -> dict:
        return {"vary": self.vary, "period": self.period, "values": self.values.tolist(),
                "points": self.points.tolist(),
                "multipliers": [[[float(m.real), float(m.imag)] for m in row] for row in self.multipliers],
                "stable": self.stable.tolist(), "bifurcations": [b.record() for b in self.bifurcations],
                "end": self.end}


class _Problem:
    """G(x, p) and its Jacobian for one model, parameter and period."""

    def __init__(self, model: Model, base: DimensionlessParameters, vary: str, period: int, integration: Integration):
        self.model, self.base, self.vary, self.period, self.integration = model, base, vary, period, integration

    def params(self, p: float) -> DimensionlessParameters:
        return dataclasses.replace(self.base, **{self.vary: float(p)})

    def residual(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """G(u) and M at u = (x, v, p); NaN where the run failed or p left its range."""
        try:
            params = self.params(u[2])
        except InvalidParameter:
            return np.full(2, np.nan), np.full((2, 2), np.nan)
        y, m, status = stroboscopic_map(self.model, params, u[:2], self.period, self.integration)
        return (y - u[:2], m) if status == Status.OK else (np.full(2, np.nan), m)

    def jacobian(self, u: np.ndarray, m: np.ndarray, h: float = 1e-7) -> np.ndarray:
        """[M - I | dG/dp] (2, 3), dG/dp by a central difference of relative step ``h``."""
        dp = h * max(1.0, abs(u[2]))
        plus, _ = self.residual(np.array([u[0], u[1], u[2] + dp]))
        minus, _ = self.residual(np.array([u[0], u[1], u[2] - dp]))
        return np.column_stack([m - np.eye(2), (plus - minus) / (2 * dp)])


def _tangent(jac: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
    """The unit null vector of the (2, 3) Jacobian, oriented along ``previous`` (or +p)."""
    t = np.cross(jac[0], jac[1])
    t /= np.linalg.norm(t)
    ref = previous if previous is not None else np.array([0.0, 0.0, 1.0])
    return t if float(t @ ref) >= 0.0 else -t


def _correct(problem: _Problem, guess: np.ndarray, t: np.ndarray, tol: float, iterations: int = 12):
    """Newton on (G(u), t . (u - guess)) = 0 from ``guess``; (u, M, converged)."""
    u = guess.copy()
    for _ in range(iterations):
        g, m = problem.residual(u)
        if not np.all(np.isfinite(g)):
            return u, m, False
        if np.linalg.norm(g) <= tol * (1.0 + np.linalg.norm(u[:2])) and abs(float(t @ (u - guess))) <= tol:
            return u, m, True
        a = np.vstack([problem.jacobian(u, m), t])
        try:
            u = u - np.linalg.solve(a, np.concatenate([g, [float(t @ (u - guess))]]))
        except np.linalg.LinAlgError:
            return u, m, False
    g, m = problem.residual(u)
    return u, m, bool(np.all(np.isfinite(g)) and np.linalg.norm(g) <= tol * (1.0 + np.linalg.norm(u[:2])))


def _tests(m: np.ndarray) -> dict[str, float]:
    """det(M - mu I) for the multipliers mu of ``KINDS``."""
    return {kind: float(np.linalg.det(m - mu * np.eye(2))) for kind, mu in KINDS.items()}


def continuation(model: Model, base: DimensionlessParameters, vary: str, start: float, stop: float, period: int = 1,
                 x0: tuple[float, float] | None = None, step: float | None = None, max_points: int = 2000,
                 tol: float = 1e-10, locate_tol: float = 1e-8, integration: Integration = SHOOTING) -> Branch:
    """The ``period``-periodic branch from ``start`` towards ``stop`` in the parameter ``vary``
    (its first orbit by :func:`~geardyn.analysis.orbits.periodic_orbit` at ``start``, from
    ``x0`` or the settled state), followed until it leaves [start, stop] (it may turn back
    at a fold), meets a non-smooth point or has ``max_points``; every period-doubling and
    fold on it located to ``locate_tol``; ``step`` the first arclength step (default 1 % of
    the range)."""
    if vary not in {f.name for f in dataclasses.fields(DimensionlessParameters)}:
        raise InvalidParameter("vary", f"must be a field of DimensionlessParameters, got {vary!r}")
    for name, value in (("start", start), ("stop", stop), ("step", 1.0 if step is None else step)):
        if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise InvalidParameter(name, f"must be a finite number, got {value!r}")
    if step is not None and not step > 0.0:
        raise InvalidParameter("step", f"must be positive, got {step!r}")
    if start == stop:
        raise InvalidParameter("stop", "must differ from start")
    max_points = check_count("max_points", max_points, 2, 10**6)
    problem = _Problem(model, base, vary, period, integration)
    first = periodic_orbit(model, problem.params(start), period, x0=x0, tol=tol, integration=integration)
    if not first.converged:
        raise InvalidParameter("x0", f"no period-{period} orbit found at {vary} = {start:g} to continue from")
    direction = 1.0 if stop > start else -1.0
    ds = step if step is not None else 0.01 * abs(stop - start)
    u = np.array([*first.point, start])
    m = first.monodromy
    t = _tangent(problem.jacobian(u, m), np.array([0.0, 0.0, direction]))
    values, points, mults = [start], [u[:2].copy()], [multipliers(m)]
    found: list[Bifurcation] = []
    low, high = min(start, stop), max(start, stop)
    while len(values) < max_points and low <= u[2] <= high and ds > MIN_STEP:
        guess = u + ds * t
        new, m_new, ok = _correct(problem, guess, t, tol)
        if not ok or np.linalg.norm(new - guess) > ds:
            ds /= 2.0
            continue
        for kind in KINDS:
            a, b = _tests(m)[kind], _tests(m_new)[kind]
            if a * b < 0.0:
                found.append(_locate(problem, u, new, kind, a, tol, locate_tol))
        t = _tangent(problem.jacobian(new, m_new), t)
        u, m = new, m_new
        values.append(float(u[2]))
        points.append(u[:2].copy())
        mults.append(multipliers(m))
        ds = min(ds * 1.5, 0.05 * abs(stop - start))
    if ds <= MIN_STEP:
        end = (f"a non-smooth point of the map at {vary} = {u[2]:.8g} (a grazing impact or a change of the "
               "impact sequence): the smooth branch ends there")
    elif len(values) >= max_points:
        end = f"the most points ({max_points})"
    else:
        end = f"left [{low:g}, {high:g}] at {vary} = {u[2]:.8g}"
    mults_arr = np.array(mults)
    return Branch(vary=vary, period=period, values=np.array(values), points=np.array(points), multipliers=mults_arr,
                  stable=np.all(np.abs(mults_arr) < 1.0, axis=1), bifurcations=found, end=end)


def _locate(problem: _Problem, a: np.ndarray, b: np.ndarray, kind: str, test_a: float, tol: float,
            locate_tol: float) -> Bifurcation:
    """Bisection of the test function of ``kind`` between the branch points ``a`` and ``b``.
    A period-doubling is bisected in the parameter itself (the branch passes it without
    turning: each middle is an orbit of :func:`periodic_orbit` from the interpolated point);
    a fold, where the parameter turns back, along the secant of the branch, each middle
    corrected onto the branch across it. Where a correction fails the bracket stops there."""
    lo, hi = a.copy(), b.copy()
    while np.linalg.norm(hi - lo) > locate_tol:
        guess = 0.5 * (lo + hi)
        if kind == "period-doubling":
            orbit = periodic_orbit(problem.model, problem.params(guess[2]), problem.period, x0=tuple(guess[:2]),
                                   tol=tol, integration=problem.integration)
            mid, m, ok = np.array([*orbit.point, guess[2]]), orbit.monodromy, orbit.converged
        else:
            chord = hi - lo
            mid, m, ok = _correct(problem, guess, chord / np.linalg.norm(chord), tol)
            ok = ok and np.linalg.norm(mid - guess) <= np.linalg.norm(chord)     # still this piece of the branch
        if not ok:
            break
        if _tests(m)[kind] * test_a > 0.0:
            lo = mid
        else:
            hi = mid
    here = 0.5 * (lo + hi)
    return Bifurcation(value=float(here[2]), kind=kind, period=problem.period, point=(float(here[0]), float(here[1])))
