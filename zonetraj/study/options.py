"""The study's settings, in one frozen :class:`StudyOptions`: what every plan, law and replay of a
comparison shares, passed down from :func:`~zonetraj.study.run_study` through
:func:`~zonetraj.study.compare_modes` to :func:`~zonetraj.study.run_mode` (and a batch task)
unchanged. Importable without the planner, the laws or MuJoCo: the command line builds one
before any work, so a bad setting is refused first."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.laws.options import DEFAULT_DEVIATION_TOLERANCE, TIMINGS, Timing
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.options import SolverOptions, TranscriptionOptions

# The study's T is this multiple of the shortest T at which the straight line keeps the limits:
# slack enough for the longer inside/outside paths, tight enough that effort matters.
DURATION_FACTOR = 2.0
# The laws compared by energy (equal duration) and the time-optimal retiming compared by duration.
DEFAULT_TIMINGS: tuple[Timing, ...] = ("nlp", "toppra")
# Inside and outside start from the pair's free plan on arms of at least this many joints: on
# UR5 (3 pairs) inside reached −2.7, −10.5 and −1.1 % lower energies from it in half the CPU
# time, outside 2 of 3 lower; on rpr3 it cost +7.7 % (docs/planning.md, "Real arms").
FROM_FREE_JOINTS = 6


@dataclass(frozen=True)
class StudyOptions:
    """How a study plans, times and replays (docs/study.md, "One pair").

    Attributes:
        timings: the laws made of every plan, in order (``nlp``: the plan's own motion; ``toppra``
            or ``ruckig``: a time-optimal retiming); may be empty (plans only).
        transcription: the planner's representation and intervals.
        solver: IPOPT's options and caps for every solve.
        limits: the limits every plan and law keeps; None: the robot's (:meth:`Limits.for_robot`).
        duration_s: one T for every pair, s; None: each pair's own, ``duration_factor`` × the
            shortest T at which its straight line keeps the limits.
        duration_factor: that multiple (used only when ``duration_s`` is None).
        replay: replay every law in MuJoCo (inverse and tracking); a study's rows need it.
        ruckig_tolerance: the largest deviation of a Ruckig law from the path, rad or m.
        from_free_joints: on arms of at least this many joints the ``inside`` and ``outside``
            plans start from the pair's free solve from the straight line (the ``free`` mode's
            first candidate), else from the straight line; None: always from the straight line.
    """

    timings: tuple[Timing, ...] = DEFAULT_TIMINGS
    transcription: TranscriptionOptions = field(default_factory=TranscriptionOptions)
    solver: SolverOptions = field(default_factory=SolverOptions)
    limits: Limits | None = None
    duration_s: float | None = None
    duration_factor: float = DURATION_FACTOR
    replay: bool = True
    ruckig_tolerance: float = DEFAULT_DEVIATION_TOLERANCE
    from_free_joints: int | None = FROM_FREE_JOINTS

    def __post_init__(self) -> None:
        if isinstance(self.timings, str):
            raise InputError(f"timings must be a tuple of {', '.join(TIMINGS)}, got the string {self.timings!r}: "
                             f"write ({self.timings!r},)")
        timings = tuple(self.timings)
        if len(set(timings)) != len(timings) or not set(timings) <= set(TIMINGS):
            raise InputError(f"timings {timings!r} must be distinct values of {', '.join(TIMINGS)}")
        object.__setattr__(self, "timings", timings)
        checks.instance(self.transcription, TranscriptionOptions, "transcription",
                        "give TranscriptionOptions(representation=..., intervals=...)")
        checks.instance(self.solver, SolverOptions, "solver", "give SolverOptions(max_cpu_time_s=...)")
        if self.limits is not None:
            checks.instance(self.limits, Limits, "limits", "give Limits.for_robot(robot, ...), or None for the robot's")
        if self.duration_s is not None:
            object.__setattr__(self, "duration_s", checks.duration(self.duration_s))
        object.__setattr__(self, "duration_factor", checks.real(self.duration_factor, "duration_factor",
                                                                positive=True))
        checks.instance(self.replay, bool, "replay", "give True or False")
        object.__setattr__(self, "ruckig_tolerance", checks.real(self.ruckig_tolerance, "ruckig_tolerance",
                                                                 positive=True))
        if self.from_free_joints is not None:
            object.__setattr__(self, "from_free_joints", checks.integer(self.from_free_joints, "from_free_joints",
                                                                        minimum=1))

    def from_free(self, robot: Robot) -> bool:
        """Whether ``robot``'s inside and outside plans start from the pair's free plan
        (:attr:`from_free_joints`)."""
        return self.from_free_joints is not None and robot.n >= self.from_free_joints

    def limits_of(self, robot: Robot) -> Limits:
        """:attr:`limits`, or ``robot``'s where they are None."""
        return Limits.for_robot(robot) if self.limits is None else self.limits

    def to_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready: the nested options as dicts, the limits as
        :meth:`Limits.to_dict` (a batch task's digest, which must follow every setting)."""
        def plain(value: Any) -> Any:
            if isinstance(value, Limits):
                return value.to_dict()
            if dataclasses.is_dataclass(value) and not isinstance(value, type):
                return dataclasses.asdict(value)
            return value

        return {f.name: plain(getattr(self, f.name)) for f in dataclasses.fields(self)}
