"""The two-trajectory method on a system with a known exponent, through the same
interval-map protocol the gear models use (issue: "generic over the model protocol")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.analysis.lyapunov import MeshPeriodMap, benettin
from geardyn.dynamics.models import ImpactFreeModel, MeshExcitation
from geardyn.dynamics.simulate import Integration
from geardyn.parameters.dimensionless import DimensionlessParameters
from tests.reference.systems import LorenzMap

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


def test_lorenz_top_exponent():
    """Lorenz (10, 28, 8/3): lambda1 = 0.9056 (Sprott 2003; sources.md). Measured 0.9052
    over 2000 time units after a transient of 50; the statistical error of such a run is
    a few 1e-3, so the tolerance is 0.01."""
    m = LorenzMap()
    state = np.array([[1.0, 1.0, 1.0]])
    for _ in range(100):
        m(state)
    logs, status = benettin(m, state[0], 4000)
    assert status == 0
    assert logs.mean() / m.interval == pytest.approx(0.9056, abs=0.01)


def test_lorenz_below_the_onset_of_chaos_is_not_chaotic():
    """rho = 10 < 24.74: the orbits settle on a stable fixed point, lambda1 < 0."""
    m = LorenzMap(rho=10.0)
    state = np.array([[1.0, 1.0, 1.0]])
    for _ in range(200):
        m(state)
    logs, _ = benettin(m, state[0], 400)
    assert logs.mean() / m.interval < -0.1


def test_gear_map_is_an_interval_map():
    """MeshPeriodMap advances by one mesh period: for the damped linear oscillator (teeth
    always in contact) the per-period growth is exp(-xi/2 T), so the mean log is -xi T/2."""
    model = ImpactFreeModel(MeshExcitation(stiffness="square", stiffness_ratio=1.0, friction=False))
    params = DimensionlessParameters(load=5.0, omega=0.8, damping=0.2, error=0.1)
    gear = MeshPeriodMap(model, params, Integration())
    state = np.array([[6.0, 0.0]])
    assert gear.advance(state, 20) == 0
    logs, status = benettin(gear, state[0], 100)
    assert status == 0
    assert logs.mean() / gear.interval == pytest.approx(-0.1, abs=1e-4)
    assert gear.interval == pytest.approx(2 * math.pi / 0.8, rel=1e-15)
