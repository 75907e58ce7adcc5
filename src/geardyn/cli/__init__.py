"""The ``geardyn`` command line: a thin typer shell over the public API, one module per
command family (registered with the app in this order, which ``--help`` lists).

Every command takes ``--json`` (a machine-readable result on stdout), exits 0 on success
and 2 with a one-line message on bad input.
"""

from geardyn.cli import meshing, impacts, dynamics, sweeps, studies  # noqa: F401, I001  (each registers its commands)
from geardyn.cli.app import _announce_compilation, app, main

__all__ = ["app", "main", "_announce_compilation"]
