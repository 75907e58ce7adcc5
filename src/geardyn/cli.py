"""The ``geardyn`` command line: a thin typer shell over the public API.

Every command takes ``--json`` (a machine-readable result on stdout), exits 0 on success
and 2 with a one-line message on bad input.
"""

from __future__ import annotations

import contextvars
import functools
import logging
import sys
import warnings
from contextlib import ExitStack
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console, Group
from rich.table import Table
from rich.text import Text
from typer.core import TyperGroup

from geardyn.cli_options import (
    ContinuationChoice,
    LawOpt,
    ModelChoice,
    ModelOptions,
    ModelsChoice,
    RtolOpt,
    StartStateOpt,
    SweepChoice,
    VaryChoice,
    MODEL_OPTIONS,
    X0Opt,
    build_models,
    choices,
    initial_state,
    shared_options,
    typed_options,
)
from geardyn.io.outputs import SUFFIXES, Target, claim
from geardyn.parameters.calibration import DEFAULT_STIFFNESS, restitution_for
from geardyn.parameters.config import GearConfig, load_config, named_pair_text, pair_names, template
from geardyn.parameters.operating_point import DEFAULT_DAMPING_RATIO
from geardyn.parameters.paper import PAPER_POWER_W, table1_config
from geardyn.physics.contact import EXPONENTS, ContactStiffness
from geardyn.physics.errors import GeardynWarning, InvalidParameter, check_count
from geardyn.physics.switching import SwitchingReading

err = Console(stderr=True)
out = Console()

ConfigOpt = Annotated[Path | None, typer.Option("--config", help="gear pair TOML file, or the name of a pair of "
                                                                   "geardyn's: " + ", ".join(pair_names())
                                                                   + " (default: paper, Table 1)")]
JsonOpt = Annotated[bool, typer.Option("--json", help="print a machine-readable result on stdout")]
PlotOpt = Annotated[Path | None, typer.Option("--plot", help="also draw the result into this PNG, PDF or SVG file (by its suffix)")]
TableOpt = Annotated[Path | None, typer.Option("--out", help="also write the table to this CSV file")]
OverwriteOpt = Annotated[bool, typer.Option("--overwrite", help="replace an earlier geardyn result of the same kind "
                                                                "at --out / --plot (never anything else)")]
LoadOpt = Annotated[float, typer.Option("--load", help="dimensionless load F")]
OmegaOpt = Annotated[float, typer.Option("--omega", help="dimensionless meshing frequency")]
DampingOpt = Annotated[float, typer.Option("--damping", help="dimensionless damping xi")]
ErrorOpt = Annotated[float, typer.Option("--error", help="dimensionless transmission error amplitude eps")]
BacklashOpt = Annotated[float, typer.Option("--backlash", help="dimensionless half backlash D")]
SpeedOpt = Annotated[float | None, typer.Option(
    "--speed", help="pinion speed (r/min): with --torque or --power and --backlash-um, a physical operating point of "
                    "the pair instead of --load, --omega, --damping, --error, --backlash")]
TorqueOpt = Annotated[float | None, typer.Option("--torque", help="pinion torque (N m) of the operating point")]
PowerOpt = Annotated[float | None, typer.Option("--power", help="transmitted power (W) of the operating point")]
BacklashUmOpt = Annotated[float | None, typer.Option(
    "--backlash-um", help="backlash on the line of action (um) of the operating point; its half is the length unit")]
ErrorUmOpt = Annotated[float | None, typer.Option(
    "--error-um", help="transmission error amplitude (um) of the operating point (default 0)")]
DampingRatioOpt = Annotated[float | None, typer.Option(
    "--damping-ratio", help=f"mesh damping ratio zeta of the operating point (xi = 2 zeta; default {DEFAULT_DAMPING_RATIO:g})")]
TransientOpt = Annotated[int, typer.Option("--transient", help="transient mesh periods (per value of a sweep)")]
SamplesOpt = Annotated[int, typer.Option("--samples", help="sampled mesh periods per value")]
WorkersOpt = Annotated[int | None, typer.Option("--workers", help="local worker processes (1 to 64; default 1)")]
SchedulerOpt = Annotated[str | None, typer.Option("--scheduler", help="address of a Dask scheduler, "
                                                                         "e.g. tcp://host:8786 (instead of --workers)")]

#: The defaults of the dimensionless numbers: the paper's Case 1 for one trajectory or
#: orbit (simulate, orbit), Table 7's base point for the commands over a range
#: (continuation, bifurcation, map, response).
CASE1_NUMBERS = {"load": (LoadOpt, 0.5), "omega": (OmegaOpt, 1.2), "damping": (DampingOpt, 0.05),
                 "error": (ErrorOpt, 0.12), "backlash": (BacklashOpt, 1.0)}
TABLE7_NUMBERS = {**CASE1_NUMBERS, "load": (LoadOpt, 0.1), "damping": (DampingOpt, 0.15), "error": (ErrorOpt, 0.2)}
#: The range of a one-parameter sweep (bifurcation, response).
sweep_range = typed_options({"start": (Annotated[float, typer.Option(help="first value")], 0.5),
                             "stop": (Annotated[float, typer.Option(help="last value")], 2.5),
                             "num": (Annotated[int, typer.Option(help="number of values")], 100)})
#: The options of the sweeps (bifurcation, map, response) with their defaults.
sweep_options = typed_options({
    **TABLE7_NUMBERS, "start_state": (StartStateOpt, None), "x0": (X0Opt, None), "transient": (TransientOpt, 300),
    "samples": (SamplesOpt, 100), "rtol": (RtolOpt, 1e-9), "workers": (WorkersOpt, None),
    "scheduler": (SchedulerOpt, None), "config": (ConfigOpt, None)})

#: The longest message printed on one line; longer ones keep their head and tail.
LINE_LIMIT = 400


def _one_line(text: str) -> str:
    """``text`` as one printable line: control characters (a newline in a path) escaped,
    and the middle of an overlong text (a 50 MB key echoed back) cut out."""
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))
    if len(text) > LINE_LIMIT:
        text = f"{text[:LINE_LIMIT - 120]} [... {len(text) - LINE_LIMIT} characters ...] {text[-100:]}"
    return text


def _say(message: str, label: str = "", style: str = "") -> None:
    """One line on stderr, after an optional styled label; the message is plain text,
    never read as rich markup."""
    err.print(Text.assemble(*(((label, style), " ") if label else ()), _one_line(message)),
              highlight=False, soft_wrap=True)


def _fail(message: str) -> None:
    _say(message, "error:", "bold red")
    raise typer.Exit(2)


