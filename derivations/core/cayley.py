"""Cayley's factorization of 4D rotations, the appendix (60)-(65).

(60) says S = R^L(l) R^R(r).  Every entry of S is bilinear in (l, r), and the
16 products l_i r_j are in turn linear in the entries of S: inverting that
16 x 16 linear system gives the matrix of (61), ``4 l_{i-1} r_{j-1} = w_{ij}(S)``.
It is derived here, once, from (2) and (3); nothing of (61) is typed in.

Then (62)-(65): with |r| = 1 (5), l_{i-1} = +sqrt(sum_j w_ij**2 / 16) at a pivot
row i, r_{j-1} = w_ij / (4 l_{i-1}), and l_{k-1} = w_kj / (4 r_{j-1}) at a pivot
column j.

Sign convention: the square root of (63) is taken positive, so the returned
``l`` has its pivot coefficient l_{i-1} > 0; the other factorization is
(-l, -r) (the double cover).

Three kinds of input, one algorithm (:func:`derivations.core.cayley_steps.factor_steps`), each kind with
its arithmetic (how values are tidied, the square root, how the pivots are decided):

* exact sympy matrices (rationals, radicals, symbols such as t = tan(phi/2));
  default pivot: the appendix's, the first row i with l_{i-1} != 0, then the
  first column j with r_{j-1} != 0;
* sympy matrices with entries a + eps b (dual, Section V); same default, the
  decisions taken on the real parts;
* 4x4 float arrays; default pivot: largest magnitude (row of largest norm,
  then the largest |r_{j-1}|).

>>> import sympy as sp
>>> from derivations import left_isoclinic, right_isoclinic
>>> l, r = cayley_factor(sp.eye(4))
>>> l, r
((1, 0, 0, 0), (1, 0, 0, 0))
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from functools import cache
from typing import Any, NamedTuple, Union, overload

import numpy as np
import sympy as sp
from sympy import ImmutableMatrix

from .algebra import L_SYMS, R_SYMS, left_isoclinic, right_isoclinic
from .cayley_steps import (
    DEFAULT_TOL,
    FLOAT_PIVOT_FLOOR,
    FloatArithmetic,
    HowToPivot,
    appendix_pivot,
    equal_up_to_sign,
    factor_steps,
)
from .decide import is_provably_zero
from .dual import Dual, DualMatrix, dsqrt, eps, has_eps
from .inputs import warn_if_costly
from .motions import refuse_complex

__all__ = [
    "S_SYMS",
    "cayley_w_matrix",
    "cayley_w_coefficients",
    "cayley_w",
    "cayley_factor",
    "CayleyFactors",
    "check_rotation4d",
    "DEFAULT_TOL",
    "FLOAT_PIVOT_FLOOR",
]

#: s_11 .. s_44 of (60), row-major.
S_SYMS: tuple[sp.Symbol, ...] = tuple(sp.Symbol(f"s_{i}{j}", real=True) for i in range(1, 5) for j in range(1, 5))

Pivot = Union[None, str, tuple[int, int]]


class CayleyFactors(NamedTuple):
    """(l, r): S = left_isoclinic(l) * right_isoclinic(r).

    Each is a tuple of 4 sympy expressions (exact input, a + eps b for dual input) or a float array of
    shape (4,) (float input); typed Any because sympy ships no types.
    """

    l: Any  # noqa: E741 - the paper's name
    r: Any


@cache
def bilinear_inverse() -> ImmutableMatrix:
    """The 16x16 matrix N with (l_i r_j)_{ij, row-major} = N * vec(S), derived from (60)."""
    s_matrix = left_isoclinic(L_SYMS) * right_isoclinic(R_SYMS)
    monomials = [a * b for a in L_SYMS for b in R_SYMS]
    rows = []
    for e in s_matrix:
        poly = sp.Poly(sp.expand(e), *L_SYMS, *R_SYMS)
        rows.append([poly.coeff_monomial(m) for m in monomials])
    forward = sp.Matrix(rows)  # vec(S) = forward * vec(l r^T)
    return ImmutableMatrix(forward.inv())


@cache
def cayley_w_coefficients() -> np.ndarray:
    """Integer array C[i, j, k, m] with w_ij = sum_km C[i,j,k,m] s_km: the matrix of (61).

    >>> cayley_w_coefficients()[0, 0].tolist()
    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    """
    n = bilinear_inverse() * 4
    c = np.zeros((4, 4, 4, 4), dtype=np.int64)
    for i in range(4):
        for j in range(4):
            for k in range(16):
                c[i, j, k // 4, k % 4] = int(n[4 * i + j, k])
    c.setflags(write=False)
    return c


@cache
def cayley_w_matrix() -> ImmutableMatrix:
    """The right-hand matrix of (61) in the symbols s_11..s_44 (without the 1/4).

    >>> cayley_w_matrix()[0, 0]
    s_11 + s_22 + s_33 + s_44
    """
    return cayley_w(ImmutableMatrix(4, 4, S_SYMS))


def cayley_w(s: Any) -> Any:
    """w_ij(S) of (61) for an exact 4x4 matrix, a DualMatrix, or a float array (..., 4, 4).

    w is linear in S, so a dual S0 + eps S1 gives w(S0) + eps w(S1).

    >>> cayley_w(np.eye(4))[0]
    array([4., 0., 0., 0.])
    """
    c = cayley_w_coefficients()
    if isinstance(s, DualMatrix):
        return DualMatrix(cayley_w(s.real), cayley_w(s.dual))
    if isinstance(s, sp.MatrixBase):
        return ImmutableMatrix(
            4,
            4,
            [
                sp.expand(sum(int(c[i, j, k, m]) * s[k, m] for k in range(4) for m in range(4) if c[i, j, k, m]))
                for i in range(4)
                for j in range(4)
            ],
        )
    arr = np.asarray(s, dtype=float)
    return np.einsum("ijkm,...km->...ij", c.astype(float), arr)


# --------------------------------------------------------------------------- checks


def _check_shape(s: Any) -> None:
    shape = getattr(s, "shape", None)
    if shape != (4, 4):
        raise ValueError(f"a 4D rotation must be a 4x4 matrix; got shape {shape}")


def _homogeneous_hint(s: Any) -> str:
    """A hint when s looks like a homogeneous transform (R t; 0 1) with t != 0, which F turns into a rotation."""
    try:
        last = [s[3, j] for j in range(4)]
        col = [s[i, 3] for i in range(3)]
        looks = all(bool(x == v) for x, v in zip(last, (0, 0, 0, 1))) and any(bool(x != 0) for x in col)
    except Exception:  # noqa: BLE001 - a hint only
        return ""
    if not looks:
        return ""
    return (
        " (this looks like a homogeneous transform (R t; 0 1): apply the map F of (33) first, "
        "cayley_factor(rotation4d_from_homogeneous(M)); for floats, "
        "derivations.numeric.dual_quaternion_from_homogeneous)"
    )


def check_rotation4d(s: Any, *, tol: float = DEFAULT_TOL, constraints: Sequence[sp.Expr] = ()) -> None:
    """Refuse what is not a 4D rotation (orthogonal, det +1), naming the reason.

    Exact input must be provably orthogonal (undecidable entries are refused:
    substitute values or use a rational parametrization; ``constraints`` such as
    n_x**2 + n_y**2 + n_z**2 - 1 are used in the proof); dual input must be
    orthogonal modulo eps**2; floats within ``tol`` (max-abs of S^T S - I).
    Complex entries are refused, exact or float.

    >>> check_rotation4d(np.diag([1.0, 1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    ValueError: determinant is -1: a reflection, not a rotation (Cayley's factorization needs det +1)
    """
    if isinstance(s, sp.MatrixBase):
        _check_shape(s)
        refuse_complex(s, "a 4D rotation")
        for k, e in enumerate(s):
            if sp.sympify(e, strict=True).has(sp.nan, sp.oo, -sp.oo, sp.zoo):
                raise ValueError(f"matrix has NaN or infinite entries: entry ({k // 4 + 1}, {k % 4 + 1}) is {e}")
        if has_eps(s):
            d = DualMatrix.from_matrix(s)
            gram = d.T @ d
            parts: tuple[tuple[str, Any], ...] = (("real part", gram.real - sp.eye(4)), ("eps part", gram.dual))
            det0 = d.real.det()
        else:
            parts = (("", ImmutableMatrix(s).T * ImmutableMatrix(s) - sp.eye(4)),)
            det0 = ImmutableMatrix(s).det()
        for what, m in parts:
            for k, e in enumerate(m):
                z = is_provably_zero(e, constraints)
                i, j = divmod(k, 4)
                place = f"entry ({i + 1}, {j + 1}) of S^T S - I" + (f" ({what})" if what else "")
                if z is False:
                    raise ValueError(f"not orthogonal: {place} is {sp.cancel(e)}, not 0{_homogeneous_hint(s)}")
                if z is None:
                    raise ValueError(
                        f"cannot decide orthogonality: {place} is {sp.cancel(e)}; "
                        "substitute values or use a rational parametrization"
                    )
        z = is_provably_zero(det0 + 1, constraints)
        if z:
            raise ValueError("determinant is -1: a reflection, not a rotation (Cayley's factorization needs det +1)")
        return
    arr = np.asarray(s)
    if np.iscomplexobj(arr):
        raise TypeError("complex entries: a 4D rotation is a real matrix")
    if arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
        raise TypeError(f"expected a sympy Matrix or a numeric array, got {type(s).__name__} of {arr.dtype}")
    _check_shape(arr)
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError("matrix has NaN or infinite entries")
    err = float(np.max(np.abs(arr.T @ arr - np.eye(4))))
    if err > tol:
        raise ValueError(f"not orthogonal: max |S^T S - I| = {err:.3g} exceeds tol = {tol:g}{_homogeneous_hint(arr)}")
    if np.linalg.det(arr) < 0:
        raise ValueError("determinant is -1: a reflection, not a rotation (Cayley's factorization needs det +1)")


# --------------------------------------------------------------------------- factorization


def _pivot_arg(pivot: Pivot) -> tuple[int, int] | str:
    if pivot is None:
        return "default"
    if isinstance(pivot, str):
        if pivot not in ("appendix", "largest"):
            raise ValueError(f"pivot must be 'appendix', 'largest' or (i, j) with i, j in 1..4; got {pivot!r}")
        return pivot
    if isinstance(pivot, tuple) and len(pivot) == 2 and all(isinstance(x, int) and 1 <= x <= 4 for x in pivot):
        return pivot
    raise ValueError(f"pivot must be 'appendix', 'largest' or (i, j) with i, j in 1..4; got {pivot!r}")


@overload
def cayley_factor(
    s: np.ndarray,
    pivot: Pivot = None,
    *,
    check: bool = True,
    tol: float = DEFAULT_TOL,
    constraints: Sequence[sp.Expr] = (),
) -> CayleyFactors: ...  # l, r float arrays of shape (4,)


@overload
def cayley_factor(
    s: sp.MatrixBase | Sequence[Sequence[float]],
    pivot: Pivot = None,
    *,
    check: bool = True,
    tol: float = DEFAULT_TOL,
    constraints: Sequence[sp.Expr] = (),
) -> CayleyFactors: ...  # a sympy Matrix: tuples of sympy expressions; nested lists: float arrays


def cayley_factor(
    s: sp.MatrixBase | np.ndarray | Sequence[Sequence[float]],
    pivot: Pivot = None,
    *,
    check: bool = True,
    tol: float = DEFAULT_TOL,
    constraints: Sequence[sp.Expr] = (),
) -> CayleyFactors:
    """Cayley's factorization S = R^L(l) R^R(r), appendix (60)-(65).

    Parameters
    ----------
    s : sympy Matrix (exact, or with entries a + eps b) or float array, 4x4
    pivot : None, 'appendix', 'largest', or (i, j) with 1 <= i, j <= 4
        the row i of (63)-(64) and column j of (65), numbered as in the paper.
        None means 'appendix' for exact and dual input, 'largest' for floats.
    check : bool
        refuse matrices that are not rotations (see :func:`check_rotation4d`).
    tol : float
        orthogonality tolerance for float input (any real number >= 0, numpy scalars included).
    constraints : sequence of sympy expressions equal to 0
        for symbolic input, e.g. ``[nx**2 + ny**2 + nz**2 - 1]`` for a unit axis: used by the
        orthogonality check and the pivot decisions.

    Float input: an explicit pivot whose coefficient is below :data:`FLOAT_PIVOT_FLOOR` (1e-6) is
    refused (zero up to rounding), and 'appendix' takes the first row and column at or above it.
    Exact input written with cos/sin of a symbol phi usually has no provably nonzero pivot (l_{i-1}
    vanishes at some phi): the error then says how to factor it with t = tan(phi/2) instead.

    Returns
    -------
    CayleyFactors (l, r): tuples of sympy expressions (exact; a + eps b for dual
    input) or float arrays; l_{i-1} > 0 at the pivot row.

    >>> import sympy as sp
    >>> from derivations import eps, rotation4d_from_homogeneous
    >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])   # (46)
    >>> l, r = cayley_factor(rotation4d_from_homogeneous(M))                     # (48), (49)
    >>> r
    (1/2 - 2*varepsilon, 1/2 - 3*varepsilon/2, 1/2, 7*varepsilon/2 + 1/2)
    """
    if isinstance(tol, (bool, np.bool_)) or not isinstance(tol, numbers.Real) or not tol >= 0:
        raise ValueError(f"tol must be a number >= 0, got {tol!r}")
    tol = float(tol)
    cons = tuple(sp.sympify(c, strict=True) for c in constraints)
    warn_if_costly("cayley_factor", s, _PRODUCT_ADVICE)
    if check:
        check_rotation4d(s, tol=tol, constraints=cons)
    elif isinstance(s, sp.MatrixBase):
        _check_shape(s)
        refuse_complex(s, "a 4D rotation")
    else:
        if np.iscomplexobj(s):
            raise TypeError("complex entries: a 4D rotation is a real matrix")
        _check_shape(np.asarray(s))
    how = _pivot_arg(pivot)
    if isinstance(s, sp.MatrixBase):
        return _factor_symbolic(s, how, cons)
    return _factor_float(np.asarray(s, dtype=float), how)


#: Expressions with more nodes than this are brought to lowest terms by arithmetic in the field of rational
#: functions (QQ(symbols)), not by expand + cancel: a product of three symbolic plane rotations then factors in
#: seconds, not minutes.  Smaller ones (every claim of the paper) keep the expand + cancel route and its forms.
LARGE_EXPRESSION = 400


def _cancel(e: sp.Expr) -> sp.Expr:
    """e in lowest terms: by expand + cancel up to LARGE_EXPRESSION nodes, in QQ(symbols) above.

    Both routes give the same rational function; only its printed form tells them apart, here at the threshold:

    >>> e = sum(2 * s for s in sp.symbols("x1:134"))
    >>> sum(1 for _ in sp.preorder_traversal(e)) == LARGE_EXPRESSION
    True
    >>> _cancel(e).is_Add, _cancel(e + 2 * sp.Symbol("x134")).is_Mul  # 2*x1 + ... + 2*x133, 2*(x1 + ... + x134)
    (True, True)
    """
    e = sp.sympify(e, strict=True)
    if sum(1 for _ in sp.preorder_traversal(e)) > LARGE_EXPRESSION and e.free_symbols:
        syms = sorted(e.free_symbols, key=str)
        try:
            field = sp.QQ.frac_field(*syms)
            return sp.factor_terms(field.to_sympy(field.from_sympy(e)))
        except (sp.CoercionFailed, sp.PolynomialError):  # radicals, trig: not rational in the symbols
            pass
    return sp.cancel(sp.expand(e))


def _tidy(e: sp.Expr, cons: tuple[sp.Expr, ...] = ()) -> sp.Expr:
    """e in lowest terms; with constraints (each = 0), numerator and denominator reduced modulo them first."""
    e = _cancel(e)
    if cons:
        gens = sorted(e.free_symbols.union(*(c.free_symbols for c in cons)), key=str)
        basis = sp.groebner([sp.expand(c) for c in cons], *gens, order="grevlex", domain=sp.QQ)
        num, den = sp.fraction(e)
        e = sp.cancel(basis.reduce(sp.expand(num))[1] / basis.reduce(sp.expand(den))[1])
    return sp.powsimp(e)


def _tidy_output(e: sp.Expr, cons: tuple[sp.Expr, ...]) -> sp.Expr:
    """A returned coefficient reduced modulo the constraints, its radicals (the root of (63)) held as symbols."""
    if not cons:
        return e
    roots = {a: sp.Dummy() for a in e.atoms(sp.Pow) if not a.exp.is_Integer}
    return _tidy(_tidy(e.xreplace(roots), cons).xreplace({v: k for k, v in roots.items()}))


_PRODUCT_ADVICE = (
    "for a product S = S_1 S_2 ..., factor each S_k and multiply, (l, r) = (l_1 l_2 ..., r_1 r_2 ...) with "
    "derivations.core.algebra.quaternion_product (the left and right isoclinic matrices commute)"
)


def _no_pivot_hint(s: Any, sq0: sp.Expr) -> str:
    """Why no row qualifies: each l_{i-1}**2 vanishes somewhere (shown for the first row, up to 200
    characters), and what to do.

    >>> s, long = sp.Matrix([[1]]), sp.Symbol("x" * 200)
    >>> "l_0**2 = x" in _no_pivot_hint(s, long), "l_0**2 = x" in _no_pivot_hint(s, sp.Symbol("x" * 201))
    (True, False)
    """
    trig = _trig_hint(s)
    if trig:
        return trig
    shown = sp.factor(sq0)
    first = f" (l_0**2 = {shown})" if len(str(shown)) <= 200 else ""
    return f": each l_{{i-1}}**2 of (62) may vanish for some values of the symbols{first}; {_PRODUCT_ADVICE}"


def _trig_hint(s: Any) -> str:
    """How to factor a matrix written with cos/sin of symbols: the half-angle substitution of Table I."""
    angles = sorted({f.args[0] for f in s.atoms(sp.sin, sp.cos) if f.args[0].free_symbols}, key=str)
    if not angles:
        return ""
    phi = angles[0]
    return (
        f"; the entries use cos/sin of {', '.join(map(str, angles))}, where l_{{i-1}} may vanish (e.g. l_0 = "
        f"cos({phi}/2)): substitute t = tan({phi}/2), e.g. t = sp.Symbol('t', real=True); "
        f"cayley_factor(half_angle(S, {phi}, t)) (derivations.core.motions.half_angle), which factors for every real t"
    )


class _Exact:
    """The arithmetic of (62)-(65) for exact input: sympy expressions in lowest terms, pivots decided exactly.

    The squares of (62) (and, with constraints, those of r_{j-1}) are reduced modulo the constraints and
    decided by :func:`is_provably_zero`; the appendix's pivot is the first row, then column, provably nonzero.
    """

    def __init__(self, s: Any, cons: tuple[sp.Expr, ...]) -> None:
        self.s, self.cons = s, cons

    def tidy(self, x: Any) -> Any:
        return _tidy(x)

    def sqrt(self, x: Any) -> Any:
        return sp.sqrt(x)

    def row(self, p: Any, i: int) -> list[Any]:
        return list(p[i])

    def column(self, p: Any, j: int) -> list[Any]:
        return [p[k][j] for k in range(4)]

    def pick(self, xs: Sequence[Any], j: int) -> Any:
        return xs[j]

    def quotients(self, xs: Sequence[Any], d: Any, skip: int | None = None, keep: Any = None) -> list[Any]:
        return [keep if k == skip else self.tidy(x / d) for k, x in enumerate(xs)]

    def pivot_row(self, square: Any, how: HowToPivot) -> tuple[int, Any]:
        squares: dict[int, Any] = {}

        def is_zero(i: int) -> bool | None:
            squares[i] = self.square(square(i))
            return self.row_is_zero(squares[i])

        if isinstance(how, tuple):  # the caller's row, refused unless provably nonzero
            i = appendix_pivot([how[0] - 1], is_zero, self.refuse_row)
        else:
            i = appendix_pivot(range(4), is_zero)
        if i is None:  # no row provably nonzero: (4) forbids it for a numeric rotation; undecidable input lands here
            raise ValueError("no row with l_{i-1} provably nonzero" + self.no_row_hint(squares[0]))
        return i, squares[i]

    def pivot_column(self, r: Sequence[Any], p_i: Sequence[Any], square: Any, how: HowToPivot) -> int:
        def is_zero(j: int) -> bool | None:
            return self.column_is_zero(r, p_i, square, j)

        if isinstance(how, tuple):
            j = appendix_pivot([how[1] - 1], is_zero, self.refuse_column)
        else:
            j = appendix_pivot(range(4), is_zero)
        return 3 if j is None else j  # none provably nonzero (undecidable input): the last column, r_3

    # what differs from the dual arithmetic
    def square(self, x: Any) -> Any:
        return _tidy(x, self.cons)

    def row_is_zero(self, square: Any) -> bool | None:
        return is_provably_zero(square, self.cons)

    def column_is_zero(self, r: Sequence[Any], p_i: Sequence[Any], square: Any, j: int) -> bool | None:
        # with constraints decided on r_{j-1}**2 = p_ij**2 / l_{i-1}**2, a rational function
        return is_provably_zero(_tidy(p_i[j] ** 2 / square, self.cons) if self.cons else r[j])

    def refuse_row(self, i: int, zero: bool | None) -> None:
        raise ValueError(
            f"pivot row i = {i + 1}: l_{i} is {'zero' if zero else 'not provably nonzero'}"
            + ("" if zero else _trig_hint(self.s))
        )

    def refuse_column(self, j: int, zero: bool | None) -> None:
        raise ValueError(f"pivot column j = {j + 1}: r_{j} is {'zero' if zero else 'not provably nonzero'}")

    def no_row_hint(self, square0: Any) -> str:
        return _no_pivot_hint(self.s, square0)

    def output(self, x: Any) -> Any:
        return _tidy_output(x, self.cons)


class _DualArithmetic(_Exact):
    """The arithmetic of (62)-(65) for dual input a + eps b (Section V): the decisions on the real parts."""

    def tidy(self, x: Any) -> Any:
        return Dual(_tidy(x.real), _tidy(x.dual))

    def sqrt(self, x: Any) -> Any:
        return dsqrt(x)

    def square(self, x: Any) -> Any:
        return self.tidy(x)

    def row_is_zero(self, square: Any) -> bool | None:
        return is_provably_zero(square.real, self.cons)

    def column_is_zero(self, r: Sequence[Any], p_i: Sequence[Any], square: Any, j: int) -> bool | None:
        return is_provably_zero(r[j].real, self.cons)

    def refuse_row(self, i: int, zero: bool | None) -> None:
        raise ValueError(f"pivot row i = {i + 1}: the real part of l_{i} is not provably nonzero")

    def refuse_column(self, j: int, zero: bool | None) -> None:
        raise ValueError(f"pivot column j = {j + 1}: the real part of r_{j} is not provably nonzero")

    def no_row_hint(self, square0: Any) -> str:  # reached only unchecked (check=False): no hint
        return ""

    def output(self, x: Any) -> Any:
        return x.expr


def _factor_symbolic(s: Any, how: HowToPivot, cons: tuple[sp.Expr, ...]) -> CayleyFactors:
    """(62)-(65) for exact or dual input (a + eps b): the appendix's pivot, decided exactly."""
    if how == "largest":
        raise ValueError("pivot 'largest' compares magnitudes: use it with float input, or give (i, j)")
    if how == "default":
        how = "appendix"
    arith: _Exact
    if has_eps(s):
        w = cayley_w(DualMatrix.from_matrix(s))
        p = [[Dual(w.real[i, j], w.dual[i, j]) * sp.Rational(1, 4) for j in range(4)] for i in range(4)]
        arith = _DualArithmetic(s, cons)
    else:
        q = cayley_w(ImmutableMatrix(s)) / 4  # p_ij = l_{i-1} r_{j-1}, (61)
        p = [[q[i, j] for j in range(4)] for i in range(4)]
        arith = _Exact(s, cons)
    ll, rr = factor_steps(p, arith, how)
    return CayleyFactors(tuple(arith.output(x) for x in ll), tuple(arith.output(x) for x in rr))


def _factor_float(s: np.ndarray, how: HowToPivot) -> CayleyFactors:
    """(62)-(65) for one float matrix: the batch arithmetic on a batch of one; default pivot 'largest'."""
    p = (cayley_w(s) / 4.0)[..., None]  # (61), with a batch axis of length 1
    ll, rr = factor_steps(p, FloatArithmetic(), "largest" if how == "default" else how)
    return CayleyFactors(ll[:, 0], rr[:, 0])


def isoclinic_factors(s: Any, pivot: Pivot = None) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """The two matrices of Cayley's factorization, (R^L, R^R) with S = R^L R^R (exact or dual input).

    >>> import sympy as sp
    >>> left, right = isoclinic_factors(sp.eye(4))
    >>> left == right == sp.eye(4)
    True
    """
    lq, rq = cayley_factor(s, pivot)
    return left_isoclinic(lq), right_isoclinic(rq)


def common_sign(a: Sequence[Any], b: Sequence[Any]) -> int:
    """+1 if a == b, -1 if a == -b exactly (the double cover of the appendix's last paragraph), else 0.

    >>> common_sign((1, 2), (-1, -2)), common_sign((1, 2), (1, 2)), common_sign((1, 2), (1, -2))
    (-1, 1, 0)
    """
    return equal_up_to_sign(tuple(a), tuple(b), _exactly_equal, _negated)[0]


def _exactly_equal(a: Sequence[Any], b: Sequence[Any]) -> bool:
    return all(sp.expand(x - y) == 0 for x, y in zip(a, b))


def _negated(a: Sequence[Any]) -> tuple[Any, ...]:
    return tuple(-x for x in a)


def factors_equal_up_to_sign(a: Sequence[Any], b: Sequence[Any]) -> bool:
    """True if a == b or a == -b exactly (the double cover of the appendix's last paragraph).

    >>> factors_equal_up_to_sign((1, 2), (-1, -2))
    True
    """
    return common_sign(a, b) != 0


__all__ += ["isoclinic_factors", "common_sign", "factors_equal_up_to_sign", "eps"]
