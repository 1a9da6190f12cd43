"""Isoclinic rotations and the matrix units of Sections II and III.

Everything here is built from two definitions, the left- and right-isoclinic
matrices (2) and (3).  The bases of (7) and (8) are *read off* those matrices
(``A_i`` is the coefficient matrix of ``l_i`` in (2), ``B_i`` that of ``r_i`` in
(3)); the units ``D_i`` of Section III are computed from their defining
products ``D_1 = A_1 B_1^{-1}``, ``D_2 = -A_2 B_2^{-1}``, ``D_3 = A_3 B_3^{-1}``,
and ``E_1 .. E_4`` from (19)-(22).  No basis matrix is typed in twice.

Coefficients are scalar first: ``(q0, q1, q2, q3)`` means
``q0 I + q1 A1 + q2 A2 + q3 A3`` (left) or the same with ``B_i`` (right).

The units are numbered as in the paper: ``A_[1]`` is A_1 (``A_[0]`` is an IndexError), and so are
``B_``, ``D_`` and ``E_``.  The coefficients of (2), (3) are ``L_SYMS`` = (l_0, .., l_3) and
``R_SYMS`` = (r_0, .., r_3).

>>> from derivations.core.algebra import A_, B_, I4
>>> A_[1] ** 2 == -I4 and A_[1] * B_[2] == B_[2] * A_[1]
True
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from functools import cache
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix, Rational

from .inputs import as_expression

__all__ = [
    "L_SYMS",
    "R_SYMS",
    "I4",
    "Z4",
    "PaperIndexed",
    "A_",
    "B_",
    "D_",
    "E_",
    "K_",
    "left_isoclinic",
    "right_isoclinic",
    "left_from_coefficients",
    "right_from_coefficients",
    "coefficients_in_basis",
    "left_coefficients",
    "right_coefficients",
    "quaternion_product",
    "q_terms",
    "k_terms",
    "basis_by_name",
]

#: Coefficients l_0..l_3 and r_0..r_3 of the left- and right-isoclinic matrices (2), (3).
L_SYMS: tuple[sp.Symbol, ...] = sp.symbols("l_0:4", real=True)
R_SYMS: tuple[sp.Symbol, ...] = sp.symbols("r_0:4", real=True)

I4 = ImmutableMatrix(sp.eye(4))
Z4 = ImmutableMatrix(sp.zeros(4, 4))


class PaperIndexed(Sequence[ImmutableMatrix]):
    """A family of units numbered as in the paper, from 1: ``A_[1]`` is A_1; ``A_[0]`` is an IndexError.

    Iterates in the paper's order; ``tuple(A_)`` is (A_1, A_2, A_3).

    >>> len(D_), D_[3] == D_[-1]
    (3, True)
    >>> A_[0]
    Traceback (most recent call last):
    ...
    IndexError: the paper numbers A_1..A_3; there is no A_0
    """

    def __init__(
        self, letter: str, members: Sequence[ImmutableMatrix] | Callable[[], Sequence[ImmutableMatrix]]
    ) -> None:
        """``members`` in the paper's order, or a function that derives them (called on first use)."""
        self.letter = letter
        self._source = members
        self._derived: tuple[ImmutableMatrix, ...] | None = None

    @property
    def _members(self) -> tuple[ImmutableMatrix, ...]:
        if self._derived is None:
            self._derived = tuple(self._source() if callable(self._source) else self._source)
        return self._derived

    def __len__(self) -> int:
        return len(self._members)

    def __getitem__(self, i: Any) -> Any:
        n = len(self._members)
        if isinstance(i, slice) or not isinstance(i, int) or isinstance(i, bool):
            raise TypeError(f"{self.letter}_ is indexed by the paper's number i of {self.letter}_i, got {i!r}")
        if i == 0 or not -n <= i <= n:
            raise IndexError(f"the paper numbers {self.letter}_1..{self.letter}_{n}; there is no {self.letter}_{i}")
        return self._members[i - 1 if i > 0 else i]

    def __iter__(self) -> Iterator[ImmutableMatrix]:
        return iter(self._members)

    def __repr__(self) -> str:
        return f"PaperIndexed({self.letter!r}, {len(self)} units {self.letter}_1..{self.letter}_{len(self)})"


def _four(q: Sequence[object], name: str, func: str) -> tuple[sp.Expr, ...]:
    """The 4 coefficients as sympy expressions by ``sympify(strict=True)``: a string (which ``sympify`` would run
    as Python code) is a TypeError naming ``func`` and the argument, never evaluated."""
    if isinstance(q, (str, bytes)) or not hasattr(q, "__len__") or len(q) != 4:
        raise ValueError(f"{name} must be a sequence of 4 coefficients (q0, q1, q2, q3), got {q!r}")
    arg = name if len(name) == 1 else "q"  # the argument's name: p, q of quaternion_product, else q
    return tuple(as_expression(func, f"{arg}[{k}]", x) for k, x in enumerate(q))


