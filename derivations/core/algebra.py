"""Isoclinic rotations and the matrix units of Sections II and III.

Everything here is built from two definitions, the left- and right-isoclinic
matrices (2) and (3).  The bases of (7) and (8) are *read off* those matrices
(``A_i`` is the coefficient matrix of ``l_i`` in (2), ``B_i`` that of ``r_i`` in
(3)); the units ``D_i`` of Section III are computed from their defining
products ``D_1 = A_1 B_1^{-1}``, ``D_2 = -A_2 B_2^{-1}``, ``D_3 = A_3 B_3^{-1}``,
and ``E_1 .. E_4`` from (19)-(22).  No basis matrix is typed in twice.

Coefficients are scalar first: ``(q0, q1, q2, q3)`` means
``q0 I + q1 A1 + q2 A2 + q3 A3`` (left) or the same with ``B_i`` (right).

>>> from derivations.core.algebra import A, B, I4
>>> A[0] ** 2 == -I4 and A[0] * B[1] == B[1] * A[0]
True
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import sympy as sp
from sympy import ImmutableMatrix, Rational

__all__ = [
    "l",
    "r",
    "I4",
    "Z4",
    "A",
    "B",
    "D",
    "E",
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

#: Coefficients of the left- and right-isoclinic matrices (2), (3).
l = sp.symbols("l_0:4", real=True)
r = sp.symbols("r_0:4", real=True)

I4 = ImmutableMatrix(sp.eye(4))
Z4 = ImmutableMatrix(sp.zeros(4, 4))


def _four(q: Sequence[object], name: str) -> tuple[sp.Expr, ...]:
    if isinstance(q, (str, bytes)) or not hasattr(q, "__len__") or len(q) != 4:
        raise ValueError(f"{name} must be a sequence of 4 coefficients (q0, q1, q2, q3), got {q!r}")
    return tuple(sp.sympify(x) for x in q)


def left_isoclinic(q: Sequence[object]) -> ImmutableMatrix:
    """The left-isoclinic matrix R^L of (2).

    >>> left_isoclinic((1, 0, 0, 0)) == I4
    True
    >>> left_isoclinic(l)[0, :]
    Matrix([[l_0, -l_3, l_2, -l_1]])
    """
    q0, q1, q2, q3 = _four(q, "left_isoclinic coefficients")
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

    >>> right_isoclinic(r)[3, :]
    Matrix([[-r_1, -r_2, -r_3, r_0]])
    """
    q0, q1, q2, q3 = _four(q, "right_isoclinic coefficients")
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
_A_all = _read_off(left_isoclinic(l), l)
#: I, B1, B2, B3 of (8): the coefficient matrices of r_0..r_3 in (3).
_B_all = _read_off(right_isoclinic(r), r)
assert _A_all[0] == I4 and _B_all[0] == I4  # (7), (8) start with the identity
A: tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix] = _A_all[1:]  # type: ignore[assignment]
B: tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix] = _B_all[1:]  # type: ignore[assignment]

#: D1, D2, D3 of Section III, from their definitions D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1.
D: tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix] = (
    ImmutableMatrix(A[0] * B[0].inv()),
    ImmutableMatrix(-A[1] * B[1].inv()),
    ImmutableMatrix(A[2] * B[2].inv()),
)

#: Signs of (I, D1, D2, D3) in (19)-(22): E_k = (1/4) sum_m sign[k][m] D_m (D_0 = I).
E_SIGNS: tuple[tuple[int, int, int, int], ...] = (
    (1, -1, 1, -1),  # (19)
    (1, 1, -1, -1),  # (20)
    (1, 1, 1, 1),  # (21)
    (1, -1, -1, 1),  # (22)
)

#: E1..E4 of (19)-(22), computed from D_i.
E: tuple[ImmutableMatrix, ...] = tuple(
    ImmutableMatrix(Rational(1, 4) * (s[0] * I4 + s[1] * D[0] + s[2] * D[1] + s[3] * D[2])) for s in E_SIGNS
)


def left_from_coefficients(q: Sequence[object]) -> ImmutableMatrix:
    """q0 I + q1 A1 + q2 A2 + q3 A3, eq. (7).

    >>> left_from_coefficients(l) == left_isoclinic(l)
    True
    """
    q0, q1, q2, q3 = _four(q, "coefficients")
    return ImmutableMatrix(q0 * I4 + q1 * A[0] + q2 * A[1] + q3 * A[2])


