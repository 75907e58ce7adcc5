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
