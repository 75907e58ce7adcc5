"""A given boundary restitution of a reading (geardyn.dynamics.readings.Reading).

Reference: ``Range.check`` returns the value "as a float" (geardyn.physics.ranges), and a
reading's ``record`` goes into the JSON records and its ``label`` into the report: a
restitution given as the integer 1 or as a numpy float32 0.5 is kept as the plain floats
1.0 and 0.5 (0.5 is exact in float32), which JSON writes as 1.0 and 0.5.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from geardyn.dynamics.readings import Reading


@pytest.mark.parametrize("given, kept", [(1, 1.0), (np.float32(0.5), 0.5)], ids=["int", "float32"])
def test_a_given_boundary_restitution_is_kept_as_a_float(given, kept):
    reading = Reading(boundary_restitution=given)
    assert type(reading.boundary_restitution) is float and reading.boundary_restitution == kept
    assert json.loads(json.dumps(reading.record()))["boundary_restitution"] == kept
    assert reading.label == f"boundary restitution {kept!r}"
