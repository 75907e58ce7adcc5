"""The adjacent-tooth coupling (``foundation_cross``, docs/model.md 4.4) against an
independent 2-D finite-element model of both Table 1 gears (tools/fe_coupling.py:
full gears, plane strain, P2 triangles, bore clamped, rack-generated involute and
trochoidal fillet, unit force along the line of action on an elliptical patch of half
width 0.2 mm).

geardyn's cross compliance lies 0.3-1.1 % below the FE's over the double-tooth zone
(ratio 0.989-0.997), and with geardyn's own self terms the FE cross terms give a
double-zone drop of -23.2 % against geardyn's -23.1 %. This check found the model's
loading wrong first: the moment M = T u_f reaches the annulus as a *radial* linear
pressure, which on the root circle has no moment about the gear axis but a tangential
resultant -M / r_f, so with the tangential root load cos a1 the body received the torque
T r_f instead of the contact force's r_b = cos a1 (r_f + u_f); the cross compliance was
15-26 % low and the drop -19.4 %. The statically equivalent loading T = cos a1 (1 + u_f /
r_f) (``foundation._root_loads``, docs/model.md 4.4) is what geardyn now uses. The FE's
own double-zone drop (its self terms at the centre-line point) is -25.6 %: the FE self
terms are 10-16 % stiffer than the beam + Sainsot ones, a difference of the self terms,
recorded but not a test of the coupling.

Tolerances, from the convergence study of tools/fe_coupling.py (mesh scale 2, 1, 0.5,
0.25, 0.125; patch half width 0.1, 0.2, 0.4 mm): the FE cross compliance changes by
0.22 % from scale 2 to 0.125 and by 0.09 % from scale 1 (used here) to 0.125, and by
0.05 % with the patch width; the implied drop by 0.01 percentage points. FE_TOL = 0.5 %
covers the discretisation. AGREEMENT_TOL = 3 % is what a correct annulus may miss by for
modelling reasons (it leaves out the teeth stiffening the rim and the fillet above the
root circle); geardyn misses by at most 1.1 %.

Runtime: about 2 s of FE (two meshes of ~16 000 dofs) plus imports.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.tool_scripts import load_tool

pytest.importorskip("skfem")
pytest.importorskip("triangle")

#: FE cross compliances (1e-11 m/N, B = 45 mm) at the 3 Gauss phases of the double zone,
#: finest mesh of the study (scale 0.125, ~150 000-170 000 dofs per gear).
FE_CROSS_FINE = {"pinion": (41.6898, 41.3857, 40.9242), "gear": (30.6120, 30.9975, 31.2841)}
#: Double-zone drop (coupled / uncoupled - 1) at the 3 phases: the FE (its own self
#: terms at the centre-line point, geardyn's Hertz), geardyn, geardyn's self terms with
#: the FE cross terms.
RECORDED_DROP = {"fe": -0.2562, "geardyn": -0.2308, "geardyn_self_fe_cross": -0.2321}
FE_TOL = 0.005
AGREEMENT_TOL = 0.03
DROP_TOL = 0.002
MESH_SCALE = 1.0


@pytest.fixture(scope="module")
def fe_result():
    return load_tool("fe_coupling").compare(order=3, scale=MESH_SCALE)


@pytest.mark.parametrize("name", ["pinion", "gear"])
def test_fe_converged(fe_result, name):
    """The test's mesh gives the fine-mesh FE cross compliance within FE_TOL, the FE
    compliance matrix is symmetric (Maxwell-Betti) and the second contact lies on the
    neighbour the line of action dictates (-1 for the pinion, +1 for the gear)."""
    fe = fe_result["fe"][name]
    np.testing.assert_allclose(fe["cross"] * 1e11, FE_CROSS_FINE[name], rtol=FE_TOL)
    assert np.all(np.abs(fe["asym"]) < 1e-9)
    assert fe["neighbour"] == (-1 if name == "pinion" else 1)


@pytest.mark.parametrize("name", ["pinion", "gear"])
def test_geardyn_cross_matches_fe(fe_result, name):
    """geardyn's foundation_cross within AGREEMENT_TOL of the FE cross compliance at every
    phase of the double zone (measured ratios 0.993, 0.992, 0.989 pinion; 0.993, 0.996,
    0.997 gear)."""
    np.testing.assert_allclose(fe_result["model"][name]["cross"], fe_result["fe"][name]["cross"],
                               rtol=AGREEMENT_TOL)


def test_double_zone_drop_recorded(fe_result):
    """The double-zone drop side by side: geardyn -23.1 %, geardyn's self terms with the FE
    cross terms -23.2 %, all-FE (self terms at the centre-line point, plane strain)
    -25.6 %. geardyn's 3-phase mean equals its exact double-zone mean 6.520e8 N/m."""
    s = fe_result["stiffness"]
    drop = {"fe": s["fe_coupled"] / s["fe_uncoupled"] - 1.0,
            "geardyn": s["model_coupled"] / s["model_uncoupled"] - 1.0,
            "geardyn_self_fe_cross": s["model_self_fe_cross"] / s["model_uncoupled"] - 1.0}
    for key, value in RECORDED_DROP.items():
        assert math.isclose(drop[key], value, abs_tol=DROP_TOL), (key, drop[key])
    assert math.isclose(s["model_coupled"], 6.520e8, rel_tol=1e-3)
    assert math.isclose(s["geardyn_stiffness_at"], s["model_coupled"], rel_tol=1e-12)
