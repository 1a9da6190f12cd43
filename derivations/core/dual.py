"""Dual numbers a + eps b with eps**2 = 0, and dual 4x4 matrices (Sections V-VII).

A dual number is kept as the pair (a, b) of sympy expressions, never as a
polynomial in ``eps`` (``expr.subs(eps**2, 0)`` does not reliably remove higher
powers).  Functions extend by f(a + eps b) = f(a) + eps b f'(a), the Taylor
expansion the paper uses after (41).  ``eps`` is the display symbol.

>>> x = Dual(1, 2)
>>> x * x
Dual(1, 4)
>>> (x * x).expr
4*varepsilon + 1
>>> Dual.from_expr(3 + 5 * eps).dual
5
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Union

import sympy as sp
from sympy import ImmutableMatrix
from sympy.printing.precedence import PRECEDENCE

from .inputs import as_expression, refuse_nested_strings, refuse_strings
from .polys import expression_kind, poly_ring

__all__ = [
    "eps",
    "Dual",
    "DualMatrix",
    "split_dual",
    "truncate",
    "has_eps",
]


class DualUnit(sp.Symbol):
    r"""The class of ``eps``: printed as ``varepsilon`` (LaTeX ``\varepsilon``), yet distinct from a user's
    ``sp.Symbol("varepsilon")``, which stays an ordinary symbol.

    >>> eps == sp.Symbol("varepsilon"), str(eps), sp.latex(eps)
    (False, 'varepsilon', '\\varepsilon')
    """

    @classmethod
    def class_key(cls) -> tuple[int, int, str]:  # sorted (hence printed) exactly where Symbol("varepsilon") was
        return sp.Symbol.class_key()


#: The dual unit of Section V, eps**2 = 0 (printed as \varepsilon).
eps = DualUnit("varepsilon")

DualLike = Union["Dual", int, float, sp.Expr]


def has_eps(obj: object) -> bool:
    """True if a sympy expression or matrix mentions ``eps``.

    >>> has_eps(1 + eps), has_eps(sp.Matrix([[1, 2]]))
    (True, False)
    """
    return (
        isinstance(obj, sp.Basic)
        and eps in obj.free_symbols
        or (isinstance(obj, sp.MatrixBase) and any(eps in e.free_symbols for e in obj))
    )


def split_dual(expr: object) -> tuple[sp.Expr, sp.Expr]:
    """Split a + eps b (a, b free of eps) into (a, b).

    Raises ValueError when ``expr`` is not of degree <= 1 in eps: an eps**2 term
    means the caller forgot to truncate (see :func:`truncate`), and a non
    polynomial dependence (1/(1+eps)) has no meaning as written.

    >>> split_dual(sp.Rational(1, 2) + 2 * eps)
    (1/2, 2)
    >>> split_dual(eps**2)
    Traceback (most recent call last):
    ...
    ValueError: eps**2 term in varepsilon**2: dual entries are linear in eps; reduce with derivations.core.dual.truncate
    """
    refuse_strings("split_dual", expr)
    e = as_expression("split_dual", "expr", expr)
    if eps not in e.free_symbols:
        return e, sp.Integer(0)
    parts = _eps_coefficients(sp.expand(e))
    if parts is None:
        raise ValueError(f"{expr} is not a polynomial in eps")
    a, b, degree = parts
    if degree > 1:
        raise ValueError(
            f"eps**{degree} term in {expr}: dual entries are linear in eps; reduce with derivations.core.dual.truncate"
        )
    return a, b


def _eps_coefficients(e: sp.Expr) -> tuple[sp.Expr, sp.Expr, int] | None:
    """(c_0, c_1, d) with e = c_0 + c_1 eps + (terms in eps**2 .. eps**d) for an expanded e (c_k free of eps),
    or None if e is not a polynomial in eps.

    The terms of the expanded sum are read one by one (``as_coeff_exponent``): the same c_0, c_1 as
    ``Poly(e, eps).coeff_monomial``, several times faster on large entries; the higher coefficients are not built.
    """
    terms: tuple[list[sp.Expr], list[sp.Expr]] = ([], [])
    degree = 0
    for term in sp.Add.make_args(e):
        c, k = term.as_coeff_exponent(eps)
        if not (k.is_Integer and k >= 0) or eps in c.free_symbols:
            return None
        if k < 2:
            terms[int(k)].append(c)
        degree = max(degree, int(k))
    return sp.Add(*terms[0]), sp.Add(*terms[1]), degree


def truncate(obj: sp.Basic | sp.MatrixBase) -> sp.Basic | ImmutableMatrix:
    """Reduce an expression or matrix modulo eps**2.

    >>> truncate((1 + eps) ** 3)
    3*varepsilon + 1
    >>> truncate(sp.Matrix([[eps**2 + eps]]))
    Matrix([[varepsilon]])
    """
    refuse_strings("truncate", obj)
    if isinstance(obj, sp.MatrixBase):
        return ImmutableMatrix(obj.shape[0], obj.shape[1], [truncate(e) for e in obj])
    e = sp.expand(as_expression("truncate", "obj", obj))
    if eps not in e.free_symbols:
        return e
    parts = _eps_coefficients(e)
    if parts is None:  # not a polynomial in eps: Poly says why (PolynomialError)
        poly = sp.Poly(e, eps)
        parts = (poly.coeff_monomial(1), poly.coeff_monomial(eps), 1)  # pragma: no cover - Poly raises above
    return sp.expand(parts[0] + eps * parts[1])


def _is_nonzero(x: sp.Expr) -> bool:
    z = sp.cancel(as_expression("Dual", "value", x))
    return z.is_zero is False


@dataclass(frozen=True)
class Dual:
    """The dual number real + eps * dual.

    >>> Dual(0, 1) * Dual(0, 1)
    Dual(0, 0)
    >>> Dual(2, 3) / Dual(2, 3)
    Dual(1, 0)
    """

    real: sp.Expr
    dual: sp.Expr

    def __init__(self, real: object, dual: object = 0) -> None:
        """Both parts by ``sympify(strict=True)``: TypeError for a string, None, a list or a non-scalar,
        ValueError for NaN or an infinity (no dual number).

        >>> Dual(float("inf"))
        Traceback (most recent call last):
        ...
        ValueError: Dual: real part is oo; NaN and infinities are no numbers here
        >>> Dual([1, 2])
        Traceback (most recent call last):
        ...
        TypeError: Dual: real part must be a number or a sympy expression, got list [1, 2]
        """
        refuse_strings("Dual", real, dual)
        object.__setattr__(self, "real", as_expression("Dual", "real part", real, finite=True))
        object.__setattr__(self, "dual", as_expression("Dual", "dual part", dual, finite=True))

    def __repr__(self) -> str:
        return f"Dual({self.real}, {self.dual})"

    @classmethod
    def from_expr(cls, expr: object) -> Dual:
        """Dual from a + eps b (see :func:`split_dual`)."""
        return cls(*split_dual(expr))

    @staticmethod
    def lift(x: DualLike) -> Dual:
        return x if isinstance(x, Dual) else Dual.from_expr(x)

    @property
    def expr(self) -> sp.Expr:
        """a + eps b as a sympy expression."""
        return sp.expand(self.real) + eps * sp.expand(self.dual) if self.dual != 0 else self.real

    def expand(self) -> Dual:
        """Both parts multiplied out.

        >>> x = sp.Symbol("x")
        >>> Dual(x * (x + 1), 2 * (x + 1)).expand()
        Dual(x**2 + x, 2*x + 2)
        """
        return Dual(sp.expand(self.real), sp.expand(self.dual))

    def __add__(self, other: DualLike) -> Dual:
        o = Dual.lift(other)
        return Dual(self.real + o.real, self.dual + o.dual)

    __radd__ = __add__

    def __neg__(self) -> Dual:
        return Dual(-self.real, -self.dual)

    def __sub__(self, other: DualLike) -> Dual:
        return self + (-Dual.lift(other))

    def __rsub__(self, other: DualLike) -> Dual:
        return Dual.lift(other) - self

    def __mul__(self, other: DualLike) -> Dual:
        o = Dual.lift(other)
        return Dual(self.real * o.real, self.real * o.dual + self.dual * o.real)

    __rmul__ = __mul__

    def inverse(self) -> Dual:
        """1/(a + eps b) = 1/a - eps b/a**2; ZeroDivisionError when a is zero.

        >>> Dual(2, 1).inverse()
        Dual(1/2, -1/4)
        """
        if not _is_nonzero(self.real):
            raise ZeroDivisionError(f"dual number {self} has a real part that is not provably nonzero")
        return Dual(1 / self.real, -self.dual / self.real**2)

    def __truediv__(self, other: DualLike) -> Dual:
        return self * Dual.lift(other).inverse()

    def __rtruediv__(self, other: DualLike) -> Dual:
        return Dual.lift(other) * self.inverse()

    def __pow__(self, n: int) -> Dual:
        if not isinstance(n, int):
            raise TypeError("Dual ** n takes an integer n; use Dual.apply for other functions")
        if n < 0:
            return (self ** (-n)).inverse()
        return Dual(self.real**n, n * self.real ** (n - 1) * self.dual if n else 0)

    def __eq__(self, other: object) -> bool:
        """Equal expanded parts; a number or sympy expression is the dual with zero dual part; anything else is
        not equal (Python's fallback, by NotImplemented).

        >>> Dual(2, 0) == 2, Dual(2, 1) == 2, Dual(2, 0) == "2"
        (True, False, False)
        """
        if not isinstance(other, (Dual, int, float, sp.Basic)):
            return NotImplemented
        o = Dual.lift(other)
        return sp.expand(self.real - o.real) == 0 and sp.expand(self.dual - o.dual) == 0

    def __hash__(self) -> int:
        """The hash of the expanded parts: ``==`` compares the expanded parts, so equal duals hash alike
        (a dual with zero dual part hashes as its expanded real part, which it also equals).

        >>> x = sp.Symbol("x")
        >>> Dual(x * (x + 1), 0) == Dual(x**2 + x, 0), hash(Dual(x * (x + 1), 0)) == hash(Dual(x**2 + x, 0))
        (True, True)
        >>> Dual(x * (x + 1), 0) == x**2 + x, hash(Dual(x * (x + 1), 0)) == hash(x**2 + x)
        (True, True)
        """
        real, dual = sp.expand(self.real), sp.expand(self.dual)
        return hash(real) if dual == 0 else hash((real, dual))

    def _latex(self, printer: Any) -> str:
        r"""a + b eps with eps printed as everywhere in the package (``\varepsilon``), the sympy printer protocol.

        >>> sp.latex(Dual(1, 4)), sp.latex(Dual(sp.Symbol("x"), -sp.Symbol("y") - 1)), sp.latex(Dual(0, 1))
        ('1 + 4 \\varepsilon', 'x - \\left(y + 1\\right) \\varepsilon', '\\varepsilon')
        """
        unit = printer._print(eps)
        if self.dual == 0:
            return str(printer._print(self.real))
        negative = self.dual.could_extract_minus_sign()
        b = -self.dual if negative else self.dual
        term = unit if b == 1 else f"{printer.parenthesize(b, PRECEDENCE['Mul'])} {unit}"
        if self.real == 0:
            return ("-" if negative else "") + term
        return f"{printer._print(self.real)} {'-' if negative else '+'} {term}"

    def subs(self, *args: Any, **kwargs: Any) -> Dual:
        """``sympy.Basic.subs`` applied to both parts.

        >>> x = sp.Symbol("x")
        >>> Dual(x, x**2).subs(x, 3)
        Dual(3, 9)
        """
        return Dual(self.real.subs(*args, **kwargs), self.dual.subs(*args, **kwargs))

    def apply(self, f: Callable[[sp.Expr], sp.Expr]) -> Dual:
        """f(a + eps b) = f(a) + eps b f'(a), the expansion quoted after (41).

        >>> Dual(0, 1).apply(sp.sin)
        Dual(0, 1)
        """
        x = sp.Dummy("x")
        fx = f(x)
        return Dual(fx.subs(x, self.real), self.dual * sp.diff(fx, x).subs(x, self.real))


def dsin(x: DualLike) -> Dual:
    """sin(a + eps b) = sin a + eps b cos a.

    >>> dsin(Dual(sp.pi / 2, 3))
    Dual(1, 0)
    """
    return Dual.lift(x).apply(sp.sin)


def dcos(x: DualLike) -> Dual:
    """cos(a + eps b) = cos a - eps b sin a.

    >>> dcos(Dual(0, 3))
    Dual(1, 0)
    """
    return Dual.lift(x).apply(sp.cos)


def dsqrt(x: DualLike) -> Dual:
    """sqrt(a + eps b) = sqrt a + eps b / (2 sqrt a); ValueError when a is not provably nonzero.

    >>> dsqrt(Dual(4, 1))
    Dual(2, 1/4)
    """
    d = Dual.lift(x)
    if not _is_nonzero(d.real):
        raise ValueError(f"sqrt of dual number {d}: its real part is not provably nonzero")
    root = sp.sqrt(d.real)
    return Dual(root, d.dual / (2 * root))


def datan2(y: DualLike, x: DualLike) -> Dual:
    """atan2(y, x) for duals: atan2(y0, x0) + eps (x0 y1 - y0 x1) / (x0**2 + y0**2).

    >>> datan2(Dual(1, 0), Dual(0, 1))
    Dual(pi/2, -1)
    """
    yy, xx = Dual.lift(y), Dual.lift(x)
    den = xx.real**2 + yy.real**2
    if not _is_nonzero(den):
        raise ValueError("atan2 of dual numbers with both real parts zero")
    return Dual(sp.atan2(yy.real, xx.real), (xx.real * yy.dual - yy.real * xx.dual) / den)


def dacos(x: DualLike) -> Dual:
    """acos(a + eps b) = acos a - eps b / sqrt(1 - a**2); ValueError at a = +-1.

    >>> dacos(Dual(sp.Rational(1, 2), -2))
    Dual(pi/3, 4*sqrt(3)/3)
    """
    d = Dual.lift(x)
    den = 1 - d.real**2
    if not _is_nonzero(den):
        raise ValueError(f"acos of {d}: derivative undefined where the real part is +-1")
    return Dual(sp.acos(d.real), sp.radsimp(-d.dual / sp.sqrt(den)))


@dataclass(frozen=True)
class DualMatrix:
    """A dual matrix M0 + eps M1, the pair (M0, M1).

    >>> X = DualMatrix.from_matrix(sp.Matrix([[1, eps], [-eps, 1]]))
    >>> (X @ X).to_matrix()
    Matrix([
    [            1, 2*varepsilon],
    [-2*varepsilon,            1]])
    """

    real: ImmutableMatrix
    dual: ImmutableMatrix

    @classmethod
    def from_matrix(cls, m: sp.MatrixBase) -> DualMatrix:
        """Split a matrix with entries a + eps b; ValueError on eps**2 terms (see :func:`split_dual`).

        TypeError for string entries (``sympy.Matrix`` would evaluate them as Python code).

        >>> DualMatrix.from_matrix([["1"]])  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        TypeError: DualMatrix.from_matrix: m holds the string '1'; ...
        """
        refuse_nested_strings("DualMatrix.from_matrix", "m", m)
        m = sp.Matrix(m)
        parts = []
        for k, e in enumerate(m):
            try:
                parts.append(split_dual(e))
            except ValueError as exc:
                i, j = divmod(k, m.shape[1])
                raise ValueError(f"entry ({i + 1}, {j + 1}): {exc}") from None
        rows, cols = m.shape
        return cls(
            ImmutableMatrix(rows, cols, [p[0] for p in parts]),
            ImmutableMatrix(rows, cols, [p[1] for p in parts]),
        )

    def to_matrix(self) -> ImmutableMatrix:
        """The matrix M0 + eps M1, of any shape.

        >>> DualMatrix.from_matrix(sp.Matrix([[1, 2 + eps, 3 * eps]])).to_matrix()
        Matrix([[1, varepsilon + 2, 3*varepsilon]])
        """
        return ImmutableMatrix(
            self.real.shape[0], self.real.shape[1], [Dual(a, b).expr for a, b in zip(self.real, self.dual)]
        )

    def __matmul__(self, other: DualMatrix) -> DualMatrix:
        return DualMatrix(
            ImmutableMatrix(self.real * other.real),
            ImmutableMatrix(self.real * other.dual + self.dual * other.real),
        )

    def __add__(self, other: DualMatrix) -> DualMatrix:
        return DualMatrix(ImmutableMatrix(self.real + other.real), ImmutableMatrix(self.dual + other.dual))

    def __sub__(self, other: DualMatrix) -> DualMatrix:
        return DualMatrix(ImmutableMatrix(self.real - other.real), ImmutableMatrix(self.dual - other.dual))

    @property
    def T(self) -> DualMatrix:  # noqa: N802 - matrix transpose, as in sympy
        return DualMatrix(self.real.T, self.dual.T)

    def entry(self, i: int, j: int) -> Dual:
        """Entry (i, j), numbered from 0, as a :class:`Dual`.

        >>> DualMatrix.from_matrix(sp.Matrix([[1, 2 + eps]])).entry(0, 1)
        Dual(2, 1)
        """
        return Dual(self.real[i, j], self.dual[i, j])

    def applyfunc(self, f: Callable[[sp.Expr], sp.Expr]) -> DualMatrix:
        return DualMatrix(self.real.applyfunc(f), self.dual.applyfunc(f))


def dual_product(*factors: sp.MatrixBase) -> ImmutableMatrix:
    """The product of matrices with entries a + eps b, reduced modulo eps**2 factor by factor.

    Multiplying the (real, dual) pairs keeps every intermediate linear in eps, which
    is much cheaper than expanding the full product and truncating at the end.

    >>> dual_product(sp.Matrix([[1, eps]]), sp.Matrix([[eps], [1]]))
    Matrix([[2*varepsilon]])
    """
    if not factors:
        raise ValueError("dual_product needs at least one factor")
    return _dual_product(tuple(ImmutableMatrix(f) for f in factors))


@lru_cache(maxsize=256)
def _dual_product(factors: tuple[ImmutableMatrix, ...]) -> ImmutableMatrix:
    # cached: a claim's derivation and its reading of the printed form multiply the same factors
    sparse = _dual_product_sparse(factors)
    if sparse is not None:
        return sparse
    acc = DualMatrix.from_matrix(factors[0])
    for f in factors[1:]:
        acc = acc @ DualMatrix.from_matrix(f)
    return acc.applyfunc(sp.expand).to_matrix()


def _dual_product_sparse(factors: tuple[ImmutableMatrix, ...]) -> ImmutableMatrix | None:
    """The dual product by sparse polynomials over QQ (each entry the pair (a, b) of a + eps b, multiplied as
    (a + eps b)(c + eps d) = ac + eps (ad + bc)); the same entries as expanding the sympy product, and None
    when an entry is not a polynomial over QQ of degree <= 1 in eps (then the sympy product decides)."""

    entries = [e for f in factors for e in f]
    if any(not e.is_commutative or expression_kind(e) != "polynomial" for e in entries):
        return None
    ring = poly_ring((eps, *sorted(set().union(*(e.free_symbols for e in entries)) - {eps}, key=str)))
    mats = []
    for f in factors:
        pairs = []
        for e in f:
            q = ring.from_expr(e)
            if q.degree(0) > 1:
                return None
            a = ring({m: c for m, c in q.items() if m[0] == 0})
            b = ring({(0, *m[1:]): c for m, c in q.items() if m[0] == 1})
            pairs.append((a, b))
        mats.append((f.shape, pairs))
    (rows, inner), acc = mats[0]
    for (r2, cols), right in mats[1:]:
        if r2 != inner:
            return None  # the sympy product names the shape error
        out = []
        for i in range(rows):
            for j in range(cols):
                a, b = ring.zero, ring.zero
                for k in range(inner):
                    (x0, x1), (y0, y1) = acc[i * inner + k], right[k * cols + j]
                    a += x0 * y0
                    b += x0 * y1 + x1 * y0
                out.append((a, b))
        acc, inner = out, cols
    return ImmutableMatrix(rows, inner, [a.as_expr() if not b else a.as_expr() + eps * b.as_expr() for a, b in acc])


__all__ += ["dual_product", "dsin", "dcos", "dsqrt", "datan2", "dacos"]
