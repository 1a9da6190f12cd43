"""Batch numeric Cayley factorization and dual quaternions, generated from the derivation (issue 6).

Nothing here re-types a formula of the paper.  The numeric kernels are generated once (``functools.cache``)
from the symbolic core and compiled to numpy code:

* ``W(F(M)) = P0 + eps P1``: the map F of (33) applied to a 4x4 matrix of symbols, split into real and eps
  parts by :meth:`derivations.dual.DualMatrix.from_matrix`, and the matrix of (61) applied to both parts by
  :func:`derivations.cayley.cayley_w` (its integer coefficients derived from (60) by
  :func:`derivations.cayley.cayley_w_coefficients`);
* ``W(S)`` for a general 4D rotation, the same (61);
* the way back: the exact product ``left_isoclinic(l) * right_isoclinic(r)`` with l = (q, -q_eps),
  r = (q, q_eps) (exchange A_i and B_i and change the sign of the dual part, Sections V-VI), truncated
  modulo eps**2 and read through F^{-1} (R from the real 3x3 block, t from the eps part of the last column);
* the screw parameters: the identification of (55) with the dual quaternion, (56)-(59), in dual arithmetic
  (:mod:`derivations.dual`: dual sqrt, atan2 and division);
* the input checks R^T R - I and det R, from sympy matrices of symbols.

The generated code (common subexpressions by ``sympy.cse``, each result written into a preallocated row)
runs on blocks of a few thousand elements in component-major layout, so that its temporaries stay in cache;
per element pivots are chosen by comparisons and applied with ``numpy.take``.  No BLAS call is in the hot
loop (a threaded BLAS on a loaded machine made the timings erratic).

Conventions: quaternions scalar first; a dual quaternion is an array (..., 8) ``(q0, q1, q2, q3, e0, e1, e2,
e3)``, real part then dual part: the right factor r of Cayley's factorization of F(M), which is the unit dual
quaternion q + eps t q / 2 of pytransform3d (``pw, px, py, pz, qw, qx, qy, qz``).  Sign: as in (63) the root
is taken positive at the pivot row i, so the real part has its largest-magnitude component positive; -dq
represents the same motion.

Float input that has drifted from a rotation (``on_drift``):

* ``"raise"`` (default): ValueError naming the worst max|R^T R - I| and its batch index, if above ``tol``;
* ``"project"``: each element beyond ``tol`` is replaced by its nearest rotation in the Frobenius norm,
  R = U V^T from the SVD R = U S V^T (the construction quoted at the start of Section V); elements within
  ``tol`` are used as given (the dual normalization of (63)-(64) returns a unit dual quaternion anyway).

A reflection or singular block (det <= 0) is refused with either policy: it has no nearest rotation worth
the name (U V^T would be a reflection or arbitrary).

>>> import numpy as np
>>> M = np.array([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])   # (46)
>>> dual_quaternion_from_homogeneous(M)                                        # (49)
array([ 0.5,  0.5,  0.5,  0.5, -2. , -1.5,  0. ,  3.5])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any, Literal, NamedTuple

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from .algebra import left_isoclinic, right_isoclinic
from .cayley import cayley_w
from .dual import Dual, DualMatrix, datan2, dsqrt, eps, truncate
from .motions import rotation4d_from_homogeneous

__all__ = [
    "random_transforms",
    "DEFAULT_TOL",
    "ScrewParameters",
    "cayley_factor_batch",
    "dual_quaternion_from_homogeneous",
    "homogeneous_from_dual_quaternion",
    "screw_parameters_from_dual_quaternion",
    "dual_quaternion_normalize",
    "generated_source",
]

#: Default tolerance for float input: max |R^T R - I| (rotations), | |q|^2 - 1 | and |q . q_eps| (dual quaternions).
DEFAULT_TOL = 1e-9

DriftPolicy = Literal["raise", "project"]

FloatArray = NDArray[np.float64]

#: Elements per block of the batch kernels (the temporaries of one block stay in the L2 cache).
_BLOCK = 4096

#: m_11 .. m_44, the entries of a symbolic 4x4 matrix, row-major.
M_SYMS: tuple[sp.Symbol, ...] = tuple(sp.Symbol(f"m_{i}{j}", real=True) for i in range(1, 5) for j in range(1, 5))
#: Real and dual coefficients of a dual quaternion, scalar first.
Q_SYMS: tuple[sp.Symbol, ...] = sp.symbols("q_0:4", real=True)
QE_SYMS: tuple[sp.Symbol, ...] = sp.symbols("e_0:4", real=True)

# --------------------------------------------------------------------------- code generation


def _py(e: sp.Expr) -> str:
    """numpy source of a polynomial expression (symbols, rationals, +, *, integer powers)."""
    if e.is_Symbol:
        return e.name
    if e.is_Rational:
        return repr(float(e))
    if e.is_Add:
        out = []
        for k, t in enumerate(e.as_ordered_terms()):
            c, rest = t.as_coeff_Mul()
            if c < 0:
                out.append(f"- {_py(-t)}")
            else:
                out.append(_py(t) if k == 0 else f"+ {_py(t)}")
        return "(" + " ".join(out).lstrip("+ ") + ")"
    if e.is_Mul:
        c, rest = e.as_coeff_Mul()
        if c == -1:
            return f"(-{_py(rest)})"
        return "(" + "*".join(_py(a) for a in e.args) + ")"
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return "(" + "*".join([_py(e.base)] * int(e.exp)) + ")"
    raise NotImplementedError(f"cannot generate numpy code for {e!r}")  # pragma: no cover


def _emit_product_into(t: sp.Expr, target: str) -> list[str]:
    """Statements writing a product of symbols and a number into ``target``."""
    c, rest = t.as_coeff_Mul()
    factors = [f for f in sp.Mul.make_args(rest) for _ in range(int(f.exp) if f.is_Pow else 1)]
    factors = [f.base if f.is_Pow else f for f in factors]
    if len(factors) == 1:
        if c == 1:
            return [f"np.copyto({target}, {_py(factors[0])})"]
        if c == -1:
            return [f"np.negative({_py(factors[0])}, out={target})"]
        return [f"np.multiply({_py(factors[0])}, {float(c)!r}, out={target})"]
    lines = [f"np.multiply({_py(factors[0])}, {_py(factors[1])}, out={target})"]
    lines += [f"np.multiply({target}, {_py(f)}, out={target})" for f in factors[2:]]
    if c != 1:
        lines.append(f"np.multiply({target}, {float(c)!r}, out={target})")
    return lines


def _is_product(t: sp.Expr) -> bool:
    _, rest = t.as_coeff_Mul()
    return all(
        f.is_Symbol or (f.is_Pow and f.base.is_Symbol and f.exp.is_Integer and f.exp > 0)
        for f in sp.Mul.make_args(rest)
    )


def _emit_value(t: sp.Expr, target: str) -> list[str]:
    if t.is_Number:
        return [f"{target}.fill({float(t)!r})"]
    if _is_product(t):
        return _emit_product_into(t, target)
    return [f"np.copyto({target}, {_py(t)})"]


def _emit_into(e: sp.Expr, target: str) -> list[str]:
    """Statements writing the value of e into the array ``target`` (ufuncs with out=; products via scratch ``w``)."""
    if not e.is_Add:
        return _emit_value(e, target)
    pos, neg = [], []
    for t in e.as_ordered_terms():
        if t.as_coeff_Mul()[0] < 0:
            neg.append(-t)
        else:
            pos.append(t)
    pos.sort(key=lambda t: t.is_Number)  # numbers last
    neg.sort(key=lambda t: t.is_Number)
    simple = lambda t: t.is_Symbol or t.is_Number  # noqa: E731
    lines: list[str] = []
    if pos:
        first = pos.pop(0)
        if simple(first) and pos and simple(pos[0]):
            lines.append(f"np.add({_py(first)}, {_py(pos.pop(0))}, out={target})")
        elif simple(first) and neg and simple(neg[0]):
            lines.append(f"np.subtract({_py(first)}, {_py(neg.pop(0))}, out={target})")
        else:
            lines += _emit_value(first, target)
    else:
        lines += _emit_value(neg.pop(0), target)
        lines.append(f"np.negative({target}, out={target})")
    for op, rest in (("add", pos), ("subtract", neg)):
        for t in rest:
            if simple(t):
                lines.append(f"np.{op}({target}, {_py(t)}, out={target})")
            elif _is_product(t):
                lines += _emit_product_into(t, "w")
                lines.append(f"np.{op}({target}, w, out={target})")
            else:
                lines.append(f"np.{op}({target}, {_py(t)}, out={target})")
    return lines


@dataclass(frozen=True)
class _Program:
    """Generated numpy code: ``fn(a, o)`` writes expression k of the rows of ``a`` into row k of ``o``."""

    fn: Callable[[Any, FloatArray], FloatArray]
    n_out: int
    constant_rows: dict[int, float]  # rows that are constants: written once when ``o`` is allocated
    source: str

    def buffer(self, n: int) -> FloatArray:
        o = np.empty((self.n_out, n))
        for k, v in self.constant_rows.items():
            o[k] = v
        return o


def _compile(exprs: Sequence[sp.Expr], syms: Sequence[sp.Symbol], name: str, *, expand: bool = True) -> _Program:
    """Compile polynomial expressions in ``syms`` to numpy code (sympy.cse, results written in place).

    A common subexpression that is itself a result is computed straight into its output row; rows equal to
    an earlier row are copied; constant rows are filled once per buffer.
    """
    inputs = [sp.Symbol(f"a{k}") for k in range(len(syms))]
    exprs = [sp.sympify(e).xreplace(dict(zip(syms, inputs))) for e in exprs]
    if expand:
        exprs = [sp.expand(e) for e in exprs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="none")
    home = {}  # temp -> the first output row that is exactly that temp
    for k, e in enumerate(reduced):
        if e.is_Symbol and e not in inputs and e not in home:
            home[e] = k
    lines = [f"def {name}(a, o):", f"    {', '.join(x.name for x in inputs)}, = a", "    w = np.empty_like(a0)"]
    for t, v in temps:
        if t in home:
            lines += [f"    {x}" for x in _emit_into(v, f"o[{home[t]}]")]
            lines.append(f"    {t.name} = o[{home[t]}]")
        else:
            lines.append(f"    {t.name} = np.empty_like(a0)")
            lines += [f"    {x}" for x in _emit_into(v, t.name)]
    constants: dict[int, float] = {}
    first_row: dict[sp.Expr, int] = {}
    for k, e in enumerate(reduced):
        if e.is_Number:
            constants[k] = float(e)
        elif e in home and home[e] == k:
            first_row.setdefault(e, k)
        elif e in first_row:
            lines.append(f"    np.copyto(o[{k}], o[{first_row[e]}])")
        else:
            first_row[e] = k
            lines += [f"    {x}" for x in _emit_into(e, f"o[{k}]")]
    lines.append("    return o")
    source = "\n".join(lines) + "\n"
    namespace: dict[str, Any] = {"np": np}
    exec(compile(source, f"<derivations.numeric generated {name}>", "exec"), namespace)  # noqa: S102
    return _Program(namespace[name], len(exprs), constants, source)


@cache
def _dq_program() -> _Program:
    """Rows 0-15: the real part of W(F(M)), rows 16-31 its eps part, row-major, from (33) and (61)."""
    m = sp.Matrix(4, 4, M_SYMS)
    f = DualMatrix.from_matrix(rotation4d_from_homogeneous(m, check=False))  # (33), split a + eps b
    w = cayley_w(f)  # (61) on both parts: W(F) = W(F0) + eps W(F1)
    return _compile([*w.real, *w.dual], M_SYMS, "w_of_f")


@cache
def _homogeneous_check_program() -> _Program:
    """Rows 0-5: the upper triangle of R^T R - I; row 6: det R; rows 7-10: last row - (0, 0, 0, 1)."""
    m = sp.Matrix(4, 4, M_SYMS)
    r = m[:3, :3]
    g = r.T * r - sp.eye(3)
    upper = [g[i, j] for i in range(3) for j in range(i, 3)]
    det = sum(r[0, j] * r.cofactor(0, j) for j in range(3))  # Laplace expansion along the first row, unexpanded
    if sp.expand(det - r.det()) != 0:  # pragma: no cover
        raise ArithmeticError("cofactor expansion is not det R")
    last = m[3, :] - sp.Matrix([[0, 0, 0, 1]])
    return _compile([*(sp.expand(e) for e in upper), det, *last], M_SYMS, "check_homogeneous", expand=False)


@cache
def _w_program() -> _Program:
    """The 16 entries w_ij(S) of (61), row-major."""
    return _compile(list(cayley_w(sp.Matrix(4, 4, M_SYMS))), M_SYMS, "w_of_s")


@cache
def _rotation4d_check_program() -> _Program:
    """Rows 0-9: the upper triangle of S^T S - I; row 10: det S."""
    s = sp.Matrix(4, 4, M_SYMS)
    g = s.T * s - sp.eye(4)
    upper = [g[i, j] for i in range(4) for j in range(i, 4)]
    return _compile([*upper, s.det(method="berkowitz")], M_SYMS, "check_rotation4d")


@cache
def _back_program() -> _Program:
    """vec(M), row-major, of M = F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps)."""
    lq = [q - eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    rq = [q + eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    x = DualMatrix.from_matrix(truncate(left_isoclinic(lq) * right_isoclinic(rq)))  # an element of the image of F
    # the shape of F(M) in (33): no eps in the 3x3 block, a pure-eps last row and column
    if any(sp.expand(e) != 0 for e in (*x.dual[:3, :3], *x.real[:3, 3], *x.real[3, :3])):  # pragma: no cover
        raise ArithmeticError("R^L(l) R^R(r) is not of the form F(M)")
    m = sp.zeros(4, 4)
    m[:3, :3] = x.real[:3, :3]  # F^{-1}: R is the real 3x3 block ...
    m[:3, 3] = x.dual[:3, 3]  # ... and t the eps part of the last column
    m[3, 3] = 1
    return _compile(list(m), [*Q_SYMS, *QE_SYMS], "homogeneous_of_dq")


@cache
def _screw_map() -> Callable[..., Any]:
    """(q, q_eps, s = |q_vec|) -> (theta, d, n, m) by identifying (55) with the dual quaternion, (56)-(59).

    cos(theta^/2) = q0 + eps e0 and n^ sin(theta^/2) = q_vec + eps e_vec with theta^ = theta + eps d and
    n^ = n + eps m: |n^| = 1 gives sin(theta^/2) = |q_vec + eps e_vec| (dual root), theta^/2 = atan2(sin, cos)
    (dual) and n^ = (q_vec + eps e_vec) / sin(theta^/2) (dual division).
    """
    s = sp.Symbol("s", positive=True)
    q0, *qv = Q_SYMS
    e0, *ev = QE_SYMS
    sin_half = dsqrt(Dual(s**2, 2 * sum(a * b for a, b in zip(qv, ev))))  # |q_vec + eps e_vec|, real part s
    half = datan2(sin_half, Dual(q0, e0))  # theta^ / 2
    n_hat = [Dual(a, b) / sin_half for a, b in zip(qv, ev)]
    exprs = [2 * half.real, 2 * half.dual, *(x.real for x in n_hat), *(x.dual for x in n_hat)]
    return sp.lambdify([*Q_SYMS, *QE_SYMS, s], exprs, modules="numpy", cse=True)


def generated_source() -> str:
    """The numpy source generated from the symbolic core, for inspection.

    >>> "def w_of_f(a, o):" in generated_source()
    True
    """
    programs = (_dq_program, _homogeneous_check_program, _w_program, _rotation4d_check_program, _back_program)
    return "\n".join(p().source for p in programs)


# --------------------------------------------------------------------------- input checks


def _check_policy(tol: float, on_drift: str) -> None:
    if on_drift not in ("raise", "project"):
        raise ValueError(f"on_drift must be 'raise' or 'project'; got {on_drift!r}")
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not (tol >= 0):
        raise ValueError(f"tol must be a number >= 0; got {tol!r}")


def _as_batch(x: ArrayLike, trailing: tuple[int, ...], what: str) -> tuple[FloatArray, tuple[int, ...]]:
    """(float64 C-contiguous array of shape (N, prod(trailing)), batch shape), or TypeError / ValueError."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{what}: expected a numeric array, got {type(x).__name__}")
    want = ", ".join(map(str, trailing))
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise ValueError(f"{what}: cannot read as an array of shape (..., {want}): {exc}") from None
    if arr.dtype == object:
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{what}: entries must be real numbers; {exc}") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{what}: expected a real numeric array, got dtype {arr.dtype}")
    n = len(trailing)
    if arr.ndim < n or arr.shape[arr.ndim - n :] != trailing:
        raise ValueError(f"{what}: expected shape (..., {want}); got {arr.shape}")
    batch = arr.shape[: arr.ndim - n]
    flat = np.ascontiguousarray(arr, dtype=np.float64).reshape(-1, int(np.prod(trailing)))
    return flat, batch


