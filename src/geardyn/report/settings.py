"""The resolution of the report's computations, quick and full, in one place: the report
sections and the readings study run the paper's dynamic results with the same settings."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Resolution:
    """``cases``: (transient, sampled) mesh periods of Cases 1-4; ``transient``: the mesh
    periods of the runs of sections 4.4 and 4.7 (from the start, no transient cut);
    ``sweep``: (values, transient, sampled periods) of the sweeps of Tables 7-10;
    ``samples``: the phases of the meshing functions over a period."""

    cases: tuple[int, int]
    transient: int
    sweep: tuple[int, int, int]
    samples: int


RESOLUTIONS = {True: Resolution(cases=(200, 60), transient=400, sweep=(40, 200, 60), samples=400),
               False: Resolution(cases=(600, 200), transient=1000, sweep=(160, 300, 100), samples=2000)}
