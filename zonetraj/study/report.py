"""The study's report as a document (:mod:`zonetraj.study.document`): what was compared and how,
the verdict, the tables per mode and of inside against each mode, the zone's predictive power,
the figures, the replays' agreement and the failures.

Every number comes from the rows of metrics.csv through :func:`~zonetraj.study.summary.summarize`
(and the study's settings for the inputs); nothing is typed in.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from zonetraj.replay.results import DEFAULT_TORQUE_TOLERANCE
from zonetraj.study.controls import controls_blocks
from zonetraj.study.document import Block, Bullets, Heading, Image, Paragraph, Table
from zonetraj.study.summary import EQUAL_DURATION, Ratio, Spread, StudySummary, percent, verdicts
from zonetraj.zones.controls import ZONE

MODE_MEANINGS = {
    "inside": "minimum energy, every check point inside the zone",
    "free": "minimum energy ignoring the zone: the cheapest of the solve from the straight line, a solve from the "
            "inside plan, and the inside plan itself",
    "outside": "minimum energy pushed out of the zone (outside it from 25 % to 75 % of T; an exact penalty where "
               "the zone cannot be left)",
    "naive": "the straight line in joint space with the cubic rest-to-rest time law, not optimized",
    "line": "the same straight line with its timing optimized for minimum energy",
}
# The energy models (zonetraj.model.energy), as the report names them; P = Στᵢq̇ᵢ, P_cu the copper loss.
ENERGY_MEANINGS = {
    "mechanical": "∫Σ|τᵢq̇ᵢ|dt, motoring and braking both cost",
    "positive": "∫Σmax(τᵢq̇ᵢ, 0)dt, braking free",
    "bus": "∫max(P, 0) − η·max(−P, 0)dt on a shared DC bus recovering η of the net braking power",
    "copper": "∫ΣRᵢ(τᵢ/(k_t,ᵢGᵢ))²dt, the windings' heat",
    "electrical": "copper loss plus mechanical power through the bus, ∫b(P_cu + P)dt",
}
TRACK_CONTROLLER = "computed torque at 10 Hz bandwidth, critically damped (zonetraj.replay.TrackingGains())"


def number(value: float | None, digits: int = 3) -> str:
    """A value with ``digits`` decimals, "—" when missing."""
    return "—" if value is None else f"{value:.{digits}f}"


def spread_cell(spread: Spread | None, digits: int = 3) -> str:
    """"median (q1–q3)", "—" without values."""
    if spread is None or not spread.count:
        return "—"
    return f"{spread.median:.{digits}f} ({spread.q1:.{digits}f}–{spread.q3:.{digits}f})"


def _limits(settings: dict[str, Any]) -> str:
    names = settings["joints"]
    limits = settings["limits"]
    units = {"hinge": ("N·m", "rad/s", "rad/s²"), "slide": ("N", "m/s", "m/s²")}

    def listed(key: str, unit_index: int) -> str:
        return ", ".join(f"{name} {'∞' if value is None else f'{value:g}'} {units[kind][unit_index]}"
                         for name, value, kind in zip(names, limits[key], settings["joint_types"]))

    return (f"Limits (every plan and law): effort {listed('effort', 0)}; velocity {listed('velocity', 1)}; "
            f"acceleration {listed('acceleration', 2)}.")


def _inputs(settings: dict[str, Any], summary: StudySummary, mujoco_version: str) -> list[str]:
    zone = settings["zone"]
    durations = Spread.of(settings["durations_s"])  # None: no duration found
    if "given_s" in settings["duration"]:
        duration = f"T = {settings['duration']['given_s']:g} s for every pair (given)."
    else:
        factor = settings["duration"]["factor_of_shortest_straight_line"]
        duration = (f"Each pair's T = {factor:g} × the shortest duration at which its straight line keeps the limits: "
                    f"median {number(durations.median)} s (IQR {number(durations.q1)}–{number(durations.q3)} s).")
    joints = ", ".join(f"{name} [{low:.4g}, {high:.4g}]" for name, (low, high) in zip(settings["joints"],
                                                                                   settings["bounds"]))
    return [
        f"Arm: `{settings['robot']}` (model sha256 {settings['model_hash'][:12]}…), joints and ranges {joints}.",
        _limits(settings),
        f"Zone: `{zone['combine']}` of the elements' regions at α = {zone['alpha']:g} over "
        f"({', '.join(zone['joints'])}), {percent(zone['fraction'])} of the joint box.",
        f"Pairs: {summary.pairs}, {settings['pairs_source']}.",
        duration,
        f"Energy in the verdict and the tables: the `{summary.energy_model}` model, "
        f"{ENERGY_MEANINGS[summary.energy_model]} (each model under \"The verdict under each energy model\"); "
        + ("no motor data for the arm: the bus with η = 0, no copper or electrical energy."
           if (motors := settings.get("motor_data")) is None
           else f"motor data from {motors['source']}, the bus's η = {motors['regeneration']:g}."),
        "Modes, each planned for the energy ∫Σ|τᵢq̇ᵢ|dt at the pair's T: "
        + "; ".join(f"`{m.mode}` — {MODE_MEANINGS.get(m.mode, m.mode)}" for m in summary.modes) + ".",
        f"Planner: IPOPT on a `{settings['representation']}` motion of {settings['intervals']} intervals.",
        f"Timings: `{EQUAL_DURATION}` (the plan's own motion at T, sampled at 1 ms: these laws are compared by "
        "energy)" + (f" and `{summary.fast_timing}` (time-optimal on each plan's path under the same limits: "
                     "compared by duration; its energies are each at its own duration)" if summary.fast_timing
                     else "") + ".",
        f"Replay: MuJoCo {mujoco_version} on the same MJCF, contacts off: `mj_inverse` at every sample (the model "
        f"check) and a tracking simulation at the model's timestep through its actuators, {TRACK_CONTROLLER}. "
        "Energy, work and effort in every table are MuJoCo's: the applied τ and the simulated q̇.",
    ]


def _mode_table(summary: StudySummary) -> Table:
    fast = summary.fast_timing
    header = ["mode", "pairs", "energy at T, J: median (IQR)", "lowest energy at T", "in zone at T: median"]
    if fast:
        header += [f"{fast} duration, s: median (IQR)", f"shortest {fast}", f"{fast} energy at its own duration, J"]
    header.append("failed rows")
    rows = []
    for m in summary.modes:
        row = [m.mode, str(m.energy_J.count), spread_cell(m.energy_J), str(m.lowest_energy),
               "—" if m.zone_time.median is None else percent(m.zone_time.median)]
        if fast:
            row += [spread_cell(m.fast_duration_s), str(m.shortest), spread_cell(m.fast_energy_J)]
        rows.append(row + [str(m.failed_rows)])
    return Table(header, rows)


def _ratio_table(summary: StudySummary) -> Table:
    fast = summary.fast_timing
    header = ["against", "pairs", "inside used less energy", "as much", "energy ratio inside/mode: median (IQR)"]
    if fast:
        header += [f"inside shorter ({fast})", f"{fast} duration ratio: median (IQR)"]
    durations = {r.against: r for r in summary.duration_ratios}
    rows = []
    for ratio in summary.energy_ratios:
        row = [ratio.against, str(ratio.pairs), str(ratio.wins), str(ratio.ties), spread_cell(ratio.ratio)]
        if fast:
            d = durations[ratio.against]
            row += [f"{d.wins} of {d.pairs}", spread_cell(d.ratio)]
        rows.append(row)
    return Table(header, rows)


def _model_cell(ratio: Ratio) -> str:
    """"wins of pairs, median ratio" (the ratio's pairs named when fewer: the others' energy was ≤ 0)."""
    if not ratio.pairs:
        return "—"
    if not ratio.ratio.count:
        return f"{ratio.wins} of {ratio.pairs}, no ratio"
    rated = f" of {ratio.ratio.count}" if ratio.ratio.count < ratio.pairs else ""
    return f"{ratio.wins} of {ratio.pairs}, {ratio.ratio.median:.3f}{rated}"


def _energy_model_table(summary: StudySummary) -> Table:
    """Per energy model, inside against each of the modes of the model verdicts: wins of pairs and the
    median ratio ("—" where the rows lack the model: no motor data)."""
    against = [r.against for r in summary.energy_models[0].ratios] if summary.energy_models else []
    header = ["energy model", *(f"inside/{m}: wins, median ratio" for m in against)]
    rows = [[f"{v.model} (the report's)" if v.model == summary.energy_model else v.model,
             *(_model_cell(r) for r in v.ratios)]
            for v in summary.energy_models]
    return Table(header, rows)


def _zone_table(summary: StudySummary) -> Table:
    rows = [[m.mode, str(m.zone_time.count), spread_cell(m.zone_time)] for m in summary.modes]
    rows.append(["the zone's share of the joint box", "—", f"{summary.zone_fraction:.3f}"])
    return Table(["motion (equal-duration law)", "pairs", "fraction of time in the zone: median (IQR)"], rows)


def _replay_table(rows: list[dict[str, Any]]) -> Table | None:
    """The laws MuJoCo did not replay cleanly: a model difference beyond replay's tolerance,
    saturated actuators, or an end away from the goal."""
    flagged = [r for r in rows if r["energy_J"] is not None and (r["model_torque_error"] > DEFAULT_TORQUE_TOLERANCE
                                                                 or r["saturation_fraction"] or r["at_goal"] is False)]
    if not flagged:
        return None
    return Table(["pair", "mode", "timing", "max |τ_MuJoCo − τ_law| / limit", "saturated, fraction of the motion",
                  "at goal at rest", "max tracking error"],
                 [[r["pair"], r["mode"], r["timing"], f"{r['model_torque_error']:.2e}",
                   number(r["saturation_fraction"], 4), "yes" if r["at_goal"] else "no",
                   f"{r['max_tracking_error']:.2e}"] for r in flagged])


def failure_table(rows: list[dict[str, Any]], lead: tuple[str, ...] = ("pair",)) -> Table | None:
    """The failed rows: their ``lead`` columns (which motion), mode, timing, stage, status and
    reason; None when none failed."""
    failed = [r for r in rows if r["error"] is not None]
    if not failed:
        return None
    return Table([*lead, "mode", "timing", "stage", "status", "reason"],
                 [[*(str(r[name]) for name in lead), r["mode"], r["timing"], r["failed_stage"],
                   r["solver_status"] or "—", r["error"]] for r in failed])


def report_blocks(settings: dict[str, Any], rows: list[dict[str, Any]], summary: StudySummary,
                  representative: str | None, figures: list[Image], video_note: str | None,
                  mujoco_version: str, sections: Sequence[Block] = ()) -> list[Block]:
    """The report: ``settings`` (:meth:`Study.settings`), ``rows`` (metrics.csv), their
    ``summary``, the ``representative`` pair the per-pair figures show, the ``figures`` (and
    video) in order, ``video_note`` (why there is no video, or None), and further ``sections``
    (e.g. the matched placements) before the failures."""
    blocks: list[Block] = [
        Heading(f"zonetraj study: {settings['robot']}, {summary.pairs} start/goal pairs", 1),
        Paragraph("The claim tested (Krakhmalev & Petreshin 2014): motions planned inside the zone of the inertia "
                  "parameters need less actuator energy than the same motions outside it. Each pair was planned in "
                  "every mode at one common duration, timed, and replayed in MuJoCo; energies are compared only "
                  "between laws of equal duration. Every number below is computed from `metrics.csv`."),
        Heading("Verdict"), Bullets(verdicts(summary)),
        Heading("What was compared, and how"), Bullets(_inputs(settings, summary, mujoco_version)),
        Heading("Per mode"),
        Paragraph("Medians and interquartile ranges over the pairs; \"lowest energy\" and \"shortest\" count the "
                  "pairs each mode won (a tie counts for each mode in it)."),
        _mode_table(summary),
        Heading("Inside against each mode"),
        Paragraph("Per pair, inside's number over the other mode's; pairs where both have it."),
        _ratio_table(summary),
        Heading("The verdict under each energy model"),
        Paragraph("Per pair, inside's energy over the other mode's at equal duration under each energy model "
                  f"({'; '.join(f'`{m}` {meaning}' for m, meaning in ENERGY_MEANINGS.items())}); the copper and "
                  "electrical models need the arm's motor data (zonetraj/models/motors.toml or a table beside the "
                  "model), \"—\" without it."),
        _energy_model_table(summary),
        Heading("The zone's predictive power"),
        Paragraph("If the zone marks where cheap motions run, the free energy optimum, which ignores the zone, should "
                  "spend much more of its time in it than the zone's share of the joint space."),
        _zone_table(summary),
        *controls_blocks(settings, rows, summary.energy_model),
        Heading("Figures"),
    ]
    if representative is not None:
        blocks.append(Paragraph(f"The per-pair figures show pair `{representative}`, the pair whose inside/outside "
                                "energy ratio is nearest the median."))
    blocks += figures
    if video_note:
        blocks.append(Paragraph(video_note))
    blocks.append(Heading("Replay in MuJoCo"))
    blocks.append(Paragraph(
        "Largest |τ_MuJoCo − τ_law| over the effort limit, over every law: "
        f"{'—' if summary.model_torque_error is None else f'{summary.model_torque_error:.2e}'}; largest tracking "
        f"error: {'—' if summary.tracking_error is None else f'{summary.tracking_error:.2e}'} rad or m; laws "
        f"replayed: {summary.replayed}; within {DEFAULT_TORQUE_TOLERANCE:g} of MuJoCo's effort: "
        f"{summary.model_agreeing}; saturated: {summary.saturated}; not at the goal at rest: {summary.off_goal}."
        + (" A law that reaches the end of a joint's range meets MuJoCo's joint-limit constraint there, which "
           "zonetraj's τ leaves out: compare the law's q with the joint ranges."
           if summary.model_agreeing < summary.replayed else "")))
    if (flagged := _replay_table([r for r in rows if (r.get("region") or ZONE) == ZONE])) is not None:
        blocks.append(flagged)
    blocks += sections
    blocks.append(Heading("Failures"))
    failures = failure_table(rows, ("region", "pair") if settings.get("controls") else ("pair",))
    blocks.append(failures if failures is not None else Paragraph("None: every plan, law and replay succeeded."))
    blocks += [Heading("Files"), Bullets([
        "`metrics.csv`: one row per pair × mode × timing (the numbers above); `pairs.csv`: the pairs "
        "(`zonetraj run --pairs-file pairs.csv` runs them again); `study.json`: the settings and this summary; "
        "`timings.json`: wall time by stage (not part of the results).",
        "`pairs/<pair>/<mode>/plan.json`, `path.csv`: each plan; `pairs/<pair>/<mode>/<timing>/law.csv`, `law.json`, "
        "`replay.json`: each law and its replays.",
        "`zone.json`, `figures/`: the zone analysis and the figures of this report."])]
    return blocks
