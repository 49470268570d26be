"""One arm variant made concrete: its model file, limits, zone analysis and motions.

A variant's model is the study's model file itself when the variant changes nothing in it, or a
file written under ``DIR/variants/<name>/model.xml``: the rpr3 generator's text with the
variant's parameters (as ``zonetraj make-model``), with any payload folded into the named
body's inertia (mass, centre of mass and inertia about it, exactly: a point mass at
``payload_pos``). :func:`prepare_variant` analyses the zone once per variant and writes what its
tasks read (``zone.json``, ``pairs.csv``); a variant prepared before, with the same inputs, is
read back instead of analysed again.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.batch.spec import StudySpec, Variant
from zonetraj.errors import InputError, ZonetrajError
from zonetraj.model.kinematics import solve_ik
from zonetraj.model.limits import Limits
from zonetraj.model.loading import load_robot, resolve_model_path
from zonetraj.model.mounting import fold_payload
from zonetraj.model.robot import Robot
from zonetraj.model.rpr3_generator import RPR3Parameters, rpr3_mjcf
from zonetraj.study import Pair, draw_pairs, pair_names, pairs_csv, read_pairs
from zonetraj.zones.analysis import ZoneOptions, analyze
from zonetraj.zones.results import load_zone
from zonetraj.zones.zone import Zone

FORMAT = "zonetraj.batch.variant/1"


@dataclass(frozen=True)
class PreparedVariant:
    """What a variant's tasks need, by file: the ``model`` and ``zone`` (zone.json) paths, the
    ``limits`` (:meth:`Limits.to_dict`), its ``pairs`` and the zone's share of the joint box."""

    name: str
    model: str
    zone: str
    limits: dict
    pairs: tuple[Pair, ...]
    zone_fraction: float


def variant_folder(out: Path, variant: Variant) -> Path:
    return out / "variants" / variant.name


def variant_model(study: StudySpec, variant: Variant, out: Path) -> Path:
    """The model file of ``variant`` (module docstring): the study's own, or one written under
    ``out``/variants/<name>/model.xml.

    Raises:
        InputError: the payload body is not in the model, or the model is a URDF (payloads
            are folded into MJCF only).
    """
    payload = variant.value("payload")
    if not variant.rpr3 and not payload:
        return resolve_model_path(study.model)
    if variant.rpr3:
        spec = mujoco.MjSpec.from_string(rpr3_mjcf(RPR3Parameters(**variant.rpr3)))
    else:
        path = resolve_model_path(study.model)
        if path.suffix.lower() == ".urdf":
            raise InputError(f"[arm] model {path} is a URDF: a payload variant needs an MJCF model")
        spec = mujoco.MjSpec.from_file(str(path))
    if payload:
        if study.payload_body is None:  # read_study refuses it; a StudySpec made in Python may lack it
            raise InputError("a payload variant needs the body it sits on: give StudySpec(payload_body=NAME)")
        fold_payload(spec, study.payload_body, payload, np.asarray(study.payload_pos, float))
    return write_atomically(variant_folder(out, variant) / "model.xml", spec.to_xml())


def variant_limits(robot: Robot, variant: Variant) -> Limits:
    """The robot's limits (:meth:`Limits.for_robot`) with the variant's scales applied."""
    base = Limits.for_robot(robot)
    return Limits(velocity=base.velocity * variant.value("velocity_scale"),
                  acceleration=base.acceleration * variant.value("acceleration_scale"),
                  jerk=base.jerk, effort=base.effort * variant.value("effort_scale"))


