"""The root loads of a unit contact force on the annulus (geardyn.physics.foundation._root_loads).

Reference (its docstring, docs/model.md 4.4): per unit force at load angle a1 whose load
line crosses the centre line u_f above the root circle of radius r_f, T = cos a1 (1 + u_f /
r_f), N = sin a1 and M / r_f = cos a1 u_f / r_f. By hand with u_f = 2 mm, r_f = 50 mm
(u_f / r_f = 0.04): at a1 = 0, (1.04, 0, 0.04); at a1 = 0.5 rad, (1.04 cos 0.5, sin 0.5,
0.04 cos 0.5) in double precision, also for an angle given in single precision (0.5 is
exact in float32), since the compliances built on these loads are compared to 1e-12.
"""

from __future__ import annotations

import math

import numpy as np

from geardyn.physics.foundation import _root_loads

HEIGHT, ROOT = 0.002, 0.05


def test_root_loads_at_zero_load_angle():
    np.testing.assert_allclose(_root_loads([0], HEIGHT, ROOT)[:, 0], [1.04, 0.0, 0.04], rtol=1e-15, atol=0)


def test_root_loads_in_double_precision_for_a_single_precision_angle():
    c, s = math.cos(0.5), math.sin(0.5)
    loads = _root_loads(np.array([0.5], dtype=np.float32), np.array([HEIGHT]), ROOT)
    np.testing.assert_allclose(loads[:, 0], [1.04 * c, s, 0.04 * c], rtol=1e-15, atol=0)
