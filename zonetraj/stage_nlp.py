"""An NLP made of small stage functions mapped over many stages, with exact sparse derivatives.

A direct transcription is a sum of identical pieces: each stage (a knot, an interval) has a few
variables z — a gather from the decision vector x — residuals r(z) and a cost c(z). Letting
CasADi differentiate the mapped NLP as a whole colours the Jacobian and Hessian with up to 64
directions of the whole graph, which generated megabytes of C for a 3-joint arm. Here every
stage's gradient, Jacobian and Lagrangian Hessian are formed once, symbolically, on the stage
(SX, exact sparsity), mapped over the stages, and assembled into IPOPT's global arrays by
constant index maps: the Jacobian is a permutation of the stages' nonzeros (each residual row
belongs to one stage), the gradient and the Hessian a sparse sum (neighbouring stages share
variables). The generated code stays the size of one stage's derivatives.

Signatures follow CasADi's IPOPT interface: ``nlp_grad_f`` (x, p) → (f, ∇f), ``nlp_jac_g``
(x, p) → (g, ∂g/∂x), ``nlp_hess_l`` (x, p, λ_f, λ_g) → the upper triangle of
∇²ₓₓ(λ_f f + λ_gᵀ g).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class StageGroup:
    """M stages of one kind.

    ``function``: (z (s, 1), p, e (1, 1)) → (r (m, 1), c (1, 1)), SX; ``z_index`` (s, M): the
    decision-vector index of each stage's z entries, increasing down each column (so a stage's
    upper triangle is the global one); ``weights`` (M,): each stage's e.
    """

    function: ca.Function
    z_index: np.ndarray
    weights: np.ndarray

    @property
    def stages(self) -> int:
        return self.z_index.shape[1]

    @property
    def residuals(self) -> int:
        return self.function.size1_out(0)


def _gather(x: ca.MX, index: np.ndarray) -> ca.MX:
    """The (s, M) matrix x[index] (column-major gather)."""
    return ca.reshape(x[index.ravel(order="F").tolist()], index.shape[0], index.shape[1])


def _derivative_functions(group: StageGroup) -> tuple[ca.Function, ca.Function]:
    """The stage's (∇c, ∂r/∂z) and triu ∇²(λ_f c + λᵀ r) as SX functions."""
    f = group.function
    z, p, e = f.sx_in()
    r, c = f(z, p, e)
    lam_f, lam = ca.SX.sym("lam_f"), ca.SX.sym("lam", f.size1_out(0))
    first = ca.Function(f"{f.name()}_d1", [z, p, e], [ca.gradient(c, z), ca.jacobian(r, z)])
    hessian, _ = ca.hessian(lam_f * c + ca.dot(lam, r), z)
    second = ca.Function(f"{f.name()}_d2", [z, p, e, lam_f, lam], [ca.triu(hessian)])
    return first, second


