"""A cell's files: ``cell.json`` (every number), ``pareto.csv`` (the fronts), the cycle's law
``cycle.csv`` + ``cycle.json`` and its JointTrajectory ``cycle.trajectory.yaml``, each move's
energy-optimal law under ``moves/``, the replay under ``replay/``, and, unless figures are off,
``figures/*.png``, the GIF ``cycle.gif`` and ``report.html``. The report's sentences come from
cell.json's numbers (:func:`sentences`), nothing typed in.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj._core.files import png_bytes, save_png, write_atomically
from zonetraj.cells.front import Front
from zonetraj.cells.run import CellRun
from zonetraj.laws.outputs import write_joint_trajectory
from zonetraj.replay.outputs import write_replay

FORMAT = "zonetraj.cell/1"
MARKER = "cell.json"  # what marks a folder as a cell's output, which a new run may replace
PARETO_COLUMNS = ("move", "mode", "duration_s", "energy_J")
# The mode changes the answer when a move's energy-optimal duration moves by more than this share
# of it, or the cycle's predicted energy by more than this share.
MODE_CHANGE_SHARE = 0.01


def _front(front: Front) -> dict[str, Any]:
    knee = front.points[front.knee_index]
    return {"mode": front.mode, "minimum_duration_s": front.minimum_duration_s,
            "time_optimal_energy_J": front.time_optimal_energy_J, "hold_power_W": front.hold_power_W,
            "knee": {"index": front.knee_index, "duration_s": knee.duration_s, "energy_J": knee.energy_J},
            "points": [{"duration_s": p.duration_s, "energy_J": p.energy_J, "warm": p.warm,
                        "warm_energy_J": p.warm_energy_J, "cold_energy_J": p.cold_energy_J,
                        "iterations": p.iterations, "cpu_time_s": p.cpu_time_s} for p in front.points]}


def _comparison(run: CellRun) -> dict[str, Any]:
    """The other mode's energy-optimal split against the cell's, and whether it differs."""
    if run.comparison is None:
        return {"run": False, "why": "not asked: run with --compare-modes to plan the split in the other mode too"}
    if run.comparison.split is None:
        return {"run": False, "mode": run.comparison.mode, "why": run.comparison.skipped}
    own, theirs = run.strategies["energy_optimal"].split, run.comparison.split
    shift = np.abs(theirs.durations_s - own.durations_s) / own.durations_s
    energy_change = (theirs.predicted_energy_J - own.predicted_energy_J) / own.predicted_energy_J
    changes = bool(shift.max() > MODE_CHANGE_SHARE or abs(energy_change) > MODE_CHANGE_SHARE)
    return {"run": True, "mode": run.comparison.mode, "durations_s": theirs.durations_s.tolist(),
            "predicted_energy_J": theirs.predicted_energy_J, "idle_s": theirs.idle_s,
            "largest_duration_shift": float(shift.max()), "predicted_energy_change": float(energy_change),
            "changes_the_answer": changes, "threshold": MODE_CHANGE_SHARE,
            "fronts": {name: _front(f) for name, f in (run.comparison.fronts or {}).items()}}


def cell_summary(run: CellRun) -> dict[str, Any]:
    """cell.json's content: every number of the run (module docstring)."""
    spec, replay = run.spec, run.replay
    optimal = run.strategies["energy_optimal"]
    strategies = {}
    for name, strategy in run.strategies.items():
        split = strategy.split
        strategies[name] = {
            "durations_s": split.durations_s.tolist(), "predicted_energy_J": split.predicted_energy_J,
            "idle_s": split.idle_s, "marginal_J_per_s": split.marginal_J_per_s,
            "cycle_duration_s": strategy.cycle.duration_s, "cycle_energy_J": strategy.cycle.energy_J,
            "move_energies_J": [s.energy_J for s in strategy.cycle.segments if s.kind == "move"],
            "move_durations_s": [s.duration_s for s in strategy.cycle.segments if s.kind == "move"],
            "segments": [s.to_dict() for s in strategy.cycle.segments]}
    moves = []
    for (name, a, b), T in zip(run.moves, optimal.split.durations_s):
        moves.append({"name": name, "from": a, "to": b, "front": _front(run.fronts[name]),
                      "energy_optimal": {"duration_s": float(T),
                                         "front_energy_J": run.fronts[name].energy_at(float(T)),
                                         "replanned_energy_J": next(s.energy_J for s in optimal.cycle.segments
                                                                 if s.kind == "move" and s.name == name),
                                         "solver_status": run.replans[name].solver_status}})
    return {
        "format": FORMAT, "name": spec.name, "cell_file": str(spec.path.resolve()),
        "arm": {"model": spec.model, "robot": run.robot.name, "model_file": str(run.robot.path.name),
                "model_hash": run.robot.model_hash, "joints": run.robot.joint_names,
                "mounting": {"base_xyz": list(spec.mounting.base_xyz), "base_rpy": list(spec.mounting.base_rpy),
                             "tool": spec.tool, "tool_body": spec.mounting.tool_body,
                             "tool_offset": list(spec.mounting.tool_offset),
                             "payload_body": spec.mounting.payload_body, "payload_kg": spec.mounting.payload_kg,
                             "payload_pos": list(spec.mounting.payload_pos)}},
        "mode": spec.mode, "energy_model": spec.energy,
        "takt": {"given": "minimum" if spec.takt_s is None else spec.takt_s, "takt_s": optimal.split.takt_s},
        "dwell_s": list(spec.dwell_s), "zone": {"fraction": run.zone.fraction},
        "front_settings": {"points": run.front_points, "span": run.span},
        "points": [{**p.to_dict(), "note": run.point_notes.get(name)} for name, p in run.points.items()],
        "moves": moves, "strategies": strategies,
        "replay": {"cycle": "energy_optimal", "max_tracking_error": float(np.abs(replay.tracking_error).max()),
                   "saturation_fraction": replay.saturation_fraction, "at_goal": replay.at_goal,
                   "closure_error": run.closure_error.tolist(), "closes": bool(replay.at_goal),
                   "goal_tolerance": replay.goal_tolerance, "failures": replay.failures()},
        "mode_comparison": _comparison(run), "cpu_time_s": run.cpu_time_s}


