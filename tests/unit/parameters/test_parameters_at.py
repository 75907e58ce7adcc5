"""A run's dimensionless parameters and its operating point
(geardyn.parameters.operating_point.parameters_at): the dimensionless numbers with the
restitution given or calibrated, or a physical operating point made dimensionless, which
replaces the numbers.

References: the calibrated restitutions of Table 1 (tests/unit/parameters/test_calibration.py):
0.95498 (LN, K of the pair: the default), 0.95599 (HC), 0.55499 (LN, K of the mesh); the
Table 1 pair at 5e5 r/min, 800 W and 100 um of backlash: omega 0.282450 with the coupling of
adjacent teeth, 0.257918 without, half backlash 50 um
(tests/unit/parameters/test_at_operating_point.py).
"""

from __future__ import annotations

import dataclasses

import pytest

from geardyn.parameters.calibration import default_restitution
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.operating_point import (
    OperatingPointSI,
    at_operating_point,
    parameters_at,
)
from geardyn.physics.contact import ContactStiffness, HysteresisLaw
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

NUMBERS = {"load": 0.1, "omega": 1.2, "damping": 0.15, "error": 0.2, "backlash": 1.0}
POINT = OperatingPointSI(speed_rpm=5e5, power_W=800.0, backlash_um=100.0)


def test_without_a_point_the_numbers_with_the_calibrated_restitution(pair):
    params, at = parameters_at(pair, NUMBERS)
    assert at is None
    assert params == DimensionlessParameters(**NUMBERS, restitution=default_restitution())
    assert params.restitution == pytest.approx(0.95498, abs=1e-5)


@pytest.mark.parametrize("options, e", [
    ({"law": HysteresisLaw.HUNT_CROSSLEY}, 0.95599),
    ({"impact_stiffness": ContactStiffness.MESH}, 0.55499),
    ({"impact_stiffness": "mesh"}, 0.55499),
    ({"restitution": 0.7, "law": HysteresisLaw.HUNT_CROSSLEY}, 0.7),
])
def test_without_a_point_the_restitution_follows_the_law_and_reading_or_is_kept(pair, options, e):
    params, at = parameters_at(pair, NUMBERS, **options)
    assert at is None and params.restitution == pytest.approx(e, abs=1e-5)
    assert dataclasses.replace(params, restitution=0.5) == DimensionlessParameters(**NUMBERS, restitution=0.5)


def test_a_bad_restitution_or_number_is_refused(pair):
    with pytest.raises(InvalidParameter):
        parameters_at(pair, NUMBERS, restitution=1.5)
    with pytest.raises(InvalidParameter) as info:
        parameters_at(pair, NUMBERS | {"damping": -1.0})
    assert info.value.field == "damping"


def test_a_point_replaces_the_numbers(pair):
    params, at = parameters_at(pair, NUMBERS, POINT)
    assert at == at_operating_point(pair, POINT) and params == at.params
    assert at.point == POINT and at.half_backlash_m == pytest.approx(50e-6, rel=1e-14)
    assert params.omega == pytest.approx(0.282450, abs=5e-7)          # not the numbers' 1.2
    assert params.restitution == default_restitution()
    assert at.rpm_per_omega * params.omega == pytest.approx(5e5, rel=1e-12)


def test_at_a_point_the_restitution_and_the_coupling_are_passed_on(pair):
    params, at = parameters_at(pair, NUMBERS, POINT, law=HysteresisLaw.HUNT_CROSSLEY, coupling=False)
    assert params.restitution == pytest.approx(0.95599, abs=1e-5)
    assert params.omega == pytest.approx(0.257918, abs=5e-7)
    assert at == at_operating_point(pair, POINT, law=HysteresisLaw.HUNT_CROSSLEY, coupling=False)
    mesh, _ = parameters_at(pair, NUMBERS, POINT, impact_stiffness="mesh")
    assert mesh.restitution == pytest.approx(0.55499, abs=1e-5)
    given, _ = parameters_at(pair, NUMBERS, POINT, restitution=0.8)
    assert given.restitution == 0.8


def test_a_point_whose_speed_leaves_the_omega_range_is_refused(pair):
    with pytest.raises(InvalidParameter) as info:
        parameters_at(pair, NUMBERS, OperatingPointSI(speed_rpm=1000.0, torque_Nm=1.0, backlash_um=100.0))
    assert info.value.field == "speed" and "r/min" in str(info.value)