def _assembly(rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]) -> tuple[ca.Sparsity, ca.DM]:
    """The sparsity of the matrix whose entries (rows[t], cols[t]) are sums of contributions t,
    and the 0/1 matrix (nnz × len(rows)) that adds the contributions into its nonzeros."""
    keys = cols.astype(np.int64) * shape[0] + rows  # column-major, as CasADi stores nonzeros
    unique, slot = np.unique(keys, return_inverse=True)
    sparsity = ca.Sparsity.triplet(shape[0], shape[1], (unique % shape[0]).tolist(), (unique // shape[0]).tolist())
    adder = ca.DM(ca.Sparsity.triplet(len(unique), len(rows), slot.tolist(), list(range(len(rows)))), 1.0)
    return sparsity, adder


def _pattern(sparsity: ca.Sparsity) -> tuple[np.ndarray, np.ndarray]:
    """(row, col) of each nonzero, in CasADi's nonzero order."""
    rows, cols = sparsity.get_triplet()
    return np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)


def stage_nlp(groups: list[StageGroup], n_x: int, n_p: int) -> tuple[dict, dict[str, ca.Function], int]:
    """The NLP {x, p, f, g} of ``groups`` (g: each group's r, stage-major, in group order), its
    derivative callbacks by name (``nlp_grad_f``, ``nlp_jac_g``, ``nlp_hess_l``, ``nlp_grad``),
    and the number of SX instructions of one stage of each group and its derivatives (what the
    generated code's size grows with)."""
    x, p = ca.MX.sym("x", n_x), ca.MX.sym("p", n_p)
    lam_f = ca.MX.sym("lam_f")
    n_g = sum(g.residuals * g.stages for g in groups)
    lam_g = ca.MX.sym("lam_g", n_g)
    costs, residuals, gradients, jacobians, hessians = [], [], [], [], []
    gradient_rows, jacobian_rows, jacobian_cols, hessian_rows, hessian_cols = [], [], [], [], []
    g_offset, instructions = 0, 0
    for group in groups:
        M, m = group.stages, group.residuals
        name = group.function.name()
        first, second = _derivative_functions(group)
        instructions += sum(f.n_instructions() for f in (group.function, first, second))
        z, e = _gather(x, group.z_index), ca.DM(group.weights).T
        r, c = group.function.map(f"{name}_map", "serial", M, [1], [])(z, p, e)
        costs.append(ca.sum2(c))
        residuals.append(ca.vec(r))
        grad, jac = first.map(f"{name}_d1_map", "serial", M, [1], [])(z, p, e)
        multipliers = ca.reshape(lam_g[g_offset:g_offset + m * M], m, M)
        hess = second.map(f"{name}_d2_map", "serial", M, [1, 3], [])(z, p, e, lam_f, multipliers)
        gradients.append(ca.vec(grad))
        jacobians.append(jac.nz[:])
        hessians.append(hess.nz[:])
        gradient_rows.append(group.z_index.ravel(order="F"))
        j_rows, j_cols = _pattern(first.sparsity_out(1))
        stage = np.repeat(np.arange(M), len(j_rows))
        jacobian_rows.append(g_offset + stage * m + np.tile(j_rows, M))
        jacobian_cols.append(group.z_index[np.tile(j_cols, M), stage])
        h_rows, h_cols = _pattern(second.sparsity_out(0))
        stage = np.repeat(np.arange(M), len(h_rows))
        hessian_rows.append(group.z_index[np.tile(h_rows, M), stage])
        hessian_cols.append(group.z_index[np.tile(h_cols, M), stage])
        g_offset += m * M
    f, g = sum(costs), ca.vertcat(*residuals)
    concat = np.concatenate
    gradient_sparsity, gradient_adder = _assembly(concat(gradient_rows), np.zeros(len(concat(gradient_rows)), np.int64),
                                                  (n_x, 1))
    jacobian_sparsity, jacobian_adder = _assembly(concat(jacobian_rows), concat(jacobian_cols), (n_g, n_x))
    hessian_sparsity, hessian_adder = _assembly(concat(hessian_rows), concat(hessian_cols), (n_x, n_x))
    gradient = ca.densify(ca.MX(gradient_sparsity, ca.mtimes(gradient_adder, ca.vertcat(*gradients))))
    jacobian = ca.MX(jacobian_sparsity, ca.mtimes(jacobian_adder, ca.vertcat(*jacobians)))
    hessian = ca.MX(hessian_sparsity, ca.mtimes(hessian_adder, ca.vertcat(*hessians)))
    callbacks = {
        "nlp_grad_f": ca.Function("nlp_grad_f", [x, p], [f, gradient], ["x", "p"], ["f", "grad_f_x"]),
        "nlp_jac_g": ca.Function("nlp_jac_g", [x, p], [g, jacobian], ["x", "p"], ["g", "jac_g_x"]),
        "nlp_hess_l": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hessian],
                                  ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
        # The Lagrangian's gradients, for the multipliers IPOPT's interface reports at the end.
        "nlp_grad": ca.Function("nlp_grad", [x, p, lam_f, lam_g],
                                [f, g, lam_f * gradient + ca.mtimes(jacobian.T, lam_g),
                                 ca.gradient(lam_f * f + ca.dot(lam_g, g), p)],
                                ["x", "p", "lam_f", "lam_g"], ["f", "g", "grad_gamma_x", "grad_gamma_p"]),
    }
    return {"x": x, "p": p, "f": f, "g": g}, callbacks, instructions
