"""The spectrum of a steady response: the one-sided amplitude spectrum of the
dynamic transmission error over the sampled periods, with a periodic (DFT-even) Hann
window, in orders of the mesh frequency.

The samples of :func:`~geardyn.dynamics.simulate.simulate` are equally spaced, n per mesh
period over P whole periods, so bin k lies at order k / P of the mesh frequency and the
mesh harmonics and the subharmonics of a period-p response (orders j / p, p dividing P)
fall on bins. The amplitude is 2 |X_k| / sum(w) (the window's coherent gain undone), so a
sinusoid on a bin reads its amplitude and spreads over that bin and its two neighbours
only; the window keeps a non-periodic response's leakage local (Harris 1978, Proc. IEEE
66(1) 51-83).
"""

from __future__ import annotations

import numpy as np
from scipy.signal.windows import hann

from geardyn.dynamics.simulate import Trajectory
from geardyn.physics.errors import InvalidParameter

#: The mesh harmonics a result lists.
HARMONICS = 5


def spectrum(tr: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """(orders of the mesh frequency, amplitude of x in half backlashes) of the sampled
    periods of ``tr``, without the mean (order 0 is left out)."""
    if tr.x.size < 4 * tr.periods:
        raise InvalidParameter("samples", "the spectrum needs at least 4 samples per mesh period")
    window = hann(tr.x.size, sym=False)
    coefficients = np.fft.rfft((tr.x - tr.x.mean()) * window)
    orders = np.arange(coefficients.size) / tr.periods
    return orders[1:], 2.0 * np.abs(coefficients[1:]) / window.sum()


def mesh_harmonics(orders: np.ndarray, amplitude: np.ndarray, count: int = HARMONICS) -> list[float]:
    """The amplitudes at the mesh harmonics 1..``count`` of a :func:`spectrum`: the largest
    bin within one bin of each order (the window spreads a line over three bins)."""
    step = orders[1] - orders[0]
    return [float(amplitude[np.abs(orders - k) <= 1.01 * step].max()) for k in range(1, count + 1)]
