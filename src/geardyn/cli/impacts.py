"""The impact commands: one tooth impact (Table 2), the switching impacts of a meshing cycle
(Tables 3-5)."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.console import Group

from geardyn.cli.app import (
    ConfigOpt,
    JsonOpt,
    OverwriteOpt,
    PlotOpt,
    TableOpt,
    _claim,
    _config,
    _emit,
    _not_with,
    _plot,
    _say,
    _table,
    _table_file,
    _target,
    _user_errors,
    app,
)
from geardyn.cli.options import (
    LawOpt,
    choices,
)
from geardyn.cli.shared import (
    RestitutionOpt,
)
from geardyn.parameters.calibration import DEFAULT_STIFFNESS
from geardyn.parameters.paper import PAPER_POWER_W
from geardyn.physics.contact import EXPONENTS, ContactStiffness
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.switching import SwitchingReading


def _velocities(values: list[str]) -> list[float]:
    """Parse ``--velocity 1 --velocity 2`` or ``--velocity 1,2,3`` into velocities in their
    range (checked before the pair is built, so that an error is the only line)."""
    from geardyn.physics.impact import IMPACT_RANGES

    out: list[float] = []
    for item in values:
        for part in item.split(","):
            try:
                v = float(part)
            except ValueError:
                raise InvalidParameter("velocity", f"must be a number in m/s, got {part!r}") from None
            out.append(IMPACT_RANGES["velocity"].check("velocity", v))
    if not out:
        raise InvalidParameter("velocity", "give at least one approach velocity in m/s")
    return out


MethodChoice = choices("MethodChoice", ("energy", "impulse"))
ExponentChoice = choices("ExponentChoice", EXPONENTS)


@app.command()
@_user_errors
def impact(method: Annotated[MethodChoice, typer.Option(help="energy (paper 3.2) or impulse (the method it is compared with)")] = MethodChoice.ENERGY,
           velocity: Annotated[list[str], typer.Option(help="approach velocity (m/s); repeat or give a comma list")] = ["1"],
           config: ConfigOpt = None, restitution: RestitutionOpt = None,
           law: LawOpt = None,
           exponent: Annotated[ExponentChoice | None, typer.Option(help="contact exponent: line (10/9, the default), point (3/2) or linear (1)")] = None,
           stiffness: Annotated[ContactStiffness | None, typer.Option(help=f"energy method contact coefficient: mesh (the paper's k(t)), pair (the entering pair's own stiffness at mesh-in) or palmgren (default: {DEFAULT_STIFFNESS.value}); the default restitution is calibrated with mesh or pair")] = None,
           integrate: Annotated[bool, typer.Option("--integrate", help="integrate the contact law instead of the closed form")] = False,
           out_file: TableOpt = None, as_json: JsonOpt = False, plot: PlotOpt = None,
           overwrite: OverwriteOpt = False) -> None:
    """Peak impact force and impact duration (Table 2)."""
    from geardyn.parameters.impacts import impact_table

    method = method.value
    if method == "impulse":           # the impulse method is elastic Hertz contact with its own coefficient
        _not_with("to --method impulse (elastic Hertz contact, n = 3/2)", restitution=restitution, law=law,
                  exponent=exponent, stiffness=stiffness, integrate=integrate)
    plot_target, out_target = _target(plot, "plot", "plot"), _target(out_file, "table")
    _claim(plot_target, out_target, overwrite=overwrite)
    speeds = _velocities(velocity)
    found = impact_table(_config(config).gear_pair(), method, speeds, law=law, restitution=restitution,
                         stiffness=stiffness, exponent=(exponent or ExponentChoice.LINE).value, integrate=integrate,
                         histories=plot is not None)
    payload = found.record()
    rows = payload["rows"]
    _table_file(out_target, rows, payload)

    def figure():
        from geardyn.plotting.meshing import impact_history_figure

        return impact_history_figure(found.histories)

    _plot(figure, plot_target)
    table = _table(f"{method} method",
                   ["v (m/s)", "peak force (N)", "duration (us)", "compression (us)", "restitution (us)", "max deform. (m)"],
                   [(f"{r['velocity_m_per_s']:g}", f"{r['peak_force_N']:.3f}", f"{r['duration_us']:.4f}",
                     f"{r['compression_us']:.4f}", f"{r['restitution_us']:.4f}", f"{r['max_deformation_m']:.4e}")
                    for r in rows])
    _emit(payload, as_json, table)


@app.command()
@_user_errors
def switching(speed: Annotated[float, typer.Option(help="pinion speed (r/min)")] = 1000.0,
              power: Annotated[float, typer.Option(help="transmitted power (W)")] = PAPER_POWER_W,
              config: ConfigOpt = None, restitution: RestitutionOpt = None, law: LawOpt = None,
              reading: Annotated[SwitchingReading, typer.Option(help="peak force: coupled (dynamic + impact force), pulse (impact alone) or unshared (impact + the pair's force where it does not share the load)")] = SwitchingReading.COUPLED,
              stiffness: Annotated[ContactStiffness, typer.Option(help="contact coefficient: mesh (the paper's k(t)), pair (the switching pair's own stiffness) or palmgren; the default restitution is calibrated with mesh or pair")] = ContactStiffness.MESH,
              out_file: TableOpt = None, as_json: JsonOpt = False, plot: PlotOpt = None,
              overwrite: OverwriteOpt = False) -> None:
    """The seven stages of a meshing cycle and the four switching impact forces (Tables 3-5)."""
    from geardyn.parameters.impacts import switching_cycle, switching_timescales
    from geardyn.physics.operating import OperatingPoint
    from geardyn.physics.switching import cycle_force, switching_instants

    plot_target, out_target = _target(plot, "plot", "plot"), _target(out_file, "table")
    _claim(plot_target, out_target, overwrite=overwrite)
    cfg = _config(config)
    gp = cfg.gear_pair()
    op = OperatingPoint(speed, power)
    cycle = switching_cycle(gp, op, law=law, restitution=restitution, stiffness=stiffness, reading=reading,
                            lubrication=cfg.lubrication_model())
    times = switching_timescales(gp, cycle)
    payload = cycle.record() | {"timescales": times.record()}
    _table_file(out_target, cycle.stage_rows(), payload)

    def figure():
        from geardyn.plotting.meshing import cycle_force_figure

        label = f"{speed:g} r/min, {power:g} W"
        return cycle_force_figure({label: cycle_force(gp, cycle, lubrication=cfg.lubrication_model())},
                                  {label: switching_instants(gp, op)})

    _plot(figure, plot_target)
    peaks = {f"{k}_impact": v for k, v in payload["peak_force_N"].items()}
    table = _table(f"meshing cycle at {speed:g} r/min, {power:g} W",
                   ["stage", "duration (us)", "share (%)", "peak force (N)"],
                   [(st["name"].replace("_", " "), f"{st['duration_us']:.4f}", f"{st['percent']:.4f}",
                     f"{peaks[st['name']]:.3f}" if st["name"] in peaks else "") for st in payload["stages"]])
    ts = payload["timescales"]
    natural, mesh = ts["over_natural_period"].values(), ts["over_mesh_period"].values()
    timing = _table("how long the impacts last", None, [
        ("natural period 2 pi / omega_n, mesh period", f"{ts['natural_period_us']:.4g} us, {ts['mesh_period_us']:.4g} us"),
        ("impact duration / natural period", f"{min(natural):.3g} to {max(natural):.3g} (impacts up to "
                                             f"{ts['impulsive_limit']:g})"),
        ("impact duration / mesh period", f"{min(mesh):.3g} to {max(mesh):.3g}")])
    if not ts["impulsive"] and not as_json:
        _say(f"the switching impacts last {min(natural):.3g} to {max(natural):.3g} natural periods of the pair, more "
             f"than the {ts['impulsive_limit']:g} an impact may (docs/model.md 6.8): they are the mesh's own "
             "vibration, not impacts", "warning:", "yellow")
    _emit(payload, as_json, Group(table, timing))