def right_from_coefficients(q: Sequence[object]) -> ImmutableMatrix:
    """q0 I + q1 B1 + q2 B2 + q3 B3, eq. (8).

    >>> right_from_coefficients(r) == right_isoclinic(r)
    True
    """
    q0, q1, q2, q3 = _four(q, "coefficients")
    return ImmutableMatrix(q0 * I4 + q1 * B[0] + q2 * B[1] + q3 * B[2])


def coefficients_in_basis(matrix: sp.MatrixBase, basis: Sequence[ImmutableMatrix]) -> tuple[sp.Expr, ...] | None:
    """Coefficients of ``matrix`` in an orthogonal basis of 4x4 matrices, or None.

    The bases {I, A_i}, {I, B_i}, {I, D_i} and {E_i} are orthogonal for the trace
    inner product, so the coefficient of ``X`` is tr(X^T M) / tr(X^T X); the
    result is returned only if the combination rebuilds ``matrix`` exactly.

    >>> coefficients_in_basis(2 * I4 + 3 * A[1], (I4,) + A)
    (2, 0, 3, 0)
    >>> coefficients_in_basis(B[0], (I4,) + A) is None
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
    c = coefficients_in_basis(matrix, (I4,) + A)
    if c is None:
        raise ValueError("matrix is not a combination of I, A1, A2, A3 (not left-isoclinic)")
    return c


def right_coefficients(matrix: sp.MatrixBase) -> tuple[sp.Expr, ...]:
    """(q0..q3) with matrix = q0 I + q1 B1 + q2 B2 + q3 B3; ValueError if not in that span.

    >>> right_coefficients(right_isoclinic((1, 2, 3, 4)))
    (1, 2, 3, 4)
    """
    c = coefficients_in_basis(matrix, (I4,) + B)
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
    p0, p1, p2, p3 = _four(p, "p")
    q0, q1, q2, q3 = _four(q, "q")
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

    >>> q_terms()[0] == (r[0] * left_isoclinic(l)).as_immutable()
    True
    """
    signs = (1, -1, 1)
    rl = left_isoclinic(l)
    return (ImmutableMatrix(r[0] * rl),) + tuple(
        ImmutableMatrix((r[i + 1] * signs[i] * A[i] * rl).expand()) for i in range(3)
    )


@cache
def k_terms() -> tuple[ImmutableMatrix, ...]:
    """K1..K4 of (23), derived from (18) by rewriting I, D_i in the E basis.

    With D_m = sum_k c[m][k] E_k (the inversion of (19)-(22)), (18) becomes
    sum_k E_k (sum_m c[m][k] Q_m), so K_k = sum_m c[m][k] Q_m.

    >>> sum((e * k for e, k in zip(E, k_terms())), Z4).expand() == (left_isoclinic(l) * right_isoclinic(r)).expand()
    True
    """
    inv = d_in_e_basis()
    qs = q_terms()
    return tuple(ImmutableMatrix(sum((inv[m][k] * qs[m] for m in range(4)), Z4).expand()) for k in range(4))


@cache
def d_in_e_basis() -> tuple[tuple[sp.Expr, ...], ...]:
    """Coefficients c[m][k] with D_m = sum_k c[m][k] E_k (D_0 = I): the inversion of (19)-(22).

    >>> d_in_e_basis()[0]
    (1, 1, 1, 1)
    """
    rows = []
    for dm in (I4,) + D:
        c = coefficients_in_basis(dm, E)
        if c is None:  # pragma: no cover - would mean (19)-(22) is not a basis
            raise ArithmeticError("I, D_i are not in the span of E_1..E_4")
        rows.append(c)
    return tuple(rows)


def basis_by_name() -> dict[str, ImmutableMatrix]:
    """Every named unit, for reading printed tables: I, 0, A1.., B1.., D1.., E1...

    >>> sorted(basis_by_name())[:3]
    ['0', 'A1', 'A2']
    """
    names: dict[str, ImmutableMatrix] = {"I": I4, "0": Z4}
    for letter, mats in (("A", A), ("B", B), ("D", D), ("E", E)):
        for i, m in enumerate(mats, start=1):
            names[f"{letter}{i}"] = m
    return names
