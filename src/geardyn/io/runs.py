"""The dynamic runs whose results can go to a file, each one call for the command line:
one trajectory (:func:`trajectory_run`), a bifurcation sweep of one or more models
(:func:`bifurcation_run`) and a 2-D map (:func:`map_run`). With an output
:class:`~geardyn.io.outputs.Target` (claimed by the caller) the result is written there
with every model option (:func:`~geardyn.io.datasets.model_provenance`), the run options of
``RECORDED`` and where the pair came from; a sweep keeps its
finished chunks beside the target while it runs (``NAME.chunks``, see
:func:`geardyn.analysis.sweep.sweep`), so that the same call resumes after an
interruption, and removes them once the result is written."""

from __future__ import annotations

import json
from collections.abc import Sequence

from geardyn.analysis.store import remove_chunk_folder
from geardyn.analysis.summary import TrajectorySummary, summarize, top_exponent
from geardyn.analysis.sweep import MapResult, SweepResult, parameter_map, sweep
from geardyn.dynamics.simulate import Integration, Model, Trajectory, simulate
from geardyn.io.datasets import (
    map_dataset,
    model_attributes,
    sweep_dataset,
    trajectory_dataset,
    write_dataset,
)
from geardyn.io.outputs import Target
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.operating_point import AtOperatingPoint


#: The run options a result file records beside the model's (when the run was given them).
RECORDED = ("transient", "samples", "lyapunov", "continuation", "x0", "integration")


def _recorded(options: dict) -> dict:
    return {k: options[k] for k in RECORDED if k in options}


def trajectory_run(model: Model, params: DimensionlessParameters, *, periods: int, transient: int,
                   x0: tuple[float, float], integration: Integration, lyapunov: bool = False,
                   out: Target | None = None, pair_source: str | None = None,
                   operating_point: AtOperatingPoint | None = None) -> tuple[Trajectory, TrajectorySummary]:
    """``simulate`` and :func:`~geardyn.analysis.summary.summarize` one trajectory (with the
    top Lyapunov exponent over the sampled periods from the same kernel run when
    ``lyapunov``); written to ``out`` with where the pair came from (``pair_source``) and
    the physical ``operating_point`` the parameters were made from, where there was one."""
    tr = simulate(model, params, periods=periods, transient=transient, x0=x0, integration=integration,
                  lyapunov=lyapunov)
    if out is not None:
        write_dataset(trajectory_dataset(tr, model, pair_source=pair_source, operating_point=operating_point,
                                         integration=integration, lyapunov=lyapunov, x0=x0), out)
    return tr, summarize(model, tr, top_exponent(tr) if lyapunov else None)


def bifurcation_run(models: dict[str, Model], base: DimensionlessParameters, vary: str, values: Sequence[float], *,
                    out: Target | None = None, pair_source: str | None = None,
                    operating_point: AtOperatingPoint | None = None, title: str = "bifurcation sweep",
                    **options) -> dict[str, list[SweepResult]]:
    """:func:`~geardyn.analysis.sweep.sweep` of every model (``options`` are the sweep's),
    by name; with ``out`` one file with a ``model`` dimension (its ``model_options``
    attribute maps each model's name to its options) titled ``title``, the chunks kept
    beside ``out`` until it is written."""
    store = None if out is None else out.path
    results = {name: sweep(m, base, vary, values, store=store, **options) for name, m in models.items()}
    if out is not None:
        import xarray as xr

        ds = xr.concat([sweep_dataset(runs, models[name], base, title=title, pair_source=pair_source,
                                      operating_point=operating_point, **_recorded(options)).expand_dims(model=[name])
                        for name, runs in results.items()], dim="model")
        ds.attrs["model_options"] = json.dumps({name: model_attributes(m) for name, m in models.items()})
        ds.attrs["title"] = f"geardyn {title} over {vary}, {' and '.join(models)} model{'s' if len(models) > 1 else ''}"
        write_dataset(ds, out)
        remove_chunk_folder(out.path)
    return results


def map_run(model: Model, base: DimensionlessParameters, first: tuple[str, Sequence[float]],
            second: tuple[str, Sequence[float]], *, out: Target | None = None, pair_source: str | None = None,
            operating_point: AtOperatingPoint | None = None, **options) -> MapResult:
    """:func:`~geardyn.analysis.sweep.parameter_map` (``options`` are its own); written to
    ``out``."""
    result = parameter_map(model, base, first, second, **options)
    if out is not None:
        write_dataset(map_dataset(result, model, base, pair_source=pair_source, operating_point=operating_point,
                                  **_recorded(options)), out)
    return result
