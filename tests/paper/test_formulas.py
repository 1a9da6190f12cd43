"""derivations.paper.formulas: the evaluation of the units of a formula."""

from __future__ import annotations

import sympy as sp

from derivations.core.dual import eps


def test_units_are_multiplied_exactly_unless_dual_is_asked_for():
    """Kills formulas/evaluate_units/truth#1 (dual=True by default): eps**2 = 0 only with dual=True."""
    from derivations.core.algebra import A_, I4
    from derivations.paper.formulas import evaluate_units, read

    e = read(r"(\mathbf{I} + \varepsilon \mathbf{A}_1)(\mathbf{I} + \varepsilon \mathbf{A}_2)")
    exact = (I4 + eps * A_[1]) * (I4 + eps * A_[2])
    assert (evaluate_units(e) - exact).applyfunc(sp.expand) == sp.zeros(4, 4)
    truncated = I4 + eps * (A_[1] + A_[2])
    assert (evaluate_units(e, dual=True) - truncated).applyfunc(sp.expand) == sp.zeros(4, 4)
