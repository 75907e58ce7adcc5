"""The command line is a thin package (``geardyn.cli``): no module of it over 400 lines, and
outside the package it imports geardyn's public API only (no private module, no private
name), so that a command forwards to the library instead of reaching into it. Read from the
source with ``ast``, so that an import inside a function counts too."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import geardyn.cli

MODULES = sorted(Path(geardyn.cli.__file__).parent.glob("*.py"))


def _geardyn_imports(tree: ast.AST) -> list[tuple[str, str]]:
    """(module, name) of every import of a geardyn module outside geardyn.cli."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "geardyn":
            found += [(node.module, alias.name) for alias in node.names]
        elif isinstance(node, ast.Import):
            found += [(alias.name, "") for alias in node.names if alias.name.split(".")[0] == "geardyn"]
    return [(m, n) for m, n in found if m != "geardyn.cli" and not m.startswith("geardyn.cli.")]


def _private(name: str) -> bool:
    """A leading underscore, a dunder (``__version__``) excepted."""
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def test_the_package_holds_the_command_families():
    assert {p.stem for p in MODULES} >= {"app", "options", "meshing", "impacts", "dynamics", "sweeps", "studies"}


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_no_module_is_over_400_lines(path):
    assert len(path.read_text().splitlines()) <= 400


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_outside_itself_the_command_line_imports_only_public_names(path):
    private = [(m, n) for m, n in _geardyn_imports(ast.parse(path.read_text()))
               if any(_private(part) for part in m.split(".")) or _private(n)]
    assert not private, private


def test_the_check_sees_a_private_import():
    tree = ast.parse("def f():\n    from geardyn.dynamics import _kernels\n    from geardyn.io.outputs import _check\n")
    assert _geardyn_imports(tree) == [("geardyn.dynamics", "_kernels"), ("geardyn.io.outputs", "_check")]
    assert _private("_kernels") and not _private("__version__") and not _private("kernel_run")


#: The libraries of numbers: a command that imports one computes a result itself.
NUMERIC = ("numpy", "scipy", "xarray", "pandas")


def _numeric_imports(tree: ast.AST) -> list[str]:
    """The numeric libraries of :data:`NUMERIC` that ``tree`` imports, anywhere in it."""
    names = [alias.name for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names]
    names += [node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module]
    return [n for n in names if n.split(".")[0] in NUMERIC]


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_no_command_computes_with_a_numeric_library(path):
    # a command parses its options, calls one library function and formats its record:
    # arithmetic on results (spectra, SI values, counts over a grid) is the library's
    assert not _numeric_imports(ast.parse(path.read_text()))


def test_the_numeric_check_sees_an_import_inside_a_function():
    tree = ast.parse("def f():\n    import numpy as np\n    from scipy.signal import hann\n    import typer\n")
    assert _numeric_imports(tree) == ["numpy", "scipy.signal"]
