"""The ``geardyn`` command line: a thin typer shell over the public API.

Every command takes ``--json`` (a machine-readable result on stdout), exits 0 on success
and 2 with a one-line message on bad input.
"""

from __future__ import annotations

import contextvars
import functools
import logging
import math
import sys
import warnings
from contextlib import ExitStack
from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from geardyn.io.outputs import Target, claim
from geardyn.parameters.config import GearConfig, load_config
from geardyn.parameters.paper import PAPER_POWER_W, table1_config
from geardyn.physics.errors import GeardynWarning, InvalidParameter, check_count

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Spur gear pair meshing parameters, tooth meshing impacts and nonlinear dynamics.")
err = Console(stderr=True)
out = Console()

ConfigOpt = Annotated[Optional[Path], typer.Option("--config", help="gear pair TOML file (default: the paper's Table 1)")]
JsonOpt = Annotated[bool, typer.Option("--json", help="print a machine-readable result on stdout")]
PlotOpt = Annotated[Optional[Path], typer.Option("--plot", help="also draw the result into this PNG file")]
OverwriteOpt = Annotated[bool, typer.Option("--overwrite", help="replace an earlier geardyn result of the same kind "
                                                                "at --out / --plot (never anything else)")]
LoadOpt = Annotated[float, typer.Option("--load", help="dimensionless load F")]
OmegaOpt = Annotated[float, typer.Option("--omega", help="dimensionless meshing frequency")]
DampingOpt = Annotated[float, typer.Option("--damping", help="dimensionless damping xi")]
ErrorOpt = Annotated[float, typer.Option("--error", help="dimensionless transmission error amplitude eps")]
BacklashOpt = Annotated[float, typer.Option("--backlash", help="dimensionless half backlash D")]
TransientOpt = Annotated[int, typer.Option("--transient", help="transient mesh periods (per value of a sweep)")]
SamplesOpt = Annotated[int, typer.Option("--samples", help="sampled mesh periods per value")]
WorkersOpt = Annotated[int, typer.Option("--workers", help="local worker processes (1 to 64)")]
SchedulerOpt = Annotated[Optional[str], typer.Option("--scheduler", help="address of a Dask scheduler, "
                                                                         "e.g. tcp://host:8786 (instead of --workers)")]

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


#: The outputs claimed by the running command (released when it returns).
_claims: contextvars.ContextVar[ExitStack] = contextvars.ContextVar("claims")


