"""Gear-pair files seen from the user's side: the shipped pairs by name, the ``geardyn init``
template, and the exact wording of the errors that tell a user what to fix.

Contract (``geardyn.parameters.config``): ``load_config(NAME)`` / ``load_pair(NAME)`` read a
shipped pair when no file of that bare name exists, and an unknown bare name is an
``InvalidParameter`` of ``config`` listing the pairs; ``template(NAME)`` is a commented
file with every key of the schema that loads back as pair NAME (an unknown NAME is an
error of ``pair``, the ``geardyn init --pair`` option). An unreadable file names the
operating system's or the decoder's reason once; a missing key is reported without a
"got" echo; a key or value is echoed in full up to ``MAX_ECHO`` characters.
"""

from __future__ import annotations

import errno
import os
import tomllib

import pytest

from geardyn.parameters.config import (
    KEY_HELP,
    MAX_ECHO,
    GearConfig,
    load_config,
    load_pair,
    named_pair_text,
    pair_names,
    parse_config,
    template,
)
from geardyn.parameters.paper import table1_config, table1_pair
from geardyn.physics.errors import InvalidParameter

#: The pairs shipped in src/geardyn/parameters/pairs (one NAME.toml each).
SHIPPED = ["high_contact_ratio", "paper", "steel_1to1"]


def _error(call, *args) -> InvalidParameter:
    with pytest.raises(InvalidParameter) as info:
        call(*args)
    return info.value


# --- shipped pairs by name ----------------------------------------------------------------


def test_pair_names_are_the_shipped_files():
    assert pair_names() == SHIPPED


def test_load_pair_by_name_is_table1():
    """``paper`` is Table 1: 21 and 26 teeth, module 5 mm (test_config.test_table1_values)."""
    pair = load_pair("paper")
    assert pair == table1_pair()
    assert (pair.pinion.teeth, pair.gear.teeth) == (21, 26)


def test_load_pair_of_a_file_is_in_si(tmp_path):
    """steel_1to1: module 3 mm, 20 mm faces, E 206 GPa, I 600 kg mm^2, bore 15 mm, read back in SI."""
    path = tmp_path / "steel.toml"
    path.write_text(named_pair_text("steel_1to1"), encoding="utf-8")
    pair = load_pair(path)
    assert pair.module == pytest.approx(3e-3)
    assert pair.pinion.teeth == pair.gear.teeth == 32
    assert pair.gear.face_width == pytest.approx(0.020)
    assert pair.pinion.youngs_modulus == pytest.approx(206e9)
    assert pair.pinion.inertia == pytest.approx(600e-6)
    assert pair.gear.bore_radius == pytest.approx(0.015)


def test_an_unknown_bare_name_is_neither_a_file_nor_a_pair(tmp_path, monkeypatch):
    """A bare name with no such file is looked up among the pairs; the error is of the
    --config option, says both were tried and lists the pairs to choose from."""
    monkeypatch.chdir(tmp_path)                       # no file called "steel" here
    exc = _error(load_config, "steel")
    assert exc.field == "config"
    assert exc.message == "'steel' is neither a file nor a pair of geardyn's (high_contact_ratio, paper, steel_1to1)"


def test_named_pair_text_of_an_unknown_name_defaults_to_the_config_option():
    exc = _error(named_pair_text, "steel")
    assert exc.field == "config" and "is neither a file nor a pair" in exc.message


def test_named_pair_text_of_another_option_says_not_a_pair():
    exc = _error(named_pair_text, "steel", "pair")
    assert exc.field == "pair"
    assert exc.message == "'steel' is not a pair of geardyn's (high_contact_ratio, paper, steel_1to1)"


# --- the geardyn init template ------------------------------------------------------------


@pytest.fixture(scope="module")
def templates() -> dict[str, str]:
    return {name: template(name) for name in SHIPPED}


@pytest.mark.parametrize("name", SHIPPED)
def test_template_loads_back_as_its_pair(tmp_path, templates, name):
    path = tmp_path / "init.toml"
    path.write_text(templates[name], encoding="utf-8")
    assert load_config(path) == load_config(name)


def test_template_of_paper_is_table1(templates):
    assert parse_config(tomllib.loads(templates["paper"])) == table1_config()


