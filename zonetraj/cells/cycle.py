"""The cycle as one motion law: its moves' laws and the dwells between them (holding q with
q̇ = q̈ = 0, τ = G(q): :func:`zonetraj.laws.from_plans.hold_law`) joined end to end at one
sample period, with the segments (what runs when) in the law's ``info``.

At a join the two laws share a sample (the end of one is the start of the next, at rest); the
move's is kept: q and q̇ are continuous there, q̈ may jump (a rest-to-rest move may start and
end with q̈ ≠ 0, a dwell has q̈ = 0), and τ with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from zonetraj.errors import InputError
from zonetraj.laws.from_plans import hold_law
from zonetraj.laws.law import MotionLaw
from zonetraj.model.energy import EnergyModel, MotorData, model_energy_J
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot

SegmentKind = Literal["move", "dwell", "wait"]
# Joins must meet to this, rad or m (and /s): the laws end on their plans' exact endpoints at rest.
JOIN_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Segment:
    """One part of the cycle: a ``move``, a ``dwell`` at a stop, or the ``wait`` that fills the
    takt; from ``start_s`` to ``end_s`` (s, cycle time), its energy under the cycle's model (J)."""

    kind: SegmentKind
    name: str
    start_s: float
    end_s: float
    energy_J: float

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    def to_dict(self) -> dict:
        return {"kind": self.kind, "name": self.name, "start_s": self.start_s, "end_s": self.end_s,
                "duration_s": self.duration_s, "energy_J": self.energy_J}


@dataclass(frozen=True)
class CycleLaw:
    """The cycle's ``law`` (method ``cycle``) and its ``segments`` in time order."""

    law: MotionLaw
    segments: tuple[Segment, ...]

    @property
    def energy_J(self) -> float:
        """The cycle's energy under its model, J: the segments' sum."""
        return float(sum(s.energy_J for s in self.segments))

    @property
    def duration_s(self) -> float:
        return self.law.duration_s


def dwell_law(robot: Robot, q: np.ndarray, duration_s: float, limits: Limits, dt: float) -> MotionLaw:
    """Holding q (n,) for ``duration_s`` (s, whole periods dt) with τ = G(q)."""
    return hold_law(robot, q, duration_s, "nlp", limits, dt=dt)


def join_laws(robot: Robot, parts: Sequence[tuple[SegmentKind, str, MotionLaw]], limits: Limits,
              energy_model: EnergyModel = "mechanical", motors: MotorData | None = None) -> CycleLaw:
    """The laws of ``parts`` ((kind, name, law), in order, each starting at t = 0 and sampled
    at one period) joined into one law (module docstring).

    Raises:
        InputError: no parts, laws of different periods, or a join where q or q̇ jump by more
            than :data:`JOIN_TOLERANCE` (naming the two parts).
    """
    if not parts:
        raise InputError("a cycle needs at least one move: give [cycle] moves")
    dt = parts[0][2].dt
    pieces: list[dict[str, np.ndarray]] = []
    segments: list[Segment] = []
    samples = 0  # the joined law's samples before this part's first (its start is samples·dt)
    for k, (kind, name, law) in enumerate(parts):
        if not np.allclose(np.diff(law.t), dt, rtol=0, atol=1e-9 * dt + 1e-12):
            raise InputError(f"the law of {kind} {name!r} is not sampled at the cycle's period {dt:g} s: resample it")
        energy = model_energy_J(energy_model, law.t, law.tau, law.qd, motors)
        piece = {"q": law.q, "qd": law.qd, "qdd": law.qdd, "tau": law.tau}
        if pieces:
            before, (previous_kind, previous_name, _) = pieces[-1], parts[k - 1]
            jump = max(float(np.max(np.abs(before["q"][-1] - law.q[0]))),
                       float(np.max(np.abs(before["qd"][-1] - law.qd[0]))))
            if jump > JOIN_TOLERANCE:
                raise InputError(f"{previous_kind} {previous_name!r} ends {jump:.3g} away from where {kind} {name!r} "
                                 "starts (q or q̇): join laws that meet")
            if previous_kind == "move":  # keep the move's sample at the join (module docstring)
                piece = {key: values[1:] for key, values in piece.items()}
            else:
                pieces[-1] = {key: values[:-1] for key, values in before.items()}
        pieces.append(piece)
        periods = len(law.t) - 1
        segments.append(Segment(kind, name, samples * dt, (samples + periods) * dt, energy))
        samples += periods
    joined = {key: np.concatenate([p[key] for p in pieces]) for key in pieces[0]}
    joined["t"] = np.arange(len(joined["q"])) * dt  # one clock: no sums of offsets drifting
    info = {"segments": [s.to_dict() for s in segments], "energy_model": energy_model}
    law = MotionLaw(t=joined["t"], q=joined["q"], qd=joined["qd"], qdd=joined["qdd"], tau=joined["tau"],
                    method="cycle", model_hash=robot.model_hash, limits=limits, info=info,
                    joint_names=tuple(robot.joint_names), robot_name=robot.name)
    return CycleLaw(law=law, segments=tuple(segments))


def cycle_parts(moves: Sequence[tuple[str, MotionLaw]], dwells_s: Sequence[float], robot: Robot, limits: Limits,
                wait_s: float = 0.0) -> list[tuple[SegmentKind, str, MotionLaw]]:
    """The parts of a cycle: each move (name, law) then its dwell at its goal (``dwells_s``, s,
    one per move; none where 0), and a ``wait`` of ``wait_s`` (s) at the last point."""
    if len(dwells_s) != len(moves):
        raise InputError(f"{len(dwells_s)} dwells for {len(moves)} moves: give one dwell per move")
    dt = moves[0][1].dt
    parts: list[tuple[SegmentKind, str, MotionLaw]] = []
    for (name, law), dwell in zip(moves, dwells_s):
        parts.append(("move", name, law))
        if dwell > 0:
            parts.append(("dwell", f"dwell after {name}", dwell_law(robot, law.q[-1], dwell, limits, dt)))
    if wait_s > 0:
        parts.append(("wait", "wait for the takt", dwell_law(robot, moves[-1][1].q[-1], wait_s, limits, dt)))
    return parts