def _user_errors(func):
    """Turn a user's mistake into one line on stderr and exit status 2 (Ctrl-C: one line
    and 130); release the command's claimed outputs however it ends."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with ExitStack() as stack:
            token = _claims.set(stack)
            try:
                return func(*args, **kwargs)
            except InvalidParameter as exc:
                _fail(str(exc))
            except OSError as exc:
                _fail(f"cannot write {exc.filename or 'the output'}: {exc.strerror or exc}")
            except KeyboardInterrupt:
                _say("interrupted: nothing half-written is left under an output's name; a sweep with --out "
                     "resumes when the same command is run again", "error:", "bold red")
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


def _given(name: str) -> bool:
    """Whether the user gave the option ``name`` (the Python parameter) on the command line."""
    from typer._click.core import ParameterSource
    from typer._click.globals import get_current_context

    ctx = get_current_context(silent=True)
    return ctx is not None and ctx.get_parameter_source(name) in (ParameterSource.COMMANDLINE,
                                                                  ParameterSource.ENVIRONMENT)


def _not_with(reason: str, *names: str) -> None:
    """Refuse options that do not apply (rather than silently ignore them)."""
    for name in names:
        if _given(name):
            raise InvalidParameter(name.replace("_", "-"), f"does not apply {reason}")


def _config(path: Path | None) -> GearConfig:
    return table1_config() if path is None else load_config(path)


def _emit(payload: dict, as_json: bool, table: Table | None) -> None:
    if as_json:
        from geardyn.io.json_text import dumps

        sys.stdout.write(dumps(payload) + "\n")
    elif table is not None:
        out.print(table)


def _plot(fig_factory, target: Target | None) -> None:
    _plots([(target, fig_factory)])


def _plots(figures) -> None:
    """Every (target, figure factory) with a target, drawn before any is written."""
    from geardyn.plotting.figures import save_pngs

    save_pngs([(t.path, factory) for t, factory in figures if t is not None])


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
         speed: Annotated[Optional[float], typer.Option(help="pinion speed (r/min) for the mesh timing")] = None,
         as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """Geometry and mesh timing of the gear pair (Table 1 by default)."""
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
              out_file: Annotated[Optional[Path], typer.Option("--out", help="write every component to this netCDF file")] = None,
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


LawOpt = Annotated[str, typer.Option("--law", help="hysteresis damping law: lankarani-nikravesh, hunt-crossley, flores, gonthier")]
RestitutionOpt = Annotated[Optional[float], typer.Option("--restitution", help="coefficient of restitution in (0, 1] (default: the calibrated one)")]


def _law_and_restitution(law: str, restitution: float | None):
    from geardyn.parameters.calibration import calibrate
    from geardyn.parameters.paper import table1_pair
    from geardyn.physics.contact import HysteresisLaw, check_restitution

    try:
        hysteresis = HysteresisLaw(law)
    except ValueError:
        raise InvalidParameter("law", f"must be one of {', '.join(h.value for h in HysteresisLaw)}, got {law!r}") from None
    with warnings.catch_warnings():          # the calibration's pair is always Table 1: no news for the user
        warnings.simplefilter("ignore", GeardynWarning)
        cal = calibrate(table1_pair(), hysteresis)
    e = cal.restitution if restitution is None else check_restitution(restitution)
    return hysteresis, e, cal


@app.command()
@_user_errors
def impact(method: Annotated[str, typer.Option(help="energy (paper 3.2) or impulse (the method it is compared with)")] = "energy",
           velocity: Annotated[list[str], typer.Option(help="approach velocity (m/s); repeat or give a comma list")] = ["1"],
           config: ConfigOpt = None, restitution: RestitutionOpt = None,
           law: LawOpt = "lankarani-nikravesh",
           exponent: Annotated[str, typer.Option(help="contact exponent: line (10/9), point (3/2) or linear (1)")] = "line",
           stiffness: Annotated[str, typer.Option(help="energy method contact coefficient: mesh (the paper's k(t)) or palmgren")] = "mesh",
           integrate: Annotated[bool, typer.Option("--integrate", help="integrate the contact law instead of the closed form")] = False,
           as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """Peak impact force and impact duration (Table 2)."""
    from geardyn.physics.contact import EXPONENTS, ContactLaw, ContactStiffness, palmgren_coefficient
    from geardyn.physics.impact import energy_impact, energy_impact_history, impulse_impact

    if method not in ("energy", "impulse"):
        raise InvalidParameter("method", f"must be 'energy' or 'impulse', got {method!r}")
    if method == "impulse":           # the impulse method is elastic Hertz contact with its own coefficient
        _not_with("to --method impulse (elastic Hertz contact, n = 3/2)",
                  "restitution", "law", "exponent", "stiffness", "integrate")
    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    if exponent not in EXPONENTS:
        raise InvalidParameter("exponent", f"must be one of {', '.join(EXPONENTS)}, got {exponent!r}")
    try:
        source = ContactStiffness(stiffness)
    except ValueError:
        raise InvalidParameter("stiffness", f"must be 'mesh' or 'palmgren', got {stiffness!r}") from None
    speeds = _velocities(velocity)
    gp = _config(config).gear_pair()
    hysteresis, e, cal = _law_and_restitution(law, restitution)
    mass = gp.equivalent_mass
    histories = {}
    if method == "impulse":
        k = cal.impulse_stiffness
        results = [impulse_impact(k, mass, v) for v in speeds]
        payload = {"method": "impulse", "contact_stiffness": k, "exponent": EXPONENTS["point"]}
    else:
        from geardyn.parameters.calibration import table2_contact_stiffness

        n = EXPONENTS[exponent]
        k = table2_contact_stiffness(gp) if source is ContactStiffness.MESH else palmgren_coefficient(gp, n)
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
              config: ConfigOpt = None, restitution: RestitutionOpt = None, law: LawOpt = "lankarani-nikravesh",
              reading: Annotated[str, typer.Option(help="peak force: coupled (dynamic + impact force) or pulse (impact alone)")] = "coupled",
              stiffness: Annotated[str, typer.Option(help="contact coefficient: mesh (the paper's k(t)) or palmgren")] = "mesh",
              as_json: JsonOpt = False, plot: PlotOpt = None, overwrite: OverwriteOpt = False) -> None:
    """The seven stages of a meshing cycle and the four switching impact forces (Tables 3-5)."""
    from geardyn.physics.contact import ContactStiffness
    from geardyn.physics.operating import OperatingPoint
    from geardyn.physics.switching import SwitchingReading, cycle_force, switching_impacts, switching_instants

    plot_target = _target(plot, "plot", "plot")
    _claim(plot_target, overwrite=overwrite)
    _flag("reading", reading, SwitchingReading)
    _flag("stiffness", stiffness, ContactStiffness)
    cfg = _config(config)
    gp = cfg.gear_pair()
    op = OperatingPoint(speed, power)
    hysteresis, e, _ = _law_and_restitution(law, restitution)
    cycle = switching_impacts(gp, op, e, hysteresis, stiffness=stiffness, reading=reading,
                              lubrication=cfg.lubrication_model())
    pct = cycle.stage_percentages
    payload = {
        "speed_rpm": speed, "power_W": power, "restitution": e, "law": hysteresis.value, "reading": reading,
        "stages": [{"name": k, "duration_us": v * 1e6, "percent": pct[k]} for k, v in cycle.stage_durations.items()],
        "peak_force_N": {k: i.peak_force for k, i in cycle.impacts.items()},
        "impact_force_N": {k: i.impact.peak_force for k, i in cycle.impacts.items()},
        "force_mutation_N": {k: i.mutation for k, i in cycle.impacts.items()},
        "approach_velocity_m_per_s": {k: i.impact.velocity_in for k, i in cycle.impacts.items()},
        "impact_duration_us": {k: i.impact.duration * 1e6 for k, i in cycle.impacts.items()},
    }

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


def _executor(workers: int, scheduler: str | None):
    """The executor of a sweep: ``workers`` local processes, or a Dask cluster's."""
    from geardyn.analysis.sweep import MAX_WORKERS

    if scheduler is None:
        return check_count("workers", workers, 1, MAX_WORKERS)
    _not_with("with --scheduler (the cluster's workers do the work)", "workers")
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


