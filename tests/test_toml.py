"""Files that are not UTF-8 TOML give one error naming the file; a UTF-8 BOM is fine."""

import codecs
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from castorlab import Castor
from castorlab.errors import CastorlabError, ParameterError
from castorlab.vehicle.model import Vehicle

DESIGN = '[castor]\ncant = "5.7deg"\ntrail = "50mm"\n'


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(codecs.BOM_UTF8 + DESIGN.encode())
    assert Castor.from_toml(path) == Castor(cant=5.7 * (math.pi / 180), trail=0.05)


@pytest.mark.parametrize(
    "content, message",
    [
        (DESIGN.replace('"5.7deg"', '"5.7\u00b0"').encode("latin-1"), r"not UTF-8 text \(byte 0xb0 on line 2\)"),
        (DESIGN.encode("utf-16"), "the file is UTF-16 or UTF-32 text; save it as UTF-8"),
        (bytes(range(128, 256)) * 3, "not UTF-8 text"),
        (b"[castor]\ncant = 0.1\x00\n", "a NUL character on line 2"),
        (b"[castor]\ncant = " + b"[" * 5000 + b"]" * 5000 + b"\n", "not valid TOML"),
    ],
)
def test_text_that_is_not_utf8_toml_is_one_error_naming_the_file(tmp_path, content, message):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    for reader in (Castor.from_toml, Vehicle.from_toml):
        with pytest.raises(CastorlabError, match=rf"bad.toml: {message}"):
            reader(path)


def test_a_folder_is_not_a_file(tmp_path):
    with pytest.raises(ParameterError, match="is a folder, not a file"):
        Castor.from_toml(tmp_path)


@settings(max_examples=60, deadline=None)
@given(st.text(st.characters(blacklist_categories=("Cs", "Cc", "Cf")), max_size=30))
def test_any_name_reads_back_as_written(tmp_path_factory, name):
    # a name with a quote or a backslash once made a file that its own reader refused ('Illegal
    # character'); control and format characters are refused in names (test_name_with_control_characters)
    path = tmp_path_factory.mktemp("toml") / "c.toml"
    castor = Castor.preset("reference-treadmill").replace(name=name)
    path.write_text(castor.to_toml(), encoding="utf-8")
    assert Castor.from_toml(path).name == name


@pytest.mark.parametrize("name", ["line\nbreak", "tab\tname", "esc\x1b[2J", "rtl\u202eoverride"])
def test_name_with_control_characters_is_refused(name):
    with pytest.raises(ParameterError, match="holds the control or format character"):
        Castor.preset("reference-treadmill").replace(name=name)
