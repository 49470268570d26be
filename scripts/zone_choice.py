"""Which zone to default to on long arms: selectivity and effort relevance of candidate zones.

    python scripts/zone_choice.py [ARM ...]      (default: rpr3 ur5 ur10 kinova panda xarm7)

For each arm, the element extrema once (``zonetraj.analyze``), then candidate zones built from
them: the paper's union of every varying element at α = 0.1 and 0.01, the mean score of every
element, and the union and mean score of M's varying diagonal elements — each at its usual level
and at the level that leaves 30 % of the box inside (``AUTO_SHARE``, as the default does). Each is measured by

- its share of the joint box (the zone's own grid or Sobol sample);
- how well it ranks motions by effort: 200 seeded straight rest-to-rest motions of equal
  range-normalized length (40 % of the box's diagonal scale), quintic timing over T = 2 s, their
  actuator energy ∫Σ|τq̇|dt from the inverse dynamics; ρ is Spearman's rank correlation between a
  motion's mean zone score and its energy (> 0: lower score, less energy — the zone's claim);
- the median energy of the motions that run ≥ 90 % inside against those ≤ 10 % inside.

Straight motions are the simplest fair probe: each candidate sees the same motions, and nothing
is planned for one zone and not another. The named arms need ``pip install "zonetraj[arms]"``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.stats import spearmanr

from zonetraj import load_robot
from zonetraj.model import mechanical_energy_J
from zonetraj.zones import AUTO_SHARE, ZoneOptions, analyze, build_zone, list_elements

ARMS = ("rpr3", "ur5", "ur10", "kinova", "panda", "xarm7")
MOTIONS, LENGTH, DURATION_S, SAMPLES, SEED = 200, 0.2, 2.0, 101, 0


def straight_motions(robot) -> tuple[np.ndarray, np.ndarray]:
    """(paths (MOTIONS, SAMPLES, n), energies (MOTIONS,) J) of seeded equal-length straight motions."""
    rng = np.random.default_rng(SEED)
    lo, hi = robot.bounds.T
    width = hi - lo
    ends = []
    while len(ends) < MOTIONS:
        middle = lo + rng.random(robot.n) * width
        direction = rng.normal(size=robot.n)
        direction /= np.linalg.norm(direction)
        a, b = middle - LENGTH * width * direction, middle + LENGTH * width * direction
        if np.all((lo <= a) & (a <= hi) & (lo <= b) & (b <= hi)):
            ends.append((a, b))
    t = np.linspace(0.0, DURATION_S, SAMPLES)
    s = t / DURATION_S
    p = 10 * s**3 - 15 * s**4 + 6 * s**5
    pd = (30 * s**2 - 60 * s**3 + 30 * s**4) / DURATION_S
    pdd = (60 * s - 180 * s**2 + 120 * s**3) / DURATION_S**2
    paths, energies = [], []
    for a, b in ends:
        q, qd, qdd = a + p[:, None] * (b - a), pd[:, None] * (b - a), pdd[:, None] * (b - a)
        paths.append(q)
        energies.append(mechanical_energy_J(t, robot.dynamics.inverse(q, qd, qdd), qd))
    return np.array(paths), np.array(energies)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arms", nargs="*", default=ARMS)
    arms = parser.parse_args().arms
    print(f"{'arm':<8}{'candidate':<24}{'terms':>6}{'alpha':>9}{'share':>8}{'rho':>7}{'E in/out':>10}"
          "  (in/out motions)")
    for arm in arms:
        robot = load_robot(arm)
        started = time.perf_counter()
        analysis = analyze(robot, ZoneOptions(elements="all"))  # the extrema; every candidate reuses them
        analysed = time.perf_counter() - started
        varying = [e for e in list_elements(robot.dynamics) if not e.constant]
        reports = {r.name: r for r in analysis.elements}
        diagonal = [e for e in varying if e.matrix == "M" and e.index[0] == e.index[1]]
        candidates = {"union all": (varying, "union", [0.1, 0.01]), "score all": (varying, "score", [0.3]),
                      "union M diagonal": (diagonal, "union", [0.1]), "score M diagonal": (diagonal, "score", [0.3])}
        paths, energies = straight_motions(robot)
        flat = paths.reshape(-1, robot.n)
        for label, (elements, combine, levels) in candidates.items():
            if not elements:
                continue
            chosen = [reports[e.name] for e in elements]
            zones = [build_zone(robot, elements, chosen, alpha, combine, 101) for alpha in levels]
            zones.append(build_zone(robot, elements, chosen, None, combine, 101, share=AUTO_SHARE))
            for zone in zones:
                score = np.asarray(zone.score(flat)).reshape(MOTIONS, SAMPLES).mean(axis=1)
                inside = np.asarray(zone.contains(flat)).reshape(MOTIONS, SAMPLES).mean(axis=1)
                rho = spearmanr(score, energies).statistic
                ins, outs = energies[inside >= 0.9], energies[inside <= 0.1]
                ratio = f"{np.median(ins) / np.median(outs):.2f}" if len(ins) >= 5 and len(outs) >= 5 else "-"
                print(f"{arm:<8}{label:<24}{len(elements):>6}{zone.alpha:>9.4f}{100 * zone.fraction:>7.1f}%"
                      f"{rho:>+7.2f}{ratio:>10}  ({len(ins)}/{len(outs)})")
        print(f"{arm:<8}(analysis {analysed:.0f} s; straight-motion energy median {np.median(energies):.3g} J)",
              flush=True)


if __name__ == "__main__":
    main()
