"""The operating point's checked values (geardyn.physics.operating.OperatingPoint).

Reference: ``check_operating`` returns the speed and the power "as a float" (its docstring),
and the operating point is written into JSON records and model representations (the
published Table 1 power is the TOML integer 800): a power given as the integer 800 or as a
numpy int64 is kept as the plain float 800.0; T1 = P / omega_1 = 800 / (2 pi 1000 / 60)
= 7.639 N m.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from geardyn.physics.operating import OperatingPoint


@pytest.mark.parametrize("power", [800, np.int64(800)], ids=["int", "int64"])
def test_the_power_is_kept_as_a_float(power):
    op = OperatingPoint(speed_rpm=1000, power_W=power)
    assert type(op.power_W) is float and op.power_W == 800.0
    assert type(op.speed_rpm) is float
    assert json.loads(json.dumps({"power_W": op.power_W})) == {"power_W": 800.0}
    assert repr(op) == "OperatingPoint(speed_rpm=1000.0, power_W=800.0)"
    assert op.pinion_torque == pytest.approx(800.0 / (2.0 * math.pi * 1000.0 / 60.0), rel=1e-15)
