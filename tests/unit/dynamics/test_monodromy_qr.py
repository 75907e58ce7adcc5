"""The Jacobian of a run's map rebuilt from its tangents (geardyn.dynamics.kernel_run.monodromy).

Reference (the function's docstring): period k starts from the Q of the QR of period k - 1,
P_k = M_k Q_(k-1), and the Jacobian is M_n ... M_1. The Q is that of the QR with a positive
diagonal of R (Gram-Schmidt on the first column, the second turned by the sign of det P),
so for a P with det P < 0 it is a reflection.

By hand: M_1 = [[0, 1], [1, 0]] (the swap, det -1) is its own Q (R = I), so with
M_2 = diag(2, 3) the second period's tangents are P_2 = M_2 Q_1 = [[0, 2], [3, 0]] and the
Jacobian is M_2 M_1 = [[0, 2], [3, 0]].
"""

from __future__ import annotations

import numpy as np

from geardyn.dynamics.kernel_run import monodromy


def _tangents(p: np.ndarray) -> tuple[float, float, float, float]:
    """One period's row of tangents: (p11, p21, p12, p22)."""
    return p[0, 0], p[1, 0], p[0, 1], p[1, 1]


def test_after_a_reflection_the_product_is_the_maps():
    tangents = np.array([_tangents(np.array([[0.0, 1.0], [1.0, 0.0]])), _tangents(np.array([[0.0, 2.0], [3.0, 0.0]]))])
    np.testing.assert_allclose(monodromy(tangents), [[0.0, 2.0], [3.0, 0.0]], rtol=0, atol=1e-15)


def test_three_periods_with_negative_determinants():
    """Three maps with det -2, -1 and 3: the tangents made with numpy's QR (its R's diagonal
    made positive) give back M_3 M_2 M_1."""
    maps = [np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([[0.5, -1.0], [0.5, 1.0]]) @ np.diag([1.0, -1.0]),
            np.array([[2.0, 1.0], [-1.0, 1.0]])]
    rows, q = [], np.eye(2)
    for m in maps:
        p = m @ q
        rows.append(_tangents(p))
        q, r = np.linalg.qr(p)
        q = q * np.sign(np.diag(r))[None, :]             # the QR whose R has a positive diagonal
    np.testing.assert_allclose(monodromy(np.array(rows)), maps[2] @ maps[1] @ maps[0], rtol=1e-13, atol=1e-13)
