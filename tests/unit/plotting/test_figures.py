"""The figures show the data they are given (issue 10): through matplotlib's objects, the
axes, their labels, and the lines and points against the numbers they stand for."""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.physics.meshing import Contact

from geardyn.analysis.sweep import MapResult, SweepResult
from geardyn.dynamics.readings import ISSUE12
from geardyn.dynamics.simulate import simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.physics.friction import friction_along_engagement
from geardyn.physics.mesh_stiffness import mesh_stiffness
from geardyn.plotting import dynamics, meshing, sweeps
from geardyn.plotting.figures import png_bytes

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

CASE2 = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
#: The impact model of the defaults before issue 23 (``readings.ISSUE12``), on which Case 2 settles on the period-1
#: orbit that the Poincare figure's test needs.
MODEL = ISSUE12.models(table1_pair())["impact"]


@pytest.fixture(scope="module")
def trajectory():
    return simulate(MODEL, CASE2, periods=8, transient=40)


def _data_lines(ax):
    """Lines that carry data (not the +-D guides, which have two points)."""
    return [line for line in ax.get_lines() if len(line.get_xdata()) > 2]


def test_phase_portrait_is_the_trajectory_with_its_poincare_points(trajectory):
    """The orbit is drawn step by step, each step in the colour of its meshing state; the
    Poincare points over it; the parameters in the title; the boundaries x = +-D."""
    from matplotlib.colors import to_rgba

    fig = dynamics.phase_figure({"impact model": trajectory})
    (ax,) = fig.axes
    assert (ax.get_xlabel(), ax.get_ylabel()) == (dynamics.X, dynamics.V)
    assert ax.get_title() == "impact model\n" + dynamics.parameters_title(trajectory) and "$F$ = 0.08" in ax.get_title()
    (orbit,) = ax.collections
    segments = orbit.get_segments()
    np.testing.assert_array_equal([seg[0] for seg in segments], np.column_stack([trajectory.x, trajectory.v])[:-1])
    np.testing.assert_array_equal(segments[-1][1], [trajectory.x[-1], trajectory.v[-1]])
    expected = [to_rgba(dynamics.STATE_COLOURS[Contact(int(c))]) for c in trajectory.contact[:-1]]
    np.testing.assert_array_equal(orbit.get_colors(), expected)
    (points,) = _data_lines(ax)
    np.testing.assert_array_equal(points.get_xdata(), trajectory.sampled_poincare[:, 0])
    guides = sorted(line.get_xdata()[0] for line in ax.get_lines() if len(line.get_xdata()) == 2)
    assert guides == [-CASE2.backlash, CASE2.backlash]               # the backlash boundaries x = +-D
    assert png_bytes(fig)[:8] == b"\x89PNG\r\n\x1a\n"


def test_force_time_total_is_the_sum_of_both_pairs(trajectory):
    fig = dynamics.force_time_figure(trajectory, periods=4)
    (ax,) = fig.axes
    entering, leaving, total = ax.get_lines()
    np.testing.assert_allclose(total.get_ydata(), entering.get_ydata() + leaving.get_ydata(), rtol=0, atol=1e-15)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["entering pair", "leaving pair", "total"]
    span = total.get_xdata()[-1] - total.get_xdata()[0]
    assert span == pytest.approx(4 * CASE2.period, rel=0.05)          # four mesh periods
    assert ax.get_xlabel() == dynamics.TAU


def test_time_history_has_displacement_over_velocity(trajectory):
    fig = dynamics.time_history_figure(trajectory, periods=3)
    top, bottom = fig.axes
    assert (top.get_ylabel(), bottom.get_ylabel(), bottom.get_xlabel()) == (dynamics.X, dynamics.V, dynamics.TAU)
    n = len(_data_lines(top)[0].get_ydata())
    np.testing.assert_array_equal(_data_lines(top)[0].get_ydata(), trajectory.x[-n:])
    np.testing.assert_array_equal(_data_lines(bottom)[0].get_ydata(), trajectory.v[-n:])


def test_stiffness_figure_plots_both_stiffnesses_in_1e8_n_per_m(pair):
    plain, coupled = mesh_stiffness(pair, samples=64, coupling=False), mesh_stiffness(pair, samples=64)
    fig = meshing.stiffness_figure(plain, coupled)
    ax = fig.axes[0]
    a, b = ax.get_lines()[:2]
    np.testing.assert_allclose(a.get_ydata(), plain.total / 1e8)
    np.testing.assert_allclose(b.get_ydata(), coupled.total / 1e8)
    assert "1e8 N/m" in ax.get_ylabel()


