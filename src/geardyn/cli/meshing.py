"""The meshing commands: the pair's geometry, its mesh stiffness, its friction coefficient."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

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
    from geardyn.physics.foundation import sainsot_fit
    from geardyn.physics.meshing import MeshGeometry, pair_record

    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    gp = _config(config).gear_pair()
    payload = pair_record(gp, speed)
    rows = [("contact ratio", f"{payload['contact_ratio']:.6f}"), ("base pitch", f"{payload['base_pitch_m'] * 1e3:.4f} mm"),
            ("centre distance", f"{payload['centre_distance_m'] * 1e3:.4f} mm"),
            ("equivalent mass", f"{payload['equivalent_mass_kg']:.4e} kg")]
    rows += [(f"{k} on the line of action", f"{v * 1e3:.4f} mm") for k, v in payload["line_of_action_m"].items()]
    rows += [(f"{name} radii pitch/base/tip/root", " / ".join(f"{r * 1e3:.4f}" for r in radii.values()) + " mm")
             for name, radii in payload["radii_m"].items()]
    for name, fit in sainsot_fit(gp).items():
        outside = [f"{label} = {value:.4g} outside {lo:g}-{hi:g}" for label, value, lo, hi in fit["outside"]]
        rows.append((f"{name} Sainsot fit (h_f, theta_f)", f"{fit['h_f']:.4g}, {fit['theta_f']:.4g}: "
                     + ("; ".join(outside) + " (the fit is extrapolated)" if outside else "inside its range")))
    if speed is not None:
        rows += [("mesh period", f"{payload['mesh_period_s'] * 1e6:.2f} us"),
                 ("double-tooth zone", f"{payload['double_tooth_s'] * 1e6:.2f} us"),
                 ("single-tooth zone", f"{payload['single_tooth_s'] * 1e6:.2f} us")]

    def figure():
        from geardyn.plotting.meshing import line_of_action_figure

        return line_of_action_figure(MeshGeometry(gp))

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
    payload = ms.record()
    if out_target is not None:
        from geardyn.io.datasets import stiffness_dataset, write_dataset

        write_dataset(stiffness_dataset(ms, gp, samples=samples), out_target)
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.meshing import stiffness_figure

        other = mesh_stiffness(gp, samples=samples, coupling=not coupling)
        return stiffness_figure(*((ms, other) if not coupling else (other, ms)))

    _plot(figure, plot_target)
    rows = [("coupling of adjacent teeth", "on" if coupling else "off"), ("mean", f"{payload['mean_N_per_m']:.5e} N/m"),
            ("double-tooth zone mean", f"{payload['double_zone_mean_N_per_m']:.5e} N/m"),
            ("single-tooth zone mean", f"{payload['single_zone_mean_N_per_m']:.5e} N/m"),
            ("min / max", f"{payload['min_N_per_m']:.5e} / {payload['max_N_per_m']:.5e} N/m"),
            ("Hertzian contact stiffness", f"{payload['hertz_N_per_m']:.5e} N/m"),
            ("double-tooth fraction of the period", f"{payload['double_zone_fraction']:.6f}")]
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
    payload = {"speed_rpm": speed, "power_W": power, **fp.record(), "viscosity_cP": cfg.lubrication.viscosity_cP,
               "roughness_um": cfg.lubrication.roughness_um}

    def figure():
        from geardyn.plotting.meshing import friction_figure

        pos = MeshGeometry(gp).positions
        span = pos["Mo"] - pos["Mi"]
        return friction_figure(fp, {k: (v - pos["Mi"]) / span for k, v in pos.items()})

    _plot(figure, plot_target)
    rows = [("speed / power", f"{speed:g} r/min / {power:g} W"), ("mu at mesh-in", f"{payload['mu_mesh_in']:.5f}"),
            ("mu at the pitch point", f"{payload['mu_pitch']:.5f}"), ("mu at mesh-out", f"{payload['mu_mesh_out']:.5f}"),
            ("largest mu", f"{payload['mu_max']:.5f}")]
    _emit(payload, as_json, _table("friction coefficient", None, rows))
