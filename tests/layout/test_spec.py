"""The [layout] region: the rpr3 example reads, and each wrong key is one InputError naming it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.layout.spec import read_layout

EXAMPLE = Path(__file__).parents[2] / "models" / "cells" / "rpr3_pick_place.toml"

CELL = """takt_s = 4.0
[arm]
model = "rpr3"
tool = "tool"
[points.home]
q = [0.7, -0.1, -1.7]
[points.pick]
xyz = [0.44, 0.26, 0.54]
[cycle]
moves = ["home", "pick", "home"]
"""
GOOD = {"x": "[-0.1, 0.1]", "y": "[0.0, 0.0]", "yaw": "[-10.0, 10.0]", "grid": "[3, 1, 2]", "budget": "8"}


def _write(tmp_path, layout: dict[str, str] | None) -> Path:
    text = CELL if layout is None else CELL + "[layout]\n" + "".join(f"{k} = {v}\n" for k, v in layout.items())
    path = tmp_path / "cell.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_rpr3_example_region_reads():
    layout = read_layout(EXAMPLE)
    poses = layout.grid_poses()
    assert len(poses) == int(np.prod(layout.grid)) >= 100
    assert layout.budget >= len(poses)
    assert np.all((poses >= layout.ranges[:, 0]) & (poses <= layout.ranges[:, 1]))


def test_a_fixed_axis_is_not_a_refinement_variable(tmp_path):
    layout = read_layout(_write(tmp_path, GOOD))
    assert layout.free_axes == [0, 2]
    assert np.unique(layout.grid_poses()[:, 1]).tolist() == [0.0]


@pytest.mark.parametrize(("change", "named"), [
    ({"x": "[0.2, 0.1]"}, "[layout] x: [0.2, 0.1] has lo > hi"),
    ({"yaw": "[-400.0, 0.0]"}, "[layout] yaw"),
    ({"grid": "[3, 2, 2]"}, "[layout] grid[1]: is 2 on the fixed axis y"),
    ({"grid": "[3, 1]"}, "[layout] grid: must be 3 integers"),
    ({"grid": "[0, 1, 1]"}, "[layout] grid[0]"),
    ({"budget": "5"}, "[layout] budget: 5 is below the grid's 6 candidates"),
    ({"spacing": "1"}, "[layout] spacing: unknown key"),
    ({"budget": None}, "[layout] budget: missing"),
    ({"points": "1"}, "[layout] points"),
    ({"points": "2", "recheck": "3"}, "[layout] recheck: 3 is more than points = 2"),
    ({"confirm": "-1"}, "[layout] confirm"),
    ({"shift_x": "[0.0, 0.1]", "grid": "[3, 1, 2, 2, 1, 1]"}, "[layout] shift_x: varies with x"),
    ({"shift_z": "[0.0, 0.1]"}, "[layout] grid: must be 6 integers"),
    ({"shift_z": "[0.1, 0.0]"}, "[layout] shift_z: [0.1, 0] has lo > hi"),
    ({"shift_z": "0.1"}, "[layout] shift_z: must be a non-empty array"),
    ({"shift_z": "[0.0, 0.1]", "grid": "[3, 1, 2, 2, 1, 2]"}, "[layout] grid[3]: is 2 on the fixed axis shift_x"),
])
def test_a_wrong_key_is_one_line_naming_it(tmp_path, change, named):
    layout = {k: v for k, v in {**GOOD, **change}.items() if v is not None}
    with pytest.raises(InputError) as raised:
        read_layout(_write(tmp_path, layout))
    assert named in str(raised.value) and "\n" not in str(raised.value)


def test_a_shift_of_the_points_is_searched_with_the_base(tmp_path):
    layout = read_layout(_write(tmp_path, {**GOOD, "x": "[0.0, 0.0]", "shift_x": "[-0.05, 0.05]",
                                           "shift_z": "[0.0, 0.1]", "grid": "[1, 1, 2, 3, 1, 2]", "budget": "12"}))
    assert layout.free_axes == [2, 3, 5] and layout.shifted
    poses = layout.grid_poses()
    assert poses.shape == (12, 6)
    assert np.unique(poses[:, 3]).tolist() == [-0.05, 0.0, 0.05] and np.unique(poses[:, 5]).tolist() == [0.0, 0.1]
    assert not read_layout(_write(tmp_path, GOOD)).shifted


def test_a_cell_without_layout_says_so(tmp_path):
    with pytest.raises(InputError, match=r"no \[layout\] table"):
        read_layout(_write(tmp_path, None))


def test_the_full_runs_front_defaults_are_zonetraj_cells():
    import inspect

    from zonetraj.cells.run import run_cell
    from zonetraj.layout.spec import DEFAULT_POINTS, DEFAULT_RECHECK

    defaults = inspect.signature(run_cell).parameters
    assert (defaults["front_points"].default, defaults["recheck"].default) == (DEFAULT_POINTS, DEFAULT_RECHECK)