def sentences(summary: dict[str, Any]) -> list[str]:
    """The run's findings in words, from cell.json's numbers."""
    strategies = summary["strategies"]
    optimal, override, wait = (strategies[k] for k in ("energy_optimal", "speed_override", "time_optimal_wait"))
    unit = f"J ({summary['energy_model']})"
    saved = lambda other: 100 * (1 - optimal["cycle_energy_J"] / other["cycle_energy_J"]) if other[
        "cycle_energy_J"] else 0.0
    durations = ", ".join(f"{T:.3f}" for T in optimal["durations_s"])
    found = [
        f"Takt {summary['takt']['takt_s']:.3f} s ({'the minimum' if summary['takt']['given'] == 'minimum' else 'given'}"
        f"), {len(summary['moves'])} moves in mode {summary['mode']}, dwells {sum(summary['dwell_s']):.3f} s in all.",
        f"Energy-optimal split: moves of {durations} s, cycle energy {optimal['cycle_energy_J']:.4g} {unit} "
        f"(predicted from the fronts {optimal['predicted_energy_J']:.4g} J), idle {optimal['idle_s']:.3f} s.",
        f"One speed override: {override['cycle_energy_J']:.4g} J; time-optimal then wait: "
        f"{wait['cycle_energy_J']:.4g} J; the energy-optimal split uses {saved(override):.1f} % less than the "
        f"override and {saved(wait):.1f} % less than waiting.",
    ]
    replay = summary["replay"]
    found.append(f"MuJoCo tracked the energy-optimal cycle within {replay['max_tracking_error']:.3g} rad or m, "
                 f"saturated {100 * replay['saturation_fraction']:.3g} % of the time, and "
                 + ("ended where it started" if replay["closes"] else "did not end where it started")
                 + f" (largest closure error {max(replay['closure_error']):.3g}, tolerance "
                 f"{replay['goal_tolerance']:g}).")
    comparison = summary["mode_comparison"]
    if comparison["run"]:
        verdict = "changes" if comparison["changes_the_answer"] else "does not change"
        found.append(f"The zone mode {verdict} the answer: in mode {comparison['mode']} the energy-optimal split is "
                     + ", ".join(f"{T:.3f}" for T in comparison["durations_s"])
                     + f" s (predicted {comparison['predicted_energy_J']:.4g} J, "
                     f"{100 * comparison['predicted_energy_change']:+.1f} %; durations moved by up to "
                     f"{100 * comparison['largest_duration_shift']:.1f} %, threshold "
                     f"{100 * comparison['threshold']:g} %).")
    else:
        found.append(f"Mode comparison not run: {comparison['why']}.")
    for point in summary["points"]:
        if point["source"] == "ik":
            found.append(f"Point {point['name']}: IK by {point['ik_choice']}: {point['reason']}.")
    return found


