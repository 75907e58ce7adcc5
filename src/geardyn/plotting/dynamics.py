"""Figures of one trajectory: phase portrait with Poincare points, Poincare map,
force-time diagram and time history (paper 4.3-4.4)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from geardyn.physics.meshing import Contact
from geardyn.plotting.figures import new_figure, parameters_text

if TYPE_CHECKING:
    from geardyn.dynamics.simulate import Trajectory


#: Axis labels (mathtext): the relative displacement, its velocity, the dimensionless time.
X, V, TAU = r"$x$", r"$\mathrm{d}x/\mathrm{d}\tau$", r"$\tau$"
#: The colour of each meshing state in a phase portrait.
STATE_COLOURS = {Contact.DISENGAGED: "C0", Contact.SURFACE: "C2", Contact.BACK: "C1"}
#: Poincare points closer than this (relative to the larger of 1 and their size) are one point.
ONE_POINT = 1e-8


def parameters_title(tr: "Trajectory") -> str:
    """The dimensionless parameters of a run, for a figure's title (the restitution only
    where the model has impacts)."""
    return parameters_text(tr.params, () if tr.model == "impact" else ("restitution",))


def _boundaries(ax, backlash: float, vertical: bool) -> None:
    for d in (backlash, -backlash):
        (ax.axvline if vertical else ax.axhline)(d, color="0.7", lw=0.8, ls=":")


def phase_portrait(ax, tr: "Trajectory", label: str | None = None) -> None:
    """x-v phase portrait of the sampled periods coloured by the meshing state of each
    step (disengagement, tooth surface meshing, tooth back contact), Poincare points as dots."""
    from matplotlib.collections import LineCollection

    points = np.column_stack([tr.x, tr.v])
    segments = np.stack([points[:-1], points[1:]], axis=1)
    states = tr.contact[:-1] if tr.contact.size == len(tr.x) else np.zeros(len(segments), dtype=int)
    colours = [STATE_COLOURS[Contact(int(c))] for c in states]
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=0.7))
    for state in sorted({int(c) for c in states}):
        ax.plot([], [], color=STATE_COLOURS[Contact(state)], lw=1.5, label=Contact(state).label)
    pts = tr.sampled_poincare
    ax.plot(pts[:, 0], pts[:, 1], "o", ms=3, color="C3", label=label or "Poincare points")
    ax.autoscale_view()
    _boundaries(ax, tr.params.backlash, vertical=True)
    ax.set_xlabel(X)
    ax.set_ylabel(V)
    ax.legend(fontsize=7, loc="best")


def phase_figure(trajectories: dict[str, "Trajectory"], title: str = ""):
    """Phase portraits side by side (e.g. the models with and without impacts)."""
    fig, axes = new_figure(1, len(trajectories), width=5 * len(trajectories), height=4, squeeze=False)
    for ax, (name, tr) in zip(axes[0], trajectories.items()):
        phase_portrait(ax, tr)
        ax.set_title(f"{name}\n{parameters_title(tr)}", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def poincare_figure(tr: "Trajectory"):
    """The Poincare points of the sampled periods; points that coincide to
    :data:`ONE_POINT` (a period-k orbit) are drawn once each, with their count, and the
    axes never shift to an offset (a 1e-13 cloud is not chaos)."""
    fig, ax = new_figure(width=5, height=4)
    pts = tr.sampled_poincare
    scale = max(1.0, float(np.abs(pts).max())) if pts.size else 1.0
    distinct = []
    for p in pts:
        if not any(np.abs(p - q).max() <= ONE_POINT * scale for q in distinct):
            distinct.append(p)
    if pts.size and len(distinct) <= len(pts) // 2:
        d = np.array(distinct)
        ax.plot(d[:, 0], d[:, 1], "o", ms=6, color="C3",
                label=f"{len(d)} distinct point{'s' if len(d) > 1 else ''} of {len(pts)} (within {ONE_POINT:g})")
        ax.legend(fontsize=8)
    else:
        ax.plot(pts[:, 0], pts[:, 1], ".", ms=4)
    ax.ticklabel_format(useOffset=False)
    ax.set_xlabel(f"{X} at the period starts")
    ax.set_ylabel(V)
    ax.set_title(f"Poincare map, {tr.model} model\n{parameters_title(tr)}", fontsize=8)
    return fig


def force_time_figure(tr: "Trajectory", periods: int = 4):
    """Meshing forces of both pairs over the last ``periods`` mesh periods."""
    fig, ax = new_figure(height=3.5)
    n = min(len(tr.time), periods * max(1, len(tr.time) // max(tr.periods, 1)))
    t = tr.time[-n:]
    ax.plot(t, tr.force[-n:, 0], lw=0.8, label="entering pair")
    ax.plot(t, tr.force[-n:, 1], lw=0.8, label="leaving pair")
    ax.plot(t, tr.force[-n:].sum(axis=1), "k", lw=0.8, label="total")
    ax.set_xlabel(TAU)
    ax.set_ylabel("meshing force (dimensionless)")
    ax.legend(fontsize=8)
    ax.set_title(f"Force-time diagram, {tr.model} model\n{parameters_title(tr)}", fontsize=8)
    return fig


def time_history_figure(tr: "Trajectory", periods: int = 20):
    fig, axes = new_figure(2, 1, height=4.5, sharex=True)
    n = min(len(tr.time), periods * max(1, len(tr.time) // max(tr.periods, 1)))
    axes[0].plot(tr.time[-n:], tr.x[-n:], lw=0.8)
    _boundaries(axes[0], tr.params.backlash, vertical=False)
    axes[0].set_ylabel(X)
    axes[0].set_title(f"Time history, {tr.model} model\n{parameters_title(tr)}", fontsize=8)
    axes[1].plot(tr.time[-n:], tr.v[-n:], lw=0.8)
    axes[1].set_ylabel(V)
    axes[1].set_xlabel(TAU)
    return fig


def poincare_history_figure(tr: "Trajectory", steady: int | None = None):
    """x of the Poincare points over all cycles (transient included)."""
    fig, ax = new_figure(height=3.2)
    ax.plot(np.arange(len(tr.poincare)), tr.poincare[:, 0], ".", ms=2)
    if steady is not None:
        ax.axvline(steady, color="C3", lw=0.8, label=f"steady state from cycle {steady}")
        ax.legend(fontsize=8)
    ax.set_xlabel("meshing cycle")
    ax.set_ylabel(f"{X} at the period start")
    ax.set_title("Transient: Poincare points over the meshing cycles", fontsize=9)
    return fig


def spectrum_figure(orders: np.ndarray, amplitude: np.ndarray, unit: str, mesh_hz: float | None = None,
                    max_order: float = 6.0):
    """The amplitude spectrum of the DTE up to ``max_order`` mesh orders, on a
    log scale, the mesh harmonics marked; with ``mesh_hz`` (the mesh frequency, Hz) the
    axis is in Hz."""
    fig, ax = new_figure(1, 1, width=7.5, height=3.8)
    scale = 1.0 if mesh_hz is None else mesh_hz
    shown = orders <= max_order
    ax.semilogy(orders[shown] * scale, amplitude[shown], lw=0.9)
    for k in range(1, int(max_order) + 1):
        ax.axvline(k * scale, color="C3", lw=0.7, ls="--", alpha=0.6)
    ax.set_xlabel("frequency / mesh frequency" if mesh_hz is None else "frequency (Hz)")
    ax.set_ylabel(f"DTE amplitude ({unit})")
    ax.set_title("spectrum of the steady response, Hann window (dashed: mesh harmonics)", fontsize=9)
    return fig
