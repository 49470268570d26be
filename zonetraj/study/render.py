"""Pictures of the arm moving: motion laws rendered offscreen by MuJoCo side by side into a GIF,
each panel carrying the time, the energy the motion has spent so far and whether it is in the
zone (:class:`Overlay`, from MuJoCo's track replay of the law).

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and
PyOpenGL its platform likewise, so a process that has imported mujoco cannot switch backends.
:func:`render_laws` therefore renders in a child process (``python -m zonetraj.study.render``),
trying ``MUJOCO_GL=egl`` (headless, works on a CPU with Mesa's llvmpipe), then ``osmesa`` —
or only the backend the user set in ``MUJOCO_GL``. A backend that cannot make a context is
reported in one line and the next one is tried; without any, the result says why and the
caller goes on without a video.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from zonetraj._core.files import atomic_path

if TYPE_CHECKING:
    from zonetraj.model.robot import Robot
    from zonetraj.replay.results import TrackReplay
    from zonetraj.zones.zone import Zone

BACKENDS = ("egl", "osmesa")
FPS = 20
FRAME_SIZE = (320, 240)  # width, height of each law's panel, pixels
_NO_BACKEND = 3  # the child's exit status when the backend cannot make a GL context
_TIMEOUT_S = 600.0


@dataclass(frozen=True)
class Overlay:
    """What a law's panel says beside the arm: at the samples ``t`` (K,) s, the energy spent so
    far ``energy_J`` (K,) J, ∫ Σ|τᵢ q̇ᵢ| dt (the study's energy) and whether the arm is in the
    zone, ``inside`` (K,); drawn in the mode's ``colour`` ("#rrggbb"). ``lowest``: this law
    spends the least energy of those shown."""

    colour: str
    t: list[float]
    energy_J: list[float]
    inside: list[bool]
    lowest: bool = False

    @classmethod
    def of(cls, track: TrackReplay, zone: Zone, colour: str) -> Overlay:
        """From MuJoCo's track replay of the law (its applied τ and its q, q̇)."""
        from scipy.integrate import cumulative_trapezoid

        power = np.abs(track.tau * track.qd).sum(axis=1)  # the trapezoid rule of mechanical_energy_J
        return cls(colour, track.t.tolist(), cumulative_trapezoid(power, track.t, initial=0).tolist(),
                   np.asarray(zone.contains(track.q)).tolist())

    def at(self, t: float) -> tuple[float, bool]:
        """(energy so far, J; in the zone) at time ``t`` (s; past the end: the end's)."""
        k = min(int(np.searchsorted(self.t, t, side="right")) - 1, len(self.t) - 1)
        return float(np.interp(t, self.t, self.energy_J)), bool(self.inside[max(k, 0)])


def marked_lowest(overlays: dict[str, Overlay]) -> dict[str, Overlay]:
    """``overlays`` with ``lowest`` set on the one(s) whose total energy is the least."""
    least = min(o.energy_J[-1] for o in overlays.values())
    return {label: Overlay(**{**asdict(o), "lowest": o.energy_J[-1] == least}) for label, o in overlays.items()}


@dataclass(frozen=True)
class RenderResult:
    """``path`` of the video and the ``backend`` that drew it, or ``reason`` why there is none."""

    path: Path | None
    backend: str | None
    reason: str | None


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return lines[-1] if lines else "no message"


def render_laws(robot: Robot, laws: list[tuple[str, Path]], out_path: str | Path,
                 overlays: dict[str, Overlay] | None = None) -> RenderResult:
    """Render each (label, law.csv) of ``laws`` on ``robot`` (its file, with its locked joints),
    side by side in one
    GIF at ``out_path`` (FPS frames per second of motion time, a shorter law holding its last
    pose), each panel with its label and time and, for the labels of ``overlays``, the energy
    so far and an in-zone marker, in a child process per backend tried (module docstring).
    Never raises for a missing backend: the result carries the reason."""
    given = os.environ.get("MUJOCO_GL", "").strip()
    reasons = []
    with tempfile.TemporaryDirectory(prefix="zonetraj-render-") as tmp:
        told = Path(tmp) / "overlays.json"
        told.write_text(json.dumps({label: asdict(o) for label, o in (overlays or {}).items()}))
        for backend in [given] if given else BACKENDS:
            env = {**os.environ, "MUJOCO_GL": backend}
            if not given:  # PyOpenGL must use the same platform as the context
                env["PYOPENGL_PLATFORM"] = backend
            command = [sys.executable, "-m", "zonetraj.study.render", str(robot.path), str(out_path),
                       "--locked", json.dumps(robot.locked), "--overlays", str(told),
                       *(f"{label}={path}" for label, path in laws)]
            try:
                done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                return RenderResult(None, None, f"rendering with MUJOCO_GL={backend} took over {_TIMEOUT_S:g} s")
            if done.returncode == 0:
                return RenderResult(Path(out_path), backend, None)
            if done.returncode != _NO_BACKEND:
                return RenderResult(None, None,
                                    f"rendering with MUJOCO_GL={backend} failed: {_last_line(done.stderr)}")
            reasons.append(f"MUJOCO_GL={backend}: {_last_line(done.stderr)}")
    return RenderResult(None, None, "no offscreen OpenGL backend could make a context (" + "; ".join(reasons)
                        + "): install EGL (libegl1) or OSMesa (libosmesa6), or set MUJOCO_GL to one that works")



def _visible(model):
    """``model`` drawn to be seen at a few hundred pixels (this process only renders): a bright
    headlight, the links orange and three times as thick, the ground light grey."""
    import mujoco

    model.vis.headlight.ambient[:] = 0.45
    model.vis.headlight.diffuse[:] = 0.7
    plane = model.geom_type == int(mujoco.mjtGeom.mjGEOM_PLANE)
    model.geom_rgba[:] = np.where(plane[:, None], [0.82, 0.84, 0.86, 1.0], [0.95, 0.45, 0.1, 1.0])
    model.geom_size[~plane, 0] *= 3.0  # radius of capsules, cylinders and spheres
    return model


def arm_model(model_path: Path, locked: dict[str, float]):
    """The MjModel the robot of ``model_path`` with the joints ``locked`` (name → rad or m)
    replays on: a URDF without its meshes, the locked joints frozen (``Robot.mujoco_model``)."""
    from zonetraj.model import load_robot

    return load_robot(model_path, lock=locked).mujoco_model()


def _caption(image: Any, label: str, t: float, overlay: Overlay | None) -> None:
    """Write the panel's label, time and, with an ``overlay``, the energy so far and the in-zone
    marker onto ``image`` (a PIL image), on a dark strip so they read on any scene."""
    from PIL import ImageDraw

    from zonetraj.zones.plots import ZONE_COLOUR

    draw = ImageDraw.Draw(image, "RGBA")
    width = image.size[0]
    draw.rectangle((0, 0, width, 44 if overlay else 16), fill=(0, 0, 0, 150))
    draw.text((6, 3), f"{label}   t = {t:.2f} s", fill=(255, 255, 255))
    if overlay is None:
        return
    energy, inside = overlay.at(t)
    draw.rectangle((0, 0, 3, 44), fill=overlay.colour)  # the mode's colour in the study's figures
    total = overlay.energy_J[-1]
    draw.text((6, 17), f"energy {energy:.2f} J of {total:.2f} J" + ("  (lowest)" if overlay.lowest else ""),
              fill=(255, 255, 255))
    box = (width - 16, 31, width - 6, 41)
    if inside:
        draw.ellipse(box, fill=ZONE_COLOUR, outline=ZONE_COLOUR)
    else:
        draw.ellipse(box, outline=(200, 200, 200))
    draw.text((width - 100, 31), "in the zone" if inside else "out of zone", fill=(255, 255, 255))


def _frames(model: Any, laws: list[tuple[str, Path]], overlays: dict[str, Overlay]) -> list[np.ndarray]:
    """The side-by-side frames (height, width·len(laws), 3) uint8 of ``model`` (an MjModel),
    captioned (:func:`_caption`); exits with _NO_BACKEND when no GL context can be made."""
    import mujoco
    from PIL import Image

    from zonetraj.laws.files import load_law

    model = _visible(model)
    data = mujoco.MjData(model)
    loaded = [(label, load_law(path)) for label, path in laws]
    width, height = FRAME_SIZE
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # whatever the GL stack raises: the backend is unusable here
        print(f"{type(exc).__name__}: {exc}", file=sys.stderr)
        raise SystemExit(_NO_BACKEND) from None
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
    camera.azimuth, camera.elevation, camera.distance = 135.0, -25.0, 1.6 * model.stat.extent
    times = np.arange(0.0, max(law.duration_s for _, law in loaded) + 0.5 / FPS, 1.0 / FPS)
    frames = []
    with renderer:
        for t in times:
            panels = []
            for label, law in loaded:
                data.qpos[:] = [np.interp(t, law.t, law.q[:, j]) for j in range(law.n)]
                mujoco.mj_forward(model, data)
                renderer.update_scene(data, camera)
                image = Image.fromarray(renderer.render())
                _caption(image, label, min(t, law.duration_s), overlays.get(label))
                panels.append(np.asarray(image.convert("RGB")))
            frames.append(np.hstack(panels))
    return frames


def main(argv: list[str] | None = None) -> int:
    """The child process: MODEL OUT.gif [--locked JSON] LABEL=LAW.csv …"""
    parser = argparse.ArgumentParser(prog="python -m zonetraj.study.render", description=__doc__.splitlines()[0])
    parser.add_argument("model", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--locked", type=json.loads, default={}, help='the locked joints, JSON {"name": value}')
    parser.add_argument("--overlays", type=Path, help="a JSON file of {label: Overlay fields}")
    parser.add_argument("laws", nargs="+", help="label=path/to/law.csv")
    args = parser.parse_args(argv)
    laws = [(label, Path(path)) for label, _, path in (item.partition("=") for item in args.laws)]
    overlays = {} if args.overlays is None else {label: Overlay(**fields) for label, fields
                                                 in json.loads(args.overlays.read_text()).items()}
    frames = _frames(arm_model(args.model, args.locked), laws, overlays)
    import imageio.v3 as iio

    with atomic_path(args.out) as tmp:
        iio.imwrite(tmp, np.stack(frames), extension=".gif", duration=1000 / FPS, loop=0)
    return 0


if __name__ == "__main__":
    sys.exit(main())
