"""Small helpers shared by the section modules."""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Comparison, Outcome, all_of, compare, up_to_sign
from derivations.core.algebra import L_SYMS, R_SYMS
from derivations.core.terms import Env, Term
from derivations.paper.forms import PrintedForms
from derivations.paper.formulas import evaluate_units
from derivations.proof import Proof, prove_equal

__all__ = [
    "Comparison",
    "Outcome",
    "PrintedForms",
    "Proof",
    "all_of",
    "compare",
    "prove_equal",
    "up_to_sign",
    "L_SYMS",
    "R_SYMS",
    "unit_norm_l",
    "unit_norm_r",
    "sym",
    "syms",
    "mat",
    "units",
    "unit_table",
]

unit_norm_l = sum(x**2 for x in L_SYMS) - 1  # (4)
unit_norm_r = sum(x**2 for x in R_SYMS) - 1  # (5)


def sym(name: str) -> sp.Symbol:
    """The real symbol the transcription reader produces for ``name``."""
    from derivations.paper.formulas import real_symbol

    return real_symbol(name)


def syms(*names: str) -> tuple[sp.Symbol, ...]:
    return tuple(sym(x) for x in names)


def units(value: Any) -> Any:
    return evaluate_units(value)


def mat(m: Any) -> ImmutableMatrix:
    return ImmutableMatrix(m)


def unit_table(p: PrintedForms, table: dict[tuple[str, str], Term]) -> dict[tuple[str, str], Any]:
    """A product table as read, its entries as unit expressions (units as symbols), for display."""
    return {(a.replace("_", ""), b.replace("_", "")): p[0].value(v, Env(units=False)) for (a, b), v in table.items()}