def left_isoclinic(q: Sequence[object]) -> ImmutableMatrix:
    """The left-isoclinic matrix R^L of (2).

    >>> left_isoclinic((1, 0, 0, 0)) == I4
    True
    >>> left_isoclinic(L_SYMS)[0, :]
    Matrix([[l_0, -l_3, l_2, -l_1]])
    """
    q0, q1, q2, q3 = _four(q, "left_isoclinic coefficients", "left_isoclinic")
    return ImmutableMatrix(
        [
            [q0, -q3, q2, -q1],
            [q3, q0, -q1, -q2],
            [-q2, q1, q0, -q3],
            [q1, q2, q3, q0],
        ]
    )


def right_isoclinic(q: Sequence[object]) -> ImmutableMatrix:
    """The right-isoclinic matrix R^R of (3).

    >>> right_isoclinic(R_SYMS)[3, :]
    Matrix([[-r_1, -r_2, -r_3, r_0]])
    """
    q0, q1, q2, q3 = _four(q, "right_isoclinic coefficients", "right_isoclinic")
    return ImmutableMatrix(
        [
            [q0, -q3, q2, q1],
            [q3, q0, -q1, q2],
            [-q2, q1, q0, q3],
            [-q1, -q2, -q3, q0],
        ]
    )


def _read_off(matrix: ImmutableMatrix, syms: Sequence[sp.Symbol]) -> tuple[ImmutableMatrix, ...]:
    return tuple(ImmutableMatrix(matrix.diff(s)) for s in syms)


#: I, A1, A2, A3 of (7): the coefficient matrices of l_0..l_3 in (2).
_A_all = _read_off(left_isoclinic(L_SYMS), L_SYMS)
#: I, B1, B2, B3 of (8): the coefficient matrices of r_0..r_3 in (3).
_B_all = _read_off(right_isoclinic(R_SYMS), R_SYMS)
assert _A_all[0] == I4 and _B_all[0] == I4  # (7), (8) start with the identity
#: A_1, A_2, A_3 of (7), numbered as in the paper.
A_ = PaperIndexed("A", _A_all[1:])
#: B_1, B_2, B_3 of (8), numbered as in the paper.
B_ = PaperIndexed("B", _B_all[1:])

#: D_1, D_2, D_3 of Section III, from their definitions D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1.
D_ = PaperIndexed(
    "D",
    (
        ImmutableMatrix(A_[1] * B_[1].inv()),
        ImmutableMatrix(-A_[2] * B_[2].inv()),
        ImmutableMatrix(A_[3] * B_[3].inv()),
    ),
)

#: Signs of (I, D1, D2, D3) in (19)-(22): E_k = (1/4) sum_m sign[k][m] D_m (D_0 = I).
E_SIGNS: tuple[tuple[int, int, int, int], ...] = (
    (1, -1, 1, -1),  # (19)
    (1, 1, -1, -1),  # (20)
    (1, 1, 1, 1),  # (21)
    (1, -1, -1, 1),  # (22)
)

#: E_1..E_4 of (19)-(22), computed from D_i, numbered as in the paper.
E_ = PaperIndexed(
    "E",
    tuple(ImmutableMatrix(Rational(1, 4) * (s[0] * I4 + s[1] * D_[1] + s[2] * D_[2] + s[3] * D_[3])) for s in E_SIGNS),
)


def left_from_coefficients(q: Sequence[object]) -> ImmutableMatrix:
    """q0 I + q1 A1 + q2 A2 + q3 A3, eq. (7).

    >>> left_from_coefficients(L_SYMS) == left_isoclinic(L_SYMS)
    True
    """
    q0, q1, q2, q3 = _four(q, "coefficients", "left_from_coefficients")
    return ImmutableMatrix(q0 * I4 + q1 * A_[1] + q2 * A_[2] + q3 * A_[3])


def right_from_coefficients(q: Sequence[object]) -> ImmutableMatrix:
    """q0 I + q1 B1 + q2 B2 + q3 B3, eq. (8).

    >>> right_from_coefficients(R_SYMS) == right_isoclinic(R_SYMS)
    True
    """
    q0, q1, q2, q3 = _four(q, "coefficients", "right_from_coefficients")
    return ImmutableMatrix(q0 * I4 + q1 * B_[1] + q2 * B_[2] + q3 * B_[3])


def coefficients_in_basis(matrix: sp.MatrixBase, basis: Sequence[ImmutableMatrix]) -> tuple[sp.Expr, ...] | None:
    """Coefficients of ``matrix`` in an orthogonal basis of 4x4 matrices, or None.

    The bases {I, A_i}, {I, B_i}, {I, D_i} and {E_i} are orthogonal for the trace
    inner product, so the coefficient of ``X`` is tr(X^T M) / tr(X^T X); the
    result is returned only if the combination rebuilds ``matrix`` exactly.

    >>> coefficients_in_basis(2 * I4 + 3 * A_[2], (I4, *A_))
    (2, 0, 3, 0)
    >>> coefficients_in_basis(B_[1], (I4, *A_)) is None
    True
    """
    m = ImmutableMatrix(matrix)
    coeffs = []
    for x in basis:
        norm = (x.T * x).trace()
        coeffs.append(sp.expand((x.T * m).trace() / norm))
    rebuilt = sum((c * x for c, x in zip(coeffs, basis)), Z4)
    if any(sp.expand(e) != 0 for e in (rebuilt - m)):
        return None
    return tuple(coeffs)


