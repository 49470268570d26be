"""CELL.toml: the examples read; each bad key is one InputError naming the file, the key and the fix."""

from __future__ import annotations

from pathlib import Path

import pytest

from zonetraj.cells.spec import read_cell
from zonetraj.errors import InputError
from zonetraj.model.mounting import TOOL_SITE

EXAMPLES = Path(__file__).parents[2] / "models" / "cells"

GOOD = """\
takt_s = 6.0
[arm]
model = "rpr3"
tool = "tool"
[points.home]
q = [0.7, -0.1, -1.7]
[points.pick]
xyz = [0.44, 0.26, 0.54]
[cycle]
moves = ["home", "pick", "home"]
dwell_s = [0.2, 0.3]
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "cell.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_the_examples_read(example):
    spec = read_cell(example)
    assert spec.moves[0] == spec.moves[-1]
    assert len(spec.dwell_s) == len(spec.moves) - 1


def test_a_good_file_reads_with_its_defaults(tmp_path):
    spec = read_cell(_write(tmp_path, GOOD))
    assert (spec.mode, spec.energy, spec.takt_s, spec.tool) == ("inside", "mechanical", 6.0, "tool")
    assert spec.points["pick"].xyz == (0.44, 0.26, 0.54) and spec.points["pick"].ik_choice == "zone"
    assert spec.points["pick"].rpy is None
    assert spec.move_names == ["01_home-pick", "02_pick-home"]
    assert spec.dwell_s == (0.2, 0.3)


def test_one_dwell_for_every_stop_and_the_minimum_takt(tmp_path):
    spec = read_cell(_write(tmp_path, GOOD.replace("takt_s = 6.0", 'takt_s = "minimum"')
                            .replace("dwell_s = [0.2, 0.3]", "dwell_s = 0.5")))
    assert spec.takt_s is None and spec.dwell_s == (0.5, 0.5)


def test_a_tool_orientation_reads_in_rad(tmp_path):
    spec = read_cell(_write(tmp_path, GOOD.replace("xyz = [0.44, 0.26, 0.54]", "xyz = [0.44, 0.26, 0.54]\n"
                                                                             "rpy = [3.14159, 0, -0.5]")))
    assert spec.points["pick"].rpy == (3.14159, 0.0, -0.5)


def test_a_tool_offset_adds_the_tool_site(tmp_path):
    text = GOOD.replace('tool = "tool"', 'tool_body = "link3"\ntool_offset = [0.5, 0, 0]\nbase_rpy = [0, 0, 0.3]')
    spec = read_cell(_write(tmp_path, text))
    assert spec.tool == TOOL_SITE and spec.mounting.tool_offset == (0.5, 0.0, 0.0)
    assert spec.mounting.base_rpy == (0.0, 0.0, 0.3)


# (old text, new text) → the key the message names and a word of its fix.
BAD = [
    (("takt_s = 6.0", "takt_s = 6.0\ntakt = 3"), "unknown table or key 'takt'"),
    (("takt_s = 6.0", 'takt_s = "fast"'), "[top level] takt_s: 'fast' is neither a number of seconds nor \"minimum\""),
    (("takt_s = 6.0", "takt_s = -1"), "takt_s = -1 must be a positive finite number"),
    (("takt_s = 6.0", 'takt_s = 6.0\nmode = "outside"'), "mode 'outside' is not one of inside, free"),
    (("takt_s = 6.0", 'takt_s = 6.0\nenergy = "heat"'), "energy 'heat' is not one of mechanical"),
    (("takt_s = 6.0", 'takt_s = 6.0\nik_choice = "near"'), "ik_choice 'near' is not one of zone, energy"),
    (('model = "rpr3"', 'model = "arms/none.xml"'), "[arm] model: "),
    (('tool = "tool"', 'tool = "tool"\ntool_body = "link3"'), "[arm] tool: and tool_body are both given"),
    (('tool = "tool"', 'tool = "tool"\ntool_offset = [0, 0, 1]'), "[arm] tool_offset: needs the body"),
    (('tool = "tool"', 'tool = "tool"\npayload_kg = 1.0'), "[arm] payload_kg: needs payload_body"),
    (('tool = "tool"', 'tool = "tool"\npayload_body = "link3"\npayload_kg = -1.0'), "[arm] payload_kg: -1 is negative"),
    (('tool = "tool"', 'tool = "tool"\nbase_xyz = [0, 0]'), "[arm] base_xyz: must be 3 numbers"),
    (('tool = "tool"', 'tool = "tool"\nbase_rpy = [0, "a", 0]'), "[arm] base_rpy[1] must be a number"),
    (('tool = "tool"', 'tool = "tool"\ncolour = 1'), "[arm] colour: unknown key"),
    (('tool = "tool"\n', ''), "[points.pick] xyz: is a tool position, but [arm] names no tool"),
    (("q = [0.7, -0.1, -1.7]", "q = [0.7, -0.1, -1.7]\nxyz = [0, 0, 1]"), "[points.home]: give exactly one of q"),
    (("q = [0.7, -0.1, -1.7]", 'q = [0.7, "x", -1.7]'), "[points.home] q[1] must be a number"),
    (("q = [0.7, -0.1, -1.7]", 'q = [0.7, -0.1, -1.7]\nik_choice = "zone"'),
     "[points.home] ik_choice: applies to xyz points only"),
    (("xyz = [0.44, 0.26, 0.54]", 'xyz = [0.44, 0.26, 0.54]\nik_choice = "random"'),
     "[points.pick] ik_choice 'random' is not one of zone, energy"),
    (('moves = ["home", "pick", "home"]', 'moves = ["home", "drop", "home"]'), "[cycle] moves: 'drop' is not a point"),
    (('moves = ["home", "pick", "home"]', 'moves = ["home", "pick"]'), "[cycle] moves: ['home', 'pick'] has fewer"),
    (('moves = ["home", "pick", "home"]', 'moves = ["home", "pick", "pick", "home"]'),
     "[cycle] moves: stays at 'pick'"),
    (('moves = ["home", "pick", "home"]', 'moves = ["home", "pick", "home", "pick"]'),
     "[cycle] moves: ends at 'pick', not where it starts"),
    (("dwell_s = [0.2, 0.3]", "dwell_s = [0.2]"), "[cycle] dwell_s: has 1 values for 2 moves"),
    (("dwell_s = [0.2, 0.3]", "dwell_s = -0.1"), "[cycle] dwell_s: -0.1 is negative"),
    (("dwell_s = [0.2, 0.3]", "dwell = 0.1"), "[cycle] dwell: unknown key"),
    (("[points.pick]\nxyz = [0.44, 0.26, 0.54]", "[points.pick]\nxyz = [0.44, 0.26, 0.54]\n[points.spare]\n"
                                                  "q = [1, 0, 0]"), "[points.spare]: is not in [cycle] moves"),
    (("q = [0.7, -0.1, -1.7]", "q = [0.7, -0.1, -1.7]\nrpy = [0, 0, 1]"),
     "[points.home] rpy: orients a tool position: give xyz with it"),
    (("xyz = [0.44, 0.26, 0.54]", "xyz = [0.44, 0.26, 0.54]\nrpy = [0, 1]"), "[points.pick] rpy: must be 3 numbers"),
    (("xyz = [0.44, 0.26, 0.54]", "xyz = [0.44, 0.26, 0.54]\nquat = [1, 0, 0, 0]"), "[points.pick] quat: unknown key"),
    (("[cycle]", "[cycles]"), "unknown table or key 'cycles'"),
    (("takt_s = 6.0\n", ""), "missing 'takt_s'"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m for _, m in BAD])
def test_each_bad_key_is_one_line_naming_it(tmp_path, change, message):
    old, new = change
    assert old in GOOD
    path = _write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(InputError) as raised:
        read_cell(path)
    text = str(raised.value)
    assert "\n" not in text and text.startswith(str(path)) and message in text


def test_an_unreadable_or_broken_file(tmp_path):
    with pytest.raises(InputError, match="cannot read the cell file"):
        read_cell(tmp_path / "none.toml")
    with pytest.raises(InputError, match="not valid TOML"):
        read_cell(_write(tmp_path, "takt_s = = 1"))
