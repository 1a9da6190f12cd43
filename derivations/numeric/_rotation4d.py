"""Cayley's factorization S = R^L(l) R^R(r) of batches of 4D rotations, appendix (60)-(65)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from derivations.core.cayley_steps import FloatArithmetic, factor_steps

from . import gufuncs as _gu
from ._backend import _BLOCK, _blocks, _rotation4d_check_program, _transpose_into, _w_program
from ._checks import (
    DEFAULT_TOL,
    PROJECTION_LIMIT,
    DriftPolicy,
    FloatArray,
    _as_batch,
    _check_policy,
    _index,
    _nearest_rotation,
    _raise_drift,
    _refuse_nonfinite,
    _refuse_reflection,
)

_SPEC_CAYLEY = _gu.Spec("cayley_factors_from_rotation4d", "cayley", ((4, 4),), ("4D rotation",), (8,), "l and r")


#: The float arithmetic of (62)-(65) for batches: pivots by largest magnitude, never below the floor.
_BATCH = FloatArithmetic(refuse_small=False)


def cayley_factors_from_rotation4d(
    S: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Cayley's factorization S = R^L(l) R^R(r) of a batch of 4D rotations, appendix (60)-(65).

    W(S) of (61) gives 4 l_{i-1} r_{j-1} = w_ij.  Per element the pivot row i is the row of W of largest
    norm; l_{i-1} = +sqrt(sum_j w_ij**2) / 4 (63, positive root), r_{j-1} = w_ij / (4 l_{i-1}) (64); the pivot
    column j is the largest |r_{j-1}| and l_{k-1} = w_kj / (4 r_{j-1}) (65).  The same algorithm and sign as
    :func:`derivations.core.cayley.cayley_factor` with ``pivot="largest"``: the generated kernel ``cayley`` of
    :mod:`derivations.numeric.gufuncs` runs the steps of :func:`derivations.core.cayley_steps.factor_steps` per
    element, with the checks, in one pass (``on_drift="project"``: the numpy path, those steps on blocks).

    Parameters
    ----------
    S : array_like, shape (..., 4, 4)
        4D rotation matrices (real numbers; sympy matrices of numbers are accepted).
    tol : float
        largest accepted max |S^T S - I| per element.
    on_drift : {"raise", "project"}
        beyond ``tol``: raise ValueError naming the worst element, or replace the element by its nearest
        rotation U V^T (SVD, Section V).  Beyond :data:`PROJECTION_LIMIT` refused with either policy.
    out : ndarray, shape (..., 8), optional
        C-contiguous, of the result's dtype: receives (l, r) packed; l and r are the views ``out[..., :4]`` and
        ``out[..., 4:]``.

    Returns
    -------
    l, r : ndarray, shape (..., 4) each
        scalar-first coefficients with S = left_isoclinic(l) @ right_isoclinic(r); l_{i-1} > 0 at the pivot;
        float32 for float32 input, else float64 (a dask array stays lazy, an array of another library comes
        back in that library).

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
    >>> l, r = cayley_factors_from_rotation4d(np.stack([S, np.eye(4)]))
    >>> (np.round(l, 6) + 0.0).tolist(), (np.round(r, 6) + 0.0).tolist()
    ([[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]], [[0.988771, 0.0, 0.0, 0.149438], [1.0, 0.0, 0.0, 0.0]])
    """
    _check_policy(tol, on_drift)
    lr = _cayley_packed(S, tol=tol, on_drift=on_drift, out=out)
    return lr[..., :4], lr[..., 4:]


def _cayley_packed(
    S: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> Any:
    """(l, r) packed, (..., 8): the kernel for ``on_drift="raise"``, else the numpy path."""
    return _gu.packed(_SPEC_CAYLEY, S, _cayley_numpy, _cayley_packed, tol=tol, on_drift=on_drift, out=out)


def _cayley_numpy(S: ArrayLike, tol: float, on_drift: DriftPolicy = "raise") -> FloatArray:
    """The numpy path of :func:`cayley_factors_from_rotation4d`: (l, r) packed, (..., 8)."""
    flat, batch = _as_batch(S, (4, 4), "4D rotation")
    n = flat.shape[0]
    err, det = np.empty(n), np.empty(n)
    lr = np.empty((n, 8))
    l_out, r_out = lr[:, :4], lr[:, 4:]
    with np.errstate(all="ignore"):  # NaN/inf/overflow are reported after the loop
        _cayley_kernel(flat, err, det, l_out, r_out)
    if not (np.isfinite(err).all() and np.isfinite(det).all() and np.isfinite(l_out).all()):
        _refuse_nonfinite(flat, batch, "4D rotation")
    if not (det > 0).all():
        k = int(np.argmax(~(det > 0)))
        _refuse_reflection(float(det[k]), _index(k, batch), "det S", "4D rotation")
    bad = err > tol
    if bad.any():
        if on_drift == "raise" or not err.max() <= PROJECTION_LIMIT:
            _raise_drift(err, batch, tol, "max |S^T S - I|")
        fixed = _nearest_rotation(flat[bad].reshape(-1, 4, 4))
        lr[bad] = _cayley_numpy(fixed, np.inf).reshape(-1, 8)
    return lr.reshape(batch + (8,))


def _cayley_kernel(flat: FloatArray, err: FloatArray, det: FloatArray, l_out: FloatArray, r_out: FloatArray) -> None:
    chk, wp = _rotation4d_check_program(), _w_program()
    buf = np.empty((16, _BLOCK))
    cbuf, wbuf = chk.buffer(_BLOCK), wp.buffer(_BLOCK)
    for s in _blocks(flat.shape[0]):
        x = flat[s : s + _BLOCK]
        k = x.shape[0]
        xt = _transpose_into(buf, x)
        c = chk.fn(xt, cbuf[:, :k])
        det[s : s + k] = c[10]
        np.abs(c[:10], out=c[:10]).max(axis=0, out=err[s : s + k])  # max |S^T S - I|
        p = wp.fn(xt, wbuf[:, :k]).reshape(4, 4, k) * 0.25  # (61): p_ij = w_ij / 4 = l_{i-1} r_{j-1}
        l, r = factor_steps(p, _BATCH, "largest")  # (62)-(65), the algorithm of cayley_factor
        l_out[s : s + k], r_out[s : s + k] = l.T, r.T
