"""Homogeneous transforms <-> unit dual quaternions: the dual Cayley factorization of F(T), (33), (61)-(64), and
the way back F^{-1}(R^L(l) R^R(r)) with l = (q, -q_eps), r = (q, q_eps)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from derivations.core.cayley_steps import largest_of_four

from . import gufuncs as _gu
from ._backend import (
    _BLOCK,
    _back_program,
    _blocks,
    _count_numpy,
    _dq_program,
    _homogeneous_check_program,
    _numba_dq_kernel,
    _transpose_into,
    backend,
)
from ._checks import (
    PROJECTION_LIMIT,
    DriftPolicy,
    FloatArray,
    _as_batch,
    _check_policy,
    _index,
    _nearest_rotation,
    _raise_drift_at,
    _refuse_nonfinite,
    _refuse_overflow,
    _refuse_reflection,
    real_array,
)
from ._normalize import _check_unit, _dual_normalize_into

_SPEC_T2DQ = _gu.Spec("dual_quaternion_from_homogeneous", "", ((4, 4),), ("T",), (8,), "the dual quaternion")
_SPEC_DQ2T = _gu.Spec(
    "homogeneous_from_dual_quaternion", "homogeneous", ((8,),), ("dq",), (4, 4), "the translation 2 q_eps q*", (0,)
)


def dual_quaternion_from_homogeneous(
    T: ArrayLike, *, tol: float | None = None, on_drift: DriftPolicy = "raise"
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
    tol : float, optional
        largest accepted max |R^T R - I| and max |last row - (0, 0, 0, 1)| per element; default
        :func:`derivations.numeric.gufuncs.default_tol` of the dtype (1e-9 for float64, 1000 eps for float32).
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError naming the worst element, or replace R by its nearest rotation
        U V^T (SVD, Section V).  The last row, det R > 0 and :data:`PROJECTION_LIMIT` are checked with either
        policy.

    Returns
    -------
    dq : ndarray, shape (..., 8)
        (q0, q1, q2, q3, e0, e1, e2, e3): real part then dual part, scalar first; the largest |q_k| has q_k > 0.
        float32 for float32 input (computed in float64), float64 otherwise; a dask array stays lazy and an
        array of another library (torch, array-api-strict) comes back in that library.

    Raises
    ------
    TypeError
        non-numeric or complex input.
    ValueError
        wrong shape, NaN/inf, overflow, last row not (0, 0, 0, 1), det R <= 0, max |R^T R - I| beyond
        :data:`PROJECTION_LIMIT`, or drift beyond ``tol`` with ``on_drift="raise"``.  The first offending
        element (in batch order) is named.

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
    other = _gu.elsewhere(dual_quaternion_from_homogeneous, _SPEC_T2DQ, (T,), {"tol": tol, "on_drift": on_drift})
    if other is not None:
        return other  # type: ignore[no-any-return]
    dtype = _gu.float_dtype(real_array(T, "homogeneous transform", "(..., 4, 4)"), "dual_quaternion_from_homogeneous")
    tol = _gu.default_tol(dtype) if tol is None else tol
    _check_policy(tol, on_drift)
    if dtype == np.float32:
        return dual_quaternion_from_homogeneous(np.asarray(T, dtype=np.float64), tol=tol, on_drift=on_drift).astype(
            np.float32
        )
    flat, batch = _as_batch(T, (4, 4), "homogeneous transform")
    out = np.empty((flat.shape[0], 8))
    st = _dq_pass(flat, out, float(tol))
    if st.fault:
        _refuse_fault(flat, batch, st)
    if st.beyond:
        if on_drift == "raise" or not st.worst <= PROJECTION_LIMIT:
            _raise_drift_at(st.worst, st.worst_index, st.beyond, batch, tol, "max |R^T R - I|")
        bad = _drifted(flat, tol)
        fixed = flat[bad].reshape(-1, 4, 4).copy()
        fixed[:, :3, :3] = _nearest_rotation(fixed[:, :3, :3])
        sub = np.empty((fixed.shape[0], 8))
        _dq_pass(fixed.reshape(-1, 16), sub, np.inf)
        out[bad] = sub
    return out.reshape(batch + (8,))


class _Pass(NamedTuple):
    """What one pass of the T -> dq kernel found: the first hard fault, and the drift beyond tol."""

    fault: int  # 0: none; 2: a non-finite result (NaN/inf input or overflow); 3: last row; 4: det R <= 0
    at: int  # flat index of the faulty element
    det: float  # its det R (fault 4)
    worst: float  # the largest max |R^T R - I| beyond tol (-1 if none)
    worst_index: int  # its flat index
    beyond: int  # elements beyond tol


def _dq_pass(flat: FloatArray, out: FloatArray, tol: float) -> _Pass:
    """The dual Cayley factorization of F(M) of every element into out (n, 8), with the checks, in one pass."""
    status = np.zeros(6)
    if flat.shape[0]:
        if backend(flat.shape[0]) == "numba":
            _numba_dq_kernel()(flat, out, tol, status)
        else:
            _count_numpy(flat.shape[0])
            with np.errstate(all="ignore"):  # NaN/inf/overflow are detected and reported element by element
                _dq_blocks(flat, out, tol, status)
    else:
        status[3] = -1.0
    return _Pass(int(status[0]), int(status[1]), float(status[2]), float(status[3]), int(status[4]), int(status[5]))


def _refuse_fault(flat: FloatArray, batch: tuple[int, ...], st: _Pass) -> None:
    what, k = "homogeneous transform", st.at
    if st.fault == 2:
        _refuse_nonfinite(flat[k : k + 1], batch, what, offset=k)
    if st.fault == 3:
        raise ValueError(
            f"last row of a {what} must be (0, 0, 0, 1); at batch index {_index(k, batch)} it is "
            f"{tuple(float(v) for v in flat[k, 12:])}"
        )
    _refuse_reflection(st.det, _index(k, batch), "det R", what)


def _drifted(flat: FloatArray, tol: float) -> NDArray[np.intp]:
    """Flat indices of the elements with max |R^T R - I| > tol (a second pass, only when some were found)."""
    chk = _homogeneous_check_program()
    buf, cbuf = np.empty((16, _BLOCK)), chk.buffer(_BLOCK)
    bad = []
    for s in _blocks(flat.shape[0]):
        x = flat[s : s + _BLOCK]
        c = chk.fn(_transpose_into(buf, x), cbuf[:, : x.shape[0]])
        bad.append(s + np.flatnonzero(np.abs(c[:6]).max(axis=0) > tol))
    return np.concatenate(bad)


def _dq_blocks(flat: FloatArray, out: FloatArray, tol: float, status: FloatArray) -> None:
    """The numpy path of :func:`_dq_pass`: blocks of ``_BLOCK`` elements, the same results and status.

    status as in the generated ``dq_from_homogeneous_kernel``: the first faulty element stops the pass.
    """
    prog, chk = _dq_program(), _homogeneous_check_program()
    buf = np.empty((16, _BLOCK))
    z = prog.buffer(_BLOCK)  # rows: W(F) real part 0-15, eps part 16-31 (row-major 4x4)
    zflat = z.reshape(-1)
    cbuf = chk.buffer(_BLOCK)
    err, last, tmp = np.empty(_BLOCK), np.empty(_BLOCK), np.empty(_BLOCK)
    ar = np.arange(_BLOCK)
    offsets = np.array([0, 1, 2, 3, 16, 17, 18, 19])[:, None] * _BLOCK  # row i of P0, then row i of P1
    worst, worst_index, count = -1.0, 0, 0
    for s in _blocks(flat.shape[0]):
        x = flat[s : s + _BLOCK]
        k = x.shape[0]
        xt = _transpose_into(buf, x)
        prog.fn(xt, z[:, :k])  # W(F(M)) = P0 + eps P1, (33) + (61)
        i = largest_of_four(z[0, :k], z[5, :k], z[10, :k], z[15, :k])  # pivot row: largest P0_ii
        g = np.take(zflat, (i * (4 * _BLOCK) + ar[:k]) + offsets)  # (8, k): P0_i, P1_i
        o = out[s : s + k]
        _dual_normalize_into(g, o)  # (63)-(64): r = P_i / |P_i| (dual)
        c = chk.fn(xt, cbuf[:, :k])
        e = np.abs(c[:6], out=c[:6]).max(axis=0, out=err[:k])  # max |R^T R - I|
        lr = np.abs(c[7:11], out=c[7:11]).max(axis=0, out=last[:k])  # max |last row - (0, 0, 0, 1)|
        t = tmp[:k]  # the kernel's finiteness test: one sum over every result
        np.add(
            np.add(o[:, 0], o[:, 1]) + np.add(o[:, 2], o[:, 3]),
            np.add(o[:, 4], o[:, 5]) + np.add(o[:, 6], o[:, 7]),
            out=t,
        )
        t += (e + lr) + c[6]
        t *= 0.0
        nonfinite = t != 0.0
        fault = nonfinite | (lr > tol) | ~(c[6] > 0)
        if fault.any():
            b = int(np.argmax(fault))
            status[0] = 2 if nonfinite[b] else 3 if lr[b] > tol else 4
            status[1], status[2] = s + b, c[6, b]
            return
        beyond = e > tol
        if beyond.any():
            count += int(beyond.sum())
            m = int(np.argmax(e))
            if e[m] > worst:
                worst, worst_index = float(e[m]), s + m
    status[3:6] = worst, worst_index, count


def homogeneous_from_dual_quaternion(
    dq: ArrayLike, *, tol: float | None = None, on_drift: DriftPolicy = "raise"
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
        largest accepted | |q|^2 - 1 | and |q . q_eps| / max(1, max_k |q_eps,k|) (the unit conditions; the
        second relative to the dual part, whose rounding grows with the translation).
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
    if on_drift == "raise":  # the generated gufunc: unit check, F^{-1} of (33) and the overflow check in one pass
        try:
            return _gu.run(  # type: ignore[no-any-return]
                _SPEC_DQ2T, (dq,), tol=tol, numpy_impl=_homogeneous_numpy, public=homogeneous_from_dual_quaternion
            )
        except ValueError:  # the numpy path words the refusal as ever (drift, projection limit, overflow)
            _homogeneous_numpy(_gu._to_numpy(dq), tol, on_drift)  # type: ignore[arg-type]
            raise
    other = _gu.elsewhere(homogeneous_from_dual_quaternion, _SPEC_DQ2T, (dq,), {"tol": tol, "on_drift": on_drift})
    if other is not None:
        return other  # type: ignore[no-any-return]
    return _homogeneous_numpy(dq, tol, on_drift)


def _homogeneous_numpy(dq: ArrayLike, tol: float | None, on_drift: DriftPolicy = "raise") -> FloatArray:
    """The numpy path of :func:`homogeneous_from_dual_quaternion` (and its only path for ``on_drift="project"``)."""
    arr = real_array(dq, "dual quaternion", "(..., 8)")
    dtype = _gu.float_dtype(arr, "homogeneous_from_dual_quaternion")
    tol = _gu.default_tol(dtype) if tol is None else tol
    _check_policy(tol, on_drift)
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    with np.errstate(over="ignore", invalid="ignore"):
        out = _back_kernel(flat)
    _refuse_overflow(~np.isfinite(out).all(axis=1), batch, "dual quaternion", "the translation 2 q_eps q*")
    return out.reshape(batch + (4, 4)).astype(dtype, copy=False)


def _back_kernel(flat: FloatArray) -> FloatArray:
    prog = _back_program()
    n = flat.shape[0]
    out = np.empty((n, 16))
    buf, o = np.empty((8, _BLOCK)), prog.buffer(_BLOCK)
    for s in _blocks(n):
        x = flat[s : s + _BLOCK]
        out[s : s + x.shape[0]] = prog.fn(_transpose_into(buf, x), o[:, : x.shape[0]]).T
    return out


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
