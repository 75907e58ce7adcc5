"""The mesh harmonics read off a spectrum (geardyn.analysis.spectrum.mesh_harmonics, issue 14).

Reference (by hand): over P = 8 whole mesh periods the bins lie at orders k / 8. A cosine of
amplitude 1 at the mesh frequency (order 1, bin 8) and one of amplitude 3 three bins above
it (order 11/8, a sideband) are both on bins: with the periodic Hann window each reads its
amplitude on its bin and half of it on its two neighbours, nothing farther (Harris 1978).
The first mesh harmonic is "the largest bin within one bin of" order 1 (the docstring):
bins 7, 8, 9 hold 0.5, 1, 0.5, so it is 1; the sideband's own bins (10, 11, 12) are two or
more bins away and do not count. Orders 2 to 5 carry nothing.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from geardyn.analysis.spectrum import mesh_harmonics, spectrum

PERIODS, SAMPLES = 8, 32


def test_a_sideband_two_bins_beyond_the_window_is_not_the_mesh_harmonic():
    t = np.arange(PERIODS * SAMPLES) / SAMPLES                   # time in mesh periods
    x = 0.7 + np.cos(2 * np.pi * t) + 3.0 * np.cos(2 * np.pi * (1 + 3 / PERIODS) * t)
    orders, amplitude = spectrum(SimpleNamespace(x=x, periods=PERIODS))
    assert orders[0] == pytest.approx(1 / PERIODS)
    bins = {k: amplitude[np.argmin(np.abs(orders - k / PERIODS))] for k in range(7, 13)}
    assert [bins[k] for k in range(7, 13)] == pytest.approx([0.5, 1.0, 0.5, 1.5, 3.0, 1.5], abs=1e-12)
    harmonics = mesh_harmonics(orders, amplitude)
    assert harmonics == pytest.approx([1.0, 0.0, 0.0, 0.0, 0.0], abs=1e-12)
