"""The Python API reference (docs/api.md), generated from the docstrings so that it cannot
drift (tests/test_cli_reference.py compares the two); run from the repository root with
geardyn installed: ``python tools/api_reference.py > docs/api.md``."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import geardyn

#: Packages whose public modules are documented (the command line has docs/cli.md).
PACKAGES = ("geardyn.physics", "geardyn.parameters", "geardyn.dynamics", "geardyn.analysis", "geardyn.io",
            "geardyn.plotting", "geardyn.report")


def _summary(obj) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.split("\n\n")[0].replace("\n", " ")


def _public(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isclass(obj) or inspect.isfunction(obj):
            yield name, obj


def reference() -> str:
    """The Markdown reference of every public module, class and function."""
    lines = ["# geardyn API reference", "",
             "Generated from the docstrings by `python tools/api_reference.py`; a test keeps it current.", ""]
    for package in PACKAGES:
        pkg = importlib.import_module(package)
        names = sorted(m.name for m in pkgutil.iter_modules(pkg.__path__) if not m.name.startswith("_"))
        for name in names:
            module = importlib.import_module(f"{package}.{name}")
            lines += [f"## `{module.__name__}`", "", _summary(module), ""]
            for obj_name, obj in _public(module):
                kind = "class" if inspect.isclass(obj) else "function"
                try:
                    signature = str(inspect.signature(obj))
                except (TypeError, ValueError):
                    signature = "(...)"
                lines.append(f"- **`{obj_name}{signature if kind == 'function' else ''}`** ({kind}): {_summary(obj)}")
            lines.append("")
    lines.append(f"geardyn {geardyn.__version__}")
    return "\n".join(lines)


if __name__ == "__main__":
    print(reference())
