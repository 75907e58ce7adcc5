"""The readings study as a picture: the share of each group's numbers within tolerance
for every reading."""

from __future__ import annotations

import matplotlib
import numpy as np

from geardyn.plotting.figures import new_figure


def readings_figure(labels: list[str], groups: list[str], share: np.ndarray):
    """A heat map, one row per reading (``labels``) and one column per group: ``share``
    (readings, groups) in [0, 1], NaN (grey) where a group has nothing judged."""
    height = 1.2 + 0.16 * len(labels)
    fig, ax = new_figure(1, 1, width=11, height=height)
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.85")
    im = ax.imshow(np.ma.masked_invalid(share), aspect="auto", cmap=cmap, vmin=0.0, vmax=1.0,
                   interpolation="nearest")
    ax.set_xticks(range(len(groups)), groups, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(len(labels)), labels, fontsize=6 if len(labels) > 30 else 8)
    fig.colorbar(im, ax=ax, label="share within tolerance")
    return fig
