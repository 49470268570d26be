"""Positions of named sites and bodies, and inverse kinematics for Cartesian endpoints.

Forward kinematics reuses the dynamics' link transforms A_{0,k}(q) (the same frames MuJoCo
uses): a site sits at its fixed offset in its body's frame, a body's point is its frame origin.
Inverse kinematics solves min ‖p(q) − x‖² inside the joint box from a deterministic set of
starts (the box's middle and a Halton sample) with scipy's bounded least squares, and keeps
every distinct solution; the one nearest the middle of the joint box is chosen
(:func:`zonetraj.zones.prefer_in_zone` chooses by a zone instead).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import mujoco
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model.robot import Robot

# A solution reaches the target when it is this close (m); two solutions are the same when no
# joint differs by more than this fraction of its range.
REACH_TOLERANCE_M = 1e-6
DISTINCT_FRACTION = 1e-3
STARTS_LOG2 = 6


def find_point(model: mujoco.MjModel, name: str, arm: str) -> tuple[int, int, np.ndarray]:
    """(site id or −1, MuJoCo body id, offset (3,) in m in that body's frame) of the site or
    body ``name`` of ``model`` (the model of the arm named ``arm``).

    Raises:
        InputError: ``name`` is neither a site nor a body other than the world (the message
            lists them).
    """
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if site >= 0:
        return site, int(model.site_bodyid[site]), model.site_pos[site].copy()
    if body >= 1:
        return -1, body, np.zeros(3)
    sites = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, i) for i in range(model.nsite)]
    bodies = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(1, model.nbody)]
    raise InputError(f"{name!r} is neither a site nor a moving body of {arm}: use one of the sites {sites} or "
                     f"bodies {bodies}")


def point_function(robot: Robot, name: str) -> ca.Function:
    """CasADi Function q (n,1) → (p (3,1) in m, ∂p/∂q (3,n)) of site or body ``name``."""
    site, body, offset = find_point(robot.mujoco_model(), name, robot.name)
    dyn = robot.dynamics
    transform = dyn.transforms[body - 1]  # links are MuJoCo's bodies 1… in order
    p = transform[:3, :3] @ ca.DM(offset) + transform[:3, 3]
    # A name unique per model and point: compiled functions of one name would share one symbol.
    kind = "site" if site >= 0 else "body"
    return ca.Function(f"zt_point_{robot.model_hash[:8]}_{kind}{site if site >= 0 else body}", [dyn.q],
                       [p, ca.jacobian(p, dyn.q)])


@dataclass(frozen=True)
class IKResult:
    """The chosen configuration ``q`` (n,), every distinct solution found (k, n), and why it was chosen."""

    q: np.ndarray
    solutions: np.ndarray
    reason: str


def solve_ik(robot: Robot, target: np.ndarray, name: str) -> IKResult:
    """Configurations inside the joint box that put site/body ``name`` at ``target`` (3,), m;
    the one chosen is the nearest to the middle of the box (range-normalized distance).

    Raises:
        InputError: the target is not 3 finite numbers, the name is unknown, or no
            configuration in the box reaches the target (with the distance of the nearest).
    """
    # Imported here: scipy.stats takes ~1 s to import, and most uses of the model never solve IK.
    from scipy.optimize import least_squares
    from scipy.stats import qmc

    target = np.asarray(target, dtype=float)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise InputError(f"target position {target} must be 3 finite numbers x,y,z in m")
    point = NumericFunction(point_function(robot, name))
    lo, hi = robot.bounds.T
    starts = np.vstack([(lo + hi) / 2, lo + qmc.Halton(d=robot.n, scramble=False).random(2**STARTS_LOG2 + 1)[1:]
                        * (hi - lo)])

    def offset(q: np.ndarray) -> np.ndarray:
        return point(q)[0] - target

    def jacobian(q: np.ndarray) -> np.ndarray:
        return point(q)[1]

    found: list[np.ndarray] = []
    nearest = (np.inf, starts[0])  # (distance, the fit's q) of the nearest fit so far
    for start in starts:
        fit = least_squares(offset, start, jac=jacobian, bounds=(lo, hi), method="trf", xtol=1e-14, ftol=1e-14,
                            gtol=1e-14)
        distance = float(np.linalg.norm(fit.fun))
        if distance < nearest[0]:
            nearest = (distance, fit.x)
        if distance <= REACH_TOLERANCE_M and not any(np.all(np.abs(fit.x - q) <= DISTINCT_FRACTION * (hi - lo))
                                                     for q in found):
            found.append(np.clip(fit.x, lo, hi))
    if not found:
        distance, q = nearest
        raise InputError(f"{name!r} cannot reach {target.tolist()} m inside the joint box: the nearest reachable "
                         f"point is {distance:.4g} m away (at q = {np.round(q, 4).tolist()}); move the target")
    solutions = np.array(found)
    middle = (lo + hi) / 2
    best = int(np.argmin(np.linalg.norm((solutions - middle) / (hi - lo), axis=1)))
    reason = f"{len(solutions)} solution(s); no zone given: chose the one nearest the middle of the joint box"
    return IKResult(q=solutions[best], solutions=solutions, reason=reason)
