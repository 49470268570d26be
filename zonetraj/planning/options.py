"""The planner's choices and options, each defined once.

Choices are ``Literal`` types with the tuple of their values beside them (``MODES``,
``OBJECTIVES``) for argument parsers and loops. Options are frozen dataclasses grouping the
knobs of one part of the planner, with the defaults documented in docs/planning.md:

- :class:`ObjectiveOptions`: the objective's weights and the solver's regularization;
- :class:`ZoneModeOptions`: how ``inside`` and ``outside`` use the zone;
- :class:`TranscriptionOptions`: the number of intervals and of dense check samples;
- :class:`SolverOptions`: options passed on to IPOPT and the B-spline's starts;
- :class:`PlanOptions`: all of the above for :func:`zonetraj.planning.plan`, with the limits and
  a warm start.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.energy import EnergyModel, MotorData
from zonetraj.model.limits import Limits

if TYPE_CHECKING:
    from zonetraj.planning.result import Plan

Mode = Literal["inside", "free", "outside", "naive", "line"]
MODES: tuple[Mode, ...] = get_args(Mode)
ZONE_MODES: tuple[Mode, ...] = ("inside", "outside")  # the modes that need a zone

ObjectiveName = Literal["energy", "effort", "time", "time_energy"]
OBJECTIVES: tuple[ObjectiveName, ...] = get_args(ObjectiveName)
NEEDS_DURATION: tuple[ObjectiveName, ...] = ("energy", "effort")  # they fall towards 0 as T grows


@dataclass(frozen=True)
class ObjectiveOptions:
    """The objective's parameters (docs/planning.md, "Objectives").

    Attributes:
        effort_weights: (n,) W of ``effort``'s ∫τᵀWτ dt; None: 1/τ_max,i² (1 where unlimited).
        energy_weight: w of ``time_energy``'s T + w·∫Σ|τᵢq̇ᵢ|dt, s/J.
        regularization: ρ of the solver's ρ·∫Σ(q̈ᵢ/q̈_max,i)² dt; None: the objective's default.
        energy_model: the energy ``energy`` and ``time_energy`` integrate (:mod:`zonetraj.model.energy`;
            default ∫Σ|τᵢq̇ᵢ|dt); ``copper`` and ``electrical`` need ``motors``.
        motors: the arm's motor data (``zonetraj.model.motor_data_of(robot)``); the bus's η comes
            from it (0 without).
    """

    effort_weights: np.ndarray | None = None
    energy_weight: float = 1.0
    regularization: float | None = None
    energy_model: EnergyModel = "mechanical"
    motors: MotorData | None = None


@dataclass(frozen=True)
class ZoneModeOptions:
    """How the zone modes use the zone (docs/planning.md, "Zone modes").

    Attributes:
        margin: how far inside (``inside``) or outside (``outside``) the zone the check points
            must be, in the units of g.
        exit_fraction: ``outside``'s ramp length φ as a fraction of T, in (0, ½].
        outside_penalty: ρ of ``outside``'s exact penalty (objective units per unit of g per s).
        project_endpoints: in ``inside`` mode, replace an endpoint outside the zone by the
            nearest zone point (range-normalized joint coordinates) instead of refusing it.
        path_retry_joints: on arms of at least this many joints whose straight line leaves the
            zone, a failed ``inside`` B-spline solve is solved again from a path through the
            zone (:mod:`zonetraj.planning.zone_path`) before Hermite–Simpson; None: never.
    """

    margin: float = 5e-3
    exit_fraction: float = 0.25
    outside_penalty: float = 1000.0
    project_endpoints: bool = False
    # The Panda's first study pair failed from the straight line and from the free plan and
    # converged from such a path; on UR5 the path start was no better than the line, so it is a
    # retry (docs/planning.md, "Real arms"). rpr3's documented plans are untouched.
    path_retry_joints: int | None = 6

    def __post_init__(self) -> None:
        if not 0 < self.exit_fraction <= 0.5:
            raise InputError(f"exit_fraction {self.exit_fraction} must be in (0, 0.5]")
        if not (np.isfinite(self.margin) and self.margin >= 0):
            raise InputError(f"zone margin {self.margin} must be a finite number ≥ 0")
        if not (np.isfinite(self.outside_penalty) and self.outside_penalty > 0):
            raise InputError(f"outside penalty {self.outside_penalty} must be a positive finite number")
        if self.path_retry_joints is not None:
            checks.integer(self.path_retry_joints, "path_retry_joints", minimum=1)


Representation = Literal["bspline", "hermite_simpson"]
REPRESENTATIONS: tuple[Representation, ...] = get_args(Representation)


@dataclass(frozen=True)
class TranscriptionOptions:
    """The motion's representation and discretization (docs/planning.md, "Transcription").

    Attributes:
        representation: ``bspline`` (a clamped cubic B-spline, the default) or
            ``hermite_simpson`` (collocation).
        intervals: the representation's intervals — B-spline knot spans (K − 3 control points
            per joint beyond the 3), Hermite–Simpson intervals N (2N+1 collocation points); None:
            the representation's default (:func:`zonetraj.planning.planner.default_intervals`:
            80 spans, 50 Hermite–Simpson intervals).
        dense_per_interval: samples per interval of the dense check and of ``Plan.dense``.
    """

    representation: Representation = "bspline"
    intervals: int | None = None
    dense_per_interval: int = 10

    def __post_init__(self) -> None:
        if self.representation not in REPRESENTATIONS:
            raise InputError(f"representation {self.representation!r} is not one of {', '.join(REPRESENTATIONS)}")
        if self.intervals is not None:
            checks.integer(self.intervals, "intervals", minimum=2)
        checks.integer(self.dense_per_interval, "dense_per_interval", minimum=1)


Start = Literal["direct", "coarse"]
STARTS: tuple[Start, ...] = get_args(Start)
ScalingPart = Literal["variables", "rows", "objective"]
SCALING_PARTS: tuple[ScalingPart, ...] = get_args(ScalingPart)


@dataclass(frozen=True)
class SolverOptions:
    """How the NLP is solved.

    Attributes:
        ipopt: IPOPT options over the planner's own (``tol``, ``max_iter``, …; see
            ``zonetraj.planning._nlp.IPOPT_OPTIONS``).
        starts: the B-spline's starts from the straight line, the lowest objective kept
            (docs/planning.md, "Two starts"): ``direct`` (the exact NLP; the default alone) and
            ``coarse`` (half the spans, the energy smoothed, then refined). Both take about twice
            the time of the direct one for no better energy on held-out pairs.
        max_iterations: the iterations one IPOPT solve may take (IPOPT's ``max_iter``; an
            explicit ``ipopt["max_iter"]`` wins): the cap, and deterministic — the same inputs
            stop at the same iterate on an idle and on a loaded machine.
        max_cpu_time_s: the CPU time one IPOPT solve may take, s (IPOPT's ``max_cpu_time``; an
            explicit ``ipopt["max_cpu_time"]`` wins): a safety net far above any plan measured,
            so that no outcome depends on the machine's load. A plan runs up to three solves,
            a few polish re-solves, and a Hermite–Simpson one after a failed B-spline, each
            capped; a solve that hits the CPU cap fails with status ``Maximum_CpuTime_Exceeded``
            and is not retried.
        scaling: the parts of the NLP scaled by the limits for IPOPT (docs/planning.md, "Real
            arms", round 3): ``variables`` (positions by their range, q̇ and q̈ by their limits,
            τ by τ_max, the energy slacks by s·τ_max·q̇_max), ``rows`` (the dynamics, power and
            limit residuals by the same units), ``objective`` (by the start's objective); the
            optimum is the same NLP's, IPOPT's path to it differs. None: the planner's rule — on
            an arm of ``scaled_joints`` joints or more a plan from the straight line scales its
            variables and turns IPOPT's gradient-based scaling off (``nlp_scaling_method`` none,
            unless ``ipopt`` sets it), an ``inside`` plan from a guess turns IPOPT's scaling off
            only; any other plan is unscaled.
        scaled_joints: the arm size from which the rule above applies; None: never.
    """

    ipopt: Mapping[str, Any] = field(default_factory=dict)
    starts: tuple[Start, ...] = ("direct",)
    # The most a plan measured took: chain7 inside/energy, 55 s of IPOPT over its three solves
    # (docs/planning.md, "Speed"), under 1000 iterations each; rpr3's plans take at most 1.5 s.
    max_iterations: int = 1000
    max_cpu_time_s: float = 1000.0
    scaling: tuple[ScalingPart, ...] | None = None
    # UR5's free plans from the straight line took half the iterations at the same energies;
    # its inside plans from the free plan wandered to dearer optima scaled and took fewer
    # iterations with IPOPT's scaling off alone; its outside plans did best unscaled; rpr3's
    # plans lost with every lever (docs/planning.md, "Real arms", round 3).
    scaled_joints: int | None = 6

    def __post_init__(self) -> None:
        checks.integer(self.max_iterations, "max_iterations", minimum=1)
        if self.scaling is not None:
            scaling = tuple(self.scaling)
            if len(set(scaling)) != len(scaling) or not set(scaling) <= set(SCALING_PARTS):
                raise InputError(f"scaling {scaling!r} must be distinct values of {', '.join(SCALING_PARTS)}, or None")
            object.__setattr__(self, "scaling", scaling)
        if self.scaled_joints is not None:
            checks.integer(self.scaled_joints, "scaled_joints", minimum=1)
        checks.real(self.max_cpu_time_s, "max_cpu_time_s", positive=True)
        starts = tuple(self.starts)
        if not starts or len(set(starts)) != len(starts) or not set(starts) <= set(STARTS):
            raise InputError(f"starts {starts!r} must be distinct values of {', '.join(STARTS)} (at least one)")
        object.__setattr__(self, "starts", starts)


@dataclass(frozen=True)
class PlanOptions:
    """How :func:`zonetraj.planning.plan` plans a task (start → goal in a mode for an objective
    over T): everything with a default of its own.

    Attributes:
        limits: velocity/acceleration/effort limits; None: ``Limits.for_robot(robot)``.
        guess: a Plan whose motion warm-starts the solver; None: the naive straight line. It
            changes where IPOPT starts, not the problem.
        objective_options: the objective's weights and the solver's regularization; not part
            of ``objective_value``.
        zone_options: the zone modes' margin, ``outside``'s ramps and penalty, and whether
            ``inside`` projects endpoints outside the zone into it.
        transcription: the representation, its intervals and the dense check's samples per interval.
        solver: options passed on to IPOPT, and the B-spline's starts.
    """

    limits: Limits | None = None
    guess: Plan | None = None
    objective_options: ObjectiveOptions = ObjectiveOptions()
    zone_options: ZoneModeOptions = ZoneModeOptions()
    transcription: TranscriptionOptions = TranscriptionOptions()
    solver: SolverOptions = SolverOptions()

    def __post_init__(self) -> None:
        from zonetraj.planning.result import Plan  # result.py imports this module

        if self.limits is not None:
            checks.instance(self.limits, Limits, "limits", "make them with zonetraj.Limits.for_robot(robot, effort=…)")
        if self.guess is not None:
            checks.instance(self.guess, Plan, "guess", "pass a Plan from an earlier plan() call, or None")
        for name, kind in (("objective_options", ObjectiveOptions), ("zone_options", ZoneModeOptions),
                           ("transcription", TranscriptionOptions), ("solver", SolverOptions)):
            checks.instance(getattr(self, name), kind, name)