def left_coefficients(matrix: sp.MatrixBase) -> tuple[sp.Expr, ...]:
    """(q0..q3) with matrix = q0 I + q1 A1 + q2 A2 + q3 A3; ValueError if not in that span.

    >>> left_coefficients(left_isoclinic((1, 2, 3, 4)))
    (1, 2, 3, 4)
    """
    c = coefficients_in_basis(matrix, (I4, *A_))
    if c is None:
        raise ValueError("matrix is not a combination of I, A1, A2, A3 (not left-isoclinic)")
    return c


def right_coefficients(matrix: sp.MatrixBase) -> tuple[sp.Expr, ...]:
    """(q0..q3) with matrix = q0 I + q1 B1 + q2 B2 + q3 B3; ValueError if not in that span.

    >>> right_coefficients(right_isoclinic((1, 2, 3, 4)))
    (1, 2, 3, 4)
    """
    c = coefficients_in_basis(matrix, (I4, *B_))
    if c is None:
        raise ValueError("matrix is not a combination of I, B1, B2, B3 (not right-isoclinic)")
    return c


def quaternion_product(p: Sequence[object], q: Sequence[object]) -> tuple[sp.Expr, ...]:
    """Hamilton's product of scalar-first quaternions, from i^2 = j^2 = k^2 = ijk = -1.

    This is the independent reference against which (9)-(13) are checked:
    left_isoclinic(p) * left_isoclinic(q) == left_isoclinic(p * q).

    >>> quaternion_product((0, 1, 0, 0), (0, 0, 1, 0))
    (0, 0, 0, 1)
    """
    p0, p1, p2, p3 = _four(p, "p", "quaternion_product")
    q0, q1, q2, q3 = _four(q, "q", "quaternion_product")
    return tuple(
        sp.expand(x)
        for x in (
            p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
        )
    )


@cache
def q_terms() -> tuple[ImmutableMatrix, ...]:
    """Q0..Q3 of (18), derived: R^L R^R = Q0 + D1 Q1 + D2 Q2 + D3 Q3.

    Substituting B_i = s_i D_i A_i (s = +1, -1, +1, the signs of the D_i
    definitions) into (8) gives R^R R^L = r0 R^L + sum_i r_i s_i D_i (A_i R^L),
    hence Q_i = r_i s_i A_i R^L.

    >>> q_terms()[0] == (R_SYMS[0] * left_isoclinic(L_SYMS)).as_immutable()
    True
    """
    signs = (1, -1, 1)  # s_1, s_2, s_3
    rl = left_isoclinic(L_SYMS)
    return (ImmutableMatrix(R_SYMS[0] * rl),) + tuple(
        ImmutableMatrix((R_SYMS[i] * signs[i - 1] * A_[i] * rl).expand()) for i in (1, 2, 3)
    )


@cache
def k_terms() -> tuple[ImmutableMatrix, ...]:
    """K1..K4 of (23), derived from (18) by rewriting I, D_i in the E basis; ``k_terms()[0]`` is K_1 (for the
    paper's numbering, use :data:`K_`: ``K_[1]``).

    With D_m = sum_k c[m][k] E_k (the inversion of (19)-(22)), (18) becomes
    sum_k E_k (sum_m c[m][k] Q_m), so K_k = sum_m c[m][k] Q_m.

    >>> lr = left_isoclinic(L_SYMS) * right_isoclinic(R_SYMS)
    >>> sum((e * k for e, k in zip(E_, k_terms())), Z4).expand() == lr.expand()
    True
    """
    inv = d_in_e_basis()
    qs = q_terms()
    return tuple(ImmutableMatrix(sum((inv[m][k] * qs[m] for m in range(4)), Z4).expand()) for k in range(4))


#: K_1..K_4 of (23), numbered as in the paper (``K_[1]`` is K_1), derived on first use by :func:`k_terms`.
K_ = PaperIndexed("K", lambda: k_terms())


@cache
def d_in_e_basis() -> tuple[tuple[sp.Expr, ...], ...]:
    """Coefficients c[m][k] with D_m = sum_k c[m][k] E_k (D_0 = I): the inversion of (19)-(22).

    >>> d_in_e_basis()[0]
    (1, 1, 1, 1)
    """
    rows = []
    for dm in (I4, *D_):
        c = coefficients_in_basis(dm, tuple(E_))
        assert c is not None, "I, D_i are not in the span of E_1..E_4: (19)-(22) would not be a basis"
        rows.append(c)
    return tuple(rows)


def basis_by_name() -> dict[str, ImmutableMatrix]:
    """Every named unit, for reading printed tables: I, 0, A1.., B1.., D1.., E1...

    >>> sorted(basis_by_name())[:3]
    ['0', 'A1', 'A2']
    """
    names: dict[str, ImmutableMatrix] = {"I": I4, "0": Z4}
    for family in (A_, B_, D_, E_):
        for i, m in enumerate(family, start=1):
            names[f"{family.letter}{i}"] = m
    return names
