r"""The bold units of the paper as noncommuting symbols that print as the paper prints them.

A unit is a letter and, but for the identity I and the zero matrix 0, an index: A_1..A_3 and B_1..B_3 of
(7), (8), D_1..D_3 of Section III, E_1..E_4 of (19)-(22), and the matrix-valued Q_0..Q_3 of (18) and
K_1..K_4 of (23).  :class:`Unit` is the one place that spells a unit in LaTeX (``\mathbf{A}_1``, as the
transcription prints it) and reads it back, so ``sympy.latex`` of any expression in units needs no
post-processing.

>>> import sympy as sp
>>> a1, b2 = unit("A1"), unit("B2")
>>> sp.latex(2 * a1 * b2 - unit("0"))
'2 \\mathbf{A}_1 \\mathbf{B}_2 - \\mathbf{0}'
>>> a1 * b2 == b2 * a1, a1.letter, a1.index
(False, 'A', 1)
>>> signed_unit(-unit("A3").matrix)
(-1, A3)
"""

from __future__ import annotations

import re
from functools import cache
from typing import Any

import sympy as sp

from .algebra import basis_by_name

__all__ = ["Unit", "unit", "units", "from_latex", "signed_unit", "BOLD_UNIT"]

#: The name of a unit: a letter and its index (A1, Q0, K4), I, or 0 (its symbol is named ``Zero``).
_NAME = re.compile(r"([ABDEKQ])(\d)|I|0")
#: A bold unit in the paper's LaTeX: ``\mathbf{A}_1``, ``\mathbf{I}``, ``\mathbf{0}`` (as :class:`Unit` prints it).
BOLD_UNIT = re.compile(r"\\mathbf\{([ABDEKQ])\}_(\d)|\\mathbf\{([I0])\}")


class Unit(sp.Symbol):
    r"""A bold unit of the paper: a noncommuting symbol printed (LaTeX) as the paper prints it.

    Its symbol name is the unit's name (``A1``, ``I``) except for the zero matrix, named ``Zero`` (an
    identifier, and not to be read as the number 0 in ``str``).  Sorted, hence printed, exactly where a plain
    noncommutative ``Symbol`` of the same name would be.

    >>> Unit("A1") == unit("A1"), sp.latex(Unit("Zero")), Unit("Zero").letter
    (True, '\\mathbf{0}', '0')
    >>> Unit("A0")
    Traceback (most recent call last):
    ...
    ValueError: not a unit of the paper: 'A0' (A1..A3, B1..B3, D1..D3, E1..E4, Q0..Q3, K1..K4, I, Zero)
    """

    def __new__(cls, name: str, **assumptions: Any) -> Unit:
        if assumptions.pop("commutative", False) or assumptions:
            raise TypeError(f"a unit is noncommutative and has no other assumptions, got {assumptions}")
        if name not in _ALL:
            raise ValueError(
                f"not a unit of the paper: {name!r} (A1..A3, B1..B3, D1..D3, E1..E4, Q0..Q3, K1..K4, I, Zero)"
            )
        return super().__new__(cls, name, commutative=False)  # type: ignore[no-any-return]

    @classmethod
    def class_key(cls) -> tuple[int, int, str]:  # sorted (hence printed) where Symbol(name) was
        return sp.Symbol.class_key()

    @property
    def letter(self) -> str:
        """The unit's letter: A, B, D, E, Q, K, I, or 0 for the zero matrix."""
        return "0" if self.name == "Zero" else self.name[0]

    @property
    def index(self) -> int | None:
        """The unit's index as the paper numbers it (A_1 has 1), None for I and 0."""
        return int(self.name[1:]) if len(self.name) == 2 else None

    @property
    def key(self) -> str:
        """The unit's name as :func:`derivations.core.algebra.basis_by_name` keys it (``A1``, ``I``, ``0``)."""
        return self.letter + ("" if self.index is None else str(self.index))

    @property
    def matrix(self) -> sp.ImmutableMatrix:
        """The 4x4 matrix of the unit (KeyError for Q_i and K_i, which are matrix-valued functions of l, r)."""
        return basis_by_name()[self.key]

    def _latex(self, printer: Any = None) -> str:
        sub = "" if self.index is None else f"_{self.index}"
        return rf"\mathbf{{{self.letter}}}{sub}"


_ALL = frozenset(
    ["I", "Zero"]
    + [f"{x}{i}" for x, n in (("A", 3), ("B", 3), ("D", 3), ("E", 4)) for i in range(1, n + 1)]
    + [f"Q{i}" for i in range(4)]
    + [f"K{i}" for i in range(1, 5)]
)


def unit(name: str) -> Unit:
    """The unit of a name as the paper and :func:`basis_by_name` spell it: ``A1``, ``I``, ``0``.

    >>> unit("0").name, unit("E4").index
    ('Zero', 4)
    """
    if not _NAME.fullmatch(name):
        raise ValueError(f"not a unit name: {name!r} (a letter and index such as A1, or I, or 0)")
    return Unit("Zero" if name == "0" else name)


@cache
def units() -> tuple[Unit, ...]:
    """The units with a constant matrix, in the order of :func:`basis_by_name`: I, 0, A_1, ..., E_4.

    >>> [u.key for u in units()][:4]
    ['I', '0', 'A1', 'A2']
    """
    return tuple(unit(name) for name in basis_by_name())


def from_latex(match: re.Match[str]) -> Unit:
    r"""The unit of a match of :data:`BOLD_UNIT` (``\mathbf{A}_1`` -> A1).

    >>> from_latex(BOLD_UNIT.search(r"2 \mathbf{D}_3"))
    D3
    """
    letter, digit, alone = match.groups()
    return unit(alone if alone else letter + digit)


def signed_unit(m: sp.MatrixBase) -> tuple[int, Unit] | None:
    """(sign, unit) with ``m == sign * unit.matrix`` (+1 or -1), the first in the order of :func:`units`; None if
    ``m`` is no unit and no negated unit.

    >>> signed_unit(basis_by_name()["D2"]), signed_unit(sp.ones(4, 4))
    ((1, D2), None)
    """
    mat = sp.ImmutableMatrix(m)
    for u in units():
        if mat == u.matrix:
            return 1, u
        if u.key != "0" and mat == -u.matrix:
            return -1, u
    return None
