"""``zonetraj run [MODEL] [--pairs N] [--seed S] [--pairs-file F] [--out DIR] …``: the study on an
arm (default: the paper's rpr3).

1. the zone analysis → DIR/zone.json, DIR/figures/;
2. the start/goal pairs: N drawn inside the zone from the seed, read from a CSV file, or the one
   pair of --start/--goal;
3. for each pair, every mode planned for minimum energy at the pair's duration, each plan timed
   (its own equal-duration law and a time-optimal one) and each law replayed in MuJoCo, with a
   progress bar on stderr over every stage (pairs × modes × plan, laws, replays) naming the
   stage in progress, the library's log lines on their own lines above it;
4. DIR/pairs/, metrics.csv, pairs.csv, study.json, the report (report.md, report.html), with
   --render a GIF; the verdict on stdout (by the energy model of --energy; metrics.csv has every
   model's); DIR/timings.json, the wall time by stage;
5. with --placements N, N motions each placed in the zone and in its complement and planned free
   (zonetraj.study.placements) → DIR/placements.csv, figures/placements.png, a report section.

Exit status 1 when a step of the study failed (the report lists it), 2 for bad input.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from zonetraj._core.clock import StageClock
from zonetraj._core.files import output_folder, write_atomically
from zonetraj.cli.args import (
    add_model,
    add_ruckig_tolerance,
    add_solve_caps,
    add_transcription,
    controls_list,
    duration,
    finite_float,
    integer_from,
    parse_configuration,
    robot_of,
    solver_options,
    transcription_of,
)
from zonetraj.errors import InputError
from zonetraj.laws import TIMINGS
from zonetraj.model import ENERGY_MODELS, Robot, require_motor_data
from zonetraj.planning import MODES
from zonetraj.study import (
    DEFAULT_PAIRS,
    DEFAULT_SEED,
    LONG_ARM_JOINTS,
    LONG_ARM_PAIRS,
    Pair,
    StageTimes,
    StudyObserver,
    StudyOptions,
    StudyStage,
    default_endpoints,
    default_pair_count,
    draw_pairs,
    drawn_source,
    pair_names,
    read_pairs,
    stage_label,
)
from zonetraj.zones import (
    COMBINATIONS,
    DEFAULT_ALPHA,
    DEFAULT_COMBINE,
    DEFAULT_GRID,
    SELECTIONS,
    Zone,
    ZoneOptions,
    analyze,
)
from zonetraj.zones.controls import CONTROLS, DEFAULT_CONTROLS, parse_controls
from zonetraj.zones.outputs import write_analysis

if TYPE_CHECKING:
    from tqdm import tqdm

    from zonetraj.study import Block, ControlPairs, MatchedMotion, PlacementStudy
    from zonetraj.zones import ZoneAnalysis

STUDY_FILE = "study.json"  # what marks a folder as an earlier run's output, which a run may replace


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser, default='rpr3')
    parser.add_argument("--out", type=Path, default=Path("zonetraj-run"),
                        help="output directory (default: zonetraj-run)")
    parser.add_argument("--pairs", type=integer_from(1),
                        help=f"start/goal pairs drawn inside the zone (default {DEFAULT_PAIRS}; "
                             f"{LONG_ARM_PAIRS} on arms of {LONG_ARM_JOINTS} or more joints)")
    parser.add_argument("--seed", type=integer_from(0),
                        help=f"the seed the pairs are drawn from (default {DEFAULT_SEED})")
    parser.add_argument("--pairs-file", type=Path, help="a CSV of pairs instead: columns start,goal (optionally "
                                                        'pair), each cell q1,…,qn in quotes, e.g. "0.1,0.2,0.3"')
    parser.add_argument("--start", help="one pair instead: its start q1,…,qn (default: 25%% of each range, moved "
                                        "into the zone)")
    parser.add_argument("--goal", help="one pair instead: its goal q1,…,qn (default: 75%% of each range, moved into "
                                       "the zone)")
    level = parser.add_mutually_exclusive_group()
    level.add_argument("--alpha", type=finite_float, help=f"zone level (default {DEFAULT_ALPHA})")
    level.add_argument("--share", type=finite_float, help="the zone's share of the workspace instead of a level")
    parser.add_argument("--combine", choices=COMBINATIONS,
                        help=f"how the elements' regions combine (default {DEFAULT_COMBINE})")
    parser.add_argument("--elements", choices=SELECTIONS, default="auto",
                        help="the elements that make the zone (default auto: see zonetraj analyze --help)")
    parser.add_argument("--grid", type=int, default=DEFAULT_GRID,
                        help=f"zone grid points per joint (default {DEFAULT_GRID})")
    parser.add_argument("--controls", type=controls_list,
                        help=f"the control regions the same study runs in, each with its own drawn pairs: a list of "
                             f"{', '.join(CONTROLS)} (random<N>: N random regions), or none (default "
                             f"{DEFAULT_CONTROLS} with drawn pairs, none with --pairs-file or --start/--goal)")
    parser.add_argument("--duration", type=duration,
                        help="one duration T for every pair, s (default: each pair's own, 2× its straight line's "
                             "shortest feasible T)")
    add_transcription(parser)
    add_solve_caps(parser)
    parser.add_argument("--timing", choices=TIMINGS, default="toppra",
                        help="the time-optimal retiming compared by duration, beside every plan's own equal-duration "
                             "law (nlp) compared by energy (default toppra; nlp: only the plans' own laws)")
    add_ruckig_tolerance(parser)
    parser.add_argument("--energy", choices=ENERGY_MODELS, default="mechanical",
                        help="the energy model of the verdict and the tables (default mechanical ∫Σ|τq̇|; positive, "
                             "bus, copper, electrical: docs/study.md, \"Energy models\"; copper and electrical need "
                             "the arm's motor data)")
    # Off by default: N motions add 6N free plans (rpr3: about 8 s each on the 2-core machine of
    # docs/study.md, several times the study's default 15 pairs at N = 12; minutes each on long arms).
    parser.add_argument("--placements", type=integer_from(0), default=0, metavar="N",
                        help="also N matched placements: N motions Δq drawn from the seed, each placed 3 times in the "
                             "zone and 3 in its complement and planned free at one T → placements.csv and a report "
                             "section (default 0: none; 6N plans)")
    parser.add_argument("--render", action="store_true", help="a GIF of the arm following the inside and the outside "
                                                              "law of the report's pair (needs an OpenGL backend)")
    parser.add_argument("--all-figures", action="store_true",
                        help="plan.png and law.png beside every plan and law (about 1 s a mode; default: none, the "
                             "report has the figures)")
    parser.set_defaults(handler=handle)


def pairs_option(args: argparse.Namespace, robot: Robot) -> Callable[[Zone], tuple[list[Pair], str]]:
    """Check the pair options against ``robot`` (before the analysis, so bad input fails fast) and
    return what gives the pairs, with how they were chosen (for the report), once the zone is known."""
    one_pair = args.start is not None or args.goal is not None
    if sum([one_pair, args.pairs_file is not None, args.pairs is not None or args.seed is not None]) > 1:
        raise InputError("choose the pairs one way: --pairs N/--seed S (drawn in the zone), --pairs-file F, or "
                         "--start Q/--goal Q (one pair)")
    if args.pairs_file is not None:
        pairs = read_pairs(args.pairs_file, robot)
        return lambda zone: (pairs, f"read from {args.pairs_file}")
    if one_pair:
        start = parse_configuration(args.start, robot, "--start") if args.start else None
        goal = parse_configuration(args.goal, robot, "--goal") if args.goal else None

        def given(zone: Zone) -> tuple[list[Pair], str]:
            if start is not None and goal is not None:
                return [Pair(pair_names(1)[0], start, goal)], "given by --start and --goal"
            default_start, default_goal = default_endpoints(robot, zone)
            return ([Pair(pair_names(1)[0], default_start if start is None else start,
                          default_goal if goal is None else goal)], "given by --start or --goal, the other the default")
        return given
    count, seed = drawn_count_and_seed(args, robot)
    return lambda zone: (draw_pairs(robot, zone, count, seed), drawn_source(seed))


def drawn_count_and_seed(args: argparse.Namespace, robot: Robot) -> tuple[int, int]:
    """How many pairs are drawn in the zone (and in each control region), and from which seed."""
    return (default_pair_count(robot.n) if args.pairs is None else args.pairs,
            DEFAULT_SEED if args.seed is None else args.seed)


def controls_option(args: argparse.Namespace) -> tuple[str, ...]:
    """The control regions of ``args``: --controls, by default complement and one random region
    with drawn pairs and none with given pairs (a control needs pairs drawn in it)."""
    given = args.pairs_file is not None or args.start is not None or args.goal is not None
    if args.controls is None:
        return () if given else parse_controls(DEFAULT_CONTROLS)
    if args.controls and given:
        raise InputError("--controls draws pairs in each control region, so it needs drawn pairs: drop "
                         "--pairs-file/--start/--goal, or give --controls none")
    return args.controls


def _controls(args: argparse.Namespace, robot: Robot, analysis: ZoneAnalysis, out: Path,
              say: Callable[[str], None]) -> list[ControlPairs]:
    """The control regions of ``args.controls`` with their drawn pairs, each region's zone.json
    written to OUT/regions/<name>/."""
    from zonetraj.study import draw_control_pairs
    from zonetraj.zones.controls import control_regions

    if not args.controls:
        return []
    count, seed = drawn_count_and_seed(args, robot)
    say(f"control regions: {', '.join(args.controls)}")
    regions = control_regions(robot, analysis.zone, args.controls, analysis.grid, seed)
    for region in regions:
        write_analysis(dataclasses.replace(analysis, zone=region.zone, selection=region.built),
                       out / "regions" / region.name, figures=False)
    return draw_control_pairs(robot, regions, count, seed)


class BarObserver(StudyObserver):
    """A tqdm bar over the study's stages: its label names the stage in progress ("p03 inside:
    planning"), it ticks as each stage ends, and skips the stages a failure makes moot."""

    def __init__(self, bar: tqdm) -> None:
        self.bar = bar

    def started(self, total: int) -> None:
        self.bar.reset(total=total)

    def stage_started(self, pair: str | None, mode: str | None, stage: StudyStage) -> None:
        self.bar.set_description_str(f"{stage_label(pair, mode)}: {stage}")  # redraws now

    def stage_finished(self, pair: str | None, mode: str | None, stage: StudyStage, seconds: float) -> None:
        self.bar.update(1)

    def skipped(self, pair: str | None, mode: str | None, count: int) -> None:
        self.bar.update(count)

    def finished(self) -> None:
        self.bar.set_description_str("study")