def test_friction_figure_plots_mu(pair):
    fp = friction_along_engagement(pair, samples=51)
    fig = meshing.friction_figure(fp, {"Mi": 0.0, "P": 0.5, "Mo": 1.0})
    line = fig.axes[0].get_lines()[0]
    np.testing.assert_array_equal(line.get_ydata(), fp.mu)
    assert fig.axes[0].get_ylabel() == "friction coefficient mu"


def _sweep(direction: str, values, points) -> SweepResult:
    n = len(values)
    return SweepResult(vary="omega", values=np.asarray(values), poincare=points, period=np.ones(n, dtype=np.int64),
                       tle=np.linspace(-0.1, 0.05, n), status=np.zeros(n, dtype=np.int64),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, np.nan),
                       state_fractions=np.full((n, 3), 1 / 3), response=np.zeros((n, 6)), direction=direction)


def test_bifurcation_figure_has_every_poincare_point_and_the_exponent():
    values = np.array([1.0, 1.5, 2.0])
    points = np.random.default_rng(1).normal(size=(3, 5, 2))
    fig = sweeps.bifurcation_figure({"impact": [_sweep("fixed", values, points)]}, "omega")
    top, bottom = fig.axes
    (cloud,) = top.get_lines()
    np.testing.assert_array_equal(cloud.get_xdata(), np.repeat(values, 5))
    np.testing.assert_array_equal(cloud.get_ydata(), points[:, :, 0].ravel())
    tle_line = [line for line in bottom.get_lines() if len(line.get_xdata()) == 3][0]
    np.testing.assert_array_equal(tle_line.get_ydata(), np.linspace(-0.1, 0.05, 3))
    assert bottom.get_xlabel() == sweeps.SYMBOLS["omega"] and top.get_title() == "impact model"
    titled = sweeps.bifurcation_figure({"impact": [_sweep("fixed", values, points)]}, "omega", base=CASE2)
    assert titled._suptitle.get_text() == (r"$F$ = 0.08, $\xi$ = 0.5, $\varepsilon$ = 0.12, $D$ = 1, "
                                           r"$e$ = 0.555")           # the fixed parameters, not the swept omega


def test_map_figure_shows_period_and_exponent_even_when_every_point_failed():
    v1, v2 = np.array([0.1, 0.2]), np.array([1.0, 1.5, 2.0])
    result = MapResult(axes=(("load", v1), ("omega", v2)), period=np.array([[1, 2, -1], [4, 1, 1]]),
                       tle=np.full((2, 3), np.nan), status=np.full((2, 3), 2),
                       impacts_per_period=np.zeros((2, 3)), state_fractions=np.zeros((2, 3, 3)))
    fig = sweeps.map_figure(result, "impact")
    period_ax, tle_ax = fig.axes[:2]
    mesh = period_ax.collections[0]
    shown = np.ma.filled(mesh.get_array().astype(float), np.nan).reshape(3, 2)
    np.testing.assert_array_equal(shown, [[1, 4], [2, 1], [np.nan, 1]])   # the first --vary along x; no period: blank
    assert (period_ax.get_xlabel(), period_ax.get_ylabel()) == (sweeps.SYMBOLS["load"], sweeps.SYMBOLS["omega"])
    colours = {k: mesh.cmap(mesh.norm(k)) for k in (1, 2, 4)}          # a discrete map: one colour per period
    assert len(set(colours.values())) == 3
    assert np.isfinite(tle_ax.collections[0].norm.vmax)


def test_a_period_one_poincare_map_is_one_point_without_an_offset(trajectory):
    """Case 2 settles on a period-1 orbit (measured on the defaults before issue 23,
    readings.ISSUE12): its Poincare points agree to 1e-13, which drawn as they are looked
    like a chaotic cloud on offset axes; the figure draws the one point."""
    spread = np.ptp(trajectory.sampled_poincare, axis=0).max()
    assert spread < dynamics.ONE_POINT
    fig = dynamics.poincare_figure(trajectory)
    (ax,) = fig.axes
    (point,) = ax.get_lines()
    assert len(point.get_xdata()) == 1
    assert point.get_xdata()[0] == trajectory.sampled_poincare[0, 0]
    assert f"1 distinct point of {len(trajectory.sampled_poincare)}" in ax.get_legend().get_texts()[0].get_text()
    assert not ax.xaxis.get_major_formatter().get_useOffset()


def test_every_bifurcation_kind_has_its_own_marker():
    # a branch figure marks each located bifurcation by its kind: a kind without a marker
    # would end the figure in a KeyError, and two kinds with one marker could not be told apart
    from geardyn.analysis.bifurcations import BifurcationKind

    assert set(sweeps.BIFURCATION_MARKERS) == set(BifurcationKind)
    assert len(set(sweeps.BIFURCATION_MARKERS.values())) == len(BifurcationKind)
