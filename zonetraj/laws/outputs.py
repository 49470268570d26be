"""The laws stage's files: a law's ``law.csv`` + ``law.json`` (:meth:`MotionLaw.to_csv`) and its
figure ``law.png``, and a law exported as ROS's JointTrajectory (YAML or JSON by the file's
extension, :mod:`zonetraj.laws.export`), each written atomically; what ``zonetraj plan``,
``check``, ``export`` and the study write. Figures import matplotlib, only when drawn."""

from __future__ import annotations

import json
from pathlib import Path

from zonetraj._core.files import save_png, write_atomically
from zonetraj.errors import InputError
from zonetraj.laws.export import joint_trajectory
from zonetraj.laws.law import MotionLaw
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot

LAW_FILE = "law.csv"  # its sidecar: law.json
FIGURE = "law.png"
# File extension → serialization of an export (the CLI's --out picks it).
EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".json": "json"}


def write_law_figure(law: MotionLaw, robot: Robot, path: str | Path, limits: Limits | None = None) -> Path:
    """The law's figure (:func:`zonetraj.laws.plots.law_figure`; limits: default the law's own)
    as a PNG at ``path``."""
    from zonetraj.laws.plots import law_figure  # matplotlib only when drawing

    return save_png(law_figure(law, robot, limits), path)


def write_law(law: MotionLaw, robot: Robot, out_dir: str | Path, figure: bool = True) -> list[Path]:
    """OUT/law.csv, OUT/law.json and, with ``figure``, OUT/law.png; the paths written."""
    out = Path(out_dir)
    written = list(law.to_csv(out / LAW_FILE))
    return [*written, write_law_figure(law, robot, out / FIGURE)] if figure else written


def check_export_path(path: str | Path, what: str = "export file") -> str:
    """The serialization of ``path`` by its extension (``"yaml"`` or ``"json"``; InputError naming
    ``what`` otherwise)."""
    kind = EXTENSIONS.get(Path(path).suffix.lower())
    if kind is None:
        raise InputError(f"{what} {path}: the file name must end in {', '.join(EXTENSIONS)} (YAML or JSON)")
    return kind


def write_joint_trajectory(law: MotionLaw, path: str | Path, dt: float | None = None) -> Path:
    """Write :func:`~zonetraj.laws.export.joint_trajectory` ``(law, dt)`` to ``path`` atomically,
    as YAML (``.yaml``, ``.yml``: block mappings, each list of n numbers on one line) or JSON
    (``.json``) by its extension; numbers in shortest round-trip form. Returns the path.

    Raises:
        InputError: another extension, or :func:`~zonetraj.laws.export.joint_trajectory`'s.
    """
    kind = check_export_path(path)
    message = joint_trajectory(law, dt)
    if kind == "json":
        text = json.dumps(message, indent=1, ensure_ascii=False) + "\n"
    else:
        import yaml  # only when writing YAML

        # libyaml's emitter where PyYAML has it: the same bytes as the Python one, 3× faster.
        dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
        text = yaml.dump(message, Dumper=dumper, sort_keys=False, default_flow_style=None, allow_unicode=True,
                         width=1 << 30)  # no line wrapping: each list on its own line
    return write_atomically(path, text)
