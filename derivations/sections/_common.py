"""Small helpers shared by the section modules: reading printed forms and comparing."""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from .. import printed
from ..algebra import l, r
from ..claims import Outcome
from ..proof import Proof, prove_equal
from ..transcription import evaluate_units, pieces, pmatrices, read

__all__ = [
    "display",
    "member",
    "members",
    "matrices_of",
    "units",
    "Outcome",
    "Proof",
    "prove_equal",
    "l",
    "r",
    "unit_norm_l",
    "unit_norm_r",
    "sym",
    "syms",
    "mat",
]

unit_norm_l = sum(x**2 for x in l) - 1  # (4)
unit_norm_r = sum(x**2 for x in r) - 1  # (5)


def sym(name: str) -> sp.Symbol:
    """The real symbol the transcription reader produces for ``name``."""
    from ..transcription import real_symbol

    return real_symbol(name)


def syms(*names: str) -> tuple[sp.Symbol, ...]:
    return tuple(sym(x) for x in names)


def display(key: str) -> str:
    return printed.DISPLAYS[key]


def members(key: str) -> list[str]:
    """The '='-separated members of the printed display ``key``."""
    return pieces(display(key))


def member(key: str, index: int, *, evaluate: bool = True) -> Any:
    """Member ``index`` of display ``key``, read (and its units evaluated to matrices)."""
    value = read(members(key)[index])
    return evaluate_units(value) if evaluate else value


def matrices_of(text: str) -> list[ImmutableMatrix]:
    """Every pmatrix of a printed string, read."""
    return [ImmutableMatrix(read(m)) for m in pmatrices(text)]


def units(value: Any) -> Any:
    return evaluate_units(value)


def mat(m: Any) -> ImmutableMatrix:
    return ImmutableMatrix(m)
