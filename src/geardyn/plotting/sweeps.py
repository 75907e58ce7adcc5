"""Bifurcation and top-Lyapunov-exponent diagrams (paper 4.5-4.8)."""

from __future__ import annotations

import numpy as np

from geardyn.analysis.bifurcations import BifurcationKind
from geardyn.plotting.figures import new_figure, parameters_text

#: The axis label of each swept dimensionless parameter (mathtext).
SYMBOLS = {"omega": r"$\omega$", "load": r"load $F$", "damping": r"damping $\xi$", "error": r"error $\varepsilon$",
           "backlash": r"half backlash $D$", "restitution": r"restitution $e$"}
X_SECTION = r"$x$ on the Poincare section"
TLE = r"top Lyapunov exponent $\lambda_1$ (1/$\tau$)"


def _symbol(vary: str) -> str:
    return SYMBOLS.get(vary, vary)


def fixed_parameters_title(base, vary: str | tuple[str, ...]) -> str:
    """The parameters a sweep or map kept fixed (all of ``base`` but ``vary``), for a title."""
    return parameters_text(base, (vary,) if isinstance(vary, str) else vary)


def bifurcation_figure(results: dict[str, list], vary: str, rpm_per_omega: float | None = None, base=None):
    """One column per model: Poincare x against the swept value, the TLE below; with
    ``rpm_per_omega`` a sweep over omega drawn against the pinion speed (r/min); the fixed
    parameters of ``base`` (DimensionlessParameters) in the title when given."""
    fig, axes = new_figure(2, len(results), width=5.5 * len(results), height=6, squeeze=False, sharex=True)
    if base is not None:
        fig.suptitle(fixed_parameters_title(base, vary), fontsize=9)
    scale = 1.0 if rpm_per_omega is None else rpm_per_omega
    for col, (name, runs) in enumerate(results.items()):
        top, bottom = axes[0, col], axes[1, col]
        for r, colour in zip(runs, ("C0", "C3")):
            x = np.repeat(r.values * scale, r.poincare.shape[1])
            top.plot(x, r.poincare[:, :, 0].ravel(), ".", ms=2.0, color=colour, alpha=0.8, mew=0)
            order = np.argsort(r.values)
            if np.any(np.isfinite(r.tle)):
                bottom.plot(r.values[order] * scale, r.tle[order], lw=0.8, color=colour, label=r.direction.value)
        bottom.axhline(0.0, color="0.6", lw=0.8)
        top.set_title(f"{name} model" if name else "", fontsize=9)
        top.set_ylabel(X_SECTION)
        bottom.set_ylabel(TLE)
        bottom.set_xlabel(_symbol(vary) if rpm_per_omega is None else "pinion speed (r/min)")
        if len(runs) > 1:
            bottom.legend(fontsize=8)
    return fig


