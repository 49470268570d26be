"""Positions and frames of named sites and bodies, and inverse kinematics for Cartesian endpoints.

Forward kinematics reuses the dynamics' link transforms A_{0,k}(q) (the same frames MuJoCo
uses): a site sits at its fixed offset and orientation in its body's frame, a body's point is
its frame origin. Inverse kinematics solves min ‖p(q) − x‖² (with an orientation R_t also
min ‖p(q) − x‖² + L²·‖R(q) − R_t‖²_F / 2, L = :data:`ORIENTATION_LENGTH_M`: for a small
rotation error θ the second term is ≈ (L·θ)²) inside the joint box from a deterministic set of
starts (the box's middle and a Halton sample) with scipy's bounded least squares, and keeps
every distinct solution; the one nearest the middle of the joint box is chosen
(:func:`zonetraj.zones.prefer_in_zone` chooses by a zone instead). A full orientation needs at
least 6 joints: on fewer the request is refused rather than solved in least squares (a
compromise between position and orientation would put the tool where nobody asked).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import mujoco
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model.mounting import rpy_quaternion
from zonetraj.model.robot import Robot

# A solution reaches the target when it is this close (m); two solutions are the same when no
# joint differs by more than this fraction of its range.
REACH_TOLERANCE_M = 1e-6
DISTINCT_FRACTION = 1e-3
# An orientation is reached within this angle (rad); its error is weighed as a position error of
# that angle times this length (m) in the fit.
ORIENTATION_TOLERANCE_RAD = 1e-6
ORIENTATION_LENGTH_M = 1.0
ORIENTATION_JOINTS = 6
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


def frame_function(robot: Robot, name: str) -> ca.Function:
    """CasADi Function q (n,1) → (p (3,1) in m, R (3,3) the frame's axes in the world,
    ∂p/∂q (3,n), ∂vec(R)/∂q (9,n), vec column-major) of site or body ``name`` (a body's frame
    is its own, a site's is turned by its ``quat`` in its body)."""
    model = robot.mujoco_model()
    site, body, offset = find_point(model, name, robot.name)
    local = np.eye(3).ravel()
    if site >= 0:
        mujoco.mju_quat2Mat(local, model.site_quat[site])
    transform = robot.dynamics.transforms[body - 1]
    p = transform[:3, :3] @ ca.DM(offset) + transform[:3, 3]
    rotation = transform[:3, :3] @ ca.DM(local.reshape(3, 3))
    q = robot.dynamics.q
    kind = "site" if site >= 0 else "body"
    return ca.Function(f"zt_frame_{robot.model_hash[:8]}_{kind}{site if site >= 0 else body}", [q],
                       [p, rotation, ca.jacobian(p, q), ca.jacobian(ca.vec(rotation), q)])


def rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    """(3, 3) the rotation Rz(yaw)·Ry(pitch)·Rx(roll) of ``rpy`` = (roll, pitch, yaw), rad."""
    flat = np.empty(9)
    mujoco.mju_quat2Mat(flat, rpy_quaternion((float(rpy[0]), float(rpy[1]), float(rpy[2]))))
    return flat.reshape(3, 3)


def rotation_angle(chord: float) -> float:
    """The angle (rad) of a rotation error whose ‖R − R_t‖_F is ``chord`` (= 2√2·sin(θ/2))."""
    return 2.0 * float(np.arcsin(min(1.0, chord / (2.0 * np.sqrt(2.0)))))


@dataclass(frozen=True)
class IKResult:
    """The chosen configuration ``q`` (n,), every distinct solution found (k, n), and why it was chosen."""

    q: np.ndarray
    solutions: np.ndarray
    reason: str


def solve_ik(robot: Robot, target: np.ndarray, name: str, rpy: np.ndarray | None = None) -> IKResult:
    """Configurations inside the joint box that put site/body ``name`` at ``target`` (3,), m,
    and, with ``rpy`` (3,) (roll about x, pitch about y, yaw about z, rad: the frame's axes are
    Rz·Ry·Rx of the world's), its frame in that orientation; the one chosen is the nearest to the
    middle of the box (range-normalized distance). Reached means within
    :data:`REACH_TOLERANCE_M` and :data:`ORIENTATION_TOLERANCE_RAD`.

    Raises:
        InputError: the target or rpy is not 3 finite numbers, the name is unknown, an
            orientation is asked of an arm with fewer than 6 joints, or no configuration in the
            box reaches the target (with the position and orientation errors of the nearest fit).
    """
    # Imported here: scipy.stats takes ~1 s to import, and most uses of the model never solve IK.
    from scipy.optimize import least_squares
    from scipy.stats import qmc

    target = np.asarray(target, dtype=float)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise InputError(f"target position {target} must be 3 finite numbers x,y,z in m")
    if rpy is not None:
        rpy = np.asarray(rpy, dtype=float)
        if rpy.shape != (3,) or not np.all(np.isfinite(rpy)):
            raise InputError(f"target orientation {rpy} must be 3 finite numbers roll, pitch, yaw in rad")
        if robot.n < ORIENTATION_JOINTS:
            raise InputError(f"a tool orientation needs at least {ORIENTATION_JOINTS} joints and {robot.name} has "
                             f"{robot.n}: give the position alone, or joint values")
    frame = NumericFunction(frame_function(robot, name))
    # vec(R) is column-major: the target's too, so residual row k compares the same entry.
    wanted = None if rpy is None else rpy_matrix(rpy).ravel(order="F")
    weight = ORIENTATION_LENGTH_M / np.sqrt(2.0)  # ‖R − R_t‖_F ≈ √2·θ for a small θ
    lo, hi = robot.bounds.T
    starts = np.vstack([(lo + hi) / 2, lo + qmc.Halton(d=robot.n, scramble=False).random(2**STARTS_LOG2 + 1)[1:]
                        * (hi - lo)])

    def errors(q: np.ndarray) -> tuple[float, float]:
        """(position error in m, orientation error in rad, 0 without rpy) at q."""
        p, rotation, _, _ = frame(q)
        chord = 0.0 if wanted is None else float(np.linalg.norm(rotation.ravel(order="F") - wanted))
        return float(np.linalg.norm(p - target)), rotation_angle(chord)

    def offset(q: np.ndarray) -> np.ndarray:
        p, rotation, _, _ = frame(q)
        if wanted is None:
            return p - target
        return np.concatenate([p - target, weight * (rotation.ravel(order="F") - wanted)])

    def jacobian(q: np.ndarray) -> np.ndarray:
        _, _, position, turning = frame(q)
        return position if wanted is None else np.vstack([position, weight * turning])

    found: list[np.ndarray] = []
    nearest = (np.inf, starts[0])  # (residual norm, the fit's q) of the nearest fit so far
    for start in starts:
        fit = least_squares(offset, start, jac=jacobian, bounds=(lo, hi), method="trf", xtol=1e-14, ftol=1e-14,
                            gtol=1e-14)
        residual = float(np.linalg.norm(fit.fun))
        if residual < nearest[0]:
            nearest = (residual, fit.x)
        distance, angle = errors(fit.x)
        if (distance <= REACH_TOLERANCE_M and angle <= ORIENTATION_TOLERANCE_RAD
                and not any(np.all(np.abs(fit.x - q) <= DISTINCT_FRACTION * (hi - lo)) for q in found)):
            found.append(np.clip(fit.x, lo, hi))
    if not found:
        q = nearest[1]
        distance, angle = errors(q)
        if rpy is None:
            raise InputError(f"{name!r} cannot reach {target.tolist()} m inside the joint box: the nearest reachable "
                             f"point is {distance:.4g} m away (at q = {np.round(q, 4).tolist()}); move the target")
        raise InputError(f"{name!r} cannot reach {target.tolist()} m with rpy {rpy.tolist()} rad inside the joint box: "
                         f"the nearest fit is {distance:.4g} m and {angle:.4g} rad away (at q = "
                         f"{np.round(q, 4).tolist()}); move or turn the target")
    solutions = np.array(found)
    middle = (lo + hi) / 2
    best = int(np.argmin(np.linalg.norm((solutions - middle) / (hi - lo), axis=1)))
    reached = "" if rpy is None else " (position and orientation)"
    reason = (f"{len(solutions)} solution(s){reached}; no zone given: chose the one nearest the middle of the "
              "joint box")
    return IKResult(q=solutions[best], solutions=solutions, reason=reason)
