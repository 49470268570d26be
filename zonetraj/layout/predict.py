"""Does the zone predict good layouts? Over the planned candidates, each predictor's Spearman
rank correlation with the planned cycle energy and a seeded bootstrap interval of it; and a
screening: plan only the zone predictor's top k, how much planning that saves and how far its
best lies above the full search's best."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

PREDICTORS = ("zone_share", "zone_score", "inertia")
RESAMPLES = 2000
LEVEL = 0.9


@dataclass(frozen=True)
class Correlation:
    """Spearman's ρ of a predictor with the energy over ``count`` candidates, and the bootstrap
    ``level`` interval [lo, hi] (percentiles of ``resamples`` resampled ρ's; None when fewer
    than 3 candidates, or the predictor or the energy is constant)."""

    predictor: str
    count: int
    rho: float | None
    lo: float | None
    hi: float | None
    level: float = LEVEL
    resamples: int = RESAMPLES

    def to_dict(self) -> dict[str, Any]:
        return {"predictor": self.predictor, "count": self.count, "rho": self.rho, "lo": self.lo, "hi": self.hi,
                "level": self.level, "resamples": self.resamples}


def spearman_interval(x: np.ndarray, y: np.ndarray, seed: int, *, resamples: int = RESAMPLES,
                      level: float = LEVEL) -> tuple[float | None, float | None, float | None]:
    """Spearman's ρ of ``x`` and ``y`` (k,) and its bootstrap interval at ``level`` (pairs
    resampled with replacement, ``resamples`` times, rng seeded by ``seed``; resamples whose ρ
    is undefined, a constant side, are left out). (None, None, None) when ρ is undefined."""
    from scipy.stats import rankdata, spearmanr

    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None, None, None
    rho = float(spearmanr(x, y).statistic)
    rng = np.random.default_rng(seed)
    draws = rng.integers(0, len(x), size=(resamples, len(x)))
    # Spearman's ρ of each resample: Pearson's r of its ranks (ties averaged, as spearmanr does).
    rx, ry = (rankdata(v[draws], axis=1) for v in (x, y))
    rx, ry = rx - rx.mean(axis=1, keepdims=True), ry - ry.mean(axis=1, keepdims=True)
    spread = np.sqrt(np.sum(rx ** 2, axis=1) * np.sum(ry ** 2, axis=1))
    kept = spread > 0
    rhos = np.sum(rx * ry, axis=1)[kept] / spread[kept]
    lo, hi = np.percentile(rhos, [50 * (1 - level), 50 * (1 + level)])
    return rho, float(lo), float(hi)


def planned_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows with a planned cycle energy."""
    return [r for r in rows if r["cycle_energy_J"] is not None]


def correlations(rows: list[dict[str, Any]], seed: int) -> list[Correlation]:
    """Each of :data:`PREDICTORS` against the cycle energy over the planned rows."""
    planned = planned_rows(rows)
    energy = np.array([r["cycle_energy_J"] for r in planned])
    found = []
    for name in PREDICTORS:
        rho, lo, hi = spearman_interval(np.array([r[name] for r in planned]), energy, seed)
        found.append(Correlation(name, len(planned), rho, lo, hi))
    return found


def zone_rank(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``rows`` best first by the zone predictor: the share in the zone, highest first, ties by
    the mean zone score, lowest first."""
    return sorted(rows, key=lambda r: (-r["zone_share"], r["zone_score"]))


def screening(rows: list[dict[str, Any]], top: int | None) -> dict[str, Any] | None:
    """Planning only the zone predictor's top ``top`` (default a quarter, at least 1) of the
    planned grid candidates: the plans saved (share) and the best energy among them against the
    best of all of them (J and relative gap). None without planned grid candidates."""
    grid = planned_rows([r for r in rows if r["on_grid"]])
    if not grid:
        return None
    k = min(top if top is not None else max(1, len(grid) // 4), len(grid))
    screened = min(r["cycle_energy_J"] for r in zone_rank(grid)[:k])
    best = min(r["cycle_energy_J"] for r in grid)
    return {"top": k, "of": len(grid), "saved_share": 1 - k / len(grid), "screened_best_J": screened,
            "full_best_J": best, "gap_share": (screened - best) / best}
