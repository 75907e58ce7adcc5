"""Periodic orbits of the gear models by Newton shooting on the stroboscopic map, with their
Floquet multipliers (issue 13; the paper reads periods off Poincare sections, 4.3-4.8).

A k-periodic orbit is a fixed point of P^k, the map of the state (x, x') over k mesh periods
(everything in the models is periodic with the mesh period, so the map restarts at
tau = 0). The kernel carries the tangent matrix of the variational equations over the same
run, with the saltation matrix at every impact, entry, stick and kink
(:mod:`geardyn.dynamics._kernels`), so that one run gives P^k(x) and its exact Jacobian,
the monodromy matrix M (:func:`geardyn.dynamics.kernel_run.monodromy`). Newton's step
solves (M - I) dx = -(P^k(x) - x), halved while it does not reduce the residual. At the
converged point the eigenvalues of M are the orbit's Floquet multipliers: the orbit is
stable when all lie inside the unit circle; a multiplier through -1 is a period-doubling,
through +1 a fold, a complex pair through the circle a Neimark-Sacker bifurcation.

Newton converges where the map is smooth near the orbit: while the orbit keeps its
sequence of impacts. Where a neighbouring start makes one impact more or fewer (grazing)
the map has a kink, and the iteration reports it did not converge rather than guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn.dynamics.codes import Status
from geardyn.dynamics.kernel_run import monodromy, run_kernel
from geardyn.dynamics.simulate import Integration, Model, check_state, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import check_count

#: The integrator settings of the shooting runs: tight, so that the residual can reach the
#: tolerance (the map itself is only as exact as its integration).
SHOOTING = Integration(rtol=1e-11, atol=1e-13)


@dataclass(frozen=True)
class Orbit:
    """A k-periodic orbit: ``point`` (x, x') on the Poincare section at tau = 0, ``period``
    k in mesh periods, the ``monodromy`` matrix of P^k there and its Floquet
    ``multipliers`` (complex, largest modulus first); ``converged`` and the final
    ``residual`` |P^k(x) - x| and ``iterations`` of Newton's method; ``status`` of the last
    kernel run."""

    point: tuple[float, float]
    period: int
    monodromy: np.ndarray
    multipliers: np.ndarray
    converged: bool
    residual: float
    iterations: int
    status: Status

    @property
    def stable(self) -> bool:
        """Every Floquet multiplier strictly inside the unit circle."""
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    def record(self) -> dict:
        """JSON keys of ``geardyn orbit``: multipliers as [re, im] pairs."""
        return {"point": list(self.point), "period": self.period,
                "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
                "stable": self.stable, "converged": self.converged, "residual": self.residual,
                "iterations": self.iterations, "status": self.status.label}


def stroboscopic_map(model: Model, params: DimensionlessParameters, x: tuple[float, float], periods: int = 1,
                     integration: Integration = SHOOTING) -> tuple[np.ndarray, np.ndarray, Status]:
    """P^k(x) for k = ``periods``, its Jacobian (the monodromy matrix) and the run's status."""
    run = run_kernel(model.kernel_arguments(params), tuple(map(float, x)), periods, 0, integration, tangent=True)
    status = Status(run.status)
    if status != Status.OK:
        return np.full(2, np.nan), np.full((2, 2), np.nan), status
    return run.poincare[-1].copy(), monodromy(run.tangents), status


def multipliers(m: np.ndarray) -> np.ndarray:
    """The Floquet multipliers of a monodromy matrix, largest modulus first (NaN if it is not finite)."""
    values = np.linalg.eigvals(m) if np.all(np.isfinite(m)) else np.full(2, np.nan + 0j)
    return values[np.argsort(-np.abs(values))]


def periodic_orbit(model: Model, params: DimensionlessParameters, period: int = 1,
                   x0: tuple[float, float] | None = None, settle: int = 300, tol: float = 1e-10,
                   max_iterations: int = 40, integration: Integration = SHOOTING,
                   start: tuple[float, float] = (0.0, 0.0)) -> Orbit:
    """The ``period``-periodic orbit of ``model`` at ``params`` nearest ``x0`` (default: the
    state after ``settle`` mesh periods from ``start``, i.e. a point of the attractor), by
    Newton shooting until |P^k(x) - x| <= ``tol`` (1 + |x|)."""
    period = check_count("period", period, 1, 10**4)
    max_iterations = check_count("max_iterations", max_iterations, 1, 10**3)
    if x0 is None:
        tr = simulate(model, params, periods=1, transient=check_count("settle", settle, 0, 10**6),
                      x0=check_state(start), integration=integration)
        x = tr.poincare[-1].astype(float)
    else:
        x = np.array(check_state(x0), dtype=float)
    identity = np.eye(2)
    y, m, status = stroboscopic_map(model, params, x, period, integration)
    residual = float(np.linalg.norm(y - x))
    iterations = 0
    while status == Status.OK and residual > tol * (1.0 + float(np.linalg.norm(x))) and iterations < max_iterations:
        iterations += 1
        try:
            step = np.linalg.solve(m - identity, -(y - x))
        except np.linalg.LinAlgError:
            break                                   # a multiplier at exactly 1: no isolated orbit
        scale = 1.0
        while scale > 1e-6:
            trial = x + scale * step
            y_t, m_t, status_t = stroboscopic_map(model, params, trial, period, integration)
            r_t = float(np.linalg.norm(y_t - trial))
            if status_t == Status.OK and r_t < residual:
                x, y, m, status, residual = trial, y_t, m_t, status_t, r_t
                break
            scale /= 2.0
        else:
            break                                   # no step reduces the residual: a kink of the map
    converged = status == Status.OK and residual <= tol * (1.0 + float(np.linalg.norm(x)))
    return Orbit(point=(float(x[0]), float(x[1])), period=period, monodromy=m, multipliers=multipliers(m),
                 converged=bool(converged), residual=residual if math.isfinite(residual) else math.nan,
                 iterations=iterations, status=status)
