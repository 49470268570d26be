"""The study file: ``STUDY.toml`` read with :mod:`tomllib` and checked, key by key, into a
:class:`StudySpec` (docs/batch.md gives the schema and a worked example).

Every key is checked before any work: a wrong type or value, a missing required key and an
unknown key (a typo would otherwise be ignored silently) are each one :class:`InputError`
naming the file, the key and what is allowed; so is a variant whose model cannot be made. Paths
in the file are relative to the file; a UTF-8 byte-order mark is skipped.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Literal

from zonetraj._core import checks
from zonetraj._core.tables import Key as _Key
from zonetraj._core.tables import array as _list
from zonetraj._core.tables import position as _position
from zonetraj._core.tables import read_toml
from zonetraj._core.tables import string as _string
from zonetraj._core.tables import table as _table
from zonetraj.errors import InputError
from zonetraj.laws.options import TIMINGS
from zonetraj.model.rpr3_generator import RPR3Parameters
from zonetraj.planning.options import MODES, REPRESENTATIONS, Mode, SolverOptions, TranscriptionOptions
from zonetraj.study import DEFAULT_TIMINGS, DURATION_FACTOR, MIN_PAIR_DISTANCE, StudyOptions
from zonetraj.zones.analysis import DEFAULT_ALPHA, DEFAULT_GRID
from zonetraj.zones.zone import COMBINATIONS

MotionKind = Literal["random", "file", "cartesian"]
MOTION_KINDS: tuple[MotionKind, ...] = ("random", "file", "cartesian")
# The built-in arm whose generator's parameters (make-model) a variant may set.
GENERATED_ARM = "rpr3"
RPR3_FIELDS = tuple(f.name for f in fields(RPR3Parameters))
# Planner defaults of a batch study: the single study's representation, and its intervals and
# IPOPT time cap unless the file sets them.
DEFAULT_MAX_CPU_TIME_S = 120.0
# The most variants a study file makes unless its [variants] max_variants raises it: each variant's
# zone is analysed and each of its motions planned in every mode, so a grid of 3 × 100 values
# (10⁶ variants) is a typo, not a study.
MAX_VARIANTS = 1000


def _fraction(value: Any, key: _Key) -> float:
    number = checks.real(value, str(key), positive=True)
    if number > 1:
        raise key.error(f"{number:g} is outside (0, 1]: give a zone level such as {DEFAULT_ALPHA}")
    return number


def _non_negative(value: Any, key: _Key) -> float:
    number = checks.real(value, str(key))
    if number < 0:
        raise key.error(f"{number:g} is negative: give a mass ≥ 0 kg")
    return number


# Variant parameters: name → (check, default, what it is). The defaults are the single study's.
PARAMETERS: dict[str, tuple[Callable[[Any, _Key], Any], Any, str]] = {
    "payload": (_non_negative, 0.0, "kg added as a point mass on [arm] payload_body"),
    "effort_scale": (lambda v, k: checks.real(v, str(k), positive=True), 1.0, "× every effort limit"),
    "velocity_scale": (lambda v, k: checks.real(v, str(k), positive=True), 1.0, "× every velocity limit"),
    "acceleration_scale": (lambda v, k: checks.real(v, str(k), positive=True), 1.0, "× every acceleration limit"),
    # None: the analysis's own default zone (the paper's where it is selective, zones.md).
    "alpha": (_fraction, None, "the zone level, in (0, 1]"),
    "combine": (lambda v, k: checks.choice(v, COMBINATIONS, str(k)), None,
                f"how the elements' regions combine: {', '.join(COMBINATIONS)}"),
    "grid": (lambda v, k: checks.integer(v, str(k), minimum=3), DEFAULT_GRID, "zone grid points per joint, ≥ 3"),
    "duration_factor": (lambda v, k: checks.real(v, str(k), positive=True), DURATION_FACTOR,
                        "each motion's T = this × its straight line's shortest feasible T"),
    "duration_s": (lambda v, k: checks.duration(v, str(k)), None, "one T for every motion, s (instead of the factor)"),
    **{name: (lambda v, k: checks.real(v, str(k), positive=True), getattr(RPR3Parameters, name),
              f"rpr3's {name} (make-model), SI units") for name in RPR3_FIELDS},
}


@dataclass(frozen=True)
class Variant:
    """One arm variant: its ``name`` (v01, v02, …) and the parameters it sets (the others take
    :data:`PARAMETERS`' defaults), in the file's order."""

    name: str
    params: tuple[tuple[str, Any], ...]

    def value(self, key: str) -> Any:
        """The parameter ``key``: this variant's, else its default."""
        return dict(self.params).get(key, PARAMETERS[key][1])

    @property
    def rpr3(self) -> dict[str, float]:
        """The rpr3 generator parameters this variant sets."""
        return {k: v for k, v in self.params if k in RPR3_FIELDS}


@dataclass(frozen=True)
class MotionSpec:
    """The motions every variant runs: ``count`` pairs drawn in the variant's zone from ``seed``
    (``random``), the pairs of a CSV ``file`` (``file``), or start/goal tool ``positions`` of
    ``site`` (m, world frame), each solved by IK (``cartesian``)."""

    kind: MotionKind
    count: int = 0
    seed: int = 0
    min_distance: float = MIN_PAIR_DISTANCE
    file: Path | None = None
    site: str | None = None
    positions: tuple[tuple[tuple[float, ...], tuple[float, ...]], ...] = ()


@dataclass(frozen=True)
class StudySpec:
    """A checked study file (module docstring). ``varied``: the parameters the variants set, in
    the file's order (the report plots against each); ``model``: a built-in or real arm's
    name, or the model file's absolute path; ``options``: the settings of [study] and
    [planner] (each task's add its variant's limits and duration rule)."""

    path: Path
    name: str
    model: str
    payload_body: str | None
    payload_pos: tuple[float, float, float]
    variants: tuple[Variant, ...]
    varied: tuple[str, ...]
    motions: MotionSpec
    options: StudyOptions
    modes: tuple[Mode, ...] = MODES
    base: tuple[tuple[str, Any], ...] = field(default=())


def _choices(value: Any, key: _Key, allowed: tuple[checks.Choice, ...]) -> tuple[checks.Choice, ...]:
    items = _list(value, key, f"of {', '.join(allowed)}")
    chosen = tuple(checks.choice(item, allowed, str(key / k)) for k, item in enumerate(items))
    if len(set(chosen)) != len(chosen):
        raise key.error(f"{list(chosen)} repeats a value: give each of {', '.join(allowed)} at most once")
    return chosen


def _parameters(data: Any, key: _Key, model: str, payload_body: str | None, *, grid: bool) -> dict[str, Any]:
    """A table of variant parameters (``grid``: each an array of values), checked."""
    if not isinstance(data, dict) or not data:
        raise key.error(f"must be a non-empty table of parameters ({', '.join(PARAMETERS)})")
    checked = {}
    for name, value in data.items():
        at = key / name
        if name not in PARAMETERS:
            raise at.error(f"unknown parameter; allowed: {', '.join(PARAMETERS)}")
        if name in RPR3_FIELDS and model != GENERATED_ARM:
            raise at.error(f"sets a parameter of the built-in arm {GENERATED_ARM}, but [arm] model is {model!r}")
        if name == "payload" and payload_body is None:
            raise at.error("a payload needs the body it sits on: set [arm] payload_body")
        check = PARAMETERS[name][0]
        checked[name] = ([check(v, at / k) for k, v in enumerate(_list(value, at, PARAMETERS[name][2]))] if grid
                         else check(value, at))
    if "duration_s" in checked and "duration_factor" in checked:
        raise key.error("sets both duration_s and duration_factor: give one duration rule")
    return checked


def _variants(data: Any, key: _Key, model: str, payload_body: str | None
              ) -> tuple[tuple[Variant, ...], tuple[str, ...], dict[str, Any]]:
    """The variants of [variants] (a ``grid`` or a ``list``, over a ``base``), the parameters
    they vary, and the base."""
    allowed = {"base": "parameters every variant has", "grid": "a table of parameter → array of values (every "
               "combination)", "list": "an array of tables of parameters, one per variant",
               "max_variants": f"the most variants the study may make (default {MAX_VARIANTS})"}
    table = _table(data, key, allowed)
    if ("grid" in table) == ("list" in table):
        raise key.error("give exactly one of grid (every combination of values) or list (one table per variant)")
    limit = (checks.integer(table["max_variants"], str(key / "max_variants"), minimum=1) if "max_variants" in table
             else MAX_VARIANTS)
    base = _parameters(table["base"], key / "base", model, payload_body, grid=False) if "base" in table else {}
    if "grid" in table:
        grid = _parameters(table["grid"], key / "grid", model, payload_body, grid=True)
        count = math.prod(len(values) for values in grid.values())
        if count > limit:  # before itertools.product makes them
            raise (key / "grid").error(f"makes {count} variants ({' × '.join(str(len(v)) for v in grid.values())} "
                                       f"values), more than {limit} (MAX_VARIANTS, or [variants] max_variants): give "
                                       "fewer values, or raise max_variants")
        combos = [dict(zip(grid, values)) for values in itertools.product(*grid.values())]
        varied = tuple(grid)
    else:
        items = _list(table["list"], key / "list", "tables of parameters")
        if len(items) > limit:
            raise (key / "list").error(f"makes {len(items)} variants, more than {limit} (MAX_VARIANTS, or [variants] "
                                       "max_variants): give fewer, or raise max_variants")
        combos = [_parameters(item, key / "list" / k, model, payload_body, grid=False) for k, item in enumerate(items)]
        varied = tuple(dict.fromkeys(name for combo in combos for name in combo))
    width = max(2, len(str(len(combos))))
    variants = []
    for k, combo in enumerate(combos):
        params = {**base, **combo}
        if "duration_s" in params and "duration_factor" in params:
            raise key.error(f"variant {k + 1} gets both duration_s and duration_factor: give one duration rule")
        variants.append(Variant(f"v{k + 1:0{width}d}", tuple(params.items())))
    if len({v.params for v in variants}) != len(variants):
        raise key.error("two variants are the same: give each variant different parameters")
    return tuple(variants), varied, base


def _motions(data: Any, key: _Key, folder: Path) -> MotionSpec:
    allowed = {"kind": f"one of {', '.join(MOTION_KINDS)}", "count": "how many pairs to draw (random)",
               "seed": "the draw's seed (random)", "min_distance": "the pairs' least range-normalized distance "
               "(random)", "file": "a pairs CSV (file)", "site": "the site or body the positions are of (cartesian)",
               "pairs": "an array of {start = [x, y, z], goal = [x, y, z]} (cartesian)"}
    table = _table(data, key, allowed, required=("kind",))
    kind = checks.choice(table["kind"], MOTION_KINDS, str(key / "kind"))
    needs = {"random": ("count",), "file": ("file",), "cartesian": ("site", "pairs")}[kind]
    belongs = {"random": ("count", "seed", "min_distance"), "file": ("file",), "cartesian": ("site", "pairs")}[kind]
    for name in table:
        if name != "kind" and name not in belongs:
            raise (key / name).error(f"does not apply to kind = {kind!r}; its keys: {', '.join(belongs)}")
    missing = [name for name in needs if name not in table]
    if missing:
        raise (key / missing[0]).error(f"missing: kind = {kind!r} needs {allowed[missing[0]]}")
    if kind == "random":
        return MotionSpec(kind, count=checks.integer(table["count"], str(key / "count"), minimum=1),
                          seed=checks.integer(table.get("seed", 0), str(key / "seed"), minimum=0),
                          min_distance=checks.real(table.get("min_distance", MIN_PAIR_DISTANCE),
                                                   str(key / "min_distance"), positive=True))
    if kind == "file":
        path = folder / _string(table["file"], key / "file", "a CSV path relative to the study file")
        if not path.is_file():
            raise (key / "file").error(f"{path} is not a file: give a pairs CSV (columns start,goal)")
        return MotionSpec(kind, file=path)
    positions = []
    for k, pair in enumerate(_list(table["pairs"], key / "pairs", "tables {start = [x, y, z], goal = [x, y, z]}")):
        at = key / "pairs" / k
        pair = _table(pair, at, {"start": "the start position [x, y, z], m", "goal": "the goal position, m"},
                      required=("start", "goal"))
        positions.append((_position(pair["start"], at / "start"), _position(pair["goal"], at / "goal")))
    return MotionSpec(kind, site=_string(table["site"], key / "site", "a site or body name"),
                      positions=tuple(positions))


def read_study(path: str | Path) -> StudySpec:
    """The checked study of the TOML file ``path`` (module docstring; docs/batch.md).

    The study is checked whole before any work: every key, and every variant's model
    (:func:`zonetraj.batch.variants.check_variants`: it loads, holds the payload body and the
    cartesian site, and fits the pairs file).

    Raises:
        InputError: the file cannot be read or parsed, a key is unknown, missing, of the wrong
            type or out of range, the grid makes more than MAX_VARIANTS variants (or [variants]
            max_variants), or a variant's model cannot be made (the message names the file, the
            key or variant and what is allowed).
    """
    path = Path(path)
    data = read_toml(path, "the study file", "a STUDY.toml")
    folder = path.resolve().parent
    top = {"study": "name, modes, timings", "arm": "model (and payload_body, payload_pos)",
           "variants": "a grid or a list of parameters", "motions": "the motions every variant runs",
           "planner": "representation, intervals, max_iterations, max_cpu_time_s"}
    unknown = [name for name in data if name not in top]
    if unknown:
        raise InputError(f"{path}: unknown table or key [{unknown[0]}]; allowed: {', '.join(f'[{t}]' for t in top)}")
    missing = [name for name in ("arm", "variants", "motions") if name not in data]
    if missing:
        raise InputError(f"{path}: missing table [{missing[0]}]: give {top[missing[0]]}")
    study = _table(data.get("study", {}), _Key(path, "study"), {
        "name": "the study's name (the report's title)", "modes": f"an array of {', '.join(MODES)}",
        "timings": f"an array of {', '.join(TIMINGS)}"})
    arm = _table(data["arm"], _Key(path, "arm"), {
        "model": "a built-in or named arm, or an MJCF/URDF path relative to the study file",
        "payload_body": "the body a payload sits on", "payload_pos": "the payload's position in that body, m"},
        required=("model",))
    model = _string(arm["model"], _Key(path, "arm", "model"), "an arm name or a model path")
    if model.endswith((".xml", ".urdf", ".mjcf")) or "/" in model:
        resolved = folder / model
        if not resolved.is_file():
            raise _Key(path, "arm", "model").error(f"{resolved} is not a file: give a model path relative to the "
                                                   "study file, or a built-in name")
        model = str(resolved)
    payload_body = (_string(arm["payload_body"], _Key(path, "arm", "payload_body"), "a body name")
                    if "payload_body" in arm else None)
    payload_pos = _position(arm.get("payload_pos", [0.0, 0.0, 0.0]), _Key(path, "arm", "payload_pos"))
    variants, varied, base = _variants(data["variants"], _Key(path, "variants"), model, payload_body)
    modes = (_choices(study["modes"], _Key(path, "study", "modes"), MODES) if "modes" in study else MODES)
    timings = (_choices(study["timings"], _Key(path, "study", "timings"), TIMINGS) if "timings" in study
               else DEFAULT_TIMINGS)
    if "nlp" not in timings:
        raise _Key(path, "study", "timings").error("must hold nlp: the equal-duration laws the energies compare")
    if len(timings) > 2:
        raise _Key(path, "study", "timings").error("holds two time-optimal retimings: give nlp and at most one of "
                                                   "toppra, ruckig")
    planner_data = data.get("planner", {})
    if isinstance(planner_data, dict) and "max_time_s" in planner_data:
        raise _Key(path, "planner", "max_time_s").error("was renamed: it caps CPU time, give max_cpu_time_s")
    planner = _table(planner_data, _Key(path, "planner"), {
        "representation": f"one of {', '.join(REPRESENTATIONS)}", "intervals": "the motion's intervals, ≥ 2",
        "max_iterations": "the iterations one IPOPT solve may take",
        "max_cpu_time_s": "the CPU-time cap of one IPOPT solve, s"})
    name = (_string(study["name"], _Key(path, "study", "name"), "a title") if "name" in study else path.stem)
    spec = StudySpec(
        path=path, name=name, model=model, payload_body=payload_body, payload_pos=payload_pos,
        variants=variants, varied=varied, base=tuple(base.items()),
        motions=_motions(data["motions"], _Key(path, "motions"), folder), modes=modes,
        options=StudyOptions(
            timings=tuple(sorted(timings, key=lambda t: t != "nlp")),
            transcription=TranscriptionOptions(
                representation=checks.choice(planner.get("representation", "bspline"), REPRESENTATIONS,
                                             str(_Key(path, "planner", "representation"))),
                intervals=(checks.integer(planner["intervals"], str(_Key(path, "planner", "intervals")), minimum=2)
                           if "intervals" in planner else None)),
            solver=SolverOptions(
                max_iterations=checks.integer(planner.get("max_iterations", SolverOptions.max_iterations),
                                              str(_Key(path, "planner", "max_iterations")), minimum=1),
                max_cpu_time_s=checks.real(planner.get("max_cpu_time_s", DEFAULT_MAX_CPU_TIME_S),
                                           str(_Key(path, "planner", "max_cpu_time_s")), positive=True))))
    from zonetraj.batch.variants import check_variants  # here: that module builds on this one

    check_variants(spec)
    return spec
