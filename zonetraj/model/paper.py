"""The nonzero elements of rpr3's M, S, K as printed in Krakhmalev & Petreshin (2014), §4.

They are kept here as data so that the computed model can confirm or refute each one
(`compare_printed_elements`); where a printed form fails, the candidate correction of method.md
is checked the same way. ρ = q2 + l2 + l3·cos q3 is the point mass's distance from the vertical axis.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from zonetraj.model.robot import Robot
from zonetraj.model.rpr3_generator import RPR3Parameters

Closed = Callable[[np.ndarray, np.ndarray, RPR3Parameters], np.ndarray]


def _rho(q2: np.ndarray, q3: np.ndarray, p: RPR3Parameters) -> np.ndarray:
    return q2 + p.l2 + p.l3 * np.cos(q3)


@dataclass(frozen=True)
class PrintedElement:
    """One element: its name as in the paper (1-based), the printed formula and, for the
    suspected misprints of method.md §4, the candidate correction."""

    name: str
    printed_text: str
    printed: Closed
    corrected_text: str | None = None
    corrected: Closed | None = None

    @property
    def matrix_index(self) -> tuple[str, int, int]:
        return self.name[0].upper(), int(self.name[1]) - 1, int(self.name[2]) - 1


PRINTED_ELEMENTS = (
    PrintedElement("m11", "m1 R1² + m2 (l2²/3 + q2²) + m3 ρ²",
                   lambda q2, q3, p: p.m1 * p.r1**2 + p.m2 * (p.l2**2 / 3 + q2**2) + p.m3 * _rho(q2, q3, p) ** 2),
    PrintedElement("m22", "m2 + m3", lambda q2, q3, p: np.full_like(q2, p.m2 + p.m3)),
    PrintedElement("m23", "−m3 l3 sin q3", lambda q2, q3, p: -p.m3 * p.l3 * np.sin(q3)),
    PrintedElement("m33", "m3 l3²", lambda q2, q3, p: np.full_like(q2, p.m3 * p.l3**2)),
    PrintedElement("s21", "−m2 q2 − m3 (q2 + l2 + l3 sin q3)",
                   lambda q2, q3, p: -p.m2 * q2 - p.m3 * (q2 + p.l2 + p.l3 * np.sin(q3)),
                   "−m2 q2 − m3 ρ", lambda q2, q3, p: -p.m2 * q2 - p.m3 * _rho(q2, q3, p)),
    PrintedElement("s23", "−m3 l3 cos q3", lambda q2, q3, p: -p.m3 * p.l3 * np.cos(q3)),
    PrintedElement("s31", "m3 l3 ρ sin q3", lambda q2, q3, p: p.m3 * p.l3 * _rho(q2, q3, p) * np.sin(q3)),
    PrintedElement("k11", "m2 q2 + m3 l3 ρ", lambda q2, q3, p: p.m2 * q2 + p.m3 * p.l3 * _rho(q2, q3, p),
                   "m2 q2 + m3 ρ", lambda q2, q3, p: p.m2 * q2 + p.m3 * _rho(q2, q3, p)),
    PrintedElement("k12", "−m3 l3 ρ sin q3", lambda q2, q3, p: -p.m3 * p.l3 * _rho(q2, q3, p) * np.sin(q3)),
)

# The point mass carries a 1e-9 kg·m² stand-in inertia (MuJoCo rejects zero): agreement is
# judged to well above that, and far below any printed coefficient.
AGREEMENT_TOLERANCE = 1e-7


@dataclass(frozen=True)
class Verdict:
    element: PrintedElement
    printed_holds: bool
    printed_deviation: float
    corrected_holds: bool | None
    corrected_deviation: float | None


def compare_printed_elements(robot: Robot, params: RPR3Parameters = RPR3Parameters(),
                             samples: int = 2000, seed: int = 0) -> list[Verdict]:
    """Check each printed element (and its correction) against the computed model at random
    configurations of the box: largest absolute deviation and whether it is below tolerance."""
    rng = np.random.default_rng(seed)
    low, high = robot.bounds.T
    q = low + rng.random((samples, robot.n)) * (high - low)
    matrices = dict(zip("MSK", robot.dynamics.matrices(q)[:3]))
    verdicts = []
    for element in PRINTED_ELEMENTS:
        matrix, i, j = element.matrix_index
        computed = matrices[matrix][:, i, j]
        deviation = float(np.abs(computed - element.printed(q[:, 1], q[:, 2], params)).max())
        corrected = None
        if element.corrected is not None:
            corrected = float(np.abs(computed - element.corrected(q[:, 1], q[:, 2], params)).max())
        verdicts.append(Verdict(element, deviation < AGREEMENT_TOLERANCE, deviation,
                                None if corrected is None else corrected < AGREEMENT_TOLERANCE, corrected))
    return verdicts


def printed_nonzero_names() -> set[str]:
    """The elements the paper prints as nonzero, with M's symmetric partners (m32 = m23)."""
    names = {e.name for e in PRINTED_ELEMENTS}
    return names | {f"m{n[2]}{n[1]}" for n in names if n[0] == "m"}