class _Commands(TyperGroup):
    """geardyn's command group: a usage error (an unknown option, a value that is not one
    of the choices, a missing value) is one line on stderr and exit status 2, whether run
    as the ``geardyn`` script or by a test runner."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        try:
            status = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except typer.TyperException as exc:          # click's usage errors (typer's ClickException)
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            _say(f"{exc.format_message()}{hint}", "error:", "bold red")
            status = exc.exit_code
        except typer.Abort:
            status = 1
        raise SystemExit(status if isinstance(status, int) else 0)


app = typer.Typer(cls=_Commands, add_completion=False, pretty_exceptions_enable=False,
                  help="Spur gear pair meshing parameters, tooth meshing impacts and nonlinear dynamics.")


@app.callback(invoke_without_command=True)
def _root(ctx: typer.Context, show_version: Annotated[bool, typer.Option(
        "--version", help="print geardyn's version and stop")] = False) -> None:
    if show_version:
        from geardyn import __version__

        out.print(f"geardyn {__version__}")
        raise typer.Exit(0)
    if ctx.invoked_subcommand is None:             # no command: the help, as --help
        out.print(ctx.get_help())


#: The outputs claimed by the running command (released when it returns).
_claims: contextvars.ContextVar[ExitStack] = contextvars.ContextVar("claims")


def _announce_compilation() -> None:
    """One line just before the integrator is compiled (a cold numba cache), so that the
    first command is not silent for a minute (the hook of ``dynamics.kernel_run``)."""
    _say("compiling the integrator, once (about a minute; later runs load it from the cache)")


def _user_errors(func):
    """Turn a user's mistake into one line on stderr and exit status 2 (Ctrl-C: one line
    and 130); release the command's claimed outputs however it ends."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with ExitStack() as stack:
            token = _claims.set(stack)
            stack.enter_context(warnings.catch_warnings())      # the command's warning filters end with it
            try:
                return func(*args, **kwargs)
            except InvalidParameter as exc:
                _fail(str(exc))
            except OSError as exc:
                _fail(f"cannot write {exc.filename or 'the output'}: {exc.strerror or exc}")
            except KeyboardInterrupt:
                _say("interrupted: nothing half-written is left under an output's name; the same command run again "
                     "resumes a sweep or readings study with --out, and reproduce", "error:", "bold red")
                raise typer.Exit(130) from None
            finally:
                _claims.reset(token)

    return wrapper


def _claim(*targets: Target | None, overwrite: bool) -> None:
    """Check and lock the command's outputs before any work (see :mod:`geardyn.io.outputs`)."""
    if overwrite and not any(targets):
        raise InvalidParameter("overwrite", "applies only with an output (--out or --plot)")
    _claims.get().enter_context(claim(*targets, overwrite=overwrite))


def _target(path: Path | None, kind: str, option: str = "out") -> Target | None:
    return None if path is None else Target(Path(path), kind, option)


def _not_with(reason: str, **given) -> None:
    """Refuse options that do not apply (rather than silently ignore them): each of
    ``given`` (option name -> value) that was given, i.e. is neither None (not given) nor
    False (a flag not set)."""
    for name, value in given.items():
        if value is not None and value is not False:
            raise InvalidParameter(name.replace("_", "-"), f"does not apply {reason}")


#: The warning every computation of the built-in pair would repeat: its pinion's root half
#: angle lies outside Sainsot's fit (docs/model.md 1); ``geardyn pair`` states it instead.
KNOWN_FOR_TABLE1 = r".*Sainsot fillet-foundation fit used outside its range"


def _config(path: Path | None) -> GearConfig:
    """The pair of ``--config``, or the paper's (whose known extrapolation of Sainsot's fit
    is then not repeated by the command's warnings)."""
    if path is not None:
        return load_config(path)
    warnings.filterwarnings("ignore", message=KNOWN_FOR_TABLE1, category=GeardynWarning)
    return table1_config()


def _pair_source(path: Path | None) -> str:
    """Where a command's pair came from, for its output files: "paper Table 1", or the TOML
    file's name and text (read after :func:`_config` accepted it), or a shipped pair's."""
    if path is None:
        return "paper Table 1"
    if path.is_file():
        return f"{path.name}:\n{path.read_text(encoding='utf-8')}"
    return f"{path} (a pair of geardyn's):\n{named_pair_text(str(path))}"


def _emit(payload: dict, as_json: bool, table: Table | Group | None) -> None:
    if as_json:
        from geardyn.io.json_text import dumps

        sys.stdout.write(dumps(payload) + "\n")
    elif table is not None:
        out.print(table)


def _table_file(target: Target | None, rows: list[dict], payload: dict) -> None:
    """Write a command's table rows to its claimed CSV ``target`` (if any); say where."""
    if target is not None:
        from geardyn.io.tables import write_csv

        write_csv(target.path, rows)
        payload["out"] = str(target.path)


def _figure_prefix(plot: str | None) -> tuple[str | None, str]:
    """A ``--plot PREFIX`` of several figures as (prefix, suffix): a prefix that ends in a
    plot suffix (case2.pdf) gives that format, any other PNG."""
    if plot is not None and Path(plot).suffix.lower() in SUFFIXES["plot"]:
        return plot[:-len(Path(plot).suffix)], Path(plot).suffix.lower()
    return plot, ".png"


def _plot(fig_factory, target: Target | None) -> None:
    _plots([(target, fig_factory)])


def _plots(figures) -> None:
    """Every (target, figure factory) with a target, drawn before any is written."""
    from geardyn.plotting.figures import save_figures

    save_figures([(t.path, factory) for t, factory in figures if t is not None])


def _table(title: str, columns: list[str] | None, rows) -> Table:
    """A rich table whose cells are plain text (never read as markup); no header row when
    ``columns`` is None (a quantity / value summary)."""
    table = Table(title=Text(title), show_header=columns is not None)
    for i, col in enumerate(columns or ["quantity", "value"]):
        table.add_column(col, justify="left" if i == 0 else "right")
    for row in rows:
        table.add_row(*(Text(str(c)) for c in row))
    return table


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


