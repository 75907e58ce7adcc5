"""The command-line reference (docs/cli.md), generated from the commands themselves so
that it cannot drift (tests/test_cli_reference.py compares the two); run from the
repository root with geardyn installed: ``python tools/cli_reference.py > docs/cli.md``."""

from __future__ import annotations

import enum

import typer.main

from geardyn.cli import app


def _plain(value):
    return value.value if isinstance(value, enum.Enum) else value


def _param_line(p) -> str:
    names = " / ".join(p.opts + list(getattr(p, "secondary_opts", [])))
    default = "" if p.default is None or getattr(p, "is_flag", False) and not p.default else f" (default: {_plain(p.default)})"
    choices = getattr(getattr(p, "type_descriptor", None), "choices", None)
    among = f" [{', '.join(str(_plain(c)) for c in choices)}]" if choices else ""
    return f"| `{names}` | {p.help or ''}{among}{default} |"


def reference() -> str:
    """The Markdown reference of every command and option."""
    group = typer.main.get_command(app)
    lines = ["# geardyn command reference", "",
             "Generated from the commands by `python tools/cli_reference.py`; a test keeps it current.", "",
             "Every command takes `--json` (a machine-readable result on stdout), exits 0 on success and 2 with "
             "a one-line message on bad input.", ""]
    for name in group.list_commands(None):
        cmd = group.get_command(None, name)
        lines += [f"## geardyn {name}", "", (cmd.help or "").strip(), "", "| option | meaning |", "|---|---|"]
        lines += [_param_line(p) for p in cmd.params if p.name != "help"]
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    print(reference())
