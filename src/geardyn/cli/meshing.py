"""The meshing commands: the pair's geometry, its mesh stiffness, its friction coefficient."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from geardyn.cli.app import (
    ConfigOpt,
    JsonOpt,
    OverwriteOpt,
    PlotOpt,
    _claim,
    _config,
    _emit,
    _plot,
    _table,
    _target,
    _user_errors,
    app,
)
from geardyn.parameters.paper import PAPER_POWER_W


@app.command()
@_user_errors
def pair(config: ConfigOpt = None,
         speed: Annotated[float | None, typer.Option(help="pinion speed (r/min) for the mesh timing")] = None,
         as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """Geometry and mesh timing of the gear pair (Table 1 by default)."""
    from geardyn.physics.foundation import SAINSOT_RANGE
    from geardyn.physics.meshing import MeshGeometry

    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    gp = _config(config).gear_pair()
    geom = MeshGeometry(gp)
    p, g = gp.tooth(gp.pinion), gp.tooth(gp.gear)
    payload = {
        "contact_ratio": gp.contact_ratio, "base_pitch_m": gp.base_pitch,
        "centre_distance_m": gp.centre_distance, "line_of_action_length_m": gp.line_of_action_length,
        "line_of_action_m": geom.positions, "equivalent_mass_kg": gp.equivalent_mass,
        "double_zone_fraction": geom.double_zone_fraction,
        "radii_m": {name: {"pitch": t.pitch_radius, "base": t.base_radius, "tip": t.tip_radius, "root": t.root_radius}
                    for name, t in (("pinion", p), ("gear", g))},
    }
    rows = [("contact ratio", f"{gp.contact_ratio:.6f}"), ("base pitch", f"{gp.base_pitch * 1e3:.4f} mm"),
            ("centre distance", f"{gp.centre_distance * 1e3:.4f} mm"),
            ("equivalent mass", f"{gp.equivalent_mass:.4e} kg")]
    rows += [(f"{k} on the line of action", f"{v * 1e3:.4f} mm") for k, v in geom.positions.items()]
    for name, t in (("pinion", p), ("gear", g)):
        rows.append((f"{name} radii pitch/base/tip/root",
                     " / ".join(f"{r * 1e3:.4f}" for r in (t.pitch_radius, t.base_radius, t.tip_radius, t.root_radius)) + " mm"))
    payload["sainsot_fit"] = {}
    for name, gear in (("pinion", gp.pinion), ("gear", gp.gear)):
        h_f, theta_f = gp.tooth(gear).root_radius / gear.bore_radius, gp.tooth(gear).fillet_root_angle
        outside = [f"{label} = {value:.4g} outside {lo:g}-{hi:g}" for label, value in (("h_f", h_f), ("theta_f", theta_f))
                   for lo, hi in [SAINSOT_RANGE[label]] if not lo <= value <= hi]
        payload["sainsot_fit"][name] = {"h_f": h_f, "theta_f": theta_f, "inside": not outside}
        rows.append((f"{name} Sainsot fit (h_f, theta_f)", f"{h_f:.4g}, {theta_f:.4g}: "
                     + ("; ".join(outside) + " (the fit is extrapolated)" if outside else "inside its range")))
    if speed is not None:
        double, single = geom.zone_durations(speed)
        payload.update(speed_rpm=speed, mesh_period_s=geom.mesh_period(speed), double_tooth_s=double, single_tooth_s=single)
        rows += [("mesh period", f"{geom.mesh_period(speed) * 1e6:.2f} us"),
                 ("double-tooth zone", f"{double * 1e6:.2f} us"), ("single-tooth zone", f"{single * 1e6:.2f} us")]

    def figure():
        from geardyn.plotting.meshing import line_of_action_figure

        return line_of_action_figure(geom)

    _plot(figure, plot_target)
    _emit(payload, as_json, _table("gear pair", None, rows))


@app.command()
@_user_errors
def stiffness(config: ConfigOpt = None,
              coupling: Annotated[bool, typer.Option("--coupling/--no-coupling", help="adjacent-tooth foundation coupling")] = True,
              samples: Annotated[int, typer.Option(help="phases per mesh period")] = 400,
              out_file: Annotated[Path | None, typer.Option("--out", help="write every component to this netCDF file")] = None,
              as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """Time-varying mesh stiffness and its components over one mesh period."""
    from geardyn.physics.mesh_stiffness import mesh_stiffness

    out_target, plot_target = _target(out_file, "stiffness"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    gp = _config(config).gear_pair()
    ms = mesh_stiffness(gp, samples=samples, coupling=coupling)
    mean, double, single = ms.zone_means()
    payload = {"coupling": coupling, "mean_N_per_m": mean, "double_zone_mean_N_per_m": double,
               "single_zone_mean_N_per_m": single, "double_zone_fraction": ms.double_zone_fraction,
               "hertz_N_per_m": ms.hertz, "min_N_per_m": float(ms.total.min()), "max_N_per_m": float(ms.total.max()),
               "phase": ms.phase.tolist(), "k_N_per_m": ms.total.tolist()}
    if out_target is not None:
        from geardyn.io.datasets import stiffness_dataset, write_dataset

        write_dataset(stiffness_dataset(ms, gp, samples=samples), out_target)
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.meshing import stiffness_figure

        other = mesh_stiffness(gp, samples=samples, coupling=not coupling)
        return stiffness_figure(*((ms, other) if not coupling else (other, ms)))

    _plot(figure, plot_target)
    rows = [("coupling of adjacent teeth", "on" if coupling else "off"), ("mean", f"{mean:.5e} N/m"),
            ("double-tooth zone mean", f"{double:.5e} N/m"), ("single-tooth zone mean", f"{single:.5e} N/m"),
            ("min / max", f"{ms.total.min():.5e} / {ms.total.max():.5e} N/m"),
            ("Hertzian contact stiffness", f"{ms.hertz:.5e} N/m"),
            ("double-tooth fraction of the period", f"{ms.double_zone_fraction:.6f}")]
    _emit(payload, as_json, _table("mesh stiffness", None, rows))


@app.command()
@_user_errors
def friction(config: ConfigOpt = None,
             speed: Annotated[float, typer.Option(help="pinion speed (r/min)")] = 1000.0,
             power: Annotated[float, typer.Option(help="transmitted power (W)")] = PAPER_POWER_W,
             samples: Annotated[int, typer.Option(help="points over one tooth engagement")] = 401,
             as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """Time-varying friction coefficient over one tooth engagement (Xu et al. 2007)."""
    from geardyn.physics.friction import friction_along_engagement
    from geardyn.physics.meshing import MeshGeometry

    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    cfg = _config(config)
    gp = cfg.gear_pair()
    fp = friction_along_engagement(gp, speed_rpm=speed, power_W=power, lubrication=cfg.lubrication_model(),
                                   samples=samples)
    payload = {"speed_rpm": speed, "power_W": power, "mu_mesh_in": fp.mu_mesh_in, "mu_mesh_out": fp.mu_mesh_out,
               "mu_pitch": fp.mu_pitch, "mu_max": float(np.max(fp.mu)),
               "viscosity_cP": cfg.lubrication.viscosity_cP, "roughness_um": cfg.lubrication.roughness_um,
               "phase": fp.phase.tolist(), "mu": fp.mu.tolist()}

    def figure():
        from geardyn.plotting.meshing import friction_figure

        pos = MeshGeometry(gp).positions
        span = pos["Mo"] - pos["Mi"]
        return friction_figure(fp, {k: (v - pos["Mi"]) / span for k, v in pos.items()})

    _plot(figure, plot_target)
    rows = [("speed / power", f"{speed:g} r/min / {power:g} W"), ("mu at mesh-in", f"{fp.mu_mesh_in:.5f}"),
            ("mu at the pitch point", f"{fp.mu_pitch:.5f}"), ("mu at mesh-out", f"{fp.mu_mesh_out:.5f}"),
            ("largest mu", f"{np.max(fp.mu):.5f}")]
    _emit(payload, as_json, _table("friction coefficient", None, rows))