RestitutionOpt = Annotated[float | None, typer.Option("--restitution", help="coefficient of restitution in (0, 1] (default: the calibrated one)")]
#: The options of every dynamic command beside its own: the physical operating point, the
#: restitution and the model options (declared once, :func:`~geardyn.cli_options.shared_options`).
dynamic_options = shared_options({
    "speed": SpeedOpt, "torque": TorqueOpt, "power": PowerOpt, "backlash_um": BacklashUmOpt, "error_um": ErrorUmOpt,
    "damping_ratio": DampingRatioOpt, "restitution": RestitutionOpt, **MODEL_OPTIONS})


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
    from geardyn.physics.contact import ContactLaw, palmgren_coefficient
    from geardyn.physics.impact import (
        energy_impact,
        energy_impact_history,
        impulse_impact,
    )

    method = method.value
    if method == "impulse":           # the impulse method is elastic Hertz contact with its own coefficient
        _not_with("to --method impulse (elastic Hertz contact, n = 3/2)", restitution=restitution, law=law,
                  exponent=exponent, stiffness=stiffness, integrate=integrate)
    plot_target, out_target = _target(plot, "plot", "plot"), _target(out_file, "table")
    _claim(plot_target, out_target, overwrite=overwrite)
    exponent = (exponent or ExponentChoice.LINE).value
    source = stiffness or DEFAULT_STIFFNESS
    speeds = _velocities(velocity)
    gp = _config(config).gear_pair()
    hysteresis, e, cal = restitution_for(law, restitution, source)
    mass = gp.equivalent_mass
    histories = {}
    if method == "impulse":
        k = cal.impulse_stiffness
        results = [impulse_impact(k, mass, v) for v in speeds]
        payload = {"method": "impulse", "contact_stiffness": k, "exponent": EXPONENTS["point"]}
    else:
        from geardyn.parameters.calibration import table2_contact_stiffness

        n = EXPONENTS[exponent]
        k = palmgren_coefficient(gp, n) if source is ContactStiffness.PALMGREN else table2_contact_stiffness(gp, source)
        contact = ContactLaw(k, n, e, hysteresis)
        if integrate or plot is not None:
            histories = {f"{v:g} m/s": energy_impact_history(contact, mass, v) for v in speeds}
        results = ([h.result for h in histories.values()] if integrate
                   else [energy_impact(contact, mass, v) for v in speeds])
        payload = {"method": "energy", "restitution": e, "law": hysteresis.value, "exponent": n,
                   "contact_stiffness": k, "contact_stiffness_source": source.value, "integrated": integrate}
    rows = [r.record() for r in results]
    payload.update({"equivalent_mass_kg": mass, "rows": rows})
    if len(rows) == 1:
        payload.update(rows[0])
    _table_file(out_target, rows, payload)

    def figure():
        from geardyn.physics.impact import energy_impact_history as history
        from geardyn.plotting.meshing import impact_history_figure

        return impact_history_figure(histories or {f"{v:g} m/s (elastic Hertz contact of the impulse method)":
                                                   history(ContactLaw(k, 1.5, 1.0), mass, v) for v in speeds})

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
    from geardyn.physics.operating import OperatingPoint
    from geardyn.physics.switching import (
        cycle_force,
        switching_impacts,
        switching_instants,
    )

    plot_target, out_target = _target(plot, "plot", "plot"), _target(out_file, "table")
    _claim(plot_target, out_target, overwrite=overwrite)
    cfg = _config(config)
    gp = cfg.gear_pair()
    op = OperatingPoint(speed, power)
    hysteresis, e, _ = restitution_for(law, restitution, stiffness)
    cycle = switching_impacts(gp, op, e, hysteresis, stiffness=stiffness, reading=reading,
                              lubrication=cfg.lubrication_model())
    pct = cycle.stage_percentages
    payload = {
        "speed_rpm": speed, "power_W": power, "restitution": e, "law": hysteresis.value, "reading": reading.value,
        "stages": [{"name": k, "duration_us": v * 1e6, "percent": pct[k]} for k, v in cycle.stage_durations.items()],
        "peak_force_N": {k: i.peak_force for k, i in cycle.impacts.items()},
        "impact_force_N": {k: i.impact.peak_force for k, i in cycle.impacts.items()},
        "force_mutation_N": {k: i.mutation for k, i in cycle.impacts.items()},
        "approach_velocity_m_per_s": {k: i.impact.velocity_in for k, i in cycle.impacts.items()},
        "impact_duration_us": {k: i.impact.duration * 1e6 for k, i in cycle.impacts.items()},
    }
    impact_keys = [k for k in payload if k.endswith(("_N", "_m_per_s", "_us")) and isinstance(payload[k], dict)]
    _table_file(out_target, [{"stage": st["name"], "duration_us": st["duration_us"], "percent": st["percent"],
                              **{key: payload[key].get(st["name"].removesuffix("_impact"), "") for key in impact_keys}}
                             for st in payload["stages"]], payload)

    def figure():
        from geardyn.plotting.meshing import cycle_force_figure

        label = f"{speed:g} r/min, {power:g} W"
        return cycle_force_figure({label: cycle_force(gp, cycle, lubrication=cfg.lubrication_model())},
                                  {label: switching_instants(gp, op)})

    _plot(figure, plot_target)
    peaks = {f"{k}_impact": i.peak_force for k, i in cycle.impacts.items()}
    table = _table(f"meshing cycle at {speed:g} r/min, {power:g} W",
                   ["stage", "duration (us)", "share (%)", "peak force (N)"],
                   [(k.replace("_", " "), f"{v * 1e6:.4f}", f"{pct[k]:.4f}", f"{peaks[k]:.3f}" if k in peaks else "")
                    for k, v in cycle.stage_durations.items()])
    _emit(payload, as_json, table)


class _Bar:
    """A rich progress bar on stderr (hidden with --json), counting parameter values."""

    def __init__(self, total: int, label: str, hidden: bool):
        from rich.progress import Progress

        self._progress = Progress(console=err, transient=True, disable=hidden or not err.is_terminal)
        self._task = self._progress.add_task(label, total=total)

    def __enter__(self):
        self._progress.__enter__()
        return lambda n: self._progress.advance(self._task, n)

    def __exit__(self, *exc):
        return self._progress.__exit__(*exc)


