"""The joints' passive forces, as the effort the actuators must supply against them.

    P(q, q̇, q̈) = B q̇ + Kₛ (q − q_s) + F sgn(q̇, q̈)          (n,), N·m or N

with B the damping, Kₛ the stiffness, q_s the spring reference and F the friction loss of each
joint (:class:`zonetraj.model.robot.Joint`): MuJoCo's ``qfrc_passive`` (damper and spring) with
its sign turned, and dry friction as a Coulomb term.

**Coulomb friction** opposes the motion that follows the instant: F·sgn(q̇ + ε q̈) with
ε = ``FRICTION_LOOKAHEAD_S`` (1 µs). That is F·sgn(q̇) except where a joint stops or turns round
within a microsecond: at rest (q̇ = 0) it is F·sgn(q̈), the friction against the motion the joint
starts (0 when q̈ = 0 too: a joint held at rest needs no friction effort), and a sample that
falls on a reversal (q̇ = 2e-9 m/s, q̈ = −1.9 m/s² in a TOPPRA law) takes the friction of the
motion after it, not the sign of a rounding residue. Every reported number uses this form:
``Dynamics.inverse``, energies, checks and replay. MuJoCo's friction loss is a soft constraint,
F·clamp((q̈ + b q̇)/(R F), −1, 1) (b and R from the joint's ``solreffriction`` and
``solimpfriction``), which is this form with ε = 1/b wherever it saturates; docs/replay.md says
where the two differ.

**Smoothed friction**, only for the planner's NLP, which needs derivatives: F·tanh(q̇ / v_s) with
v_s = ``FRICTION_SMOOTHING_VELOCITY`` (0.01 rad/s or m/s). It is within 1 % of F·sgn(q̇) once
|q̇| > 2.65·v_s, and within 1e-6 beyond 7.3·v_s.
"""

from __future__ import annotations

import itertools

import casadi as ca
import numpy as np

FRICTION_SMOOTHING_VELOCITY = 0.01
FRICTION_LOOKAHEAD_S = 1e-6


def coulomb_friction(frictionloss: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """F·sgn(q̇ + ε q̈), ε = 1 µs (module docstring): frictionloss (n,), qd and qdd (n,) or (N, n)
    → (…, n), N·m or N."""
    return frictionloss * np.sign(np.asarray(qd, dtype=float) + FRICTION_LOOKAHEAD_S * np.asarray(qdd, dtype=float))


def smooth_friction_expr(frictionloss: np.ndarray, qd: ca.SX) -> ca.SX:
    """F·tanh(q̇ / v_s) (n, 1) for the joints with friction loss, 0 elsewhere (exact zeros)."""
    return ca.vertcat(*[f * ca.tanh(qd[i] / FRICTION_SMOOTHING_VELOCITY) if f else ca.SX(0)
                        for i, f in enumerate(frictionloss)])


def linear_passive_expr(damping: np.ndarray, stiffness: np.ndarray, springref: np.ndarray,
                        q: ca.SX, qd: ca.SX) -> ca.SX:
    """B q̇ + Kₛ (q − q_s) (n, 1), adding only nonzero terms (an arm without them keeps its expressions)."""
    terms = []
    for i, (b, k, ref) in enumerate(zip(damping, stiffness, springref)):
        term = ca.SX(0)
        if b:
            term += b * qd[i]
        if k:
            term += k * (q[i] - ref)
        terms.append(term)
    return ca.vertcat(*terms)


def sticking_accelerations(mass: np.ndarray, rhs: np.ndarray, frictionloss: np.ndarray) -> np.ndarray:
    """q̈ (n,) of joints at rest under dry friction: the solution of M q̈ + f = rhs with
    f_i = F_i sgn(q̈_i) where q̈_i ≠ 0 and |f_i| ≤ F_i where q̈_i = 0 (joint i sticks).

    mass (n, n) symmetric positive definite, rhs (n,) the effort left after every other force,
    frictionloss (n,) the friction of the joints at rest (0 for the others). It is the minimizer
    of ½ q̈ᵀMq̈ − rhsᵀq̈ + Σ Fᵢ|q̈ᵢ| (strictly convex, so unique); found by trying each joint's
    three states (sliding either way, sticking), the likeliest first.
    """
    frictional = np.flatnonzero(frictionloss)
    free = np.linalg.solve(mass, rhs)
    first = np.sign(free[frictional])
    for states in itertools.chain([tuple(first)], itertools.product((1.0, -1.0, 0.0), repeat=len(frictional))):
        sliding = np.ones(len(rhs), dtype=bool)
        force = np.zeros(len(rhs))
        for joint, state in zip(frictional, states):
            sliding[joint] = state != 0
            force[joint] = frictionloss[joint] * state
        qdd = np.zeros(len(rhs))
        qdd[sliding] = np.linalg.solve(mass[np.ix_(sliding, sliding)], (rhs - force)[sliding])
        held = rhs - mass @ qdd  # the friction the sticking joints need
        slides_as_assumed = all(state == 0 or np.sign(qdd[j]) == state for j, state in zip(frictional, states))
        sticks_within = all(state != 0 or abs(held[j]) <= frictionloss[j] * (1 + 1e-12)
                            for j, state in zip(frictional, states))
        if slides_as_assumed and sticks_within:
            return qdd
    raise ArithmeticError("no stick/slip state solves the dry-friction problem (is M positive definite?)")
