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

Three kinds of input, one algorithm:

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

from ._inputs import warn_if_costly
from .algebra import l as L_SYMS
from .algebra import left_isoclinic, right_isoclinic
from .algebra import r as R_SYMS
from .decide import is_provably_zero
from .dual import Dual, DualMatrix, dsqrt, eps, has_eps
from .motions import refuse_complex

__all__ = [
    "S_SYMS",
    "cayley_w_matrix",
    "cayley_w_coefficients",
    "cayley_w",
    "cayley_factor",
    "CayleyFactors",
    "check_rotation4d",
    "DEFAULT_FLOAT_TOL",
    "FLOAT_PIVOT_FLOOR",
]

#: s_11 .. s_44 of (60), row-major.
S_SYMS: tuple[sp.Symbol, ...] = tuple(sp.Symbol(f"s_{i}{j}", real=True) for i in range(1, 5) for j in range(1, 5))

DEFAULT_FLOAT_TOL = 1e-9

#: Float input: the least pivot coefficient |l_{i-1}| (row, (63)) or |r_{j-1}| (column, (64)) divided by.
#: The divisions of (64), (65) amplify rounding (and drift up to ``tol``) by 1 / pivot; below 1e-6 that
#: exceeds 1e6.  Some row and some column always reach 1/2 (|l| = |r| = 1), so 'largest' never falls short.
FLOAT_PIVOT_FLOOR = 1e-6

Pivot = Union[None, str, tuple[int, int]]


class CayleyFactors(NamedTuple):
    """(l, r): S = left_isoclinic(l) * right_isoclinic(r).

    Each is a tuple of 4 sympy expressions (exact input, a + eps b for dual input) or a float array of
    shape (4,) (float input); typed Any because sympy ships no types.
    """

    l: Any  # noqa: E741 - the paper's name
    r: Any


@cache
def _bilinear_inverse() -> ImmutableMatrix:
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
    n = _bilinear_inverse() * 4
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


def check_rotation4d(s: Any, *, tol: float = DEFAULT_FLOAT_TOL, constraints: Sequence[sp.Expr] = ()) -> None:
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
            if sp.sympify(e).has(sp.nan, sp.oo, -sp.oo, sp.zoo):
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
    tol: float = DEFAULT_FLOAT_TOL,
    constraints: Sequence[sp.Expr] = (),
) -> CayleyFactors: ...  # l, r float arrays of shape (4,)


@overload
def cayley_factor(
    s: sp.MatrixBase | Sequence[Sequence[float]],
    pivot: Pivot = None,
    *,
    check: bool = True,
    tol: float = DEFAULT_FLOAT_TOL,
    constraints: Sequence[sp.Expr] = (),
) -> CayleyFactors: ...  # a sympy Matrix: tuples of sympy expressions; nested lists: float arrays