def _executor(workers: int | None, scheduler: str | None):
    """The executor of a sweep: ``workers`` local processes (default 1), or a Dask cluster's."""
    from geardyn.analysis.sweep import MAX_WORKERS

    if scheduler is None:
        return check_count("workers", 1 if workers is None else workers, 1, MAX_WORKERS)
    _not_with("with --scheduler (the cluster's workers do the work)", workers=workers)
    if not scheduler.strip() or any(c.isspace() for c in scheduler):
        raise InvalidParameter("scheduler", f"must be a scheduler address such as tcp://host:8786, got {scheduler!r}")
    try:
        from dask.distributed import Client
    except ImportError:
        raise InvalidParameter("scheduler", "needs dask[distributed]: pip install 'geardyn[dask]'") from None
    try:
        return Client(scheduler, timeout=10).get_executor()
    except (OSError, ValueError, TypeError, TimeoutError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InvalidParameter("scheduler", f"cannot reach a Dask scheduler at {scheduler!r}: {reason}") from None


#: The options of a physical operating point (the fields of :class:`OperatingPointSI`, by
#: the name of the command's argument).
PHYSICAL = {"speed": "speed_rpm", "torque": "torque_Nm", "power": "power_W", "backlash_um": "backlash_um",
            "error_um": "error_um", "damping_ratio": "damping_ratio"}


def _parameters(ctx: typer.Context, model, shared: dict, **numbers: float) -> tuple:
    """A command's dimensionless parameters and, where it was given one, its physical
    operating point (an :class:`~geardyn.parameters.operating_point.AtOperatingPoint`,
    else None): ``numbers`` the command's dimensionless numbers (load, omega, damping,
    error, backlash), ``shared`` its shared options (the operating point, the restitution
    and the model options), ``ctx`` its typer context (which tells an option typed from its
    default). An operating point is refused beside any dimensionless number given on the
    command line."""
    from geardyn.parameters.dimensionless import DimensionlessParameters
    from geardyn.parameters.operating_point import OperatingPointSI, at_operating_point

    given = {field: shared[name] for name, field in PHYSICAL.items() if shared[name] is not None}
    if not given:
        _, e, _ = restitution_for(shared["law"], shared["restitution"], shared["impact_stiffness"])
        return DimensionlessParameters(**numbers, restitution=e), None
    for name in numbers:
        if getattr(ctx.get_parameter_source(name), "name", None) == "COMMANDLINE":
            raise InvalidParameter(name, "give the dimensionless numbers or a physical operating point "
                                         "(--speed ...), not both")
    for name in ("speed", "backlash_um"):
        if PHYSICAL[name] not in given:
            raise InvalidParameter(name, f"the operating point needs --{name.replace('_', '-')}")
    at = at_operating_point(model.excitation.pair, OperatingPointSI(**given), restitution=shared["restitution"],
                            law=shared["law"], impact_stiffness=shared["impact_stiffness"],
                            coupling=model.excitation.coupling)
    return at.params, at


def _operating_row(operating) -> list[tuple[str, str]]:
    """The table row of an operating point's dimensionless values (none without one)."""
    if operating is None:
        return []
    d = operating.params
    return [("dimensionless parameters of the operating point",
             f"F = {d.load:.6g}, omega = {d.omega:.6g}, xi = {d.damping:.6g}, eps = {d.error:.6g}")]


def _speed_row(model, omega: float, payload: dict) -> tuple[str, str]:
    """The pinion speed of ``omega`` for the model's pair, put into ``payload``
    (``pinion_speed_rpm``) and as a table row: with the paper's inertias (kg mm^2) the
    dimensionless cases lie at millions of r/min, which a user should see."""
    from geardyn.parameters.dimensionless import pinion_speed_rpm

    ex = model.excitation
    payload["pinion_speed_rpm"] = rpm = pinion_speed_rpm(ex.pair, omega, ex.coupling)
    return f"pinion speed at omega = {omega:g}", f"{rpm:.4g} r/min (mesh frequency / natural frequency of this pair)"


def _integration(rtol: float):
    """The integrator settings of ``--rtol`` (atol = rtol / 100)."""
    from geardyn.dynamics.simulate import Integration

    return Integration(rtol=rtol, atol=rtol * 1e-2)


@app.command()
@_user_errors
@dynamic_options
@typed_options(CASE1_NUMBERS)
def simulate(ctx: typer.Context, model: Annotated[ModelChoice, typer.Option(help="impact (with tooth meshing impacts) or impact-free")] = ModelChoice.IMPACT,
             *, load, omega, damping, error, backlash,
             shared: dict | None = None,
             start_state: StartStateOpt = None,
             x0: X0Opt = None,
             periods: Annotated[int, typer.Option(help="sampled mesh periods after the transient")] = 100,
             transient: TransientOpt = 300,
             lyapunov: Annotated[bool, typer.Option("--lyapunov", help="also the top Lyapunov exponent over the sampled periods")] = False,
             rtol: RtolOpt = 1e-10,
             config: ConfigOpt = None,
             out_file: Annotated[Path | None, typer.Option("--out", help="write the trajectory to this netCDF file")] = None,
             plot: Annotated[str | None, typer.Option("--plot", help="PREFIX: writes PREFIX_phase.png, _poincare, _force, _time, _spectrum (PREFIX.pdf or PREFIX.svg: those formats)")] = None,
             as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """One trajectory: phase portrait, Poincare map, force-time diagram, period, boundary impacts.
    Defaults: the paper's Case 1 (F 0.5, omega 1.2, xi 0.05, eps 0.12). rtol 1e-10."""
    from geardyn.analysis.spectrum import mesh_harmonics, spectrum
    from geardyn.dynamics.codes import StartState, Status
    from geardyn.dynamics.models import start_point
    from geardyn.io.runs import trajectory_run

    options, origin = ModelOptions.of(shared), initial_state(x0, start_state)
    if plot is not None and (plot.endswith(("/", "\\")) or Path(plot).name in ("", ".", "..")):
        raise InvalidParameter("plot", f"must be a file name prefix such as case2, got {plot!r}")
    prefix, suffix = _figure_prefix(plot)
    plot_targets = {} if plot is None else {k: Target(Path(f"{prefix}_{k}{suffix}"), "plot", "plot")
                                            for k in ("phase", "poincare", "force", "time", "spectrum")}
    out_target = _target(out_file, "trajectory")
    _claim(out_target, *plot_targets.values(), overwrite=overwrite)
    (m,) = build_models(model.value, options, _config(config).gear_pair()).values()
    params, operating = _parameters(ctx, m, shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    start = start_point(m, params, origin) if isinstance(origin, StartState) else origin
    tr, summary = trajectory_run(m, params, periods=periods, transient=transient, x0=start,
                                 integration=_integration(rtol), lyapunov=lyapunov, out=out_target,
                                 pair_source=_pair_source(config), operating_point=operating)
    payload = summary.record() | ({} if operating is None else {"operating_point": operating.record()})
    speed = _speed_row(m, params.omega, payload)
    si_rows = []
    if operating is not None:
        from geardyn.analysis.physical import si_results

        payload["si"] = si = si_results(tr, operating.half_backlash_m, operating.force_unit_N)
        si_rows = [("dynamic transmission error (mean, RMS, peak to peak)",
                    f"{si['dte_mean_um']:.4g}, {si['dte_rms_um']:.4g}, {si['dte_pp_um']:.4g} um"),
                   ("dynamic mesh force (mean, largest)", f"{si['mesh_force_mean_N']:.5g}, {si['mesh_force_max_N']:.5g} N"),
                   ("dynamic factor (largest mesh force / static load)", f"{si['dynamic_factor']:.4f}"),
                   ("largest boundary impact force", "-" if si["boundary_impact_force_max_N"] is None
                    else f"{si['boundary_impact_force_max_N']:.5g} N")]
    length, unit = (1.0, "b_c") if operating is None else (operating.half_backlash_m * 1e6, "um")
    complete = tr.status == Status.OK                   # a failed run has no steady response to analyse
    orders, amplitude = spectrum(tr) if complete else (np.zeros(0), np.zeros(0))
    payload["spectrum"] = {"unit": unit, "mesh_harmonics": [a * length for a in mesh_harmonics(orders, amplitude)]
                           if complete else None}
    if out_target is not None:
        payload["out"] = str(out_file)
    if plot_targets:
        from geardyn.plotting import dynamics as figs

        mesh_hz = None if operating is None else operating.point.speed_rpm / 60.0 * m.excitation.pair.pinion.teeth
        factories = {"phase": lambda: figs.phase_figure({f"{m.name} model": tr}), "poincare": lambda: figs.poincare_figure(tr),
                     "force": lambda: figs.force_time_figure(tr), "time": lambda: figs.time_history_figure(tr),
                     "spectrum": lambda: figs.spectrum_figure(orders, amplitude * length, unit, mesh_hz)}
        _plots([(plot_targets[k], factories[k]) for k in plot_targets])
        payload["plots"] = [str(t.path) for t in plot_targets.values()]
    steady, whole = summary.steady_state_cycles, summary.impacts
    rows = [("status", payload["status"]), ("motion", summary.motion),
            ("steady state after", "-" if steady is None else f"{steady} cycles ({summary.pinion_rotations:.2f} pinion rotations)"),
            ("boundary impacts (surface / back)", f"{whole.count['surface']} / {whole.count['back']}"),
            ("longest run of consecutive impacts", f"{whole.longest_run['surface']} / {whole.longest_run['back']}"),
            ("longest run of mesh cycles with an impact",
             f"{whole.longest_cycle_run['surface']} / {whole.longest_cycle_run['back']}"),
            ("last Poincare point", "x = {:.6f}, v = {:.6f}".format(*summary.last_state)),
            ("DTE at the mesh harmonics 1-5", ", ".join(f"{a:.3g}" for a in payload["spectrum"]["mesh_harmonics"])
             + f" {unit}" if complete else "-"),
            ("integrator steps", str(tr.counts["steps"])), speed, *_operating_row(operating), *si_rows]
    if summary.tle is not None:
        rows.append(("top Lyapunov exponent", f"{summary.tle:.5f} per unit tau"))
    _emit(payload, as_json, _table(f"{m.name} model", None, rows))


@app.command()
@_user_errors
@dynamic_options
@typed_options(CASE1_NUMBERS)
def orbit(ctx: typer.Context, model: Annotated[ModelChoice, typer.Option(help="impact (with tooth meshing impacts) or impact-free")] = ModelChoice.IMPACT,
          period: Annotated[int, typer.Option(help="the orbit's period k in mesh periods")] = 1,
          *, load, omega, damping, error, backlash,
          shared: dict | None = None,
          start_state: StartStateOpt = None,
          x0: Annotated[tuple[float, float] | None, typer.Option(
              "--x0", help="the guess (x, v) of a point of the orbit (default: the state after --transient periods "
                           "from --start-state)")] = None,
          transient: TransientOpt = 300,
          config: ConfigOpt = None,
          as_json: JsonOpt = False) -> None:
    """A periodic orbit by Newton shooting: its point, Floquet multipliers and stability.
    Defaults: the paper's Case 1 (F 0.5, omega 1.2, xi 0.05, eps 0.12)."""
    from geardyn.analysis.orbits import periodic_orbit
    from geardyn.dynamics.codes import StartState
    from geardyn.dynamics.models import start_point

    options, origin = ModelOptions.of(shared), initial_state(x0, start_state)
    (m,) = build_models(model.value, options, _config(config).gear_pair()).values()
    params, operating = _parameters(ctx, m, shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    if isinstance(origin, StartState):
        found = periodic_orbit(m, params, period, settle=transient, start=start_point(m, params, origin))
    else:
        found = periodic_orbit(m, params, period, x0=origin)
    payload = found.record() | ({} if operating is None else {"operating_point": operating.record()})
    si_rows = []
    if operating is not None and found.converged:
        from geardyn.analysis.physical import si_results
        from geardyn.dynamics.simulate import simulate

        tr = simulate(m, params, periods=period, transient=0, x0=found.point)
        payload["si"] = si = si_results(tr, operating.half_backlash_m, operating.force_unit_N)
        si_rows = [("DTE over the orbit (RMS, peak to peak)", f"{si['dte_rms_um']:.4g}, {si['dte_pp_um']:.4g} um"),
                   ("dynamic factor over the orbit", f"{si['dynamic_factor']:.4f}")]
    rows = [("converged", f"{found.converged} ({found.iterations} Newton steps, residual {found.residual:.2e})"),
            ("point (x, v)", "{:.10f}, {:.10f}".format(*found.point)),
            *((f"Floquet multiplier {i + 1}", f"{mu.real:.6f} {mu.imag:+.6f}i (|mu| = {abs(mu):.6f})")
              for i, mu in enumerate(found.multipliers)),
            ("stable", str(found.stable)), _speed_row(m, params.omega, payload), *_operating_row(operating), *si_rows]
    _emit(payload, as_json, _table(f"period-{period} orbit, {m.name} model", None, rows))


@app.command()
@_user_errors
@dynamic_options
@typed_options(TABLE7_NUMBERS)
def continuation(ctx: typer.Context, vary: Annotated[VaryChoice, typer.Option(help="the continued parameter")] = VaryChoice.OMEGA,
                 start: Annotated[float, typer.Option(help="first value (the orbit is found there)")] = 0.5,
                 stop: Annotated[float, typer.Option(help="last value")] = 2.5,
                 model: Annotated[ModelChoice, typer.Option(help="impact (with tooth meshing impacts) or impact-free")] = ModelChoice.IMPACT,
                 period: Annotated[int, typer.Option(help="the orbit's period k in mesh periods")] = 1,
                 *, load, omega, damping, error, backlash,
                 shared: dict | None = None,
                 x0: Annotated[tuple[float, float] | None, typer.Option(
                     "--x0", help="the guess (x, v) of the first orbit (default: the settled state from rest)")] = None,
                 max_period: Annotated[int, typer.Option(
                     help="switch onto the doubled branch at each period-doubling, up to this period "
                          "(equal to --period: no switching)")] = 8,
                 sweep_values: Annotated[int | None, typer.Option(
                     "--sweep", help="also the brute-force bifurcation diagram over [start, stop] with this many "
                                     "values, drawn under the branches by --plot")] = None,
                 config: ConfigOpt = None,
                 plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """Branches of periodic orbits over one parameter, with their bifurcations located and the
    period-doubling cascade followed. Defaults: Table 7's base point (F 0.1, omega 1.2, xi 0.15, eps 0.2)."""
    from geardyn.analysis.continuation import cascade
    from geardyn.dynamics.simulate import check_state

    options = ModelOptions.of(shared)
    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    (m,) = build_models(model.value, options, _config(config).gear_pair()).values()
    base, operating = _parameters(ctx, m, shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    if max_period < period:
        raise InvalidParameter("max_period", f"must be at least --period ({period}), got {max_period}")
    brute = None
    if sweep_values is not None:
        from geardyn.analysis.sweep import axis, sweep

        (brute,) = sweep(m, base, vary.value, axis(min(start, stop), max(start, stop), sweep_values))
    branches = cascade(m, base, vary.value, start, stop, period, x0=None if x0 is None else check_state(x0),
                       max_period=max_period)
    found = sorted((b for branch in branches for b in branch.bifurcations), key=lambda b: (b.value, b.period))
    payload = {"vary": vary.value, "branches": [b.record() for b in branches], "bifurcations": [b.record() for b in found]}
    rpm_per_omega = None
    if operating is not None:
        payload["operating_point"] = operating.record()
        if vary is VaryChoice.OMEGA:                      # an engineer reads the bifurcations in r/min
            from geardyn.parameters.dimensionless import pinion_speed_rpm

            rpm_per_omega = pinion_speed_rpm(m.excitation.pair, 1.0, m.excitation.coupling)
            for record in payload["bifurcations"]:
                record["speed_rpm"] = record["value"] * rpm_per_omega
    if brute is not None:
        payload["sweep"] = brute.record()

    def figure():
        from geardyn.plotting.sweeps import branches_figure

        return branches_figure(branches, vary.value, m.name, brute, rpm_per_omega)

    _plot(figure, plot_target)
    rows = [(f"period-{b.period} branch", f"{b.values.size} points, {int(b.stable.sum())} stable; {b.end}")
            for b in branches]
    rows += [(f"{b.kind} (period {b.period})", f"{vary.value} = {b.value:.8f}"
              + ("" if rpm_per_omega is None else f" ({b.value * rpm_per_omega:.6g} r/min)")) for b in found]
    rows += _operating_row(operating)
    _emit(payload, as_json, _table(f"branches over {vary.value}, {m.name} model", None, rows))


@app.command()
@_user_errors
@dynamic_options
@sweep_options
@sweep_range
def bifurcation(ctx: typer.Context, model: Annotated[ModelsChoice, typer.Option(help="impact, impact-free or both (the options of the impact model alone then shape its impact model)")] = ModelsChoice.BOTH,
                vary: Annotated[SweepChoice, typer.Option(
                    help="the swept parameter; speed: the pinion speed in r/min of an operating point (--speed "
                         "--torque ...), at its torque")] = SweepChoice.OMEGA,
                *, start, stop, num,
                load, omega, damping, error, backlash,
                shared: dict | None = None,
                start_state, x0, transient, samples,
                lyapunov: Annotated[bool, typer.Option("--lyapunov", help="also the top Lyapunov exponent")] = False,
                continuation: Annotated[ContinuationChoice | None, typer.Option(help="seed each value with the previous attractor, going up, down or both")] = None,
                refine: Annotated[bool, typer.Option(
                    "--refine", help="locate each transition on the periodic orbits continued from the sweep's "
                                     "periodic windows, where a branch reaches it")] = False,
                rtol, workers, scheduler, config,
                out_file: Annotated[Path | None, typer.Option("--out", help="FILE.nc or FILE.zarr for the diagram data; an interrupted run resumes")] = None,
                plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """Bifurcation and top Lyapunov exponent diagrams over one parameter. Defaults: Table 7's base point (F 0.1, omega 1.2, xi 0.15, eps 0.2). rtol 1e-9."""
    from geardyn.analysis.sweep import axis
    from geardyn.io.runs import bifurcation_run

    options, origin = ModelOptions.of(shared), initial_state(x0, start_state)
    values = axis(start, stop, num)
    out_target, plot_target = _target(out_file, "sweep"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(workers, scheduler)
    models = build_models(model.value, options, _config(config).gear_pair())
    base, operating = _parameters(ctx, next(iter(models.values())), shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    field, swept, rpm_per_omega = vary.value, values, None
    if vary is SweepChoice.SPEED:
        field, swept, rpm_per_omega = "omega", *_speeds(values, operating, next(iter(models.values())))
    directions = 2 if continuation is ContinuationChoice.BOTH else 1
    with _Bar(num * directions * len(models), f"bifurcation over {vary.value}", as_json) as advance:
        results = bifurcation_run(models, base, field, swept, out=out_target, pair_source=_pair_source(config),
                                  operating_point=operating, transient=transient, samples=samples,
                                  lyapunov=lyapunov, continuation=continuation and continuation.value,
                                  executor=executor, progress=advance, x0=origin, integration=_integration(rtol))
    payload = {"vary": vary.value, "values": values.tolist(),
               "models": {name: [r.record() for r in runs] for name, runs in results.items()}}
    if rpm_per_omega is not None:
        payload["omega_values"] = swept.tolist()
        for t in (t for runs in payload["models"].values() for r in runs for t in r["transitions"]):
            t["speed_rpm"] = t["value"] * rpm_per_omega
    if refine:
        _refine(models, base, results, payload["models"])
    if operating is not None:
        from geardyn.analysis.physical import sweep_si

        payload["operating_point"] = operating.record()
        for name, runs in results.items():
            for r, record in zip(runs, payload["models"][name]):
                record["si"] = sweep_si(r, base, operating)
    name = next(iter(models))
    first = payload["models"][name][0]
    payload.update({key: first[key] for key in ("period", "tle", "motion", "transitions")})
    if directions == 2:
        from geardyn.analysis.response import hysteresis

        payload["hysteresis"] = {name: [list(h) for h in hysteresis(*runs, "x_rms")] for name, runs in results.items()}
    if out_target is not None:
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.sweeps import bifurcation_figure

        return bifurcation_figure(results, field, rpm_per_omega, base)

    _plot(figure, plot_target)
    tables = []
    for label, records in payload["models"].items():
        for record in records:
            way = "" if record["direction"] == "fixed" else f", going {record['direction']}"
            rows = [(_transition_value(t) + ("" if rpm_per_omega is None else f" ({t['speed_rpm']:.5g})"), t["kind"],
                     t["from"], t["to"]) for t in record["transitions"]]
            tables.append(_table(f"bifurcation over {vary.value}: transitions ({label} model{way})",
                                 ["value" if rpm_per_omega is None else "omega (pinion r/min)", "kind", "from", "to"],
                                 rows or [("-", "none", "", "")]))
        if directions == 2:
            tables.append(_table(f"{label} model: where the up and down attractors differ (RMS of x)", None,
                                 [("up and down differ", f"{a:.5g} to {b:.5g}" + (
                                     "" if rpm_per_omega is None else f" ({a * rpm_per_omega:.5g} to {b * rpm_per_omega:.5g} r/min)"))
                                  for a, b in payload["hysteresis"][label]] or [("up and down differ", "nowhere")]))
    _emit(payload, as_json, Group(*tables))


ResponseChoice = choices("ResponseChoice", ("omega", "speed"))


@app.command()
@_user_errors
@dynamic_options
@sweep_options
@sweep_range
def response(ctx: typer.Context, model: Annotated[ModelChoice, typer.Option(help="impact (with tooth meshing impacts) or impact-free")] = ModelChoice.IMPACT,
             vary: Annotated[ResponseChoice, typer.Option(
                 help="omega (dimensionless) or speed (pinion r/min of an operating point, at its torque)")] = ResponseChoice.OMEGA,
             *, start, stop, num,
             direction: Annotated[ContinuationChoice, typer.Option(
                 help="follow the attractor going up, down or both (both shows the jumps and the hysteresis)")] = ContinuationChoice.BOTH,
             load, omega, damping, error, backlash,
             shared: dict | None = None,
             start_state, x0, transient, samples,
             rtol, workers, scheduler, config,
             out_file: Annotated[Path | None, typer.Option("--out", help="FILE.nc or FILE.zarr for the response data; an interrupted run resumes")] = None,
             plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """Frequency response: RMS and peak-to-peak dynamic transmission error and dynamic factor
    per value, followed up and down, with the jumps and the hysteresis. Defaults: Table 7's base point (F 0.1, omega 1.2, xi 0.15, eps 0.2). rtol 1e-9."""
    from geardyn.analysis.physical import sweep_si
    from geardyn.analysis.response import hysteresis, jumps
    from geardyn.analysis.sweep import axis
    from geardyn.io.runs import bifurcation_run

    options, origin = ModelOptions.of(shared), initial_state(x0, start_state)
    values = axis(start, stop, num)
    out_target, plot_target = _target(out_file, "sweep"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(workers, scheduler)
    models = build_models(model.value, options, _config(config).gear_pair())
    (m,) = models.values()
    base, operating = _parameters(ctx, m, shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    swept, scale = values, 1.0
    if vary is ResponseChoice.SPEED:
        swept, scale = _speeds(values, operating, m)
    with _Bar(num * (2 if direction is ContinuationChoice.BOTH else 1), f"response over {vary.value}", as_json) as advance:
        (runs,) = bifurcation_run(models, base, "omega", swept, out=out_target, pair_source=_pair_source(config),
                                  operating_point=operating, title="frequency response", transient=transient,
                                  samples=samples, continuation=direction.value, executor=executor, progress=advance,
                                  x0=origin, integration=_integration(rtol)).values()
    curves = []
    for r in runs:
        record = r.record()
        found = jumps(r, "x_rms")
        for j in found:
            j["value"] *= scale
        record.update(values=(r.values * scale).tolist(), jumps=found)
        if operating is not None:
            record["si"] = sweep_si(r, base, operating)
        curves.append(record)
    ranges = [(a * scale, b * scale) for a, b in hysteresis(*runs, "x_rms")] if len(runs) == 2 else []
    payload = {"vary": vary.value, "values": values.tolist(), "directions": curves,
               "hysteresis": [list(h) for h in ranges]}
    if vary is ResponseChoice.SPEED:
        payload["omega_values"] = swept.tolist()
    if operating is not None:
        payload["operating_point"] = operating.record()
    if out_target is not None:
        payload["out"] = str(out_file)
    length, unit = (operating.half_backlash_m * 1e6, "um") if operating is not None else (1.0, "b_c")

    def curve(c):
        """One direction drawn: the RMS DTE and the jumps in ``unit``, the dynamic factor."""
        stats = {k: np.array(v, dtype=float) for k, v in c["response"].items()}
        return {"direction": c["direction"], "values": np.array(c["values"]), "rms": stats["x_rms"] * length,
                "dynamic_factor": stats["force_max"] / base.load,
                "jumps": [dict(j, before=j["before"] * length, after=j["after"] * length) for j in c["jumps"]]}

    def figure():
        from geardyn.plotting.sweeps import response_figure

        label = "pinion speed (r/min)" if vary is ResponseChoice.SPEED else "omega"
        return response_figure([curve(c) for c in curves], label, f"RMS dynamic transmission error ({unit})", ranges,
                               m.name)

    _plot(figure, plot_target)
    rows = []
    at = " r/min" if vary is ResponseChoice.SPEED else ""
    for c in map(curve, curves):
        peak = int(np.nanargmax(c["rms"]))
        rows.append((f"{c['direction']}: largest RMS DTE", f"{c['rms'][peak]:.4g} {unit} at {c['values'][peak]:.5g}{at}"))
        rows += [(f"{c['direction']}: jump at {j['value']:.5g}{at}",
                  f"RMS DTE {j['before']:.4g} -> {j['after']:.4g} {unit}") for j in c["jumps"]]
    rows += [("up and down differ", f"{a:.5g} to {b:.5g}{at}") for a, b in ranges]
    rows += _operating_row(operating)
    _emit(payload, as_json, _table(f"frequency response over {vary.value}, {m.name} model", None, rows))


def _speeds(values: np.ndarray, operating, model) -> tuple[np.ndarray, float]:
    """The omegas of a sweep over the pinion speeds ``values`` (r/min) and the r/min per unit
    omega of the model's pair. Only omega changes: the load F, and so the torque, stay those
    of the operating point (with --power, the torque at its --speed)."""
    from geardyn.parameters.operating_point import speeds_to_omegas

    if operating is None:
        raise InvalidParameter("vary", "a sweep over speed needs an operating point (--speed, --torque, --backlash-um)")
    return speeds_to_omegas(model.excitation.pair, values, model.excitation.coupling, "start")


def _refine(models: dict, base, results: dict, records: dict) -> None:
    """Each transition of ``records`` (the sweep records by model and direction) with its
    located value where a continued branch reaches it: ``grid_value`` keeps the sweep's,
    ``located`` the bifurcation (None: no branch reaches it)."""
    from geardyn.analysis.refine import by_continuation, window_branches
    from geardyn.analysis.sweep import transitions

    for name, runs in results.items():
        for run, record in zip(runs, records[name]):
            branches = window_branches(models[name], base, run)
            for t, entry in zip(transitions(run), record["transitions"]):
                found = by_continuation(run, t, branches)
                entry["grid_value"] = t["value"]
                entry["located"] = None if found is None else found.record()
                if found is not None:
                    entry["value"] = found.value


def _transition_value(t: dict) -> str:
    """A transition's value for the table: located to 8 digits (with the bifurcation), else the grid's."""
    if t.get("located") is None:
        return f"{t['value']:.4g}" + (" (grid)" if "located" in t else "")
    return f"{t['value']:.8f} ({t['located']['kind']})"


def _pair_option(name: str, text: str, cast):
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 2:
        raise InvalidParameter(name, f"give two comma-separated values, got {text!r}")
    try:
        return tuple(cast(p) for p in parts)
    except ValueError:
        raise InvalidParameter(name, f"cannot read {text!r}") from None


@app.command("map")
@_user_errors
@dynamic_options
@sweep_options
def parameter_map(ctx: typer.Context, model: Annotated[ModelChoice, typer.Option(help="impact or impact-free")] = ModelChoice.IMPACT,
                  vary: Annotated[str, typer.Option(help="two parameters, e.g. omega,load")] = "omega,load",
                  start: Annotated[str, typer.Option(help="first values, e.g. 0.5,0.05")] = "0.5,0.05",
                  stop: Annotated[str, typer.Option(help="last values, e.g. 2.5,0.3")] = "2.5,0.3",
                  num: Annotated[str, typer.Option(help="number of values of each, e.g. 40,20")] = "40,20",
                  *, load, omega, damping, error, backlash,
                  shared: dict | None = None,
                  start_state, x0, transient, samples,
                  rtol, workers, scheduler, config,
                  out_file: Annotated[Path | None, typer.Option("--out", help="FILE.nc or FILE.zarr for the map")] = None,
                  plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """2-D map of period and top Lyapunov exponent over two parameters. Defaults: Table 7's base point (F 0.1, omega 1.2, xi 0.15, eps 0.2). rtol 1e-9."""
    from geardyn.analysis.classify import chaotic
    from geardyn.analysis.sweep import axis
    from geardyn.io.runs import map_run

    options, origin = ModelOptions.of(shared), initial_state(x0, start_state)
    names = _pair_option("vary", vary, str)
    starts, stops = _pair_option("start", start, float), _pair_option("stop", stop, float)
    counts = _pair_option("num", num, int)
    axes = [(n, axis(a, b, c)) for n, a, b, c in zip(names, starts, stops, counts)]
    out_target, plot_target = _target(out_file, "map"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(workers, scheduler)
    (m,) = build_models(model.value, options, _config(config).gear_pair()).values()
    base, operating = _parameters(ctx, m, shared, load=load, omega=omega, damping=damping, error=error, backlash=backlash)
    with _Bar(counts[0] * counts[1], f"map over {', '.join(names)}", as_json) as advance:
        result = map_run(m, base, axes[0], axes[1], out=out_target, pair_source=_pair_source(config),
                         operating_point=operating, transient=transient, samples=samples,
                         executor=executor, progress=advance, x0=origin, integration=_integration(rtol))
    payload = result.record() | ({} if operating is None else {"operating_point": operating.record()})
    if out_target is not None:
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.sweeps import map_figure

        return map_figure(result, m.name, base)

    _plot(figure, plot_target)
    exponents = result.tle[np.isfinite(result.tle)]
    rows = [("grid", f"{counts[0]} x {counts[1]} ({names[0]} x {names[1]})"),
            ("periodic points", str(int(np.sum(result.period > 0)))),
            ("chaotic points (no period, TLE > 0)", str(int(np.sum(chaotic(result.period, result.tle))))),
            ("largest TLE", f"{exponents.max():.4f} per unit tau" if exponents.size else "-"),
            ("failed points (status not ok)", str(int(np.sum(result.status != 0))))]
    _emit(payload, as_json, _table(f"map, {m.name} model", None, rows))


@app.command()
@_user_errors
def readings(quick: Annotated[bool, typer.Option("--quick", help="the quick grid (8 readings in two stages) at the coarse resolution")] = False,
             out_file: Annotated[Path | None, typer.Option("--out", help="write every reading's scores to this netCDF "
                                                                          "(.nc) or zarr file; an interrupted run resumes")] = None,
             plot: PlotOpt = None, workers: Annotated[int | None, typer.Option(
                 "--workers", help="local worker processes (1 to 64; default 2)")] = None,
             scheduler: SchedulerOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """The readings study: every reading of the declared grid scored on the paper's results."""
    from geardyn.report.readings import GROUPS, declared_grid, planned_tasks, readings_run, score_row

    out_target, plot_target = _target(out_file, "readings"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(2 if workers is None and scheduler is None else workers, scheduler)
    grid = declared_grid(quick)
    tasks = planned_tasks(quick)
    if not as_json:
        _say(f"scoring {len(grid)} readings in two stages, {tasks} dynamic runs of the paper's results, one model each "
             "(expected time on 2 cores: "
             f"{'under a minute' if quick else 'under 10 minutes'})")
    with _Bar(tasks, "readings study", as_json) as advance:
        finished = [0]

        def progress(done: int, _total: int) -> None:
            advance(done - finished[0])
            finished[0] = done

        outcome = readings_run(quick, executor, out=out_target, plot=plot_target, progress=progress)
    if out_target is not None:
        outcome["out"] = str(out_file)
    if plot_target is not None:
        outcome["plot"] = str(plot)
    rows = [[str(r["stage"]), *score_row(r)] for r in outcome["readings"]]
    short = [g.replace("Tables ", "T").replace("Table ", "T").replace("Cases ", "C").replace("back contact", "back")
             .replace(" period", "p") for g in GROUPS]
    _emit(outcome, as_json, _table(f"readings study (within tolerance / judged): stage 1 chose "
                                   f"{outcome['stage1']['label']}, stage 2 {outcome['chosen']['label']}; "
                                   f"goal met by {len(outcome['goal_met'])}", ["stage", "reading", *short, "T7-10"], rows))


@app.command()
@_user_errors
def init(path: Annotated[Path, typer.Argument(help="the new gear-pair file to write (.toml; it must not exist)")],
         start: Annotated[str, typer.Option("--pair", help="the pair of geardyn's to start from: "
                                                            + ", ".join(pair_names()))] = "steel_1to1",
         as_json: JsonOpt = False) -> None:
    """Write a commented gear-pair file to edit, for --config."""
    if path.suffix.lower() != ".toml":
        raise InvalidParameter("path", f"must name a .toml file, got {str(path)!r}")
    text = template(start)
    if not path.parent.is_dir():
        raise InvalidParameter("path", f"{path.parent} is not a folder")
    try:
        with path.open("x", encoding="utf-8") as f:              # a new file only: never one of the user's
            f.write(text)
    except FileExistsError:
        raise InvalidParameter("path", f"{path} exists: init writes a new file only (choose another name)") from None
    _emit({"written": str(path), "pair": start}, as_json,
          _table("gear pair file", None, [("written", str(path)), ("from the pair", start),
                                          ("use it with", f"--config {path}")]))


@app.command()
@_user_errors
def reproduce(out_dir: Annotated[Path, typer.Option("--out", help="directory for report.html and results.json")] = Path("reproduce"),
              quick: Annotated[bool, typer.Option("--quick", help="coarser resolutions, for a fast look")] = False,
              as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """Recompute the paper's tables and figures; write report.html and results.json."""
    from rich.progress import Progress

    from geardyn.report.reproduce import reproduce as run

    _claim(Target(out_dir / "report.html", "report page"), Target(out_dir / "results.json", "report data"),
           overwrite=overwrite)
    if not as_json:
        _say(f"reproducing the paper into {out_dir}/ (expected time on 2 cores: "
             f"{'about 90 s' if quick else 'about 10 minutes, most of it the readings study'})")
    with Progress(console=err, transient=True, disable=as_json or not err.is_terminal) as bar:
        task = bar.add_task("reproducing", total=None)

        def progress(name: str, done: int, total: int) -> None:
            bar.update(task, description=name, completed=done, total=total)

        summary = run(out_dir, quick=quick, progress=progress)
    rows = [("report", summary["report_html"]), ("results", summary["results_json"]),
            ("numbers computed", str(summary["numbers"])),
            ("numbers compared with the paper's", str(summary["compared"])),
            ("within tolerance", str(summary["within_tolerance"])),
            ("outside tolerance", str(summary["outside_tolerance"])),
            ("missing (none of ours to match)", str(summary["missing"])),
            ("shown without a tolerance", str(summary["not_judged"])),
            ("paper claims confirmed", f"{summary['claims_confirmed']} of {summary['claims']}"),
            ("internal checks passed", f"{summary['internal_checks_passed']} of {summary['internal_checks']}")]
    _emit(summary, as_json, _table("geardyn reproduce", None, rows))


_shown: set[str] = set()


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Every warning as one line, each text once; another library's names its category."""
    text = str(message) if issubclass(category, GeardynWarning) else f"{category.__name__}: {message}"
    if text not in _shown:
        _shown.add(text)
        _say(text, "warning:", "yellow")


def main() -> None:
    """Entry point of the ``geardyn`` script: every error of the user's is one line and
    status 2 (:class:`_Commands`), every warning one line, a cold compile announced."""
    from geardyn.dynamics import kernel_run

    warnings.showwarning = _show_warning
    kernel_run.on_compile = _announce_compilation
    # zarr reads chunks in tasks of its own event loop; after a damaged chunk ends a read, the
    # sibling tasks still pending are reported by asyncio's logger at exit, as tracebacks
    # beside geardyn's one-line message about the damaged store
    logging.getLogger("asyncio").setLevel(logging.CRITICAL + 1)
    app()
