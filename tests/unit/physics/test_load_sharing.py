"""Load sharing between the pairs in contact (geardyn.physics.load_sharing, paper 2.2).

References: docs/model.md section 3 (reading 2): the entering pair carries 1/3 at Mi
rising linearly to 2/3 at A, all of the load from A to C, the leaving pair 2/3 at C falling
to 1/3 at Mo; in a double zone the two shares sum to 1. The "stiffness" rule shares in
proportion to the pairs' stiffnesses (equal approach; geardyn.physics.mesh_stiffness).
"""

import numpy as np
import pytest

from geardyn.physics.load_sharing import LoadSharingRule, load_sharing, paper_share
from geardyn.physics.mesh_stiffness import mesh_stiffness
from geardyn.physics.meshing import MeshGeometry


def test_paper_rule_is_linear_in_the_double_zone_and_one_in_the_single(pair):
    ls = load_sharing(pair, samples=200)
    f = MeshGeometry(pair).double_zone_fraction
    double, single = ls.phase < f, ls.phase >= f
    np.testing.assert_allclose(ls.shares[0][double], 1 / 3 + ls.phase[double] / f / 3, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ls.shares.sum(axis=0)[double], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(ls.shares[0][single], 1.0)
    np.testing.assert_array_equal(ls.shares[1][single], 0.0)
    assert ls.rule is LoadSharingRule.PAPER


def test_paper_share_at_the_key_points_and_its_one_sided_limits(pair):
    pos = MeshGeometry(pair).positions
    assert paper_share(pos["Mi"], pos) == pytest.approx(1 / 3)
    assert paper_share(pos["Mo"], pos) == pytest.approx(1 / 3)
    assert paper_share(pos["A"], pos) == pytest.approx(2 / 3) and paper_share(pos["C"], pos) == pytest.approx(2 / 3)
    assert paper_share(pos["A"], pos, limit="right") == 1.0 and paper_share(pos["C"], pos, limit="left") == 1.0
    assert paper_share(pos["P"], pos) == 1.0
    assert paper_share(pos["Mi"] - 1e-4, pos) == 0.0 and paper_share(pos["Mo"] + 1e-4, pos) == 0.0


def test_stiffness_rule_is_the_mesh_stiffness_share(pair):
    ls = load_sharing(pair, samples=64, rule="stiffness")
    ms = mesh_stiffness(pair, samples=64)
    assert ls.rule is LoadSharingRule.STIFFNESS
    np.testing.assert_array_equal(ls.shares, ms.load_share)
    f = MeshGeometry(pair).double_zone_fraction
    double = ls.phase < f
    np.testing.assert_allclose(ls.shares.sum(axis=0)[double], 1.0, rtol=1e-12)
    # the stiffer pair carries more: the entering pair starts at its tip (soft) below 1/2
    assert ls.shares[0][0] < 0.5 < ls.shares[0][double][-1]