def pareto_csv(run: CellRun) -> str:
    """pareto.csv: every front point of every move (and of the other mode's fronts)."""
    rows = [row for name, front in run.fronts.items() for row in front.rows(name)]
    if run.comparison is not None and run.comparison.fronts:
        rows += [row for name, front in run.comparison.fronts.items() for row in front.rows(name)]
    lines = [",".join(PARETO_COLUMNS)] + [",".join(str(row[c]) if isinstance(row[c], str) else repr(float(row[c]))
                                                   for c in PARETO_COLUMNS) for row in rows]
    return "\n".join(lines) + "\n"


def write_cell(run: CellRun, out: str | Path, *, figures: bool = True) -> dict[str, Any]:
    """Write the cell's files into ``out`` (module docstring); returns cell.json's content."""
    out = Path(out)
    summary = cell_summary(run)
    optimal = run.strategies["energy_optimal"]
    optimal.cycle.law.to_csv(out / "cycle.csv")
    write_joint_trajectory(optimal.cycle.law, out / "cycle.trajectory.yaml")
    for name, law in optimal.laws.items():
        law.to_csv(out / "moves" / f"{name}.csv")
    write_atomically(out / "pareto.csv", pareto_csv(run))
    if figures:
        summary["figures"] = _write_report(run, summary, out)
    write_replay(run.replay, out / "replay", extra={"cycle": "energy_optimal"})
    write_atomically(out / MARKER, json.dumps(summary, indent=1, allow_nan=False) + "\n")
    return summary


def _write_report(run: CellRun, summary: dict[str, Any], out: Path) -> dict[str, Any]:
    """figures/*.png, cycle.gif and report.html; what was drawn and how the GIF was made."""
    from zonetraj.cells.plots import STRATEGY_LABELS, energy_figure, fronts_figure, gantt_figure, tool_path_figure
    from zonetraj.study.document import Block, Bullets, Heading, Image, Paragraph, Table, html_document
    from zonetraj.study.render import Overlay, render_laws

    drawn = {"gantt": gantt_figure(run), "fronts": fronts_figure(run), "energy": energy_figure(run),
             "tool_path": tool_path_figure(run)}
    captions = {"gantt": "The cycle of each strategy: moves, dwells and the wait, with the takt.",
                "fronts": "Each move's energy–time front (points, convex fit, time-optimal square, knee star) and "
                          "the three strategies' moves.",
                "energy": "Energy per move and of the whole cycle, by strategy (the laws' samples).",
                "tool_path": "The tool's path over the energy-optimal cycle (world frame)."}
    images = []
    for name, figure in drawn.items():
        if figure is None:
            continue
        save_png(figure, out / "figures" / f"{name}.png")
        images.append(Image(f"figures/{name}.png", png_bytes(figure), captions[name]))
    overlay = Overlay.of(run.replay, run.zone, "#1f5fbf")
    rendered = render_laws(run.robot, [("energy-optimal cycle", out / "cycle.csv")], out / "cycle.gif",
                           {"energy-optimal cycle": overlay})
    gif = {"written": rendered.path is not None, "how": f"MuJoCo offscreen, MUJOCO_GL={rendered.backend}"
           if rendered.path else None, "why_not": rendered.reason}
    rows = [[STRATEGY_LABELS[name], ", ".join(f"{T:.3f}" for T in s["move_durations_s"]),
             ", ".join(f"{E:.4g}" for E in s["move_energies_J"]), f"{s['cycle_energy_J']:.4g}",
             f"{s['predicted_energy_J']:.4g}", f"{s['idle_s']:.3f}"] for name, s in summary["strategies"].items()]
    table = Table(["strategy", "move durations, s", "move energies, J", "cycle energy, J",
                   "predicted from the fronts, J", "wait, s"], rows)
    blocks: list[Block] = [Heading(f"zonetraj cell: {run.spec.name}", 1), Bullets(sentences(summary)), table,
                           *images[:1],
              Heading("Fronts and strategies"), *images[1:]]
    if rendered.path is not None:
        blocks += [Heading("The cycle in MuJoCo"),
                   Image("cycle.gif", Path(rendered.path).read_bytes(), f"The energy-optimal cycle, rendered by "
                                                                         f"MuJoCo offscreen ({gif['how']}).")]
    else:
        blocks.append(Paragraph(f"No GIF: {rendered.reason}."))
    write_atomically(out / "report.html", html_document(blocks, f"zonetraj cell: {run.spec.name}"))
    return {"png": [f"figures/{name}.png" for name, f in drawn.items() if f is not None], "gif": gif}
