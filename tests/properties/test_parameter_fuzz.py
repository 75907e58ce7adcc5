"""Fuzzing the parameter models: any value either builds a valid object or raises
InvalidParameter naming the field -- never another exception, never a silent NaN."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn.dynamics.models import MeshExcitation
from geardyn.dynamics.simulate import Integration
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.operating import OperatingPoint

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

ANY = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**9, 10**9), st.booleans(),
                st.text(max_size=3), st.none(), st.just(1e308), st.just(-0.0))
FIELDS = ("load", "omega", "damping", "error", "backlash", "restitution")


@settings(max_examples=300, deadline=None)
@given(st.fixed_dictionaries({f: ANY for f in FIELDS}))
def test_dimensionless_parameters(values):
    try:
        p = DimensionlessParameters(**values)
    except InvalidParameter as exc:
        assert exc.field in FIELDS
        return
    for f in FIELDS:
        assert math.isfinite(getattr(p, f))
    assert p.omega > 0 and p.backlash > 0 and 0 < p.restitution <= 1 and p.period > 0


@settings(max_examples=200, deadline=None)
@given(ANY, ANY)
def test_operating_point(speed, power):
    try:
        op = OperatingPoint(speed, power)
    except InvalidParameter as exc:
        assert exc.field in ("speed", "power")
        return
    assert math.isfinite(op.pinion_torque) and op.pinion_torque > 0


@settings(max_examples=200, deadline=None)
@given(ANY, ANY, ANY)
def test_integration_settings(rtol, atol, samples):
    try:
        it = Integration(rtol=rtol, atol=atol, samples_per_period=samples)
    except InvalidParameter as exc:
        assert exc.field in ("rtol", "atol", "samples_per_period")
        return
    assert (it.rtol, it.atol, it.samples_per_period) == (rtol, atol, samples)
    assert math.isfinite(it.rtol) and 0 < it.rtol < 1 and math.isfinite(it.atol) and 0 < it.atol < 1
    assert isinstance(it.samples_per_period, int) and not isinstance(it.samples_per_period, bool)
    assert 0 <= it.samples_per_period <= 10**4


@settings(max_examples=100, deadline=None)
@given(ANY, st.sampled_from(["tvms", "square", "harmonic", "cubic"]))
def test_mesh_excitation(ratio, stiffness):
    try:
        ex = MeshExcitation(stiffness=stiffness, stiffness_ratio=ratio)
    except InvalidParameter as exc:
        # an unknown representation is named first, then a ratio that is not one
        assert exc.field == ("stiffness" if stiffness == "cubic" else "stiffness_ratio")
        return
    assert stiffness != "cubic"
    assert ex.stiffness.value == stiffness
    assert math.isfinite(ex.stiffness_ratio) and ex.stiffness_ratio >= 1
