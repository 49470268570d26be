"""Independent references shared by the tests: random states of an arm, MuJoCo's own M and
inverse dynamics at them, and the elements' derivatives by the paper's trace formulas.

The trace formulas: every element is a sum of traces e = Σ_k tr(D_a A · H_k · D_b Aᵀ) with
A = A_{0,k}(q) and D_a the partial derivative by the multi-index a: m_ij has a = (i), b = (j);
s_ij has a = (i), b = (j, j); k_ih has a = (i), b = (j, l) for the pair h ↔ (j, l). The product
rule gives the paper's formulas (6)–(8),

    ∂e/∂q_s = Σ_k tr(D_{a+s} A H D_bᵀ) + tr(D_a A H D_{b+s}ᵀ),

and their second-derivative counterparts (up to fourth derivatives of A),

    ∂²e/∂q_s∂q_t = Σ_k tr(D_{a+s+t} H D_bᵀ) + tr(D_{a+s} H D_{b+t}ᵀ) + tr(D_{a+t} H D_{b+s}ᵀ)
                   + tr(D_a H D_{b+s+t}ᵀ),

an independent check of the automatic differentiation the analysis compiles.
"""

from __future__ import annotations

import functools

import casadi as ca
import mujoco
import numpy as np

from zonetraj.model.dynamics import trace_product


def random_states(robot, count, seed=0):
    rng = np.random.default_rng(seed)
    low, high = robot.bounds.T
    q = low + rng.random((count, robot.n)) * (high - low)
    return q, rng.normal(size=(count, robot.n)) * 2, rng.normal(size=(count, robot.n)) * 3


def mujoco_reference(robot, q, qd, qdd):
    """MuJoCo's dense M (mj_fullM) and qfrc_inverse (mj_inverse) at each state."""
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    masses, taus = [], []
    for qi, qdi, qddi in zip(q, qd, qdd):
        data.qpos[:], data.qvel[:] = qi, qdi
        mujoco.mj_forward(model, data)
        data.qacc[:] = qddi  # after mj_forward, which overwrites qacc
        mujoco.mj_inverse(model, data)
        mass = np.zeros((robot.n, robot.n))
        mujoco.mj_fullM(model, data, mass)
        masses.append(mass)
        taus.append(data.qfrc_inverse.copy())
    return np.array(masses), np.array(taus)


def _multi_indices(element, dynamics):
    """(a, b) with e = Σ_k tr(D_a A H D_bᵀ), 0-based joint indices."""
    row, column = element.index
    if element.matrix == "M":
        return (row,), (column,)
    if element.matrix == "S":
        return (row,), (column, column)
    return (row,), dynamics.pairs[column]


class TraceDerivatives:
    """The elements and their derivatives by the trace formulas, from derivatives of A_{0,k}."""

    def __init__(self, dynamics):
        self.dynamics = dynamics
        self._massive = [(k, link.pseudo_inertia) for k, link in enumerate(dynamics.robot.links) if link.mass > 0]

    @functools.cache  # noqa: B019 — the reference lives for one test module
    def derivative(self, link: int, multi_index: tuple[int, ...]) -> ca.SX:
        """∂^|a| A_{0,link} / ∂q_a (4×4) for a sorted multi-index a (cached; () gives A itself)."""
        if not multi_index:
            return self.dynamics.transforms[link]
        lower = self.derivative(link, multi_index[:-1])
        s = multi_index[-1]
        return ca.reshape(ca.jacobian(ca.vec(lower), self.dynamics.q[s]), 4, 4)

    def _term(self, a: tuple[int, ...], b: tuple[int, ...]) -> ca.SX:
        total = ca.SX(0)
        for k, h in self._massive:
            left, right = self.derivative(k, tuple(sorted(a))), self.derivative(k, tuple(sorted(b)))
            if left.nnz() and right.nnz():
                total += trace_product(left, h, right)
        return total

    def value(self, element) -> ca.SX:
        """The element by its trace formula (2)–(4), unfolded; a diagonal element of M gets its
        joint's armature (a constant, so the derivatives need none)."""
        row, column = element.index
        armature = self.dynamics.armature[row] if element.matrix == "M" and row == column else 0.0
        return self._term(*_multi_indices(element, self.dynamics)) + armature

    def gradient(self, element) -> ca.SX:
        """(n, 1) gradient of the element by the trace formulas (6)–(8)."""
        a, b = _multi_indices(element, self.dynamics)
        return ca.vertcat(*[self._term(a + (s,), b) + self._term(a, b + (s,)) for s in range(self.dynamics.n)])

    def hessian(self, element) -> ca.SX:
        """(n, n) Hessian of the element by the second-derivative trace formulas."""
        a, b = _multi_indices(element, self.dynamics)
        n = self.dynamics.n
        hess = ca.SX.zeros(n, n)
        for s in range(n):
            for t in range(s, n):
                hess[s, t] = (self._term(a + (s, t), b) + self._term(a + (s,), b + (t,))
                              + self._term(a + (t,), b + (s,)) + self._term(a, b + (s, t)))
                hess[t, s] = hess[s, t]
        return hess
