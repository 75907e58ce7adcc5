"""The commands of one run: a trajectory (simulate) and a periodic orbit (orbit)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from geardyn.cli.app import (
    CASE1_NUMBERS,
    ConfigOpt,
    JsonOpt,
    OverwriteOpt,
    TransientOpt,
    _claim,
    _config,
    _emit,
    _figure_prefix,
    _pair_source,
    _plots,
    _table,
    _target,
    _user_errors,
    app,
)
from geardyn.cli.options import (
    ModelChoice,
    ModelOptions,
    RtolOpt,
    StartStateOpt,
    X0Opt,
    build_models,
    initial_state,
    typed_options,
)
from geardyn.cli.shared import (
    _integration,
    _operating_row,
    _parameters,
    _speed_row,
    dynamic_options,
)
from geardyn.io.outputs import Target
from geardyn.physics.errors import InvalidParameter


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
