"""An NLP made of small stage functions mapped over many stages, with exact sparse derivatives.

A direct transcription is a sum of identical pieces: each stage (a check point, an interval)
has a few variables z — a gather from the decision vector x — residuals r(z) and a cost c(z).
Letting CasADi differentiate the mapped NLP as a whole colours its Jacobian and Hessian with up
to 64 directions of the whole graph, which generated megabytes of C for a 3-joint arm. Here
every stage's gradient, Jacobian and Lagrangian Hessian are formed once, symbolically, on the
stage (SX, exact sparsity), mapped over the stages, and assembled into IPOPT's global arrays
by constant index maps: the Jacobian is a permutation of the stages' nonzeros (each residual
row belongs to one stage), the gradient and the Hessian sparse sums (neighbouring stages share
variables).

The stage functions and their derivatives do not depend on the number of stages; they are
compiled once into a cached library (:func:`zonetraj._core.compiled.cached_library`), named by a
digest of the stage cores and of the deriving code so that a warm cache skips the
differentiation, and called as CasADi externals (with their reverse mode, ``adj1_*``, for the
multipliers CasADi computes at the end); the assembly runs in CasADi's virtual machine.
Without a compiler the same stage functions run in the virtual machine too.

Callback signatures follow CasADi's IPOPT interface: ``grad_f`` (x, p) → (f, ∇f), ``jac_g``
(x, p) → (g, ∂g/∂x), ``hess_lag`` (x, p, λ_f, λ_g) → the upper triangle of ∇²ₓₓ(λ_f f + λ_gᵀ g).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from zonetraj._core import compiled
from zonetraj._core.compiled import cached_library, generated_source

# The code that turns a group's core into compiled stages: part of every stage library's name.
_DERIVATION_CODE = hashlib.sha256(Path(__file__).read_bytes() + Path(compiled.__file__).read_bytes()
                                  + ca.__version__.encode()).hexdigest()  # type: ignore[attr-defined]  # casadi's stubs omit it


@dataclass(frozen=True)
class StageGroup:
    """M stages of one kind.

    A stage's residuals and cost are ``core`` (y (k, 1), p, c) → (r (m, 1), cost (1, 1)) of
    ``lift`` (z (s, 1), c) → y, both SX: the lift holds the cheap (linear or nearly) part, the
    core the expensive part, whose Hessian is then taken in the k lifted variables rather than
    the s stage variables (by the chain rule; a 7-joint arm's inverse dynamics depend on 21
    lifted values but on 35 stage variables). ``lift`` None means y = z. Names are unique per
    group. ``z_index`` (s, M): the decision-vector index of each stage's z entries, increasing
    down each column (so a stage's upper triangle is the global one); ``constants`` (c, M):
    each stage's c.
    """

    core: ca.Function
    z_index: np.ndarray
    constants: np.ndarray
    lift: ca.Function | None = None

    @property
    def stages(self) -> int:
        return self.z_index.shape[1]

    @property
    def residuals(self) -> int:
        return self.core.size1_out(0)


@dataclass(frozen=True)
class StageFunctions:
    """A stage's ``function`` (z, p, c) → (r, cost) and its derivatives: ``first`` (z, p, c) →
    (∇c, ∂r/∂z) and ``second`` (z, p, c, λ_c, λ) → triu ∇²_zz(λ_c c + λᵀ r)."""

    function: ca.Function
    first: ca.Function
    second: ca.Function

    @classmethod
    def of(cls, group: StageGroup) -> StageFunctions:
        name = group.core.name()
        y, p, c = group.core.sx_in()
        # CasADi's SX graphs repeat subexpressions (the dynamics' and the zone's elements share
        # many); eliminating them before differentiating makes the derivatives 2–4× smaller.
        core = ca.Function(name, [y, p, c], ca.cse(list(group.core(y, p, c))))
        z = ca.SX.sym("z", group.z_index.shape[0])
        y_of_z = group.lift(z, c) if group.lift is not None else z
        r, cost = core(y_of_z, p, c)
        lam_c, lam = ca.SX.sym("lam_c"), ca.SX.sym("lam", core.size1_out(0))
        lift_jacobian = ca.jacobian(y_of_z, z)
        first = ca.Function(f"{name}_d1", [z, p, c], ca.cse([ca.gradient(cost, z), ca.jacobian(r, z)]))
        # Chain rule through the lift, J = ∂y/∂z:
        # ∇²_zz Φ(y(z)) = Jᵀ ∇²_yy Φ J + Σᵢ ∂Φ/∂yᵢ ∇²_zz yᵢ with Φ = λ_c c + λᵀ r.
        r_y, cost_y = core(y, p, c)
        hessian_y, gradient_y = ca.hessian(lam_c * cost_y + ca.dot(lam, r_y), y)
        core_second = ca.Function(f"{name}_core_d2", [y, p, c, lam_c, lam], [hessian_y, gradient_y])
        H_y, g_y = core_second(y_of_z, p, c, lam_c, lam)
        seeds = ca.SX.sym("seeds", y.numel())
        curvature = ca.Function(f"{name}_lift_d2", [z, c, seeds], [ca.hessian(ca.dot(seeds, y_of_z), z)[0]])
        hessian = ca.mtimes(lift_jacobian.T, ca.mtimes(H_y, lift_jacobian)) + curvature(z, c, g_y)
        second = ca.Function(f"{name}_d2", [z, p, c, lam_c, lam], ca.cse([ca.triu(hessian)]))
        function = ca.Function(name, [z, p, c], ca.cse([r, cost]))
        return cls(function, first, second)

    def all(self) -> list[ca.Function]:
        return [self.function, self.function.reverse(1), self.first, self.second]


def _gather(x: ca.MX, index: np.ndarray) -> ca.MX:
    """The (s, M) matrix x[index] (column-major gather)."""
    return ca.reshape(x[index.ravel(order="F").tolist()], index.shape[0], index.shape[1])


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


def stage_functions(groups: list[StageGroup]) -> tuple[list[StageFunctions], bool]:
    """The stage functions and derivatives of each group — externals of one compiled library,
    or the symbolic functions when compilation is off or fails — and whether they are compiled.
    They depend on each group's core, lift and sizes only, not on its number of stages; a
    library in the cache is loaded without deriving them again."""
    derived: list[StageFunctions] = []

    def source() -> str:
        derived.extend(StageFunctions.of(group) for group in groups)
        return generated_source([f for stage in derived for f in stage.all()], "zt_stages")

    library = cached_library(f"zt_stages_{_derivation_digest(groups)}", source)
    if library is None:
        return derived or [StageFunctions.of(group) for group in groups], False
    external = lambda name: ca.external(name, str(library))  # reverse mode: its adj1_ function
    names = [group.core.name() for group in groups]
    return [StageFunctions(external(n), external(f"{n}_d1"), external(f"{n}_d2")) for n in names], True


def _derivation_digest(groups: list[StageGroup]) -> str:
    """What the compiled stages are made from: each group's core, lift and sizes, and the code
    that derives and generates them (this module, zonetraj._core.compiled, CasADi's version)."""
    digest = hashlib.sha256(_DERIVATION_CODE.encode())
    for group in groups:
        digest.update(group.core.serialize().encode())
        digest.update(group.lift.serialize().encode() if group.lift is not None else b"-")
        digest.update(f"{group.z_index.shape[0]},{group.constants.shape[0]}".encode())
    return digest.hexdigest()[:20]


def stage_nlp(groups: list[StageGroup], stages: list[StageFunctions], n_x: int,
              n_p: int) -> tuple[dict, dict[str, ca.Function]]:
    """The NLP {x, p, f, g} of ``groups`` (g: each group's r, stage-major, in group order) with
    their ``stages`` (:func:`stage_functions`), and its derivative callbacks as nlpsol options
    (``grad_f``, ``jac_g``, ``hess_lag``)."""
    x, p = ca.MX.sym("x", n_x), ca.MX.sym("p", n_p)
    lam_f = ca.MX.sym("lam_f")
    n_g = sum(g.residuals * g.stages for g in groups)
    lam_g = ca.MX.sym("lam_g", n_g)
    costs, residuals, gradients, jacobians, hessians = [], [], [], [], []
    gradient_rows, jacobian_rows, jacobian_cols, hessian_rows, hessian_cols = [], [], [], [], []
    g_offset = 0
    for group, stage in zip(groups, stages):
        M, m, name = group.stages, group.residuals, group.core.name()
        z, c = _gather(x, group.z_index), ca.DM(group.constants)
        r, cost = stage.function.map(f"{name}_map", "serial", M, [1], [])(z, p, c)
        costs.append(ca.sum2(cost))
        residuals.append(ca.vec(r))
        grad, jac = stage.first.map(f"{name}_d1_map", "serial", M, [1], [])(z, p, c)
        multipliers = ca.reshape(lam_g[g_offset:g_offset + m * M], m, M)
        hess = stage.second.map(f"{name}_d2_map", "serial", M, [1, 3], [])(z, p, c, lam_f, multipliers)
        gradients.append(ca.vec(grad))
        # vec: the nonzeros of a one-row matrix (one residual, as a one-joint arm's) come as a row.
        jacobians.append(ca.vec(jac.nz[:]))
        hessians.append(ca.vec(hess.nz[:]))
        gradient_rows.append(group.z_index.ravel(order="F"))
        j_rows, j_cols = _pattern(stage.first.sparsity_out(1))
        index = np.repeat(np.arange(M), len(j_rows))
        jacobian_rows.append(g_offset + index * m + np.tile(j_rows, M))
        jacobian_cols.append(group.z_index[np.tile(j_cols, M), index])
        h_rows, h_cols = _pattern(stage.second.sparsity_out(0))
        index = np.repeat(np.arange(M), len(h_rows))
        hessian_rows.append(group.z_index[np.tile(h_rows, M), index])
        hessian_cols.append(group.z_index[np.tile(h_cols, M), index])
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
        "grad_f": ca.Function("nlp_grad_f", [x, p], [f, gradient], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [x, p], [g, jacobian], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hessian],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }
    return {"x": x, "p": p, "f": f, "g": g}, callbacks