def _index(k: int, batch: tuple[int, ...]) -> tuple[int, ...]:
    return tuple(int(i) for i in np.unravel_index(k, batch)) if batch else ()


def _check_finite(flat: FloatArray, batch: tuple[int, ...], what: str, offset: int = 0) -> None:
    """ValueError naming the first element with a NaN or infinite entry, if any."""
    bad = ~np.isfinite(flat).all(axis=1)
    if bad.any():
        k = offset + int(np.argmax(bad))
        raise ValueError(f"{what}: NaN or infinite entries at batch index {_index(k, batch)}")


def _refuse_nonfinite(flat: FloatArray, batch: tuple[int, ...], what: str, offset: int = 0) -> None:
    """Called when a computed quantity is not finite: NaN/inf input, or else overflow."""
    _check_finite(flat, batch, what, offset)
    raise ValueError(f"{what}: overflow (entries too large for float64 arithmetic)")


def _raise_drift(err: FloatArray, batch: tuple[int, ...], tol: float, name: str) -> None:
    k = int(np.argmax(err))
    _raise_drift_at(float(err[k]), k, int((err > tol).sum()), batch, tol, name)


def _raise_drift_at(worst: float, k: int, count: int, batch: tuple[int, ...], tol: float, name: str) -> None:
    raise ValueError(
        f"drift from a rotation: {name} = {worst:.3g} at batch index {_index(k, batch)} exceeds tol = {tol:g} "
        f"({count} element(s) beyond tol); pass on_drift='project' for the nearest rotation U V^T (SVD, Section V)"
    )


