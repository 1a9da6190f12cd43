"""Batch numeric Cayley factorization and dual quaternions, generated from the derivation (issue 6).

Nothing here re-types a formula of the paper.  The numeric kernels are built
once (``functools.cache``) from the symbolic core:

* the matrix of (61), ``4 l_{i-1} r_{j-1} = w_ij(S)``, as the integer tensor
  :func:`derivations.cayley.cayley_w_coefficients`;
* the map F of (33) applied to a 4x4 matrix of symbols and split into its real
  and eps parts by :meth:`derivations.dual.DualMatrix.from_matrix`; the
  constant, linear and bilinear coefficients of every entry are read off with
  ``sympy.Poly`` and composed with (61), so ``P = W(F(M)) / 4 = P0 + eps P1``
  is a fixed affine map of vec(M) (P0) plus a fixed quadratic form (P1);
* the way back from the exact product ``left_isoclinic(l) * right_isoclinic(r)``
  with l = (q, -q_eps), r = (q, q_eps) (Sections V-VI: exchange A_i and B_i and
  change the sign of the dual part), truncated modulo eps**2 and read through
  F^{-1}, lambdified;
* the screw parameters from the identification of (55) with the dual
  quaternion, (56)-(59), computed in dual arithmetic (:mod:`derivations.dual`)
  and lambdified.

Conventions: quaternions scalar first; a dual quaternion is an array (..., 8)
``(q0, q1, q2, q3, e0, e1, e2, e3)``, real part then dual part, the right
factor r of Cayley's factorization of F(M).  This is the unit dual quaternion
q + eps t q / 2 of pytransform3d (``pw, px, py, pz, qw, qx, qy, qz``).  Sign:
as in (63) the root is taken positive at the pivot row i (the row of W(F(M))
of largest norm), so the returned real part has its largest-magnitude
component positive; the same motion is also represented by -dq.

Float input that has drifted from a rotation (``on_drift``):

* ``"raise"`` (default): ValueError naming the worst max|R^T R - I| and its
  batch index when it exceeds ``tol``;
* ``"project"``: each element beyond ``tol`` is replaced by its nearest
  rotation in the Frobenius norm, R = U V^T from the SVD R = U S V^T (the
  construction quoted at the start of Section V); elements within ``tol`` are
  used as given (the dual normalization of (63)-(64) returns a unit dual
  quaternion anyway).

A reflection (det < 0) is refused in both modes: no rotation is near it.

>>> import numpy as np
>>> M = np.array([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])   # (46)
>>> dual_quaternion_from_homogeneous(M)                                        # (49)
array([ 0.5,  0.5,  0.5,  0.5, -2. , -1.5,  0. ,  3.5])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache
from typing import Any, Literal, NamedTuple

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from .algebra import left_isoclinic, right_isoclinic
from .cayley import cayley_w_coefficients
from .dual import Dual, DualMatrix, datan2, dsqrt, eps, truncate
from .motions import rotation4d_from_homogeneous

__all__ = [
    "DEFAULT_TOL",
    "ScrewParameters",
    "cayley_factor_batch",
    "dual_quaternion_from_homogeneous",
    "homogeneous_from_dual_quaternion",
    "screw_parameters_from_dual_quaternion",
    "dual_quaternion_normalize",
]

#: Default tolerance for float input: max |R^T R - I| (rotations), | |q|^2 - 1 | and |q . q_eps| (dual quaternions).
DEFAULT_TOL = 1e-9

DriftPolicy = Literal["raise", "project"]

FloatArray = NDArray[np.float64]

#: Elements per block of the batch kernels: the temporaries of one block stay in cache.
_CHUNK = 8192

#: m_11 .. m_44, the entries of a symbolic 4x4 matrix, row-major.
M_SYMS: tuple[sp.Symbol, ...] = tuple(sp.Symbol(f"m_{i}{j}", real=True) for i in range(1, 5) for j in range(1, 5))
#: Real and dual coefficients of a dual quaternion, scalar first.
Q_SYMS: tuple[sp.Symbol, ...] = sp.symbols("q_0:4", real=True)
QE_SYMS: tuple[sp.Symbol, ...] = sp.symbols("e_0:4", real=True)

# --------------------------------------------------------------------------- generation (symbolic, once)


class _Polynomials(NamedTuple):
    """Entries e_k = const_k + lin_k . x + sum_(a,b) coeff x_a x_b, read off sympy polynomials."""

    const: FloatArray  # (n,)
    lin: FloatArray  # (n, len(x))
    quad: tuple[tuple[int, int, int, float], ...]  # (k, a, b, coeff)


def _split_polynomials(exprs: Sequence[sp.Expr], syms: Sequence[sp.Symbol]) -> _Polynomials:
    """Exact coefficient extraction for entries of degree <= 2 (anything else is a generation bug)."""
    const = np.zeros(len(exprs))
    lin = np.zeros((len(exprs), len(syms)))
    quad = []
    for k, e in enumerate(exprs):
        e = sp.expand(e)
        if e == 0:
            continue
        for monom, coeff in sp.Poly(e, *syms).terms():
            if not coeff.is_Rational:  # pragma: no cover - F and W have rational coefficients
                raise ArithmeticError(f"non-rational coefficient {coeff} in {e}")
            idx = [a for a, power in enumerate(monom) for _ in range(power)]
            if len(idx) == 0:
                const[k] = float(coeff)
            elif len(idx) == 1:
                lin[k, idx[0]] = float(coeff)
            elif len(idx) == 2:
                quad.append((k, idx[0], idx[1], float(coeff)))
            else:  # pragma: no cover
                raise ArithmeticError(f"entry {k} has degree {len(idx)} > 2: {e}")
    return _Polynomials(const, lin, tuple(quad))


class _HomogeneousKernel(NamedTuple):
    """P = W(F(M))/4 = P0 + eps P1 as coefficient tensors acting on x = vec(M) (row-major)."""

    A0: FloatArray  # (16, 16): P0 = A0 @ x + a0, rows are P0_ij row-major
    a0: FloatArray  # (16,)
    A1: FloatArray  # (16, 16): linear part of P1
    a1: FloatArray  # (16,)
    quad_rows: tuple[tuple[int, int, int, float], ...]  # bilinear terms of the eps part of F, k renumbered
    W_quad: FloatArray  # (16, k): columns of W/4 acting on those entries of F's eps part
    rot_index: tuple[int, ...]  # positions of R (the 3x3 block) in x
    last_row_index: tuple[int, ...]  # positions of the last row in x
    det3: Callable[..., Any]  # det R, lambdified from sympy


@cache
def _w_over_4() -> FloatArray:
    """W/4 as a 16x16 matrix acting on vec(S): (61) divided by 4."""
    w = cayley_w_coefficients().reshape(16, 16).astype(float) / 4.0
    w.setflags(write=False)
    return w


@cache
def _homogeneous_kernel() -> _HomogeneousKernel:
    """Build the kernel of :func:`dual_quaternion_from_homogeneous` from (33) and (61)."""
    m = sp.Matrix(4, 4, M_SYMS)
    f = DualMatrix.from_matrix(rotation4d_from_homogeneous(m, check=False))  # (33), split into real + eps parts
    real = _split_polynomials(list(f.real), M_SYMS)
    dual = _split_polynomials(list(f.dual), M_SYMS)
    if real.quad:  # pragma: no cover - the real part of F(M) is affine in M
        raise ArithmeticError("real part of F(M) is not affine in M")
    w = _w_over_4()
    outs = sorted({k for k, _, _, _ in dual.quad})
    renumber = {k: n for n, k in enumerate(outs)}
    rot = tuple(4 * i + j for i in range(3) for j in range(3))
    r3 = sp.Matrix(3, 3, [M_SYMS[k] for k in rot])
    det3 = sp.lambdify([M_SYMS[k] for k in rot], r3.det(), modules="numpy", cse=True)
    return _HomogeneousKernel(
        A0=w @ real.lin,
        a0=w @ real.const,
        A1=w @ dual.lin,
        a1=w @ dual.const,
        quad_rows=tuple((renumber[k], a, b, c) for k, a, b, c in dual.quad),
        W_quad=np.ascontiguousarray(w[:, outs]),
        rot_index=rot,
        last_row_index=(12, 13, 14, 15),
        det3=det3,
    )


@cache
def _det4() -> Callable[..., Any]:
    """det S of a 4x4 matrix, lambdified (for the sign test of :func:`cayley_factor_batch`)."""
    return sp.lambdify(M_SYMS, sp.Matrix(4, 4, M_SYMS).det(method="berkowitz"), modules="numpy", cse=True)


@cache
def _back_map() -> Callable[..., Any]:
    """(q, q_eps) -> the 12 entries (R row-major, then t) of F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps)."""
    lq = [q - eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    rq = [q + eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    x = DualMatrix.from_matrix(truncate(left_isoclinic(lq) * right_isoclinic(rq)))  # an element of the image of F
    # the shape of F(M) (33): no eps in the 3x3 block, pure eps last row and column
    if any(sp.expand(e) != 0 for e in (*x.dual[:3, :3], *x.real[:3, 3], *x.real[3, :3])):  # pragma: no cover
        raise ArithmeticError("R^L(l) R^R(r) is not of the form F(M)")
    exprs = [*x.real[:3, :3], *x.dual[:3, 3]]  # F^{-1}: R is the real 3x3 block, t the eps part of the last column
    return sp.lambdify([*Q_SYMS, *QE_SYMS], exprs, modules="numpy", cse=True)


@cache
def _screw_map() -> Callable[..., Any]:
    """(q, q_eps, s = |q_vec|) -> (theta, d, n, m) by identifying (55) with the dual quaternion, (56)-(59).

    cos(theta^/2) = q0 + eps e0 and n^ sin(theta^/2) = q_vec + eps e_vec with theta^ = theta + eps d and
    n^ = n + eps m, m = (q p) x n: |n^| = 1 gives sin(theta^/2) = |q_vec + eps e_vec| (dual root),
    theta^/2 = atan2(sin, cos) (dual), n^ = (q_vec + eps e_vec) / sin(theta^/2) (dual division).
    """
    s = sp.Symbol("s", positive=True)
    q0, *qv = Q_SYMS
    e0, *ev = QE_SYMS
    sin_half = dsqrt(Dual(s**2, 2 * sum(a * b for a, b in zip(qv, ev))))  # |q_vec + eps e_vec|, real part s
    half = datan2(sin_half, Dual(q0, e0))  # theta^/2
    n_hat = [Dual(a, b) / sin_half for a, b in zip(qv, ev)]
    exprs = [2 * half.real, 2 * half.dual, *(x.real for x in n_hat), *(x.dual for x in n_hat)]
    return sp.lambdify([*Q_SYMS, *QE_SYMS, s], exprs, modules="numpy", cse=True)


# --------------------------------------------------------------------------- input checks


def _check_policy(tol: float, on_drift: str) -> None:
    if on_drift not in ("raise", "project"):
        raise ValueError(f"on_drift must be 'raise' or 'project'; got {on_drift!r}")
    if not (isinstance(tol, (int, float, np.floating)) and np.isfinite(tol) and tol >= 0):
        raise ValueError(f"tol must be a finite number >= 0; got {tol!r}")


def _as_batch(x: ArrayLike, trailing: tuple[int, ...], what: str) -> tuple[FloatArray, tuple[int, ...]]:
    """(array of shape (N, prod(trailing)), float64, C-contiguous; batch shape), or TypeError / ValueError."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{what}: expected a numeric array, got {type(x).__name__}")
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        want = ", ".join(map(str, trailing))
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
        want = ", ".join(map(str, trailing))
        raise ValueError(f"{what}: expected shape (..., {want}); got {arr.shape}")
    batch = arr.shape[: arr.ndim - n]
    flat = np.ascontiguousarray(arr, dtype=np.float64).reshape(-1, int(np.prod(trailing)))
    if not np.isfinite(flat.sum()):  # cheap: a sum is finite iff no entry is NaN/inf (or it overflowed)
        bad = ~np.isfinite(flat).all(axis=1)
        if bad.any():
            raise ValueError(f"{what}: NaN or infinite entries at batch index {_index(int(np.argmax(bad)), batch)}")
    return flat, batch


