"""``zonetraj info MODEL [--q Q]``: the arm's summary, every limit with where it came from, the
sites and the tool position, and its M, S, K, G at a configuration."""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from zonetraj.cli.args import add_model, parse_configuration, robot_of
from zonetraj.model import Limits, Robot
from zonetraj.zones.measures import default_tool

# The unit of each limit, for hinges and slides.
_UNITS = {"range": ("rad", "m"), "velocity": ("rad/s", "m/s"), "acceleration": ("rad/s²", "m/s²"),
          "jerk": ("rad/s³", "m/s³"), "effort": ("N·m", "N")}


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser, default='rpr3')
    parser.add_argument("--q", help="configuration q1,…,qn (default: the middle of the joint ranges)")
    parser.set_defaults(handler=handle)


def limits_table(robot: Robot, model: mujoco.MjModel) -> str:
    """Every joint's position range and velocity, acceleration, jerk and effort limits, with units
    and where each came from: ``model`` (the MJCF: joint ranges, actuator force ranges), ``URDF``
    (its ``<limit>``), ``default`` (a hinge's ±π without a range; DEFAULT_RATES for the rates
    the file does not give, zonetraj.model.limits) or ``none`` (unlimited effort)."""
    limits = Limits.for_robot(robot)
    given = "URDF" if robot.path.suffix.lower() == ".urdf" else "model"
    joint_ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in robot.joint_names]
    width = max(len(name) for name in ["joint", *robot.joint_names]) + 2
    header = f"  {'joint':<{width}}{'position range':<31}" + "".join(
        f"{kind:<24}" for kind in ("velocity", "acceleration", "jerk", "effort"))
    lines = ["limits (from model: the MJCF file; URDF: its <limit>; default: zonetraj's, where the file gives none):",
             header.rstrip()]
    for j, (joint, jid) in enumerate(zip(robot.joints, joint_ids)):
        slide = joint.type == "slide"
        unit = {kind: units[slide] for kind, units in _UNITS.items()}
        lo, hi = joint.range
        cells = [f"[{lo:+.4f}, {hi:+.4f}] {unit['range']} {given if model.jnt_limited[jid] else 'default'}"]
        cells.append(f"{limits.velocity[j]:.4g} {unit['velocity']} "
                     f"{'URDF' if np.isfinite(robot.velocity_limits[j]) else 'default'}")
        cells += [f"{getattr(limits, kind)[j]:.4g} {unit[kind]} default" for kind in ("acceleration", "jerk")]
        effort = limits.effort[j]
        cells.append(f"{effort:.4g} {unit['effort']} {given}" if np.isfinite(effort) else "unlimited none")
        lines.append((f"  {joint.name:<{width}}{cells[0]:<31}" + "".join(f"{cell:<24}" for cell in cells[1:])).rstrip())
    return "\n".join(lines)


def points_table(robot: Robot, model: mujoco.MjModel, configurations: dict[str, np.ndarray]) -> str:
    """The tool point (:func:`zonetraj.zones.measures.default_tool`: the site ``tool``, else the
    last link's frame origin) and every site, with its body and world position (m) at each of
    ``configurations`` (label → q (n,)), from MuJoCo's forward kinematics."""
    data = mujoco.MjData(model)
    sites = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, s) or f"site#{s}" for s in range(model.nsite)]
    tool = default_tool(robot)
    positions: dict[str, list[np.ndarray]] = {name: [] for name in sites}
    tool_positions = []
    tool_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, tool)
    for q in configurations.values():
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        for s, name in enumerate(sites):
            positions[name].append(data.site_xpos[s].copy())
        tool_positions.append(data.site_xpos[sites.index(tool)].copy() if tool in sites
                              else data.xpos[tool_body].copy())
    shown = lambda p: f"({p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f})"
    width = max(len(name) for name in ["site", tool, *sites]) + 2
    labels = list(configurations)
    kind = "site" if tool in sites else f"frame of the last link {tool!r}; no site 'tool'"
    lines = [f"tool point {tool!r} ({kind}), m: "
             + "; ".join(f"{shown(p)} at {label}" for p, label in zip(tool_positions, labels))]
    if not sites:
        lines.append("sites: none")
        return "\n".join(lines)
    lines.append((f"  {'site':<{width}}{'body':<{width}}" + "".join(f"{'at ' + label + ', m':<29}"
                                                                  for label in labels)).rstrip())
    for s, name in enumerate(sites):
        body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.site_bodyid[s])) or "world"
        cells = "".join(f"{shown(p):<29}" for p in positions[name])
        lines.append(f"  {name:<{width}}{body:<{width}}{cells}".rstrip())
    return "\n".join(lines)


def describe(robot: Robot, q: np.ndarray, q_label: str = "--q") -> str:
    """The summary, the limits, the tool and sites (at q = 0 and at q, called ``q_label``) plus
    M, S, K, G at q, as text."""
    dyn = robot.dynamics
    model = robot.mujoco_model()
    mass, centrifugal, coriolis, gravity = dyn.matrices(q)
    pairs = ", ".join(f"({j + 1},{l + 1})" for j, l in dyn.pairs)
    with np.printoptions(precision=5, suppress=True, linewidth=120):
        return "\n".join([
            robot.summary(),
            limits_table(robot, model),
            points_table(robot, model, {"q = 0": np.zeros(robot.n), q_label: q}),
            f"\nat q = {q}",
            f"M(q) (n×n):\n{mass}",
            f"S(q) (n×n, multiplies q̇²):\n{centrifugal}",
            f"K(q) (n×{len(dyn.pairs)}, columns {pairs}; multiplies 2 q̇ᵢq̇ⱼ):\n{coriolis}",
            f"G(q) (holds the arm against gravity):\n{gravity}",
        ])


def handle(args: argparse.Namespace) -> int:
    robot = robot_of(args)
    q = parse_configuration(args.q, robot, "--q", within_range=False) if args.q else robot.bounds.mean(axis=1)
    print(describe(robot, q, "--q" if args.q else "mid-range q"))
    return 0
