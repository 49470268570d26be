"""The nonzero elements of M, S and K, named as the paper names them.

Each element is a scalar CasADi SX expression in the dynamics' symbol ``q``. The dynamics core
has already rewritten every element without the coordinates it does not depend on, so
``ca.depends_on`` tells the dependence exactly and structural zeros are exact SX zeros.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, TypeVar

import casadi as ca

from zonetraj.errors import InputError
from zonetraj.model.dynamics import Dynamics

MATRICES = ("M", "S", "K")


@dataclass(frozen=True)
class Element:
    """One nonzero element of M, S or K.

    Attributes:
        name: the paper's 1-based name, e.g. ``m11``, ``m23``, ``s21``, ``k12`` (K's second index
            is the pair index h); with an index ≥ 10 the two indices are separated: ``k1_10``.
        matrix: ``"M"``, ``"S"`` or ``"K"``.
        index: 0-based (row, column) in that matrix; K's column is the pair index h.
        expr: the element as a scalar SX expression of ``Dynamics.q`` (n, 1).
        depends_on: 0-based indices of the joints the element depends on.
    """

    name: str
    matrix: str
    index: tuple[int, int]
    expr: ca.SX
    depends_on: tuple[int, ...]

    @property
    def constant(self) -> bool:
        """True when the element depends on no joint."""
        return not self.depends_on


def element_name(matrix: str, row: int, column: int) -> str:
    """The paper's name of element (row, column) (0-based) of ``matrix``: m23, k12, k1_10."""
    sep = "_" if max(row, column) >= 9 else ""
    return f"{matrix.lower()}{row + 1}{sep}{column + 1}"


def element_unit(element: Element, dynamics: Dynamics) -> str:
    """SI unit of an element: τ_i (N·m for a hinge, N for a slide) per q̈_j, q̇_j² or q̇_j q̇_l.

    E.g. rpr3: m11 kg·m², m22 kg, m23 kg·m, s31 kg·m², k11 kg·m.
    """
    types = dynamics.robot.joint_types
    length = {"hinge": 0, "slide": 1}  # the power of m in a joint's coordinate
    row, column = element.index
    over = {"M": (column,), "S": (column, column), "K": dynamics.pairs[column] if element.matrix == "K" else ()}
    power = (2 if types[row] == "hinge" else 1) - sum(length[types[j]] for j in over[element.matrix])
    return {-1: "kg/m", 0: "kg", 1: "kg·m", 2: "kg·m²"}[power]


def list_elements(dynamics: Dynamics) -> list[Element]:
    """Every element of M, S, K that is not identically zero, in matrix then row-major order.

    M is symmetric: only its upper triangle is listed (m23, not m32).
    """
    matrices = {"M": dynamics.M_expr, "S": dynamics.S_expr, "K": dynamics.K_expr}
    elements: list[Element] = []
    for matrix in MATRICES:
        expr = matrices[matrix]
        for row in range(expr.size1()):
            for column in range(row if matrix == "M" else 0, expr.size2()):
                entry = expr[row, column]
                if entry.is_zero():
                    continue
                joints = tuple(s for s in range(dynamics.n) if ca.depends_on(entry, dynamics.q[s]))
                elements.append(Element(element_name(matrix, row, column), matrix, (row, column), entry, joints))
    return elements


class _Named(Protocol):
    name: str


Named = TypeVar("Named", bound=_Named)


def find_element(elements: Sequence[Named], name: str) -> Named:
    """The element (or element report) called ``name``; InputError listing the known names otherwise."""
    for element in elements:
        if element.name == name:
            return element
    raise InputError(f"no element {name!r}: use one of the nonzero elements {', '.join(e.name for e in elements)}")