def _index(k: int, batch: tuple[int, ...]) -> tuple[int, ...]:
    return tuple(int(i) for i in np.unravel_index(k, batch)) if batch else ()


def _gram_error(cols: FloatArray, size: int) -> FloatArray:
    """max_ij |(R^T R - I)_ij| per element; ``cols`` holds R row-major as rows of a (size*size, n) array."""
    err = np.zeros(cols.shape[1])
    for i in range(size):
        for j in range(i, size):
            g = sum(cols[k * size + i] * cols[k * size + j] for k in range(size))
            if i == j:
                g = g - 1.0
            np.maximum(err, np.abs(g), out=err)
    return err


def _nearest_rotation(m: FloatArray) -> FloatArray:
    """R = U V^T, the nearest rotation in the Frobenius norm (Section V); m has det > 0."""
    u, _, vt = np.linalg.svd(m)
    return u @ vt


# --------------------------------------------------------------------------- dual normalization


def _dual_normalize_rows(p0: FloatArray, p1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(p0 + eps p1) / |p0 + eps p1| for (4, n) arrays: |.| = a + eps b, a = |p0|, b = p0.p1 / a (dual root)."""
    a = np.sqrt(np.einsum("kn,kn->n", p0, p0))
    r0 = p0 / a
    r1 = (p1 - r0 * np.einsum("kn,kn->n", r0, p1)) / a
    return r0, r1


def dual_quaternion_normalize(dq: ArrayLike) -> FloatArray:
    """The unit dual quaternion dq / |dq| (dual division by the dual norm), shape (..., 8).

    With dq = p + eps p_eps, |dq| = |p| + eps (p . p_eps) / |p| (sqrt(a + eps b) = sqrt a + eps b / (2 sqrt a),
    the expansion quoted after (41)); the result has |q| = 1 and q . q_eps = 0, the conditions (5) of a unit
    dual quaternion.  The same normalization turns a pivot row of (61) into r in (63)-(64).

    >>> dual_quaternion_normalize([2.0, 0, 0, 0, 0, 2.0, 0, 0])
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    if (np.einsum("nk,nk->n", flat[:, :4], flat[:, :4]) == 0).any():
        raise ValueError("dual quaternion with zero real part has no normalization")
    r0, r1 = _dual_normalize_rows(np.ascontiguousarray(flat[:, :4].T), np.ascontiguousarray(flat[:, 4:].T))
    return np.concatenate([r0.T, r1.T], axis=1).reshape(batch + (8,))


# --------------------------------------------------------------------------- Cayley factorization (60)-(65)


def _pivot_rows(p: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Row norms**2 of P (16, n) and the per-element pivot index i of the largest one."""
    norms = np.einsum("ijn,ijn->in", p.reshape(4, 4, -1), p.reshape(4, 4, -1))
    return norms, np.argmax(norms, axis=0)


def _gather_row(p: FloatArray, i: FloatArray) -> FloatArray:
    """Row i[n] of the 4x4 matrix P[:, n] (p of shape (16, n)), as a (4, n) array."""
    return np.take_along_axis(p.reshape(4, 4, -1), i[None, None, :], axis=0)[0]


def cayley_factor_batch(
    S: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> tuple[FloatArray, FloatArray]:
    """Cayley's factorization S = R^L(l) R^R(r) of a batch of 4D rotations, appendix (60)-(65).

    P = W(S) / 4 with W the matrix of (61), P_ij = l_{i-1} r_{j-1}.  Per element the pivot row i is the row of
    P of largest norm; l_{i-1} = +sqrt(sum_j P_ij**2) (63, positive root), r_{j-1} = P_ij / l_{i-1} (64); the
    pivot column j is the largest |r_{j-1}| and l_{k-1} = P_kj / r_{j-1} (65).  The same algorithm and sign as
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
        wrong shape, NaN/inf, det S < 0, or drift beyond ``tol`` with ``on_drift="raise"``.

    Examples
    --------
    >>> import numpy as np
    >>> c, s = np.cos(0.3), np.sin(0.3)
    >>> S = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    >>> l, r = cayley_factor_batch(np.stack([S, np.eye(4)]))
    >>> np.round(l, 6).tolist(), np.round(r, 6).tolist()
    ([[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]], [[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(S, (4, 4), "4D rotation")
    n = flat.shape[0]
    err = np.empty(n)
    det = np.empty(n)
    det4 = _det4()
    for s in range(0, n, _CHUNK):
        xt = np.ascontiguousarray(flat[s : s + _CHUNK].T)
        err[s : s + _CHUNK] = _gram_error(xt, 4)
        det[s : s + _CHUNK] = det4(*xt)
    if not (det > 0).all():
        b = int(np.argmax(~(det > 0)))
        _refuse_reflection(float(det[b]), _index(b, batch), "det S", "4D rotation")
    bad = err > tol
    if bad.any():
        if on_drift == "raise":
            _raise_drift(err, batch, tol, "max |S^T S - I|")
        flat = flat.copy()
        flat[bad] = _project_4d(flat[bad])
    w = _w_over_4()
    l_out = np.empty((n, 4))
    r_out = np.empty((n, 4))
    for s in range(0, n, _CHUNK):
        p = w @ flat[s : s + _CHUNK].T  # (61): P_ij = l_{i-1} r_{j-1}, shape (16, chunk)
        norms, i = _pivot_rows(p)
        li = np.sqrt(np.take_along_axis(norms, i[None, :], axis=0)[0])  # (63), positive root
        r = _gather_row(p, i) / li  # (64)
        j = np.argmax(np.abs(r), axis=0)
        rj = np.take_along_axis(r, j[None, :], axis=0)[0]
        l = np.take_along_axis(p.reshape(4, 4, -1), j[None, None, :], axis=1)[:, 0, :] / rj  # (65)
        np.put_along_axis(l, i[None, :], li[None, :], axis=0)
        l_out[s : s + _CHUNK] = l.T
        r_out[s : s + _CHUNK] = r.T
    return l_out.reshape(batch + (4,)), r_out.reshape(batch + (4,))


def _project_4d(flat: FloatArray) -> FloatArray:
    return _nearest_rotation(flat.reshape(-1, 4, 4)).reshape(-1, 16)


def _project_homogeneous(flat: FloatArray) -> FloatArray:
    out = flat.reshape(-1, 4, 4).copy()
    out[:, :3, :3] = _nearest_rotation(out[:, :3, :3])
    return out.reshape(-1, 16)


def _refuse_reflection(value: float, index: tuple[int, ...], name: str, what: str) -> None:
    raise ValueError(
        f"{what}: {name} = {value:.6g} at batch index {index}: "
        "a reflection (or singular), not a rotation; refused with either on_drift policy"
    )


def _raise_drift(err: FloatArray, batch: tuple[int, ...], tol: float, name: str) -> None:
    k = int(np.argmax(err))
    raise ValueError(
        f"drift from a rotation: {name} = {err[k]:.3g} at batch index {_index(k, batch)} exceeds tol = {tol:g} "
        f"({int((err > tol).sum())} element(s) beyond tol); pass on_drift='project' for the nearest rotation "
        "U V^T (SVD, Section V)"
    )


# --------------------------------------------------------------------------- homogeneous <-> dual quaternion


def _dq_block(x: FloatArray, k: _HomogeneousKernel) -> FloatArray:
    """The dual Cayley factorization of F(M) for a block x = vec(M) (n, 16): returns (n, 8)."""
    xt = np.ascontiguousarray(x.T)  # (16, n): one row per entry of M
    p0 = k.A0 @ xt + k.a0[:, None]  # real part of W(F(M))/4, (33) + (61)
    p1 = k.A1 @ xt + k.a1[:, None]  # eps part: linear terms ...
    if k.quad_rows:
        fq = np.zeros((k.W_quad.shape[1], xt.shape[1]))
        for row, a, b, c in k.quad_rows:  # ... and the bilinear terms -eps t^T R of (33)
            fq[row] += c * (xt[a] * xt[b])
        p1 += k.W_quad @ fq
    _, i = _pivot_rows(p0)  # pivot: the row of P0 of largest norm
    r0, r1 = _dual_normalize_rows(_gather_row(p0, i), _gather_row(p1, i))  # (63)-(64) in dual arithmetic
    return np.concatenate([r0.T, r1.T], axis=1)


def dual_quaternion_from_homogeneous(
    T: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> FloatArray:
    """Unit dual quaternions of rigid motions: the right factor r of Cayley's factorization of F(T), (33), (61)-(64).

    F(T) = (R, eps t; -eps t^T R, 1) of (33) is a dual 4D rotation; P = W(F(T)) / 4 = P0 + eps P1 by (61).
    Per element the pivot row i is the row of P0 of largest norm, l_{i-1} = sqrt(sum_j P_ij**2) > 0 in dual
    arithmetic (63) and r = P_i / l_{i-1} (64): the dual normalization of the pivot row.  r = q + eps t q / 2,
    as (49) for the example (46).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        homogeneous transforms (R t; 0 1) with R a rotation.
    tol : float
        largest accepted max |R^T R - I| and |last row - (0, 0, 0, 1)| per element.
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError naming the worst element, or replace R by its nearest rotation
        U V^T (SVD, Section V).  The last row and det R > 0 are checked in both modes.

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
    >>> dual_quaternion_from_homogeneous(bent, on_drift="project")[:4].round(6)   # R = U V^T: about z by -0.0005
    array([ 1.     ,  0.     ,  0.     , -0.00025])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(T, (4, 4), "homogeneous transform")
    k = _homogeneous_kernel()
    n = flat.shape[0]
    out = np.empty((n, 8))
    err = np.empty(n)
    rot, last = list(k.rot_index), list(k.last_row_index)
    want_last = np.array([0.0, 0.0, 0.0, 1.0])
    for s in range(0, n, _CHUNK):
        x = flat[s : s + _CHUNK]
        xt = np.ascontiguousarray(x.T[rot + last])  # R row-major, then the last row
        bad_last = np.abs(xt[9:] - want_last[:, None]).max(axis=0) > tol
        if bad_last.any():
            b = int(np.argmax(bad_last))
            raise ValueError(
                "last row of a homogeneous transform must be (0, 0, 0, 1); at batch index "
                f"{_index(s + b, batch)} it is {tuple(float(v) for v in xt[9:, b])}"
            )
        det = k.det3(*xt[:9])
        if not (det > 0).all():
            b = int(np.argmax(~(det > 0)))
            _refuse_reflection(float(det[b]), _index(s + b, batch), "det R", "homogeneous transform")
        err[s : s + _CHUNK] = _gram_error(xt[:9], 3)
        out[s : s + _CHUNK] = _dq_block(x, k)
    bad = err > tol
    if bad.any():
        if on_drift == "raise":
            _raise_drift(err, batch, tol, "max |R^T R - I|")
        out[bad] = _dq_block(_project_homogeneous(flat[bad]), k)
    return out.reshape(batch + (8,))


def _check_unit(flat: FloatArray, batch: tuple[int, ...], tol: float, on_drift: str) -> FloatArray:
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
    if (np.einsum("nk,nk->n", q[bad], q[bad]) == 0).any():
        raise ValueError("dual quaternion with zero real part has no normalization")
    flat = flat.copy()
    flat[bad] = dual_quaternion_normalize(flat[bad])
    return flat


def homogeneous_from_dual_quaternion(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise"
) -> FloatArray:
    """Homogeneous transforms from unit dual quaternions: F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps).

    The left factor follows from the right one by exchanging A_i and B_i and changing the sign of the dual part
    (Sections V-VI); their product, truncated modulo eps**2, is F(M) of (33), and F^{-1} reads R off its real
    3x3 block and t off the eps part of its last column.  The expressions are generated from that exact product.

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
    entries = _back_map()(*flat.T)
    n = flat.shape[0]
    out = np.zeros((n, 16))
    for k, v in enumerate(entries[:9]):
        out[:, 4 * (k // 3) + k % 3] = v
    for k, v in enumerate(entries[9:]):
        out[:, 4 * k + 3] = v
    out[:, 15] = 1.0
    return out.reshape(batch + (4, 4))


class ScrewParameters(NamedTuple):
    """Screw parameters in pytransform3d's convention (``screw_parameters_from_dual_quaternion``).

    q : (..., 3) the point of the screw axis nearest the origin (q p of Fig. 1, projected on the axis)
    s_axis : (..., 3) the unit direction n
    h : (...,) pitch d / theta (inf for a pure translation)
    theta : (...,) rotation angle in [0, pi]; for a pure translation (theta = 0) pytransform3d stores the
        translation distance here, and so do we.
    """

    q: FloatArray
    s_axis: FloatArray
    h: FloatArray
    theta: FloatArray

    @property
    def d(self) -> FloatArray:
        """The translation d along the axis (the dual part of theta^ = theta + eps d)."""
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
    the point on the axis is n x m.  A pure translation (theta below machine epsilon) gets pytransform3d's
    convention: s_axis = t / |t|, q = 0, h = inf, theta = |t|.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        unit dual quaternions, real part then dual part, scalar first.
    tol, on_drift :
        as for :func:`homogeneous_from_dual_quaternion`.

    Returns
    -------
    ScrewParameters (q, s_axis, h, theta), with properties ``d`` and ``moment``.

    Examples
    --------
    >>> import numpy as np
    >>> sp_ = screw_parameters_from_dual_quaternion([0.5, 0.5, 0.5, 0.5, -2, -1.5, 0, 3.5])   # (49)
    >>> float(sp_.theta / np.pi), float(sp_.d * np.sqrt(3))                                 # 2 pi / 3, 8 / sqrt(3)
    (0.6666666666666666, 8.0)
    >>> np.round(sp_.s_axis * np.sqrt(3), 12)
    array([1., 1., 1.])
    """
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    flat = np.where(flat[:, :1] < 0, -flat, flat)  # q0 >= 0: theta in [0, pi]
    s = np.sqrt(np.einsum("nk,nk->n", flat[:, 1:4], flat[:, 1:4]))
    pure = s == 0
    theta, d, *nm = _screw_map()(*flat.T, np.where(pure, 1.0, s))
    n = np.stack(nm[:3], axis=-1)
    m = np.stack(nm[3:], axis=-1)
    q = np.cross(n, m)
    theta = np.asarray(theta, dtype=float)
    h = np.asarray(d, dtype=float) / np.where(theta == 0, 1.0, theta)
    pure = theta < np.finfo(float).eps
    if pure.any():
        back = homogeneous_from_dual_quaternion(flat[pure], tol=np.inf)
        t = back[:, :3, 3]
        dist = np.linalg.norm(t, axis=-1)
        axis = np.where(dist[:, None] < np.finfo(float).eps, [1.0, 0.0, 0.0], t / np.where(dist == 0, 1, dist)[:, None])
        n[pure], q[pure], h[pure], theta[pure] = axis, 0.0, np.inf, dist
    return ScrewParameters(q.reshape(batch + (3,)), n.reshape(batch + (3,)), h.reshape(batch), theta.reshape(batch))
