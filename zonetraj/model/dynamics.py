"""The Lagrange–Euler model of a serial arm from 4×4 transforms and pseudo-inertias.

    τ = M(q) q̈ + S(q) {q̇²} + 2 K(q) {q̇ᵢ q̇ⱼ}_{i<j} + G(q)                (method.md eq. 1)

with, summed over the links k (A = A_{0,k}(q), H = H_k, method.md eqs. 2–4):

    m_ij = Σ_k tr(∂A/∂q_i · H · ∂Aᵀ/∂q_j)
    s_ij = Σ_k tr(∂A/∂q_i · H · ∂²Aᵀ/∂q_j²)
    k_ih = Σ_k tr(∂A/∂q_i · H · ∂²Aᵀ/∂q_j∂q_l),   h ↔ (j, l), j < l, in the order (1,2), (1,3), …
    G_i  = −Σ_k m_k gᵀ ∂A/∂q_i c̄_k                   (minus the generalized gravity force Q_G)

M also holds the joints' armature on its diagonal, as MuJoCo's ``mj_fullM`` does (the armature
is the inertia of what the joint drives besides the links: rotors seen through their gears).
The actuators must also overcome the passive forces P(q, q̇, q̈) (:mod:`zonetraj.model.passive`):

    τ = M q̈ + S {q̇²} + 2K {q̇ᵢq̇ⱼ} + G + B q̇ + Kₛ (q − q_s) + F sgn(q̇ + ε q̈)

Everything is a CasADi SX expression in q, so structurally zero elements are exact zeros and
the same expressions serve the zone analysis and the planner's NLP. ``inverse`` contracts the
same traces with the accelerations first, τ_i = Σ_k tr(∂A/∂q_i · H · Äᵀ) + G_i with
Ä = d²A/dt² (forward-mode AD), which is O(n²) per link instead of the O(n³) of assembling M, S
and K — equal to them up to rounding, as the tests check.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
from typing import Literal

import casadi as ca
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj.model.passive import coulomb_friction, linear_passive_expr, smooth_friction_expr, sticking_accelerations
from zonetraj.model.robot import Joint, Robot

# Identity testing: an element is taken not to depend on q_s when it does not contain q_s at all
# (CasADi's sparsity of ∂e/∂q, exact) or when |∂e/∂q_s|·(width of q_s's sample box) stays below
# this fraction of its matrix's scale at every sample (an analytic function whose partial
# vanishes at random points of a box is independent of that coordinate everywhere, with
# probability 1). The sample box is the arm's own scale, not the joint range: hinges over one
# period about ref (the elements are trigonometric polynomials in hinge angles), slides over
# ref ± the chain's length. So the decision, and the folded expressions, are the same for any
# range (a range of ±1e10 m once made a 1e20 scale that swallowed M22 = 4).
_IDENTITY_TOLERANCE = 1e-10
_IDENTITY_SAMPLES = 24

# Model constants within this of 0 or ±1 are snapped there, so that frames rotated by exact
# right angles (whose quaternions carry 1e-17 residue) keep exact structural zeros.
_SNAP_TOLERANCE = 1e-12


def _snap(values: np.ndarray) -> np.ndarray:
    out = np.array(values, dtype=float)
    for target in (0.0, 1.0, -1.0):
        out[np.abs(out - target) < _SNAP_TOLERANCE] = target
    return out


def _homogeneous(rot: ca.SX | np.ndarray, pos: ca.SX | np.ndarray) -> ca.SX:
    transform = ca.SX.eye(4)
    transform[:3, :3] = rot
    transform[:3, 3] = pos
    return transform


def _joint_transform(joint: Joint, q: ca.SX) -> ca.SX:
    """Displacement of a body by its joint at q, in the body frame (4×4)."""
    axis = _snap(joint.axis)
    displacement = q - joint.ref
    if joint.type == "slide":
        return _homogeneous(np.eye(3), ca.SX(axis) * displacement)
    # Rodrigues: R = cosθ I + sinθ [a]× + (1 − cosθ) a aᵀ, adding only nonzero terms (and an
    # exact 1 on the diagonal entry of a coordinate axis), so the expressions stay small.
    cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    outer = _snap(np.outer(axis, axis))
    sin, cos = ca.sin(displacement), ca.cos(displacement)
    rot = ca.SX.zeros(3, 3)
    for r, c in itertools.product(range(3), range(3)):
        if r == c and outer[r, c] == 1:
            rot[r, c] = 1
            continue
        entry = ca.SX(0)
        if r == c:
            entry += cos
        if cross[r, c] != 0:
            entry += cross[r, c] * sin
        if outer[r, c] != 0:
            entry += outer[r, c] * (1 - cos)
        rot[r, c] = entry
    anchor = _snap(joint.anchor)
    if not anchor.any():
        return _homogeneous(rot, np.zeros(3))
    return _homogeneous(rot, ca.SX(anchor) - rot @ ca.SX(anchor))


def pair_index(n: int) -> list[tuple[int, int]]:
    """The paper's order of the velocity products q̇_j q̇_l, j < l (0-based): (0,1), (0,2), …, (n−2, n−1)."""
    return list(itertools.combinations(range(n), 2))