def map_figure(result, model: str, base=None):
    """Period and top Lyapunov exponent over a grid of two parameters, the first of
    ``--vary`` along x; the periods in a discrete colour map (one colour per period found,
    blank: none)."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    (n1, v1), (n2, v2) = result.axes
    fig, axes = new_figure(1, 2, width=11, height=4.2)
    found = sorted({int(p) for p in np.unique(result.period) if p > 0})
    period = np.where(result.period > 0, result.period, np.nan).astype(float).T
    if found:
        edges = np.array([found[0] - 0.5, *[(a + b) / 2 for a, b in zip(found, found[1:])], found[-1] + 0.5])
        cmap = ListedColormap([f"C{i % 10}" for i in range(len(found))])
        im = axes[0].pcolormesh(v1, v2, period, shading="nearest", cmap=cmap, norm=BoundaryNorm(edges, cmap.N))
        bar = fig.colorbar(im, ax=axes[0], label="period (blank: none found)", ticks=found)
        bar.ax.set_yticklabels([str(k) for k in found])
    else:
        axes[0].pcolormesh(v1, v2, period, shading="nearest")
        axes[0].set_title("no period found anywhere", fontsize=9)
    finite = np.abs(result.tle[np.isfinite(result.tle)])
    scale = float(finite.max()) if finite.size and finite.max() > 0 else 1.0     # every point failed: any scale
    im = axes[1].pcolormesh(v1, v2, result.tle.T, shading="nearest", cmap="coolwarm", vmin=-scale, vmax=scale)
    fig.colorbar(im, ax=axes[1], label=TLE)
    for ax in axes:
        ax.set_xlabel(_symbol(n1))
        ax.set_ylabel(_symbol(n2))
    fig.suptitle(f"{model} model" + ("" if base is None else f"; {fixed_parameters_title(base, (n1, n2))}"),
                 fontsize=10)
    return fig


#: Marker of each located bifurcation kind on a branch figure.
BIFURCATION_MARKERS = {BifurcationKind.PERIOD_DOUBLING: ("o", "C3"), BifurcationKind.FOLD: ("s", "C2"),
                       BifurcationKind.NEIMARK_SACKER: ("P", "C6"), BifurcationKind.GRAZING: ("^", "C1"),
                       BifurcationKind.IMPACT_COUNT_CHANGE: ("v", "C4"), BifurcationKind.IMPACT_SEQUENCE_CHANGE: ("D", "C5")}


def branches_figure(branches: list, vary: str, model: str, sweep=None, rpm_per_omega: float | None = None):
    """Continued branches: the orbits' x on the section against the parameter,
    stable parts solid, unstable dashed, one colour per period, the located bifurcations
    marked; over the brute-force bifurcation diagram ``sweep`` (a SweepResult) when given;
    with ``rpm_per_omega`` branches over omega drawn against the pinion speed (r/min)."""
    fig, ax = new_figure(1, 1, width=7.5, height=4.5)
    scale = 1.0 if rpm_per_omega is None else rpm_per_omega
    if sweep is not None:
        ax.plot(np.repeat(sweep.values * scale, sweep.poincare.shape[1]), sweep.poincare[:, :, 0].ravel(), ".", ms=1.0,
                color="0.65", label="brute-force sweep", zorder=1)
    periods = sorted({b.period for b in branches})
    colours = {k: f"C{i % 10}" for i, k in enumerate(periods)}
    shown: set = set()
    for b in branches:
        for stable, style in ((True, "-"), (False, "--")):
            y = np.where(b.stable == stable, b.points[:, 0], np.nan)
            label = f"period-{b.period} {'stable' if stable else 'unstable'}"
            ax.plot(b.values * scale, y, style, lw=1.2, color=colours[b.period], zorder=2,
                    label=None if label in shown else label)
            shown.add(label)
        for f in b.bifurcations:
            marker, colour = BIFURCATION_MARKERS[f.kind]
            ax.plot(f.value * scale, f.point[0], marker, ms=6, mfc="none", mec=colour, mew=1.4, zorder=3,
                    label=None if f.kind in shown else f.kind.value)
            shown.add(f.kind)
    ax.set_xlabel(_symbol(vary) if rpm_per_omega is None else "pinion speed (r/min)")
    ax.set_ylabel(X_SECTION)
    ax.set_title("continued periodic orbits" + (f", {model} model" if model else ""), fontsize=9)
    ax.legend(fontsize=7, loc="best")
    return fig


def response_figure(curves: list[dict], axis_label: str, amplitude_label: str, hysteresis: list[tuple[float, float]],
                    model: str):
    """A frequency response: the RMS of the dynamic transmission error (top) and
    the dynamic factor (bottom) against the swept value, one curve per direction
    (``curves``: direction, values, rms, dynamic factor, jumps on the same axis), the
    jumps marked by arrows and the ranges where the directions differ shaded."""
    fig, (top, bottom) = new_figure(2, 1, width=7.5, height=6.0, sharex=True)
    colours = {"up": "C0", "down": "C3", "fixed": "C0"}
    for c in curves:
        order = np.argsort(c["values"])
        x, rms, factor = c["values"][order], c["rms"][order], c["dynamic_factor"][order]
        at = np.searchsorted(x, [j["value"] for j in c["jumps"]])      # no line across a jump: its arrow shows it
        x, rms, factor = (np.insert(a, at, np.nan) for a in (x, rms, factor))
        colour = colours[c["direction"]]
        top.plot(x, rms, ".-", ms=3, lw=1.0, color=colour, label=c["direction"])
        bottom.plot(x, factor, ".-", ms=3, lw=1.0, color=colour)
        for j in c["jumps"]:
            top.annotate("", xy=(j["value"], j["after"]), xytext=(j["value"], j["before"]),
                         arrowprops={"arrowstyle": "->", "color": colour, "lw": 1.2})
    for a, b in hysteresis:
        for ax in (top, bottom):
            ax.axvspan(a, b, color="0.9", zorder=0)
    top.set_ylabel(amplitude_label)
    bottom.set_ylabel("dynamic factor")
    bottom.set_xlabel(axis_label)
    top.set_title(f"frequency response, {model} model (arrows: jumps; shaded: up and down differ)", fontsize=9)
    top.legend(fontsize=8)
    return fig