def handle(args: argparse.Namespace) -> int:
    # Everything the options name is checked before the analysis, so bad input writes nothing.
    robot = robot_of(args)
    require_motor_data(robot, args.energy)
    choose_pairs = pairs_option(args, robot)
    args.controls = controls_option(args)
    options = StudyOptions(timings=tuple(dict.fromkeys(("nlp", args.timing))), transcription=transcription_of(args),
                           solver=solver_options(args), duration_s=args.duration,
                           ruckig_tolerance=args.ruckig_tolerance)
    with output_folder(args.out, "--out", STUDY_FILE) as out:
        status = _study(args, robot, choose_pairs, options, out)
    print(f"wrote {args.out}/: report.html, report.md, metrics.csv, {'placements.csv, ' if args.placements else ''}"
          "pairs.csv, study.json, timings.json, pairs/, zone.json, figures/")
    return status


def _study(args: argparse.Namespace, robot: Robot, choose_pairs: Callable[[Zone], tuple[list[Pair], str]],
           options: StudyOptions, out: Path) -> int:
    """The study of ``args`` with ``options`` written into the folder ``out``; its exit status."""
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    # The study's stages (toppra, MuJoCo replay) and its figures' matplotlib load only now,
    # after every argument was checked.
    from zonetraj.study import (
        control_verdicts,
        draw_motions,
        region_effects,
        run_study,
        summarize,
        verdicts,
        write_study,
    )

    def say(message: str) -> None:
        tqdm.write(f"run: {message}", file=sys.stderr)

    started = time.perf_counter()
    clock = StageClock()
    with clock.stage("analysis"):
        analysis = analyze(robot, ZoneOptions(alpha=args.alpha, share=args.share, combine=args.combine,
                                              elements=args.elements, grid=args.grid), progress=say)
        write_analysis(analysis, out, progress=say)
        print(analysis.summary())
        pairs, source = choose_pairs(analysis.zone)
        controls = _controls(args, robot, analysis, out, say)
        seed = DEFAULT_SEED if args.seed is None else args.seed
        motions = draw_motions(robot, analysis.zone, args.placements, seed) if args.placements else []
    print(f"{len(pairs)} pairs, {source}; modes {', '.join(MODES)}; timings {', '.join(options.timings)}"
          + "".join(f"; {len(c.pairs)} pairs in the control {c.region.name} ({c.region.built})" for c in controls))
    # The library's notices (compiling, …) go through tqdm.write, each on its own line above the bar.
    with (tqdm(desc="study", unit="stage", file=sys.stderr, dynamic_ncols=True) as bar,
          logging_redirect_tqdm(loggers=[logging.getLogger("zonetraj")])):
        study = run_study(robot, analysis.zone, pairs, pairs_source=source, options=options,
                          observers=(BarObserver(bar), StageTimes(clock)), controls=controls)
    placements: PlacementStudy | None = None
    sections: list[Block] = []
    if motions:
        placements, sections = _placements(robot, analysis.zone, motions, seed, options, out, clock)
    write_study(study, out, all_figures=args.all_figures, render=args.render, progress=say, clock=clock,
                energy=args.energy, sections=sections)
    for sentence in verdicts(summarize(study.rows(), analysis.zone.fraction, args.energy)):
        print(f"- {sentence}")
    for sentence in control_verdicts(region_effects(study.rows(), study.settings(), args.energy)) if controls else ():
        print(f"- controls: {sentence}")
    wall = time.perf_counter() - started
    write_atomically(out / "timings.json", json.dumps({"stages_s": clock.seconds, "total_s": wall}, indent=1)
                     + "\n")
    print("wall time by stage: " + ", ".join(f"{name} {seconds:.1f} s" for name, seconds in clock.seconds.items())
          + f"; total {wall:.1f} s", file=sys.stderr)
    return 1 if study.failures or (placements is not None and placements.failures) else 0


def _placements(robot: Robot, zone: Zone, motions: list[MatchedMotion], seed: int, options: StudyOptions, out: Path,
                clock: StageClock) -> tuple[PlacementStudy, list[Block]]:
    """The matched placements of ``motions`` planned with ``options`` (a bar over the plans),
    placements.csv and its figure written into ``out``; the study and the report's section."""
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    from zonetraj.study import run_placements, write_placements

    total = sum(len(m.placements) for m in motions)
    with (clock.stage("placements"), tqdm(total=total, desc="placements", unit="plan", file=sys.stderr,
                                          dynamic_ncols=True) as bar,
          logging_redirect_tqdm(loggers=[logging.getLogger("zonetraj")])):
        def told(label: str) -> None:  # before each plan: the bar counts the plans started
            bar.set_description_str(f"placements: {label}")
            bar.update(1)

        placements = run_placements(robot, zone, motions, seed=seed, options=options, progress=told)
        bar.update(total - bar.n)  # the plans a failed duration skipped
        _, sections = write_placements(placements, out)
    return placements, sections
