"""Systems with known Lyapunov exponents, for validating the analyses (not gear models;
test support, not part of the package).

The Lorenz system x' = sigma (y - x), y' = x (rho - z) - y, z' = x y - beta z, whose top
exponent at (10, 28, 8/3) is 0.9056 (Sprott, Chaos and Time-Series Analysis, 2003),
stepped by classical RK4 with a fixed step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geardyn.dynamics._jit import jit


@jit
def _lorenz_rhs(x, y, z, sigma, rho, beta):
    return sigma * (y - x), x * (rho - z) - y, x * y - beta * z


@jit
def _lorenz_advance(states, steps, dt, sigma, rho, beta):
    for i in range(states.shape[0]):
        x, y, z = states[i, 0], states[i, 1], states[i, 2]
        for _ in range(steps):
            a1, b1, c1 = _lorenz_rhs(x, y, z, sigma, rho, beta)
            a2, b2, c2 = _lorenz_rhs(x + 0.5 * dt * a1, y + 0.5 * dt * b1, z + 0.5 * dt * c1, sigma, rho, beta)
            a3, b3, c3 = _lorenz_rhs(x + 0.5 * dt * a2, y + 0.5 * dt * b2, z + 0.5 * dt * c2, sigma, rho, beta)
            a4, b4, c4 = _lorenz_rhs(x + dt * a3, y + dt * b3, z + dt * c3, sigma, rho, beta)
            x += dt * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
            y += dt * (b1 + 2.0 * b2 + 2.0 * b3 + b4) / 6.0
            z += dt * (c1 + 2.0 * c2 + 2.0 * c3 + c4) / 6.0
        states[i, 0], states[i, 1], states[i, 2] = x, y, z


@dataclass(frozen=True)
class LorenzMap:
    """The Lorenz flow over ``interval`` time units, as an interval map (see
    :class:`geardyn.analysis.lyapunov.IntervalMap`)."""

    sigma: float = 10.0
    rho: float = 28.0
    beta: float = 8.0 / 3.0
    interval: float = 0.5
    dt: float = 0.005

    def __call__(self, states: np.ndarray) -> int:
        _lorenz_advance(states, int(round(self.interval / self.dt)), self.dt, self.sigma, self.rho, self.beta)
        return 0
