"""The layout tests' shared context: rpr3 with a joint-valued home and a tool-position pick."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.cells.spec import CellSpec, PointSpec
from zonetraj.layout.candidates import LayoutContext
from zonetraj.layout.spec import LayoutSpec
from zonetraj.model.mounting import Mounting

POSE = np.array([0.07, -0.04, 25.0, 0.0, 0.0, 0.0])  # x m, y m, yaw deg, no shift
Z = 0.03
HOME = (0.7, -0.1, -1.7)
PICK = (0.44, 0.26, 0.54)  # m, in the cell


@pytest.fixture(scope="session")
def context(tmp_path_factory) -> LayoutContext:
    folder = tmp_path_factory.mktemp("layout")
    cell = CellSpec(path=folder / "cell.toml", name="t", model="rpr3", mounting=Mounting(), tool="tool",
                    points={"home": PointSpec("home", q=HOME), "pick": PointSpec("pick", xyz=PICK)},
                    moves=("home", "pick", "home"), dwell_s=(0.0, 0.0), takt_s=None, mode="inside",
                    energy="mechanical")
    ranges = np.array([[0.0, 0.1], [-0.1, 0.0], [0.0, 30.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    layout = LayoutSpec(cell=cell, ranges=ranges, z=Z, grid=(2, 2, 2, 1, 1, 1), budget=8, front_points=2, recheck=0,
                        confirm=1, screen_top=None, seed=0)
    return LayoutContext.build(layout, folder / "model.xml")
