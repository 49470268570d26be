"""The paper's printed elements of rpr3 (§4) against the model computed from A_{0,k} and H_k."""

from __future__ import annotations

import itertools

from zonetraj.model.paper import compare_printed_elements, printed_nonzero_names


def computed_nonzero_names(robot) -> set[str]:
    dyn = robot.dynamics
    names = set()
    for letter, expr in zip("msk", (dyn.M_expr, dyn.S_expr, dyn.K_expr)):
        for i, j in itertools.product(range(expr.size1()), range(expr.size2())):
            if not expr[i, j].is_zero():
                names.add(f"{letter}{i + 1}{j + 1}")
    return names


def test_elements_the_paper_omits_are_exactly_zero(rpr3):
    assert computed_nonzero_names(rpr3) == printed_nonzero_names()


def test_every_printed_element_holds_or_its_correction_does(rpr3):
    for verdict in compare_printed_elements(rpr3):
        assert verdict.printed_holds or verdict.corrected_holds, verdict.element.name


def test_method_md_suspected_misprints_are_confirmed(rpr3):
    """s21 (sin q3 printed for cos q3) and k11 (a stray l3) are misprints; the rest hold as printed."""
    verdicts = {v.element.name: v for v in compare_printed_elements(rpr3)}
    misprints = {name for name, v in verdicts.items() if not v.printed_holds}
    assert misprints == {"s21", "k11"}
    for name in misprints:
        assert verdicts[name].corrected_holds
        assert verdicts[name].printed_deviation > 0.05  # a real difference, not rounding


def test_no_element_depends_on_q1(rpr3):
    import casadi as ca

    dyn = rpr3.dynamics
    for expr in (dyn.M_expr, dyn.S_expr, dyn.K_expr, dyn.G_expr):
        assert not ca.depends_on(expr, dyn.q[0])
        assert ca.depends_on(expr, dyn.q[1]) or ca.depends_on(expr, dyn.q[2])


def test_closed_forms_document_is_current():
    import importlib.util
    from pathlib import Path

    docs = Path(__file__).resolve().parents[2] / "docs"
    spec = importlib.util.spec_from_file_location("paper_closed_forms", docs / "paper_closed_forms.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert (docs / "paper_closed_forms.md").read_text() == script.render()
