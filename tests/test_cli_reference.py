"""docs/cli.md and docs/api.md are the generated references (tools/cli_reference.py,
tools/api_reference.py), kept current."""

from pathlib import Path

from tests.tool_scripts import load_tool

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_cli_reference_is_current():
    assert (DOCS / "cli.md").read_text(encoding="utf-8").strip() == load_tool("cli_reference").reference().strip(), \
        "docs/cli.md is stale: run python tools/cli_reference.py > docs/cli.md"


def test_every_command_is_documented():
    text = load_tool("cli_reference").reference()
    for name in ("pair", "stiffness", "friction", "impact", "switching", "simulate", "bifurcation", "map", "reproduce"):
        assert f"## geardyn {name}" in text


def test_api_reference_is_current():
    assert (DOCS / "api.md").read_text(encoding="utf-8").strip() == load_tool("api_reference").reference().strip(), \
        "docs/api.md is stale: run python tools/api_reference.py > docs/api.md"