@pytest.mark.parametrize("name", SHIPPED)
def test_template_gives_every_key_of_the_schema(templates, name):
    """Optional keys too (material, ha*, hf*, pressure angle, [lubrication]): the user sees all."""
    data = tomllib.loads(templates[name])
    assert list(data) == ["pair", "pinion", "gear", "lubrication"]
    for section, body in data.items():
        model = GearConfig.model_fields[section].annotation
        assert set(body) == set(model.model_fields), section


def test_template_comments_each_key(templates):
    """Each key's line ends in its KEY_HELP comment; the header is comments only."""
    lines = templates["steel_1to1"].splitlines()
    header = lines[:lines.index("[pair]")]
    assert header[0].startswith("# A gear pair for geardyn, from its pair 'steel_1to1'")
    assert all(line.startswith("# ") for line in header if line)
    for line in lines:
        if "=" in line and not line.startswith("#"):
            key = line.split("=")[0].strip()
            assert line.endswith(f"# {KEY_HELP[key]}"), line


def test_template_writes_numbers_and_strings_as_toml(templates):
    """steel_1to1 has 32 teeth and module 3 mm: written as numbers, the material as a string."""
    lines = templates["steel_1to1"].splitlines()
    assert any(line.startswith("teeth = 32 ") for line in lines)
    assert any(line.startswith("module_mm = 3.0 ") for line in lines)
    assert any(line.startswith('material = "steel" ') for line in lines)


def test_template_of_an_unknown_pair_names_the_pair_option():
    exc = _error(template, "steel")
    assert exc.field == "pair"
    assert exc.message.startswith("'steel' is not a pair of geardyn's")


# --- what the errors say ------------------------------------------------------------------


def test_a_missing_file_gives_the_system_reason_once(tmp_path):
    path = tmp_path / "nope.toml"
    exc = _error(load_config, path)
    assert exc.field == "config"
    assert exc.message == f"cannot read {path}: {os.strerror(errno.ENOENT)}"


def test_a_non_utf8_file_gives_the_decoders_reason(tmp_path):
    """b"# \\xff": 0xff can start no UTF-8 sequence, at byte 2."""
    path = tmp_path / "latin.toml"
    path.write_bytes(b"# \xff\n")
    exc = _error(load_config, path)
    assert exc.field == "config"
    assert exc.message == f"cannot read {path}: 'utf-8' codec can't decode byte 0xff in position 2: invalid start byte"


def test_a_missing_key_echoes_no_value():
    data = tomllib.loads(named_pair_text("paper"))
    del data["pinion"]["poisson"]
    exc = _error(parse_config, data)
    assert (exc.field, exc.message) == ("pinion.poisson", "field required")


def test_a_wrong_value_is_echoed():
    data = tomllib.loads(named_pair_text("paper"))
    data["pinion"]["teeth"] = "21"
    exc = _error(parse_config, data)
    assert exc.field == "pinion.teeth" and exc.message.endswith(" (got '21')")


@pytest.mark.parametrize("length,echoed", [(MAX_ECHO, "k" * MAX_ECHO), (MAX_ECHO + 1, "k" * (MAX_ECHO - 3) + "...")],
                         ids=["max", "max+1"])
def test_a_key_is_echoed_in_full_up_to_max_echo_characters(length, echoed):
    data = tomllib.loads(named_pair_text("paper"))
    data["pinion"]["k" * length] = 1
    exc = _error(parse_config, data)
    assert exc.field == f"pinion.{echoed}"


def test_a_bore_reaching_the_root_names_the_file_key_and_its_unit(tmp_path):
    """Table 1 pinion: root radius 5 * 21 / 2 - 1.25 * 5 = 46.25 mm; the physics message
    (in m) is kept whole, the key and the file's unit named."""
    path = tmp_path / "bore.toml"
    path.write_text(named_pair_text("paper").replace("bore_radius_mm = ", "bore_radius_mm = 50 #", 1),
                    encoding="utf-8")
    exc = _error(load_config, path)
    assert exc.field == "pinion.bore_radius_mm"
    assert exc.message == ("the bore (0.05 m) reaches the root circle (0.04625 m) "
                           "(the check is made in SI units; the file gives mm)")