def _pairs(study: StudySpec, robot: Robot, zone: Zone) -> list[Pair]:
    """The study's motions for this variant's robot and zone."""
    motions = study.motions
    if motions.kind == "random":
        return draw_pairs(robot, zone, motions.count, motions.seed, min_distance=motions.min_distance)
    if motions.kind == "file":
        if motions.file is None:  # read_study refuses it; a MotionSpec made in Python may lack it
            raise InputError("motions of kind 'file' need a pairs CSV: give MotionSpec(\"file\", file=PATH)")
        return read_pairs(motions.file, robot)
    if motions.site is None:
        raise InputError("motions of kind 'cartesian' need the site of their positions: give "
                         "MotionSpec(\"cartesian\", site=NAME, ...)")
    pairs = []
    for name, (start, goal) in zip(pair_names(len(motions.positions)), motions.positions):
        ends = [solve_ik(robot, np.asarray(target), motions.site).q for target in (start, goal)]
        pairs.append(Pair(name, *ends))
    return pairs


def _inputs_digest(study: StudySpec, variant: Variant, robot: Robot) -> str:
    """What the variant's zone and motions follow from: a changed input prepares it again."""
    motions = study.motions
    file_hash = None if motions.file is None else hashlib.sha256(motions.file.read_bytes()).hexdigest()
    inputs = {"model_hash": robot.model_hash, "params": [[k, v] for k, v in variant.params],
              "motions": {"kind": motions.kind, "count": motions.count, "seed": motions.seed,
                          "min_distance": motions.min_distance, "file": file_hash,
                          "site": motions.site, "positions": motions.positions}}
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def _paths(out: Path, variant: Variant) -> tuple[Path, Path, Path]:
    folder = variant_folder(out, variant)
    return folder / "variant.json", folder / "zone.json", folder / "pairs.csv"


def _prepared(variant: Variant, model: Path, robot: Robot, zone, pairs: list[Pair], out: Path) -> PreparedVariant:
    return PreparedVariant(name=variant.name, model=str(model), zone=str(_paths(out, variant)[1]),
                           limits=variant_limits(robot, variant).to_dict(), pairs=tuple(pairs),
                           zone_fraction=zone.fraction)


def prepared_before(study: StudySpec, variant: Variant, out: str | Path) -> PreparedVariant | None:
    """``variant`` as an earlier run into ``out`` prepared it from the same inputs (its
    variant.json holds their digest), or None."""
    out = Path(out)
    marker, zone_path, pairs_path = _paths(out, variant)
    try:
        earlier = json.loads(marker.read_text(encoding="utf-8"))
        model = Path(earlier["model"])
        robot = load_robot(model)
    except (OSError, ValueError, KeyError, ZonetrajError):
        return None
    if earlier.get("inputs") != _inputs_digest(study, variant, robot) or not (zone_path.is_file()
                                                                            and pairs_path.is_file()):
        return None
    return _prepared(variant, model, robot, load_zone(zone_path), read_pairs(pairs_path, robot), out)


def prepare_variant(study: StudySpec, variant: Variant, out: str | Path) -> PreparedVariant:
    """``variant``'s model, limits, zone (analysed once, DIR/variants/<name>/zone.json) and
    motions (pairs.csv), written under ``out``, with variant.json marking them done for these
    inputs (:func:`prepared_before` reads them back).

    Raises:
        InputError, ModelError, SolverError: the model, payload or motions cannot be made for
            this variant (the model does not load, too few pairs in its zone, an IK target out
            of reach).
    """
    out = Path(out)
    marker, zone_path, pairs_path = _paths(out, variant)
    model = variant_model(study, variant, out)
    robot = load_robot(model)
    analysis = analyze(robot, ZoneOptions(alpha=variant.value("alpha"), combine=variant.value("combine"),
                                          grid=variant.value("grid")))
    pairs = _pairs(study, robot, analysis.zone)
    analysis.to_json(zone_path)
    write_atomically(pairs_path, pairs_csv(pairs))
    write_atomically(marker, json.dumps({"format": FORMAT, "variant": variant.name,
                                         "inputs": _inputs_digest(study, variant, robot),
                                         "params": dict(variant.params), "model": str(model)}, indent=1) + "\n")
    return _prepared(variant, model, robot, analysis.zone, pairs, out)