def trace_product(left: ca.SX, weight: np.ndarray, right: ca.SX) -> ca.SX:
    """tr(left · weight · rightᵀ) for 4×4 left/right; only the top 3 rows of a ∂A are nonzero."""
    return ca.sum1(ca.sum2((left[:3, :] @ ca.SX(weight)) * right[:3, :]))


class Dynamics:
    """Symbolic and numeric Lagrange–Euler dynamics of a :class:`Robot`.

    Numeric methods accept one configuration, shape (n,), or a batch, shape (N, n), and return
    arrays with a leading N axis for a batch. Units: q in rad (hinge) or m (slide); τ in N·m or N.

    Symbolic attributes (CasADi SX in the symbol ``q``): ``M_expr`` (n, n, with the armature),
    ``S_expr`` (n, n), ``K_expr`` (n, n(n−1)/2), ``G_expr`` (n, 1), and ``transforms`` — the
    A_{0,k}(q), one per link. The joints' passive parameters, each (n,): ``armature``,
    ``damping``, ``stiffness``, ``springref``, ``frictionloss`` (:class:`Joint`).
    """

    robot: Robot
    n: int
    q: ca.SX
    pairs: list[tuple[int, int]]
    armature: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    springref: np.ndarray
    frictionloss: np.ndarray
    transforms: list[ca.SX]
    M_expr: ca.SX
    S_expr: ca.SX
    K_expr: ca.SX
    G_expr: ca.SX

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.n = n = robot.n
        self.q = ca.SX.sym("q", n)
        self.pairs = pair_index(n)
        passive = lambda name: np.array([getattr(j, name) for j in robot.joints], dtype=float)
        self.armature, self.damping, self.stiffness = passive("armature"), passive("damping"), passive("stiffness")
        self.springref, self.frictionloss = passive("springref"), passive("frictionloss")
        self._has_friction = bool(self.frictionloss.any())  # read on every call of inverse
        self.transforms = self._link_transforms()
        self._masses = [(k, link) for k, link in enumerate(robot.links) if link.mass > 0]
        self._first = {k: self._jacobian_blocks(self.transforms[k]) for k, _ in self._masses}
        raw = (*self._inertia_matrices(), self._gravity())
        self._rigid_M, self.S_expr, self.K_expr, self.G_expr = self._fold_identities(raw)
        self.M_expr = self._rigid_M + ca.diag(ca.SX(self.armature)) if self.armature.any() else self._rigid_M

    # --- symbolic construction -------------------------------------------------------------

    def _link_transforms(self) -> list[ca.SX]:
        transforms: list[ca.SX] = []
        for link in self.robot.links:
            parent = ca.SX.eye(4) if link.parent < 0 else transforms[link.parent]
            transform = parent @ _homogeneous(_snap(link.rot), _snap(link.pos))
            for j in link.joints:
                transform = transform @ _joint_transform(self.robot.joints[j], self.q[j])
            transforms.append(transform)
        return transforms

    def _jacobian_blocks(self, matrix: ca.SX) -> list[ca.SX]:
        """[∂matrix/∂q_i for i in range(n)], each 4×4."""
        jac = ca.jacobian(ca.vec(matrix), self.q)
        return [ca.reshape(jac[:, i], 4, 4) for i in range(self.n)]

    @functools.cached_property
    def second_derivatives(self) -> dict[int, list[list[ca.SX]]]:
        """Per massive link k: [[∂²A_{0,k}/∂q_j∂q_l]] (n × n lists of 4×4)."""
        return {k: [self._jacobian_blocks(d) for d in self._first[k]] for k, _ in self._masses}

    def _inertia_matrices(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        n = self.n
        mass = ca.SX.zeros(n, n)
        centrifugal = ca.SX.zeros(n, n)
        coriolis = ca.SX.zeros(n, len(self.pairs))
        for k, link in self._masses:
            h = link.pseudo_inertia
            first, second = self._first[k], self.second_derivatives[k]
            for i in range(n):
                if first[i].nnz() == 0:
                    continue
                for j in range(i, n):
                    mass[i, j] += trace_product(first[i], h, first[j])
                for j in range(n):
                    centrifugal[i, j] += trace_product(first[i], h, second[j][j])
                for p, (j, l) in enumerate(self.pairs):
                    coriolis[i, p] += trace_product(first[i], h, second[j][l])
        for i, j in itertools.combinations(range(n), 2):
            mass[j, i] = mass[i, j]
        return mass, centrifugal, coriolis

    def _gravity(self) -> ca.SX:
        g = np.append(self.robot.gravity, 0.0)
        gravity = ca.SX.zeros(self.n, 1)
        for k, link in self._masses:
            com = np.append(link.com, 1.0)
            for i, d in enumerate(self._first[k]):
                if d.nnz():
                    gravity[i] -= link.mass * (ca.SX(g).T @ d @ ca.SX(com))
        return gravity

    def _fold_identities(self, matrices: tuple[ca.SX, ...]) -> list[ca.SX]:
        """Rewrite each element without the coordinates it does not depend on.

        The trace formulas leave trigonometric identities that CasADi does not simplify
        (sin²q1 + cos²q1 in m11; 1e-17 residues in elements that are zero). Dependence is
        decided from the expression's structure and by sampling the gradient over the arm-scale
        box of :meth:`_identity_box` (see _IDENTITY_TOLERANCE); independent
        coordinates are then set to 0, which folds the expression: constants become numbers and
        zero elements become exact, structural zeros.
        """
        flat = ca.vertcat(*[ca.vec(m) for m in matrices])
        jac = ca.jacobian(flat, self.q)
        contains = np.array(ca.DM(jac.sparsity(), 1)) != 0  # (elements, n): e contains q_s at all
        sampler = ca.Function("zt_identity", [self.q], [ca.densify(flat), ca.densify(jac)])
        centre, width = self._identity_box()
        rng = np.random.default_rng(20140101)
        points = centre + (rng.random((_IDENTITY_SAMPLES, self.n)) - 0.5) * width
        values, grads = sampler.map(_IDENTITY_SAMPLES)(points.T)
        values = np.asarray(values).reshape(-1, _IDENTITY_SAMPLES)  # (elements, samples)
        grads = np.asarray(grads).reshape(-1, _IDENTITY_SAMPLES, self.n)  # (elements, samples, n)
        variation = np.abs(grads).max(axis=1) * width  # (elements, n)
        folded, start = [], 0
        for m in matrices:
            stop = start + m.numel()
            if stop == start:  # K of a one-joint arm has no columns
                folded.append(m)
                continue
            scale = max(np.abs(values[start:stop]).max(), np.abs(variation[start:stop]).max(), 1e-300)
            elements = []
            for e in range(start, stop):
                independent = [s for s in range(self.n)
                               if not contains[e, s] or variation[e, s] <= _IDENTITY_TOLERANCE * scale]
                if len(independent) == self.n and np.abs(values[e]).max() <= _IDENTITY_TOLERANCE * scale:
                    elements.append(ca.SX(1, 1))  # structural zero
                    continue
                elements.append(ca.substitute(flat[e], self.q[independent], ca.SX.zeros(len(independent)))
                                if independent else flat[e])
            folded.append(ca.reshape(ca.vertcat(*elements), m.size1(), m.size2()))
            start = stop
        return folded

    def _identity_box(self) -> tuple[np.ndarray, np.ndarray]:
        """(centre, width), each (n,), of the box the identity test samples: about each joint's
        ref, 2π wide for a hinge (rad) and twice the chain's length for a slide (m)."""
        length = float(sum(np.linalg.norm(link.pos) + np.linalg.norm(link.com) for link in self.robot.links))
        length += float(sum(np.linalg.norm(joint.anchor) for joint in self.robot.joints))
        slide = np.array([joint.type == "slide" for joint in self.robot.joints])
        width = np.where(slide, 2 * (length or 1.0), 2 * np.pi)
        return np.array([joint.ref for joint in self.robot.joints]), width

    @functools.cached_property
    def digest(self) -> str:
        """SHA-256 of the serialized inverse dynamics: identifies the dynamics by content."""
        return hashlib.sha256(self.inverse_function.serialize().encode()).hexdigest()

    @functools.cached_property
    def inverse_function(self) -> ca.Function:
        """CasADi Function (q, qd, qdd) → τ, all (n, 1), with the NLP's smoothed friction
        (:func:`zonetraj.model.passive.smooth_friction_expr`; equal to ``inverse`` on arms
        without friction loss)."""
        qd, qdd = ca.SX.sym("qd", self.n), ca.SX.sym("qdd", self.n)
        tau = self._frictionless_inverse(qd, qdd)
        if self.frictionloss.any():
            tau += smooth_friction_expr(self.frictionloss, qd)
        return ca.Function("zt_inverse", [self.q, qd, qdd], [tau], ["q", "qd", "qdd"], ["tau"])

    @functools.cached_property
    def _frictionless_function(self) -> ca.Function:
        """(q, qd, qdd) → τ without dry friction, (n, 1): what ``inverse`` compiles."""
        qd, qdd = ca.SX.sym("qd", self.n), ca.SX.sym("qdd", self.n)
        return ca.Function("zt_inverse", [self.q, qd, qdd], [self._frictionless_inverse(qd, qdd)],
                           ["q", "qd", "qdd"], ["tau"])

    def _frictionless_inverse(self, qd: ca.SX, qdd: ca.SX) -> ca.SX:
        """M q̈ + S q̇² + 2K{q̇ᵢq̇ⱼ} + G + B q̇ + Kₛ(q − q_s) in the symbols qd, qdd.

        Two equal forms of the rigid-body part are built and the one with fewer instructions is
        kept: τ assembled from the folded M, S, K, G (small when the folding removed much, as
        for rpr3), or the traces contracted with Ä first (O(n²) per link, smaller for long chains).
        """
        squares = qd**2
        products = ca.vertcat(*[qd[j] * qd[l] for j, l in self.pairs]) if self.pairs else ca.SX(0, 1)
        assembled = self._rigid_M @ qdd + self.S_expr @ squares + self.G_expr
        if self.pairs:
            assembled += 2 * (self.K_expr @ products)
        contracted = ca.SX(self.G_expr)
        for k, link in self._masses:
            a = self.transforms[k]
            a_dot = ca.jtimes(a, self.q, qd)
            a_ddot = ca.jtimes(a_dot, self.q, qd) + ca.jtimes(a, self.q, qdd)
            for i, d in enumerate(self._first[k]):
                if d.nnz():
                    contracted[i] += trace_product(d, link.pseudo_inertia, a_ddot)
        rigid = min((assembled, contracted),
                    key=lambda tau: ca.Function("zt_size", [self.q, qd, qdd], [tau]).n_instructions())
        if self.armature.any():
            rigid += self.armature * qdd
        if self.damping.any() or self.stiffness.any():
            rigid += linear_passive_expr(self.damping, self.stiffness, self.springref, self.q, qd)
        return rigid

    @functools.cached_property
    def bias_function(self) -> ca.Function:
        """CasADi Function (q, qd) → S q̇² + 2K{q̇ᵢq̇ⱼ} + G, (n, 1)."""
        qd = ca.SX.sym("qd", self.n)
        bias = self.inverse_function(self.q, qd, ca.SX.zeros(self.n))
        return ca.Function("zt_bias", [self.q, qd], [bias], ["q", "qd"], ["bias"])

    @functools.cached_property
    def forward_function(self) -> ca.Function:
        """CasADi Function (q, qd, tau) → q̈, all (n, 1)."""
        qd, tau = ca.SX.sym("qd", self.n), ca.SX.sym("tau", self.n)
        qdd = ca.solve(self.M_expr, tau - self.bias_function(self.q, qd))
        return ca.Function("zt_forward", [self.q, qd, tau], [qdd], ["q", "qd", "tau"], ["qdd"])

    @functools.cached_property
    def matrices_function(self) -> ca.Function:
        """CasADi Function q → (M, S, K, G)."""
        return ca.Function("zt_matrices", [self.q], [self.M_expr, self.S_expr, self.K_expr, self.G_expr],
                           ["q"], ["M", "S", "K", "G"])

    # --- numeric evaluation ----------------------------------------------------------------

    @functools.cached_property
    def _numeric_matrices(self) -> NumericFunction:
        return NumericFunction(self.matrices_function, vector_outputs=(False, False, False, True))

    # M and G alone: through the matrices they would cost S and K too (7 joints: 2.7 µs of C
    # against 0.3 µs for M).
    @functools.cached_property
    def _numeric_mass(self) -> NumericFunction:
        return NumericFunction(ca.Function("zt_mass", [self.q], [self.M_expr]), vector_outputs=(False,))

    @functools.cached_property
    def _numeric_gravity(self) -> NumericFunction:
        return NumericFunction(ca.Function("zt_gravity", [self.q], [self.G_expr]))

    @functools.cached_property
    def _numeric_inverse(self) -> NumericFunction:
        return NumericFunction(self._frictionless_function)

    @functools.cached_property
    def _numeric_smooth_inverse(self) -> NumericFunction:
        return NumericFunction(self.inverse_function) if self.frictionloss.any() else self._numeric_inverse

    @functools.cached_property
    def _numeric_mass_bias(self) -> NumericFunction:
        qd = ca.SX.sym("qd", self.n)
        bias = self._frictionless_function(self.q, qd, ca.SX.zeros(self.n))
        return NumericFunction(ca.Function("zt_mass_bias", [self.q, qd], [self.M_expr, bias]),
                               vector_outputs=(False, True))

    def matrices(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M, S, K, G) at q: shapes (n, n), (n, n), (n, n(n−1)/2), (n,) — with a leading N for a batch."""
        M, S, K, G = self._numeric_matrices(q)
        return M, S, K, G

    def M(self, q: np.ndarray) -> np.ndarray:
        """Mass matrix (n, n) or (N, n, n), with the armature on its diagonal."""
        return self._numeric_mass(q)[0]

    def S(self, q: np.ndarray) -> np.ndarray:
        """Centrifugal matrix (n, n) or (N, n, n): its column j multiplies q̇_j²."""
        return self.matrices(q)[1]

    def K(self, q: np.ndarray) -> np.ndarray:
        """Coriolis matrix (n, n(n−1)/2) or batched: column h multiplies 2 q̇_j q̇_l, (j, l) = pairs[h]."""
        return self.matrices(q)[2]

    def G(self, q: np.ndarray) -> np.ndarray:
        """Gravity-holding generalized force (n,) or (N, n)."""
        return self._numeric_gravity(q)[0]

    def inverse(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, *,
                friction: Literal["coulomb", "smooth"] = "coulomb") -> np.ndarray:
        """Joint efforts τ (n,) or (N, n) that produce accelerations qdd at state (q, qd),
        passive forces included; dry friction exact (Coulomb, the default) or as the NLP's
        smoothed form (``friction="smooth"``, what ``inverse_function`` computes)."""
        if friction == "smooth":
            return self._numeric_smooth_inverse(q, qd, qdd)[0]
        tau = self._numeric_inverse(q, qd, qdd)[0]
        if self._has_friction:
            tau = tau + coulomb_friction(self.frictionloss, qd, qdd)
        return tau

    def passive(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """The passive part of ``inverse``, B q̇ + Kₛ(q − q_s) + F sgn(q̇ + ε q̈), (n,) or (N, n)
        (:mod:`zonetraj.model.passive`): the effort against the dampers, springs and dry friction."""
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        return (self.damping * qd + self.stiffness * (q - self.springref)
                + coulomb_friction(self.frictionloss, qd, qdd))

    def forward(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations q̈ (n,) or (N, n) under efforts tau at state (q, qd).

        Dry friction opposes q̇; a joint at rest with friction loss sticks (q̈ = 0) while the
        friction can hold it and otherwise slides against it
        (:func:`zonetraj.model.passive.sticking_accelerations`), so forward inverts ``inverse``
        (except at states where a moving joint would stop within ε = 1 µs)."""
        mass, bias = self._numeric_mass_bias(q, qd)
        rhs = np.asarray(tau, dtype=float) - bias
        if not self._has_friction:
            return np.linalg.solve(mass, rhs[..., None])[..., 0]
        qd = np.broadcast_to(np.asarray(qd, dtype=float), rhs.shape)
        rhs = rhs - self.frictionloss * np.sign(qd)
        qdd = np.linalg.solve(mass, rhs[..., None])[..., 0]
        resting = ((qd == 0) & (self.frictionloss > 0)).reshape(-1, self.n)
        masses = np.broadcast_to(mass, (*rhs.shape, self.n)).reshape(-1, self.n, self.n)
        flat_qdd, flat_rhs = qdd.reshape(-1, self.n), rhs.reshape(-1, self.n)  # flat_qdd is a view of qdd
        for k in np.flatnonzero(resting.any(axis=1)):
            flat_qdd[k] = sticking_accelerations(masses[k], flat_rhs[k], self.frictionloss * resting[k])
        return qdd

    def velocity_products(self, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """({q̇²}, {q̇_j q̇_l}_{j<l}) of shapes (…, n) and (…, n(n−1)/2), the vectors of eq. (1)."""
        qd = np.asarray(qd, dtype=float)
        first = [j for j, _ in self.pairs]
        second = [l for _, l in self.pairs]
        return qd**2, qd[..., first] * qd[..., second]

    def coriolis_matrix(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """C(q, q̇) (n, n) at one state, q and qd (n,), with C q̇ = S{q̇²} + 2K{q̇ᵢq̇ⱼ}:
        C_ij = s_ij q̇_j + Σ_{l≠j} k_i(j,l) q̇_l (the Christoffel form).

        Assembled from S and K; Ṁ − 2C is then skew-symmetric (the power identity)."""
        _, s, k, _ = self.matrices(q)
        qd = np.asarray(qd, dtype=float)
        c = s * qd
        for h, (j, l) in enumerate(self.pairs):
            c[:, j] += k[:, h] * qd[l]
            c[:, l] += k[:, h] * qd[j]
        return c
