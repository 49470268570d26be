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
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.batch.spec import StudySpec, Variant
from zonetraj.errors import InputError, ZonetrajError
from zonetraj.model.kinematics import find_point, solve_ik
from zonetraj.model.limits import Limits
from zonetraj.model.loading import load_robot, resolve_model_path, robot_from_mjmodel
from zonetraj.model.mounting import mjcf_numbers, with_point_mass
from zonetraj.model.robot import Robot
from zonetraj.model.rpr3_generator import RPR3Parameters, rpr3_mjcf
from zonetraj.model.urdf import is_urdf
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


def _with_payload(text: str, model: mujoco.MjModel, body: str, mass_kg: float, pos: np.ndarray) -> str:
    """MJCF ``text`` (compiled: ``model``) with a point mass ``mass_kg`` at ``pos`` (m, the body's
    frame) folded into ``body``'s inertia: its ``<inertial>`` replaced by the compiled one's
    with the point mass added, the rest of the text as it is."""
    index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    if index < 1:  # 0: the world, which carries no payload
        raise InputError(f"[arm] payload_body {body!r} is not a body of the model: give one of "
                         + ", ".join(model.body(k).name for k in range(1, model.nbody)))
    total, centre, inertia = with_point_mass(model, index, mass_kg, pos)
    root = ET.fromstring(text)
    target = next((element for element in root.iter("body") if element.get("name") == body), None)
    if target is None:
        raise InputError(f"[arm] payload_body {body!r} is not in the model's own file (it comes from an "
                         "<include>): give a body of the main file")
    for inertial in target.findall("inertial"):
        target.remove(inertial)
    full = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
    target.insert(0, ET.Element("inertial", pos=mjcf_numbers(centre), mass=repr(total), fullinertia=mjcf_numbers(full)))
    return ET.tostring(root, encoding="unicode")


def _variant_text(study: StudySpec, variant: Variant) -> str | None:
    """The MJCF text of ``variant``'s model (rpr3's generated text, its payload folded in), or
    None when it is the study's model file unchanged."""
    payload = variant.value("payload")
    if not variant.rpr3 and not payload:
        return None
    if variant.rpr3:
        text = rpr3_mjcf(RPR3Parameters(**variant.rpr3))
        model = mujoco.MjModel.from_xml_string(text) if payload else None
    else:
        path = resolve_model_path(study.model)
        if is_urdf(path):
            raise InputError(f"[arm] model {path} is a URDF: a payload variant needs an MJCF model")
        text, model = path.read_text(encoding="utf-8"), mujoco.MjModel.from_xml_path(str(path))
    if payload and model is not None:
        if study.payload_body is None:  # read_study refuses it; a StudySpec made in Python may lack it
            raise InputError("a payload variant needs the body it sits on: give StudySpec(payload_body=NAME)")
        text = _with_payload(text, model, study.payload_body, payload, np.asarray(study.payload_pos, float))
    return text


def variant_model(study: StudySpec, variant: Variant, out: Path) -> Path:
    """The model file of ``variant`` (module docstring): the study's own, or one written under
    ``out``/variants/<name>/model.xml.

    Raises:
        InputError: the payload body is not in the model, or the model is a URDF (payloads
            are folded into MJCF only).
    """
    text = _variant_text(study, variant)
    if text is None:
        return resolve_model_path(study.model)
    return write_atomically(variant_folder(out, variant) / "model.xml", text)


def check_variants(study: StudySpec) -> None:
    """Raise unless every variant of ``study`` can be made as far as is known before its zone is
    analysed: its model loads (a payload on a body of it, a URDF without one), the cartesian
    motions' site is a site or body of it, and the pairs file's pairs lie in its joint box.
    Nothing is written; the models are compiled in memory.

    Raises:
        InputError: the model or a variant cannot be made (the message names the study file,
            the variant and the reason).
    """
    try:
        base = load_robot(study.model)
        base_model = base.mujoco_model()
    except ZonetrajError as exc:
        raise InputError(f"{study.path}: [arm] model: {exc}") from None
    checked: set[tuple[tuple[str, ...], bytes]] = set()  # the joints and boxes the pairs file fits
    for variant in study.variants:
        try:
            text = _variant_text(study, variant)
            # A payload changes no joint, site or body name: the study's own model shows them.
            model = mujoco.MjModel.from_xml_string(text) if text is not None and variant.rpr3 else base_model
            robot = robot_from_mjmodel(model, base.path) if model is not base_model else base
            motions = study.motions
            if motions.kind == "cartesian" and motions.site is not None:
                find_point(model, motions.site, robot.name)
            box = (tuple(robot.joint_names), robot.bounds.tobytes())
            if motions.kind == "file" and motions.file is not None and box not in checked:
                read_pairs(motions.file, robot)
                checked.add(box)
        except (ZonetrajError, ValueError) as exc:  # ValueError: MuJoCo's compiler
            settings = ", ".join(f"{k} = {v}" for k, v in variant.params)
            raise InputError(f"{study.path}: variant {variant.name} ({settings}): {exc}") from None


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