def _dimensionless(load: float, omega: float, damping: float, error: float, backlash: float,
                   restitution: float | None):
    """The dimensionless parameters of a command, with the calibrated restitution by default."""
    from geardyn.parameters.dimensionless import DimensionlessParameters

    _, e, _ = _law_and_restitution("lankarani-nikravesh", restitution)
    return DimensionlessParameters(load=load, omega=omega, damping=damping, error=error, backlash=backlash,
                                   restitution=e)


def _flag_in(name: str, value: str, allowed) -> str:
    if value not in allowed:
        raise InvalidParameter(name, f"must be one of {', '.join(allowed)}, got {value!r}")
    return value


def _flag(name: str, value: str, kind) -> str:
    return _flag_in(name, value, [k.value for k in kind])


@app.command()
@_user_errors
def simulate(model: Annotated[str, typer.Option(help="impact (with tooth meshing impacts) or impact-free")] = "impact",
             load: LoadOpt = 0.5,
             omega: OmegaOpt = 1.2,
             damping: DampingOpt = 0.05,
             error: ErrorOpt = 0.12,
             backlash: BacklashOpt = 1.0,
             restitution: RestitutionOpt = None,
             stiffness: Annotated[str, typer.Option(help="tvms (the pair's potential-energy stiffness), square or harmonic")] = "tvms",
             stiffness_ratio: Annotated[float, typer.Option(help="double/single (square) or max/min (harmonic) stiffness ratio")] = 1.7,
             x0: Annotated[tuple[float, float], typer.Option(help="initial displacement and velocity")] = (0.0, 0.0),
             periods: Annotated[int, typer.Option(help="sampled mesh periods after the transient")] = 100,
             transient: TransientOpt = 300,
             friction: Annotated[bool, typer.Option("--friction/--no-friction", help="friction factors of the impact model")] = True,
             boundary_law: Annotated[str, typer.Option(help="boundary impact law: force, paper, rebound or absorb")] = "force",
             rtol: Annotated[float, typer.Option(help="relative tolerance of the integrator")] = 1e-10,
             config: ConfigOpt = None,
             out_file: Annotated[Optional[Path], typer.Option("--out", help="write the trajectory to this netCDF file")] = None,
             plot: Annotated[Optional[str], typer.Option("--plot", help="PREFIX: writes PREFIX_phase.png, _poincare, _force, _time")] = None,
             as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """One trajectory: phase portrait, Poincare map, force-time diagram, period, boundary impacts."""
    from geardyn.dynamics.models import ImpactFreeModel, ImpactModel, MeshExcitation, StiffnessModel
    from geardyn.dynamics.simulate import Integration
    from geardyn.dynamics.simulate import simulate as run
    from geardyn.dynamics.steady_state import boundary_impacts, detect_period, motion_type, steady_state_cycles

    if model not in ("impact", "impact-free"):
        raise InvalidParameter("model", f"must be 'impact' or 'impact-free', got {model!r}")
    _flag("stiffness", stiffness, StiffnessModel)
    from geardyn.dynamics.codes import BoundaryLaw

    BoundaryLaw.parse(boundary_law, "boundary_law")
    if plot is not None and (plot.endswith(("/", "\\")) or Path(plot).name in ("", ".", "..")):
        raise InvalidParameter("plot", f"must be a file name prefix such as case2, got {plot!r}")
    plot_targets = {} if plot is None else {k: Target(Path(f"{plot}_{k}.png"), "plot", "plot")
                                            for k in ("phase", "poincare", "force", "time")}
    out_target = _target(out_file, "trajectory")
    _claim(out_target, *plot_targets.values(), overwrite=overwrite)
    gp = _config(config).gear_pair()
    params = _dimensionless(load, omega, damping, error, backlash, restitution)
    excitation = MeshExcitation(pair=gp, stiffness=stiffness, stiffness_ratio=stiffness_ratio, friction=friction)
    m = ImpactModel(excitation, boundary_law=boundary_law) if model == "impact" else ImpactFreeModel(excitation)
    tr = run(m, params, periods=periods, transient=transient, x0=x0, integration=Integration(rtol=rtol, atol=rtol * 1e-2))
    period = detect_period(tr.poincare[transient:])
    steady = steady_state_cycles(tr.poincare, period)
    whole, after = boundary_impacts(tr), boundary_impacts(tr, transient * params.period)
    payload = {
        "status": tr.status.name.lower(), "model": model, "parameters": {k: getattr(params, k) for k in
                                                                         ("load", "omega", "damping", "error", "backlash", "restitution")},
        "period": period, "motion": motion_type(tr, period), "steady_state_cycles": steady,
        "pinion_rotations_to_steady_state": None if steady is None else steady / gp.pinion.teeth,
        "poincare": tr.sampled_poincare.tolist(),
        "boundary_impacts": {"total": whole.count, "sampled_periods": after.count,
                             "longest_consecutive": whole.longest_run, "chatter_sticks": whole.sticks},
        "counts": tr.counts,
    }
    if out_target is not None:
        from geardyn.io.datasets import trajectory_dataset, write_dataset

        write_dataset(trajectory_dataset(tr, stiffness=stiffness, friction=friction, boundary_law=boundary_law),
                      out_target)
        payload["out"] = str(out_file)
    if plot_targets:
        from geardyn.plotting import dynamics as figs

        factories = {"phase": lambda: figs.phase_figure({f"{model} model": tr}), "poincare": lambda: figs.poincare_figure(tr),
                     "force": lambda: figs.force_time_figure(tr), "time": lambda: figs.time_history_figure(tr)}
        _plots([(plot_targets[k], factories[k]) for k in plot_targets])
        payload["plots"] = [str(t.path) for t in plot_targets.values()]
    rows = [("status", payload["status"]), ("motion", payload["motion"]),
            ("steady state after", "-" if steady is None else f"{steady} cycles ({steady / gp.pinion.teeth:.2f} pinion rotations)"),
            ("boundary impacts (surface / back)", f"{whole.count['surface']} / {whole.count['back']}"),
            ("longest run of consecutive impacts", f"{whole.longest_run['surface']} / {whole.longest_run['back']}"),
            ("last Poincare point", f"x = {tr.poincare[-1, 0]:.6f}, v = {tr.poincare[-1, 1]:.6f}"),
            ("integrator steps", str(tr.counts["steps"]))]
    _emit(payload, as_json, _table(f"{model} model", None, rows))


@app.command()
@_user_errors
def bifurcation(model: Annotated[str, typer.Option(help="impact, impact-free or both")] = "both",
                vary: Annotated[str, typer.Option(help="omega, load, damping, error (or backlash, restitution)")] = "omega",
                start: Annotated[float, typer.Option(help="first value")] = 0.5,
                stop: Annotated[float, typer.Option(help="last value")] = 2.5,
                num: Annotated[int, typer.Option(help="number of values")] = 100,
                load: LoadOpt = 0.1,
                omega: OmegaOpt = 1.2,
                damping: DampingOpt = 0.15,
                error: ErrorOpt = 0.2,
                backlash: BacklashOpt = 1.0,
                restitution: RestitutionOpt = None,
                transient: TransientOpt = 300,
                samples: SamplesOpt = 100,
                lyapunov: Annotated[bool, typer.Option("--lyapunov", help="also the top Lyapunov exponent")] = False,
                continuation: Annotated[Optional[str], typer.Option(help="up, down or both (seed each value with the previous attractor)")] = None,
                workers: WorkersOpt = 1,
                scheduler: SchedulerOpt = None,
                out_file: Annotated[Optional[Path], typer.Option("--out", help="FILE.nc or FILE.zarr for the diagram data; an interrupted run resumes")] = None,
                plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """Bifurcation and top Lyapunov exponent diagrams over one parameter."""
    from geardyn.analysis.classify import classify
    from geardyn.analysis.sweep import SWEEPABLE, axis, sweep, transitions
    from geardyn.dynamics.models import ImpactFreeModel, ImpactModel

    _flag_in("vary", vary, SWEEPABLE)
    if model not in ("impact", "impact-free", "both"):
        raise InvalidParameter("model", f"must be impact, impact-free or both, got {model!r}")
    values = axis(start, stop, num)
    base = _dimensionless(load, omega, damping, error, backlash, restitution)
    out_target, plot_target = _target(out_file, "sweep"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(workers, scheduler)
    models = {"impact": ImpactModel(), "impact-free": ImpactFreeModel()}
    chosen = list(models) if model == "both" else [model]
    directions = 2 if continuation == "both" else 1
    # finished chunks go to FILE.chunks as they come, so that the same command resumes after an interruption
    with _Bar(num * directions * len(chosen), f"bifurcation over {vary}", as_json) as advance:
        results = {name: sweep(models[name], base, vary, values, transient=transient, samples=samples,
                               lyapunov=lyapunov, continuation=continuation, executor=executor, progress=advance,
                               store=None if out_target is None else out_target.chunks / name)
                   for name in chosen}
    payload = {"vary": vary, "values": values.tolist(), "models": {}}
    for name, runs in results.items():
        payload["models"][name] = [{
            "direction": r.direction, "values": r.values.tolist(),
            "period": [None if p < 0 else int(p) for p in r.period],
            "tle": [None if not math.isfinite(t) else float(t) for t in r.tle],
            "motion": [classify(int(p), float(t)) for p, t in zip(r.period, r.tle)],
            "state_fractions": r.state_fractions.tolist(),
            "status": r.status.tolist(), "transitions": transitions(r)} for r in runs]
    first = payload["models"][chosen[0]][0]
    payload.update(period=first["period"], tle=first["tle"], motion=first["motion"], transitions=first["transitions"])
    if out_target is not None:
        import xarray as xr

        from geardyn.io.datasets import sweep_dataset, write_dataset
        from geardyn.io.outputs import remove_chunks

        ds = xr.concat([sweep_dataset(runs, name, base, transient=transient, samples=samples)
                        .expand_dims(model=[name]) for name, runs in results.items()], dim="model")
        write_dataset(ds, out_target)
        remove_chunks(out_target)
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.sweeps import bifurcation_figure

        return bifurcation_figure(results, vary)

    _plot(figure, plot_target)
    table = _table(f"bifurcation over {vary}: transitions ({chosen[0]} model)", ["value", "kind", "from", "to"],
                   [(f"{t['value']:.4g}", t["kind"], t["from"], t["to"]) for t in first["transitions"]])
    _emit(payload, as_json, table)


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
def parameter_map(model: Annotated[str, typer.Option(help="impact or impact-free")] = "impact",
                  vary: Annotated[str, typer.Option(help="two parameters, e.g. omega,load")] = "omega,load",
                  start: Annotated[str, typer.Option(help="first values, e.g. 0.5,0.05")] = "0.5,0.05",
                  stop: Annotated[str, typer.Option(help="last values, e.g. 2.5,0.3")] = "2.5,0.3",
                  num: Annotated[str, typer.Option(help="number of values of each, e.g. 40,20")] = "40,20",
                  load: LoadOpt = 0.1,
                  omega: OmegaOpt = 1.2,
                  damping: DampingOpt = 0.15,
                  error: ErrorOpt = 0.2,
                  backlash: BacklashOpt = 1.0,
                  restitution: RestitutionOpt = None,
                  transient: TransientOpt = 300,
                  samples: SamplesOpt = 100,
                  workers: WorkersOpt = 1,
                  scheduler: SchedulerOpt = None,
                  out_file: Annotated[Optional[Path], typer.Option("--out", help="FILE.nc or FILE.zarr for the map")] = None,
                  plot: PlotOpt = None, as_json: JsonOpt = False, overwrite: OverwriteOpt = False) -> None:
    """2-D map of period and top Lyapunov exponent over two parameters."""
    from geardyn.analysis.sweep import SWEEPABLE, axis
    from geardyn.analysis.sweep import parameter_map as run
    from geardyn.dynamics.models import ImpactFreeModel, ImpactModel

    if model not in ("impact", "impact-free"):
        raise InvalidParameter("model", f"must be impact or impact-free, got {model!r}")
    names = _pair_option("vary", vary, str)
    for name in names:
        _flag_in("vary", name, SWEEPABLE)
    starts, stops = _pair_option("start", start, float), _pair_option("stop", stop, float)
    counts = _pair_option("num", num, int)
    axes = [(n, axis(a, b, c)) for n, a, b, c in zip(names, starts, stops, counts)]
    base = _dimensionless(load, omega, damping, error, backlash, restitution)
    out_target, plot_target = _target(out_file, "map"), _target(plot, "plot", "plot")
    _claim(out_target, plot_target, overwrite=overwrite)
    executor = _executor(workers, scheduler)
    m = ImpactModel() if model == "impact" else ImpactFreeModel()
    with _Bar(counts[0] * counts[1], f"map over {', '.join(names)}", as_json) as advance:
        result = run(m, base, axes[0], axes[1], transient=transient, samples=samples, executor=executor,
                     progress=advance)
    payload = {"vary": list(names), "values": [a[1].tolist() for a in axes],
               "period": [[None if p < 0 else int(p) for p in row] for row in result.period],
               "tle": result.tle.tolist(), "impacts_per_period": result.impacts_per_period.tolist(),
               "state_fractions": result.state_fractions.tolist(),
               "status": result.status.tolist()}
    if out_target is not None:
        from geardyn.io.datasets import map_dataset, write_dataset

        write_dataset(map_dataset(result, model, base, transient=transient, samples=samples), out_target)
        payload["out"] = str(out_file)

    def figure():
        from geardyn.plotting.sweeps import map_figure

        return map_figure(result, model)

    _plot(figure, plot_target)
    periodic = int(np.sum(result.period > 0))
    from geardyn.analysis.classify import chaotic as is_chaotic

    chaotic = int(np.sum(is_chaotic(result.period, result.tle)))
    exponents = result.tle[np.isfinite(result.tle)]
    rows = [("grid", f"{counts[0]} x {counts[1]} ({names[0]} x {names[1]})"), ("periodic points", str(periodic)),
            ("chaotic points (no period, TLE > 0)", str(chaotic)),
            ("largest TLE", f"{exponents.max():.4f} per unit tau" if exponents.size else "-"),
            ("failed points (status not ok)", str(int(np.sum(result.status != 0))))]
    _emit(payload, as_json, _table(f"map, {model} model", None, rows))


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
             f"{'about 20 s' if quick else 'about 1 minute'})")
    with Progress(console=err, transient=True, disable=as_json or not err.is_terminal) as bar:
        task = bar.add_task("reproducing", total=None)

        def progress(name: str, done: int, total: int) -> None:
            bar.update(task, description=name, completed=done, total=total)

        summary = run(out_dir, quick=quick, progress=progress)
    rows = [("report", summary["report_html"]), ("results", summary["results_json"]),
            ("numbers compared", str(summary["numbers"])),
            ("outside tolerance", f"{summary['outside_tolerance']} of {summary['judged']} judged"),
            ("paper statements confirmed", f"{summary['checks_confirmed']} of {summary['checks']}")]
    _emit(summary, as_json, _table("geardyn reproduce", None, rows))


_shown: set[str] = set()


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Every warning as one line, each text once; another library's names its category."""
    text = str(message) if issubclass(category, GeardynWarning) else f"{category.__name__}: {message}"
    if text not in _shown:
        _shown.add(text)
        _say(text, "warning:", "yellow")


def main() -> None:
    """Entry point of the ``geardyn`` script: usage errors become one line and status 2."""
    # typer vendors click; its exception classes live in typer._click (typer >= 0.29).
    from typer._click.exceptions import ClickException, NoArgsIsHelpError

    warnings.showwarning = _show_warning
    # zarr reads chunks in tasks of its own event loop; after a damaged chunk ends a read, the
    # sibling tasks still pending are reported by asyncio's logger at exit, as tracebacks
    # beside geardyn's one-line message about the damaged store
    logging.getLogger("asyncio").setLevel(logging.CRITICAL + 1)
    try:
        status = app(standalone_mode=False)
    except NoArgsIsHelpError as exc:
        out.print(exc.ctx.get_help() if exc.ctx else "see geardyn --help")
        raise SystemExit(0) from None
    except ClickException as exc:
        ctx = getattr(exc, "ctx", None)
        hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
        _say(f"{exc.format_message()}{hint}", "error:", "bold red")
        raise SystemExit(exc.exit_code) from None
    except (typer.Exit, typer.Abort) as exc:
        raise SystemExit(getattr(exc, "exit_code", 1)) from None
    raise SystemExit(status if isinstance(status, int) else 0)