def _refuse_reflection(value: float, index: tuple[int, ...], name: str, what: str) -> None:
    raise ValueError(
        f"{what}: {name} = {value:.6g} at batch index {index}: a reflection (or singular), "
        "not a rotation; refused with either on_drift policy"
    )


def _nearest_rotation(m: FloatArray) -> FloatArray:
    """R = U V^T, the nearest rotation in the Frobenius norm (Section V); m has det > 0."""
    u, _, vt = np.linalg.svd(m)
    return u @ vt


def _blocks(n: int) -> range:
    return range(0, n, _BLOCK)


def _transpose_into(buf: FloatArray, x: FloatArray) -> FloatArray:
    """x (n, k) -> the component-major view buf[:, :n] (k, n)."""
    xt = buf[:, : x.shape[0]]
    np.copyto(xt, x.T)
    return xt


def _largest_of_four(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> NDArray[np.intp]:
    """Per element index 0..3 of the largest of four arrays (the first one on ties, as numpy.argmax)."""
    c1 = b > a
    best = np.maximum(a, b)
    c2 = c > best
    np.maximum(best, c, out=best)
    c3 = d > best
    return np.where(c3, 3, np.where(c2, 2, c1))


# --------------------------------------------------------------------------- dual normalization


def _dual_normalize_into(g: FloatArray, out: FloatArray) -> None:
    """Rows g[:4] + eps g[4:] (component-major) divided by their dual norm, written to out (n, 8).

    |p + eps p_eps| = a + eps b with a = |p|, b = p . p_eps / a (sqrt(a + eps b) = sqrt a + eps b / (2 sqrt a),
    the expansion quoted after (41)); the quotient is r0 + eps r1, r0 = p / a, r1 = (p_eps - r0 (r0 . p_eps)) / a.
    """
    g0, g1 = g[:4], g[4:]
    a = g0[0] * g0[0]
    for k in (1, 2, 3):
        a += g0[k] * g0[k]
    np.sqrt(a, out=a)
    np.divide(1.0, a, out=a)
    g0 *= a
    b = g0[0] * g1[0]
    for k in (1, 2, 3):
        b += g0[k] * g1[k]
    g1 -= g0 * b
    g1 *= a
    out[...] = g.T


def dual_quaternion_normalize(dq: ArrayLike) -> FloatArray:
    """The unit dual quaternion dq / |dq| (dual division by the dual norm), shape (..., 8).

    With dq = p + eps p_eps, |dq| = |p| + eps (p . p_eps) / |p| (the dual square root of (41)'s expansion); the
    result has |q| = 1 and q . q_eps = 0, the unit conditions.  The same normalization turns a pivot row of
    (61) into r in (63)-(64).

    >>> dual_quaternion_normalize([2.0, 0, 0, 0, 0, 2.0, 0, 0])
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    _check_finite(flat, batch, "dual quaternion")
    zero = ~(np.einsum("nk,nk->n", flat[:, :4], flat[:, :4]) > 0)
    if zero.any():
        raise ValueError(f"dual quaternion with zero real part at batch index {_index(int(np.argmax(zero)), batch)}")
    out = np.empty_like(flat)
    _dual_normalize_into(np.ascontiguousarray(flat.T), out)
    return out.reshape(batch + (8,))


# --------------------------------------------------------------------------- Cayley factorization (60)-(65)


def cayley_factor_batch(
    S: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> tuple[FloatArray, FloatArray]:
    """Cayley's factorization S = R^L(l) R^R(r) of a batch of 4D rotations, appendix (60)-(65).

    W(S) of (61) gives 4 l_{i-1} r_{j-1} = w_ij.  Per element the pivot row i is the row of W of largest
    norm; l_{i-1} = +sqrt(sum_j w_ij**2) / 4 (63, positive root), r_{j-1} = w_ij / (4 l_{i-1}) (64); the pivot
    column j is the largest |r_{j-1}| and l_{k-1} = w_kj / (4 r_{j-1}) (65).  The same algorithm and sign as
    :func:`derivations.cayley.cayley_factor` with ``pivot="largest"``, vectorized.

    Parameters
    ----------
    S : array_like, shape (..., 4, 4)
        4D rotation matrices (real numbers; sympy matrices of numbers are accepted).
    tol : float
        largest accepted max |S^T S - I| per element.
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError naming the worst element, or replace the element by its nearest
        rotation U V^T (SVD, Section V).

    Returns
    -------
    l, r : ndarray, shape (..., 4) each
        scalar-first coefficients with S = left_isoclinic(l) @ right_isoclinic(r); l_{i-1} > 0 at the pivot.

    Raises
    ------
    TypeError
        non-numeric or complex input.
    ValueError
        wrong shape, NaN/inf, det S <= 0, or drift beyond ``tol`` with ``on_drift="raise"``.

    Examples
    --------
    >>> import numpy as np
    >>> c, s = np.cos(0.3), np.sin(0.3)
    >>> S = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])   # R_z(0.3), (24)-like
    >>> l, r = cayley_factor_batch(np.stack([S, np.eye(4)]))
    >>> (np.round(l, 6) + 0.0).tolist(), (np.round(r, 6) + 0.0).tolist()
    ([[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]], [[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(S, (4, 4), "4D rotation")
    n = flat.shape[0]
    err, det = np.empty(n), np.empty(n)
    l_out, r_out = np.empty((n, 4)), np.empty((n, 4))
    with np.errstate(all="ignore"):  # NaN/inf/overflow are reported after the loop
        _cayley_kernel(flat, err, det, l_out, r_out)
    if not (np.isfinite(err).all() and np.isfinite(det).all() and np.isfinite(l_out).all()):
        _refuse_nonfinite(flat, batch, "4D rotation")
    if not (det > 0).all():
        k = int(np.argmax(~(det > 0)))
        _refuse_reflection(float(det[k]), _index(k, batch), "det S", "4D rotation")
    bad = err > tol
    if bad.any():
        if on_drift == "raise":
            _raise_drift(err, batch, tol, "max |S^T S - I|")
        fixed = _nearest_rotation(flat[bad].reshape(-1, 4, 4))
        l_out[bad], r_out[bad] = cayley_factor_batch(fixed, tol=np.inf)
    return l_out.reshape(batch + (4,)), r_out.reshape(batch + (4,))


def _cayley_kernel(flat: FloatArray, err: FloatArray, det: FloatArray, l_out: FloatArray, r_out: FloatArray) -> None:
    chk, wp = _rotation4d_check_program(), _w_program()
    buf = np.empty((16, _BLOCK))
    cbuf, wbuf = chk.buffer(_BLOCK), wp.buffer(_BLOCK)
    ar = np.arange(_BLOCK)
    for s in _blocks(flat.shape[0]):
        x = flat[s : s + _BLOCK]
        k = x.shape[0]
        xt = _transpose_into(buf, x)
        c = chk.fn(xt, cbuf[:, :k])
        det[s : s + k] = c[10]
        np.abs(c[:10], out=c[:10]).max(axis=0, out=err[s : s + k])  # max |S^T S - I|
        p = wp.fn(xt, wbuf[:, :k])  # (61): w_ij = 4 l_{i-1} r_{j-1}
        l_out[s : s + k], r_out[s : s + k] = _factor_block(p, ar[:k])


def _factor_block(p: FloatArray, ar: NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
    """(63)-(65) on a block: p (16, k) holds w_ij row-major, component-major."""
    k = p.shape[1]
    sq = p * p
    norms = sq[0::4] + sq[1::4] + sq[2::4] + sq[3::4]  # sum_j w_ij**2, (4, k)
    i = _largest_of_four(*norms)
    li = np.sqrt(np.take_along_axis(norms, i[None, :], axis=0)[0])  # 4 l_{i-1} of (63), positive root
    r = np.take_along_axis(p.reshape(4, 4, k), i[None, None, :], axis=0)[0] / li  # (64)
    a = np.abs(r)
    j = _largest_of_four(*a)
    rj = np.take_along_axis(r, j[None, :], axis=0)[0]
    l = np.take_along_axis(p.reshape(4, 4, k), j[None, None, :], axis=1)[:, 0, :] / (4 * rj)  # (65)
    l[i, ar] = li / 4
    return l.T, r.T


# --------------------------------------------------------------------------- homogeneous <-> dual quaternion


def dual_quaternion_from_homogeneous(
    T: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> FloatArray:
    """Unit dual quaternions of rigid motions: the right factor r of Cayley's factorization of F(T), (33), (61)-(64).

    F(T) = (R, eps t; -eps t^T R, 1) of (33) is a dual 4D rotation and W(F(T)) = P0 + eps P1 by (61), with
    P_ij = 4 l_{i-1} r_{j-1}.  Per element the pivot row i is the row of largest norm; r = P_i / |P_i| with the
    dual norm |P_i| = 4 l_{i-1} > 0 of (63) (positive root): the dual normalization of the pivot row, (64).
    The result is r = q + eps t q / 2, as (49) for the example (46).

    For F(T) the real part is P0 = 4 q q^T (l = r = q for a rotation, (30)), so |P0_i|**2 = 4 P0_ii: the row of
    largest norm is the row of largest diagonal entry, which is how the pivot is found.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        homogeneous transforms (R t; 0 1) with R a rotation.
    tol : float
        largest accepted max |R^T R - I| and max |last row - (0, 0, 0, 1)| per element.
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError naming the worst element, or replace R by its nearest rotation
        U V^T (SVD, Section V).  The last row and det R > 0 are checked with either policy.

    Returns
    -------
    dq : ndarray, shape (..., 8)
        (q0, q1, q2, q3, e0, e1, e2, e3): real part then dual part, scalar first; the largest |q_k| has q_k > 0.

    Raises
    ------
    TypeError
        non-numeric or complex input.
    ValueError
        wrong shape, NaN/inf, last row not (0, 0, 0, 1), det R <= 0, or drift beyond ``tol`` with
        ``on_drift="raise"``.

    Examples
    --------
    >>> import numpy as np
    >>> T = np.eye(4); T[:3, 3] = (1.0, 2.0, 3.0)          # a pure translation, (34): r = 1 + eps t / 2
    >>> dual_quaternion_from_homogeneous(T)
    array([1. , 0. , 0. , 0. , 0. , 0.5, 1. , 1.5])
    >>> bent = T.copy(); bent[0, 1] = 1e-3
    >>> dual_quaternion_from_homogeneous(bent)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: drift from a rotation: max |R^T R - I| = 0.001 at batch index () exceeds tol = 1e-09 ...
    >>> (dual_quaternion_from_homogeneous(bent, on_drift="project")[:4].round(6) + 0.0).tolist()  # R = U V^T
    [1.0, 0.0, 0.0, -0.00025]
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(T, (4, 4), "homogeneous transform")
    out = np.empty((flat.shape[0], 8))
    with np.errstate(all="ignore"):  # NaN/inf/overflow are detected and reported below, element by element
        drift = _dq_kernel(flat, out, batch, tol)
    if drift.bad.size:
        if on_drift == "raise":
            _raise_drift_at(drift.worst, drift.worst_index, drift.bad.size, batch, tol, "max |R^T R - I|")
        fixed = flat[drift.bad].reshape(-1, 4, 4).copy()
        fixed[:, :3, :3] = _nearest_rotation(fixed[:, :3, :3])
        sub = np.empty((fixed.shape[0], 8))
        _dq_kernel(fixed.reshape(-1, 16), sub, (fixed.shape[0],), np.inf)
        out[drift.bad] = sub
    return out.reshape(batch + (8,))


class _Drift(NamedTuple):
    worst: float  # the largest max |R^T R - I| of the batch
    worst_index: int  # its flat index
    bad: NDArray[np.intp]  # flat indices of the elements beyond tol


def _dq_kernel(flat: FloatArray, out: FloatArray, batch: tuple[int, ...], tol: float) -> _Drift:
    """The dual Cayley factorization of F(M) blockwise, into out (n, 8); refuses bad elements as it goes.

    Returns the drift of R (max |R^T R - I|) for the caller's policy; NaN/inf, a last row other than
    (0, 0, 0, 1) and det R <= 0 raise at the first offending element.
    """
    prog, chk = _dq_program(), _homogeneous_check_program()
    n = flat.shape[0]
    buf = np.empty((16, _BLOCK))
    z = prog.buffer(_BLOCK)  # rows: W(F) real part 0-15, eps part 16-31 (row-major 4x4)
    zflat = z.reshape(-1)
    cbuf = chk.buffer(_BLOCK)
    err, last = np.empty(_BLOCK), np.empty(_BLOCK)
    ar = np.arange(_BLOCK)
    offsets = np.array([0, 1, 2, 3, 16, 17, 18, 19])[:, None] * _BLOCK  # row i of P0, then row i of P1
    worst, worst_index, bad = -1.0, 0, []
    for s in _blocks(n):
        x = flat[s : s + _BLOCK]
        k = x.shape[0]
        xt = _transpose_into(buf, x)
        prog.fn(xt, z[:, :k])  # W(F(M)) = P0 + eps P1, (33) + (61)
        i = _largest_of_four(z[0, :k], z[5, :k], z[10, :k], z[15, :k])  # pivot row: largest |P0_i|
        g = np.take(zflat, (i * (4 * _BLOCK) + ar[:k]) + offsets)  # (8, k): P0_i, P1_i
        _dual_normalize_into(g, out[s : s + k])  # (63)-(64): r = P_i / |P_i| (dual)
        c = chk.fn(xt, cbuf[:, :k])
        e = np.abs(c[:6], out=c[:6]).max(axis=0, out=err[:k])  # max |R^T R - I|
        lr = np.abs(c[7:11], out=c[7:11]).max(axis=0, out=last[:k])  # max |last row - (0, 0, 0, 1)|
        if not (np.isfinite(g).all() and np.isfinite(e).all() and np.isfinite(lr).all()):
            _refuse_nonfinite(x, batch, "homogeneous transform", offset=s)
        if not (lr <= tol).all():
            b = int(np.argmax(~(lr <= tol)))
            raise ValueError(
                "last row of a homogeneous transform must be (0, 0, 0, 1); at batch index "
                f"{_index(s + b, batch)} it is {tuple(float(v) for v in x[b, 12:])}"
            )
        if not (c[6] > 0).all():
            b = int(np.argmax(~(c[6] > 0)))
            _refuse_reflection(float(c[6, b]), _index(s + b, batch), "det R", "homogeneous transform")
        m = int(np.argmax(e))
        if e[m] > worst:
            worst, worst_index = float(e[m]), s + m
        if worst > tol and e[m] > tol:
            bad.append(s + np.flatnonzero(e > tol))
    return _Drift(worst, worst_index, np.concatenate(bad) if bad else np.zeros(0, dtype=np.intp))


def _check_unit(flat: FloatArray, batch: tuple[int, ...], tol: float, on_drift: str) -> FloatArray:
    _check_finite(flat, batch, "dual quaternion")
    q, e = flat[:, :4], flat[:, 4:]
    err = np.maximum(np.abs(np.einsum("nk,nk->n", q, q) - 1.0), np.abs(np.einsum("nk,nk->n", q, e)))
    bad = err > tol
    if not bad.any():
        return flat
    if on_drift == "raise":
        k = int(np.argmax(err))
        raise ValueError(
            f"not a unit dual quaternion: max(| |q|^2 - 1 |, |q . q_eps|) = {err[k]:.3g} at batch index "
            f"{_index(k, batch)} exceeds tol = {tol:g}; pass on_drift='project' to normalize (dual norm)"
        )
    flat = flat.copy()
    flat[bad] = dual_quaternion_normalize(flat[bad])
    return flat


def homogeneous_from_dual_quaternion(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> FloatArray:
    """Homogeneous transforms from unit dual quaternions: F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps).

    The left factor follows from the right one by exchanging A_i and B_i and changing the sign of the dual part
    (Sections V-VI); their product, truncated modulo eps**2, is F(M) of (33), and F^{-1} reads R off its real
    3x3 block and t off the eps part of its last column.  The code is generated from that exact product.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        (q0, q1, q2, q3, e0, e1, e2, e3), real part then dual part, scalar first.
    tol : float
        largest accepted | |q|^2 - 1 | and |q . q_eps| (the unit conditions).
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError, or normalize with :func:`dual_quaternion_normalize`.

    Returns
    -------
    T : ndarray, shape (..., 4, 4)

    Raises
    ------
    TypeError
        non-numeric or complex input.
    ValueError
        wrong shape, NaN/inf, or not unit within ``tol`` with ``on_drift="raise"``.

    Examples
    --------
    >>> homogeneous_from_dual_quaternion([0.5, 0.5, 0.5, 0.5, -2, -1.5, 0, 3.5])   # (49) -> (46)
    array([[ 0.,  0.,  1.,  4.],
           [ 1.,  0.,  0., -3.],
           [ 0.,  1.,  0.,  7.],
           [ 0.,  0.,  0.,  1.]])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    return _back_kernel(flat).reshape(batch + (4, 4))


def _back_kernel(flat: FloatArray) -> FloatArray:
    prog = _back_program()
    n = flat.shape[0]
    out = np.empty((n, 16))
    buf, o = np.empty((8, _BLOCK)), prog.buffer(_BLOCK)
    for s in _blocks(n):
        x = flat[s : s + _BLOCK]
        out[s : s + x.shape[0]] = prog.fn(_transpose_into(buf, x), o[:, : x.shape[0]]).T
    return out


class ScrewParameters(NamedTuple):
    """Screw parameters in pytransform3d's convention (``screw_parameters_from_dual_quaternion``).

    q : (..., 3) the point of the screw axis nearest the origin (q p of Fig. 1, moved along the axis)
    s_axis : (..., 3) the unit direction n
    h : (...,) pitch d / theta (inf for a pure translation)
    theta : (...,) rotation angle in [0, pi]; for a pure translation pytransform3d stores the distance
        |t| here (with h = inf), and so do we.
    """

    q: FloatArray
    s_axis: FloatArray
    h: FloatArray
    theta: FloatArray

    @property
    def d(self) -> FloatArray:
        """The translation d along the axis: the dual part of theta^ = theta + eps d."""
        return np.where(np.isinf(self.h), self.theta, self.h * self.theta)

    @property
    def moment(self) -> FloatArray:
        """The moment m = q x n of the axis: the dual part of n^ = n + eps m in (55)."""
        return np.cross(self.q, self.s_axis)


def screw_parameters_from_dual_quaternion(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> ScrewParameters:
    """Screw parameters by identifying the dual quaternion with (55): cos(theta^/2), n^ sin(theta^/2), (56)-(59).

    theta^ = theta + eps d and n^ = n + eps m follow in dual arithmetic (sqrt, atan2 and division of dual
    numbers, generated from :mod:`derivations.dual`): theta^/2 = atan2(|q_vec + eps e_vec|, q0 + eps e0) and
    n^ = (q_vec + eps e_vec) / sin(theta^/2).  The sign of dq is chosen so that q0 >= 0 (theta in [0, pi]);
    the point of the axis nearest the origin is n x m.  A pure translation (theta below machine epsilon) gets
    pytransform3d's convention: s_axis = t / |t|, q = 0, h = inf, theta = |t|.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        unit dual quaternions, real part then dual part, scalar first.
    tol, on_drift :
        as for :func:`homogeneous_from_dual_quaternion`.

    Returns
    -------
    ScrewParameters
        (q, s_axis, h, theta), with properties ``d`` and ``moment``.

    Examples
    --------
    >>> import numpy as np
    >>> p = screw_parameters_from_dual_quaternion([0.5, 0.5, 0.5, 0.5, -2, -1.5, 0, 3.5])   # (49)
    >>> float(p.theta / np.pi), float(p.d * np.sqrt(3))                                   # 2 pi / 3, 8 / sqrt(3)
    (0.6666666666666666, 8.0)
    >>> np.round(p.s_axis * np.sqrt(3), 12)
    array([1., 1., 1.])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    flat = np.where(flat[:, :1] < 0, -flat, flat)  # q0 >= 0: theta in [0, pi]
    s = np.sqrt(np.einsum("nk,nk->n", flat[:, 1:4], flat[:, 1:4]))
    with np.errstate(divide="ignore", invalid="ignore"):
        theta, d, *nm = (np.asarray(v, dtype=float) for v in _screw_map()(*flat.T, s))
    n = np.stack(np.broadcast_arrays(*nm[:3]), axis=-1)
    m = np.stack(np.broadcast_arrays(*nm[3:]), axis=-1)
    q = np.cross(n, m)
    theta = np.broadcast_to(theta, s.shape).copy()
    pure = theta < np.finfo(float).eps
    h = np.asarray(d, dtype=float) / np.where(pure, 1.0, theta)
    if pure.any():
        t = homogeneous_from_dual_quaternion(flat[pure], tol=np.inf)[:, :3, 3]
        dist = np.linalg.norm(t, axis=-1)
        tiny = dist < np.finfo(float).eps
        axis = np.where(tiny[:, None], np.array([1.0, 0.0, 0.0]), t / np.where(tiny, 1.0, dist)[:, None])
        n[pure], q[pure], h[pure], theta[pure] = axis, 0.0, np.inf, dist
    return ScrewParameters(q.reshape(batch + (3,)), n.reshape(batch + (3,)), h.reshape(batch), theta.reshape(batch))


def random_transforms(n: int, seed: int = 0, scale: float = 3.0) -> FloatArray:
    """``n`` random rigid motions, (n, 4, 4): uniform rotations and Gaussian translations (for tests, benchmarks).

    The rotation comes from a normalized Gaussian quaternion through :func:`homogeneous_from_dual_quaternion`
    (so no rotation formula is typed here); the translation is N(0, scale^2) per coordinate.

    >>> t = random_transforms(3, seed=1)
    >>> t.shape, bool(np.allclose(t[:, 3], [0, 0, 0, 1]))
    ((3, 4, 4), True)
    """
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    out = homogeneous_from_dual_quaternion(np.concatenate([q, np.zeros((n, 4))], axis=1)).reshape(n, 4, 4)
    out[:, :3, 3] = rng.normal(scale=scale, size=(n, 3))
    return out