def cayley_factor(
    s: sp.MatrixBase | np.ndarray | Sequence[Sequence[float]],
    pivot: Pivot = None,
    *,
    check: bool = True,
    tol: float = DEFAULT_FLOAT_TOL,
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
    cons = tuple(sp.sympify(c) for c in constraints)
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
        if has_eps(s):
            return _factor_dual(DualMatrix.from_matrix(s), how, cons)
        return _factor_exact(ImmutableMatrix(s), how, cons)
    return _factor_float(np.asarray(s, dtype=float), how)


#: Expressions with more nodes than this are brought to lowest terms by arithmetic in the field of rational
#: functions (QQ(symbols)), not by expand + cancel: a product of three symbolic plane rotations then factors in
#: seconds, not minutes.  Smaller ones (every claim of the paper) keep the expand + cancel route and its forms.
LARGE_EXPRESSION = 400


def _cancel(e: sp.Expr) -> sp.Expr:
    e = sp.sympify(e)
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
    """Why no row qualifies: each l_{i-1}**2 vanishes somewhere (shown for the first row), and what to do."""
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


def _factor_exact(s: ImmutableMatrix, how: tuple[int, int] | str, cons: tuple[sp.Expr, ...] = ()) -> CayleyFactors:
    if how == "largest":
        raise ValueError("pivot 'largest' compares magnitudes: use it with float input, or give (i, j)")
    p = cayley_w(s) / 4  # p_ij = l_{i-1} r_{j-1}, (61)
    rows = range(4) if not isinstance(how, tuple) else [how[0] - 1]
    squares = []
    for i in rows:
        sq = _tidy(sum(p[i, j] ** 2 for j in range(4)), cons)  # (62) with (5)
        squares.append(sq)
        nz = is_provably_zero(sq, cons)
        if nz is False:
            break
        if isinstance(how, tuple):
            raise ValueError(
                f"pivot row i = {i + 1}: l_{i} is {'zero' if nz else 'not provably nonzero'}"
                + ("" if nz else _trig_hint(s))
            )
    else:  # no row provably nonzero: (4) forbids it for a numeric rotation, undecidable symbolic input lands here
        raise ValueError("no row with l_{i-1} provably nonzero" + _no_pivot_hint(s, squares[0]))
    li = _tidy(sp.sqrt(sq))  # (63), positive root
    rr = [_tidy(p[i, j] / li) for j in range(4)]  # (64)
    cols = range(4) if not isinstance(how, tuple) else [how[1] - 1]
    for j in cols:  # r_{j-1} != 0; with constraints decided on r_{j-1}**2 = p_ij**2 / l_{i-1}**2, a rational function
        nz = is_provably_zero(_tidy(p[i, j] ** 2 / sq, cons) if cons else rr[j])
        if nz is False:
            break
        if isinstance(how, tuple):
            raise ValueError(f"pivot column j = {j + 1}: r_{j} is {'zero' if nz else 'not provably nonzero'}")
    ll = [li if k == i else _tidy(p[k, j] / rr[j]) for k in range(4)]  # (65)
    return CayleyFactors(tuple(_tidy_output(x, cons) for x in ll), tuple(_tidy_output(x, cons) for x in rr))


def _dual_tidy(d: Dual) -> Dual:
    return Dual(_tidy(d.real), _tidy(d.dual))


def _factor_dual(s: DualMatrix, how: tuple[int, int] | str, cons: tuple[sp.Expr, ...] = ()) -> CayleyFactors:
    if how == "largest":
        raise ValueError("pivot 'largest' compares magnitudes: use it with float input, or give (i, j)")
    w = cayley_w(s)
    p = [[Dual(w.real[i, j], w.dual[i, j]) * sp.Rational(1, 4) for j in range(4)] for i in range(4)]
    rows = range(4) if not isinstance(how, tuple) else [how[0] - 1]
    for i in rows:
        sq = _dual_tidy(sum((p[i][j] * p[i][j] for j in range(4)), Dual(0)))
        nz = is_provably_zero(sq.real, cons)
        if nz is False:
            break
        if isinstance(how, tuple):
            raise ValueError(f"pivot row i = {i + 1}: the real part of l_{i} is not provably nonzero")
    else:  # pragma: no cover
        raise ValueError("no row with l_{i-1} provably nonzero")
    li = _dual_tidy(dsqrt(sq))
    rr = [_dual_tidy(p[i][j] / li) for j in range(4)]
    cols = range(4) if not isinstance(how, tuple) else [how[1] - 1]
    for j in cols:
        nz = is_provably_zero(rr[j].real, cons)
        if nz is False:
            break
        if isinstance(how, tuple):
            raise ValueError(f"pivot column j = {j + 1}: the real part of r_{j} is not provably nonzero")
    ll = [li if k == i else _dual_tidy(p[k][j] / rr[j]) for k in range(4)]
    return CayleyFactors(tuple(x.expr for x in ll), tuple(x.expr for x in rr))


def _factor_float(s: np.ndarray, how: tuple[int, int] | str) -> CayleyFactors:
    if how == "default":
        how = "largest"
    p = cayley_w(s) / 4.0
    norms = np.sqrt((p**2).sum(axis=1))
    if how == "appendix":  # the first row at or above the floor: "nonzero" up to rounding
        i = int(np.argmax(norms >= FLOAT_PIVOT_FLOOR))
    elif how == "largest":
        i = int(np.argmax(norms))
    else:
        assert isinstance(how, tuple)
        i = how[0] - 1
    li = norms[i]
    if li < FLOAT_PIVOT_FLOOR:
        raise ValueError(f"pivot row i = {i + 1}: l_{i} {_small(li)}")
    rr = p[i] / li
    if how == "appendix":
        j = int(np.argmax(np.abs(rr) >= FLOAT_PIVOT_FLOOR))
    elif how == "largest":
        j = int(np.argmax(np.abs(rr)))
    else:
        assert isinstance(how, tuple)
        j = how[1] - 1
    if abs(rr[j]) < FLOAT_PIVOT_FLOOR:
        raise ValueError(f"pivot column j = {j + 1}: r_{j} {_small(rr[j])}")
    ll = p[:, j] / rr[j]
    ll[i] = li
    return CayleyFactors(ll, rr)


def _small(x: float) -> str:
    if x == 0:
        return "is zero"
    return (
        f"= {x:.3g} is zero up to rounding: below FLOAT_PIVOT_FLOOR = {FLOAT_PIVOT_FLOOR:g}, dividing by it in "
        "(64)-(65) would lose the accuracy; use pivot='largest' (the default for floats) or another (i, j)"
    )


def isoclinic_factors(s: Any, pivot: Pivot = None) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """The two matrices of Cayley's factorization, (R^L, R^R) with S = R^L R^R (exact or dual input).

    >>> import sympy as sp
    >>> left, right = isoclinic_factors(sp.eye(4))
    >>> left == right == sp.eye(4)
    True
    """
    lq, rq = cayley_factor(s, pivot)
    return left_isoclinic(lq), right_isoclinic(rq)


def factors_equal_up_to_sign(a: Sequence[Any], b: Sequence[Any]) -> bool:
    """True if a == b or a == -b exactly (the double cover of the appendix's last paragraph).

    >>> factors_equal_up_to_sign((1, 2), (-1, -2))
    True
    """
    same = all(sp.expand(x - y) == 0 for x, y in zip(a, b))
    opposite = all(sp.expand(x + y) == 0 for x, y in zip(a, b))
    return same or opposite


__all__ += ["isoclinic_factors", "factors_equal_up_to_sign", "eps"]
