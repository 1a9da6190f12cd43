"""Batch numeric Cayley factorization and dual quaternions, generated from the derivation.

Nothing here re-types a formula of the paper.  The kernels are generated from the symbolic core by
:mod:`derivations.numeric.codegen` (``python tools/gen_numeric.py``) and checked in as
``derivations/numeric/_generated.py``
(a test asserts that the file is current), so importing and using this module pays no sympy:

* ``W(F(M)) = P0 + eps P1``: the map F of (33) applied to a 4x4 matrix of symbols, split into real and eps
  parts by :meth:`derivations.core.dual.DualMatrix.from_matrix`, and the matrix of (61) applied to both parts by
  :func:`derivations.core.cayley.cayley_w`;
* the dual normalization of the pivot row of (61), (63)-(64), in dual arithmetic;
* ``W(S)`` for a general 4D rotation, the same (61);
* the way back: the exact product ``left_isoclinic(l) * right_isoclinic(r)`` with l = (q, -q_eps),
  r = (q, q_eps) (exchange A_i and B_i and change the sign of the dual part, Sections V-VI), truncated
  modulo eps**2 and read through F^{-1} (R from the real 3x3 block, t from the eps part of the last column);
* the screw parameters: the identification of (55) with the dual quaternion, (56)-(59), in dual arithmetic;
* the input checks R^T R - I, det R and the last row.

Homogeneous transforms -> dual quaternions run in one pass over the input, checks included: a per-element loop
compiled by numba (``cache=True``: compiled once per installation) when numba is installed, else numpy code on
blocks of a few thousand elements in component-major layout (temporaries in cache, pivots by comparisons and
``numpy.take``); :func:`backend` says which runs (``DERIVATIONS_NUMERIC_BACKEND=numpy`` or ``numba`` chooses).
The way back, the screw parameters, Cayley's factorization of 4D rotations and the normalization run the
generated per-element kernels of :mod:`derivations.numeric.gufuncs` (numba gufuncs, plain Python for one element,
the numpy block code kept as their numpy path) with ``on_drift="raise"``; ``"project"`` runs the numpy path.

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

Projection is for drift (rounding accumulated in long products), not for matrices that are no rotation: an
element beyond :data:`PROJECTION_LIMIT` (max |R^T R - I|, or the unit conditions of a dual quaternion) is
refused with either policy, and so is a reflection or singular block (det <= 0): U V^T would be a reflection
or arbitrary.

>>> import numpy as np
>>> M = np.array([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])   # (46)
>>> dual_quaternion_from_homogeneous(M)                                        # (49)
array([ 0.5,  0.5,  0.5,  0.5, -2. , -1.5,  0. ,  3.5])
"""

from __future__ import annotations

import inspect
import os
import warnings
from collections.abc import Callable
from functools import cache
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from derivations.core.cayley_steps import DEFAULT_FLOAT_TOL, FloatArithmetic, factor_steps, largest_of_four

from . import _generated as _gen
from . import gufuncs as _gu

_SPEC_T2DQ = _gu.Spec("dual_quaternion_from_homogeneous", "", ((4, 4),), ("T",), (8,), "the dual quaternion")
_SPEC_NORMALIZE = _gu.Spec("dual_quaternion_normalize", "normalize", ((8,),), ("dq",), (8,), "the normalized dual part")
_SPEC_DQ2T = _gu.Spec(
    "homogeneous_from_dual_quaternion", "homogeneous", ((8,),), ("dq",), (4, 4), "the translation 2 q_eps q*", (0,)
)
_SPEC_SCREW = _gu.Spec(
    "screw_parameters_from_dual_quaternion", "screw", ((8,),), ("dual quaternion",), (8,), "the screw axis"
)
_SPEC_CAYLEY = _gu.Spec("cayley_factors_from_rotation4d", "cayley", ((4, 4),), ("4D rotation",), (8,), "l and r")

__all__ = [
    "random_transforms",
    "DEFAULT_TOL",
    "PROJECTION_LIMIT",
    "ScrewParameters",
    "backend",
    "cayley_factors_from_rotation4d",
    "dual_quaternion_from_homogeneous",
    "homogeneous_from_dual_quaternion",
    "screw_parameters_from_dual_quaternion",
    "dual_quaternion_normalize",
    "generated_source",
]

#: Default tolerance for float input: max |R^T R - I| (rotations), | |q|^2 - 1 | and |q . q_eps| / max(1, |q_eps|)
#: (dual quaternions); the one default of the package (:data:`derivations.core.cayley_steps.DEFAULT_FLOAT_TOL`).
DEFAULT_TOL = DEFAULT_FLOAT_TOL

#: Largest drift that ``on_drift="project"`` repairs: max |R^T R - I| (or | |q|^2 - 1 | and the relative
#: |q . q_eps| of a dual quaternion).  Beyond it the input is no drifted rotation (e.g. 1.5 I, or a
#: homogeneous matrix passed as a 4D rotation) and is refused with either policy.
PROJECTION_LIMIT = 0.1

DriftPolicy = Literal["raise", "project"]

FloatArray = NDArray[np.float64]

#: Elements per block of the numpy kernels (the temporaries of one block stay in the L2 cache).
_BLOCK = 4096

#: The float arithmetic of (62)-(65) for batches: pivots by largest magnitude, never below the floor.
_BATCH = FloatArithmetic(refuse_small=False)


#: Old names, still served with a DeprecationWarning: old -> new.
_RENAMED = {"cayley_factor_batch": "cayley_factors_from_rotation4d"}


def __getattr__(name: str) -> Any:
    """The sympy symbols of the generator (``M_SYMS``, ``Q_SYMS``, ``QE_SYMS``) and ``eps``, imported on use;
    the dual-quaternion algebra of :mod:`derivations.numeric.dual_quaternion` (``dual_quaternion_product``, ...);
    the old name ``cayley_factor_batch`` of :func:`cayley_factors_from_rotation4d`, with a DeprecationWarning."""
    if (
        name.startswith(("dual_quaternion_", "pq_from_", "check_unit_", "is_unit_"))
        and name != "dual_quaternion_normalize"
    ):
        from . import dual_quaternion as numeric_dq

        if name in numeric_dq.__all__:
            return getattr(numeric_dq, name)
    if name in ("M_SYMS", "Q_SYMS", "QE_SYMS"):
        from . import codegen

        return getattr(codegen, name)
    if name == "eps":
        from derivations.core.dual import eps

        return eps
    if name in _RENAMED:
        new = _RENAMED[name]
        warnings.warn(f"{__name__}.{name} is deprecated; use {__name__}.{new}", DeprecationWarning, stacklevel=2)
        return globals()[new]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# --------------------------------------------------------------------------- the generated programs


class _Program(NamedTuple):
    """A generated numpy block function: ``fn(a, o)`` writes expression k of the rows of ``a`` into row k of ``o``."""

    fn: Callable[[Any, FloatArray], FloatArray]
    n_out: int
    constant_rows: dict[int, float]  # rows that are constants: written once when ``o`` is allocated

    def buffer(self, n: int) -> FloatArray:
        o = np.empty((self.n_out, n))
        for k, v in self.constant_rows.items():
            o[k] = v
        return o


def _program(name: str) -> _Program:
    return _Program(
        getattr(_gen, name), getattr(_gen, f"{name.upper()}_N_OUT"), getattr(_gen, f"{name.upper()}_CONSTANT_ROWS")
    )


def _dq_program() -> _Program:
    """Rows 0-15: the real part of W(F(M)), rows 16-31 its eps part, row-major, from (33) and (61)."""
    return _program("w_of_f")


def _homogeneous_check_program() -> _Program:
    """Rows 0-5: the upper triangle of R^T R - I; row 6: det R; rows 7-10: last row - (0, 0, 0, 1)."""
    return _program("check_homogeneous")


def _w_program() -> _Program:
    """The 16 entries w_ij(S) of (61), row-major."""
    return _program("w_of_s")


def _rotation4d_check_program() -> _Program:
    """Rows 0-9: the upper triangle of S^T S - I; row 10: det S."""
    return _program("check_rotation4d")


def _back_program() -> _Program:
    """vec(M), row-major, of M = F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps)."""
    return _program("homogeneous_of_dq")


def generated_source() -> str:
    """The source generated from the symbolic core (the module ``derivations.numeric._generated``).

    >>> "def w_of_f(a, o):" in generated_source()
    True
    """
    return inspect.getsource(_gen)


# --------------------------------------------------------------------------- backends


#: Elements after which loading the numba kernel has paid for itself: loading it from numba's cache costs
#: about 0.5 s once per process, the numpy block path about 0.4 us per element more than the kernel.
NUMBA_BREAK_EVEN = 1 << 20
_numpy_elements = 0  # elements this process has sent down the numpy path so far


def backend(n: int | None = None) -> Literal["numba", "numpy"]:
    """The backend that :func:`dual_quaternion_from_homogeneous` uses for a batch of ``n`` elements.

    "numba" when numba is installed and its kernel is already loaded in this process, or when this batch,
    added to the elements the numpy path has already done here, reaches :data:`NUMBA_BREAK_EVEN` (``n=None``:
    a batch that large); else "numpy".  This is the ski-rental rule: a process pays the 0.5 s of loading the
    compiled kernel only once the numpy path has cost about as much, so no process pays more than twice the
    best choice made in hindsight, and a first call on up to about 10^5 transforms takes milliseconds.  The
    environment variable ``DERIVATIONS_NUMERIC_BACKEND`` ("numba" or "numpy") chooses for every size.

    >>> backend() in ("numba", "numpy")
    True
    >>> backend(10) if not _numba_dq_kernel.cache_info().currsize else "numpy"
    'numpy'
    """
    choice = os.environ.get("DERIVATIONS_NUMERIC_BACKEND", "")
    if choice not in ("", "numba", "numpy"):
        raise ValueError(f"DERIVATIONS_NUMERIC_BACKEND must be 'numba' or 'numpy'; got {choice!r}")
    if choice:
        return choice  # type: ignore[return-value]
    if not _numba_available():
        return "numpy"
    if _numba_dq_kernel.cache_info().currsize or n is None or _numpy_elements + n >= NUMBA_BREAK_EVEN:
        return "numba"
    return "numpy"


@cache
def _numba_available() -> bool:
    import importlib.util

    return importlib.util.find_spec("numba") is not None


@cache
def _numba_dq_kernel() -> Callable[[FloatArray, FloatArray, float, FloatArray], None]:
    """The generated per-element loop, compiled by numba: cached on disk beside the generated module (a new
    process loads it rather than compiling), and releasing the GIL (threads may convert batches in parallel)."""
    import numba

    return numba.njit(cache=True, nogil=True, error_model="numpy")(_gen.dq_from_homogeneous_kernel)


# --------------------------------------------------------------------------- input checks


def _check_policy(tol: float, on_drift: str) -> None:
    if on_drift not in ("raise", "project"):
        raise ValueError(f"on_drift must be 'raise' or 'project'; got {on_drift!r}")
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not (tol >= 0):
        raise ValueError(f"tol must be a number >= 0; got {tol!r}")


def real_array(x: ArrayLike, what: str, shape: str) -> np.ndarray:
    """``x`` as a real numeric array (any shape yet), or the TypeError / ValueError that names what is wrong:
    the first input check of every batch function (here and in :mod:`derivations.numeric.dual_quaternion`).

    >>> real_array([[1, 2]], "points", "(..., 2)").dtype.kind
    'i'
    >>> real_array(np.ones(2, np.float16), "points", "(..., 2)")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    TypeError: points: dtype float16 is not supported (float32 or float64); ...
    """
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{what}: expected a numeric array, got {type(x).__name__}")
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise ValueError(f"{what}: cannot read as an array of shape {shape}: {exc}") from None
    if arr.dtype == object:
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{what}: entries must be real numbers; {exc}") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{what}: expected a real numeric array, got dtype {arr.dtype}")
    if arr.dtype.kind == "f" and arr.dtype.itemsize not in (4, 8):
        raise TypeError(
            f"{what}: dtype {arr.dtype} is not supported (float32 or float64); convert explicitly, e.g. "
            "x.astype(np.float64), so that no precision is cut silently"
        )
    return arr


def _as_batch(x: ArrayLike, trailing: tuple[int, ...], what: str) -> tuple[FloatArray, tuple[int, ...]]:
    """(float64 C-contiguous array of shape (N, prod(trailing)), batch shape), or TypeError / ValueError."""
    want = ", ".join(map(str, trailing))
    arr = real_array(x, what, f"(..., {want})")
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
    where = f"{name} = {worst:.3g} at batch index {_index(k, batch)}"
    if not worst <= PROJECTION_LIMIT:
        _refuse_beyond_limit("not a rotation", where, tol, count)
    raise ValueError(
        f"drift from a rotation: {where} exceeds tol = {tol:g} "
        f"({count} element(s) beyond tol); pass on_drift='project' for the nearest rotation U V^T (SVD, Section V)"
    )


def _refuse_beyond_limit(what: str, where: str, tol: float, count: int) -> None:
    raise ValueError(
        f"{what}: {where} exceeds tol = {tol:g} and the projection limit {PROJECTION_LIMIT:g} ({count} element(s) "
        "beyond tol): too far for drift, refused with either on_drift policy"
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

    The input is not modified.  Refused (ValueError): NaN/inf, a zero real part, and |p|**2 or a result
    beyond float64 (overflow: |p| >= 1e154 or so).

    >>> dual_quaternion_normalize([2.0, 0, 0, 0, 0, 2.0, 0, 0])
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    try:  # the generated kernel (gufunc, or plain Python for one pose); float32 stays float32
        return _gu.run(  # type: ignore[no-any-return]
            _SPEC_NORMALIZE, (dq,), numpy_impl=lambda x, t: _normalize_numpy(x), public=dual_quaternion_normalize
        )
    except ValueError:  # the numpy path words the refusal as ever
        _normalize_numpy(_gu._to_numpy(dq))  # type: ignore[arg-type]
        raise


def _normalize_numpy(dq: ArrayLike) -> FloatArray:
    """The numpy path of :func:`dual_quaternion_normalize`."""
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    _check_finite(flat, batch, "dual quaternion")
    with np.errstate(over="ignore"):
        sq = np.einsum("nk,nk->n", flat[:, :4], flat[:, :4])
    zero = ~(sq > 0)
    if zero.any():
        raise ValueError(f"dual quaternion with zero real part at batch index {_index(int(np.argmax(zero)), batch)}")
    _refuse_overflow(~np.isfinite(sq), batch, "dual quaternion", "|q|^2")
    out = np.empty_like(flat)
    with np.errstate(over="ignore", invalid="ignore"):
        _dual_normalize_into(flat.T.copy(), out)  # a copy: the caller's array is never written
    _refuse_overflow(~np.isfinite(out).all(axis=1), batch, "dual quaternion", "the normalized dual part")
    return out.reshape(batch + (8,))


def _refuse_overflow(bad: Any, batch: tuple[int, ...], what: str, quantity: str) -> None:
    if bad.any():
        raise ValueError(
            f"{what}: overflow at batch index {_index(int(np.argmax(bad)), batch)}: {quantity} is beyond float64"
        )


# --------------------------------------------------------------------------- Cayley factorization (60)-(65)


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
    if on_drift == "raise":
        try:
            return _gu.run(_SPEC_CAYLEY, (S,), tol=tol, out=out, numpy_impl=_cayley_numpy, public=_cayley_packed)
        except ValueError:  # the numpy path words the refusal as ever
            _cayley_numpy(_gu._to_numpy(S), tol)  # type: ignore[arg-type]
            raise
    other = _gu.elsewhere(_cayley_packed, _SPEC_CAYLEY, (S,), {"tol": tol, "on_drift": on_drift})
    if other is not None:
        return other
    return _into(out, _cayley_numpy(S, tol, on_drift), S, "cayley_factors_from_rotation4d")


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


# --------------------------------------------------------------------------- homogeneous <-> dual quaternion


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
            global _numpy_elements
            _numpy_elements += flat.shape[0]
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


def _check_unit(flat: FloatArray, batch: tuple[int, ...], tol: float, on_drift: str) -> FloatArray:
    """The unit conditions | |q|^2 - 1 | <= tol and |q . q_eps| <= tol max(1, max_k |q_eps,k|).

    The second is relative to the size of the dual part (q_eps = t q / 2 grows with the translation, and so
    does the rounding of q . q_eps), so every output of :func:`dual_quaternion_from_homogeneous` is accepted.
    """
    _check_finite(flat, batch, "dual quaternion")
    q, e = flat[:, :4], flat[:, 4:]
    with np.errstate(over="ignore", invalid="ignore"):
        scale = np.maximum(1.0, np.abs(e).max(axis=1))
        err = np.maximum(
            np.abs(np.einsum("nk,nk->n", q, q) - 1.0), np.abs(np.einsum("nk,nk->n", q, e / scale[:, None]))
        )
    bad = ~(err <= tol)
    if not bad.any():
        return flat
    k = int(np.argmax(np.where(bad, np.nan_to_num(err, nan=np.inf), -1.0)))
    where = f"max(| |q|^2 - 1 |, |q . q_eps| / max(1, |q_eps|)) = {err[k]:.3g} at batch index {_index(k, batch)}"
    if not err[k] <= PROJECTION_LIMIT:
        _refuse_beyond_limit("not a unit dual quaternion", where, tol, int(bad.sum()))
    if on_drift == "raise":
        raise ValueError(
            f"not a unit dual quaternion: {where} exceeds tol = {tol:g}; pass on_drift='project' to normalize "
            "(dual norm)"
        )
    flat = flat.copy()
    flat[bad] = dual_quaternion_normalize(flat[bad])
    return flat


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
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> ScrewParameters:
    """Screw parameters by identifying the dual quaternion with (55): cos(theta^/2), n^ sin(theta^/2), (56)-(59).

    theta^ = theta + eps d and n^ = n + eps m follow in dual arithmetic (sqrt, atan2 and division of dual
    numbers; the expressions of :meth:`derivations.core.dual_quaternion.DualQuaternion.screw`):
    theta^/2 = atan2(|q_vec + eps e_vec|, q0 + eps e0) and n^ = (q_vec + eps e_vec) / sin(theta^/2).  The sign of
    dq is chosen so that q0 >= 0 (theta in [0, pi]); the point of the axis nearest the origin is n x m.  A pure
    translation (theta below machine epsilon) gets pytransform3d's convention: s_axis = t / |t|, q = 0,
    h = inf, theta = |t|.

    One pass per element (the generated kernel ``screw`` of :mod:`derivations.numeric.gufuncs`: unit check, sign,
    the parameters and the overflow check); ``on_drift="project"`` runs the numpy path.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        unit dual quaternions, real part then dual part, scalar first.
    tol, on_drift :
        as for :func:`homogeneous_from_dual_quaternion`.
    out : ndarray, shape (..., 8), optional
        C-contiguous, of the result's dtype: receives (q, s_axis, h, theta) packed, and the fields of the result
        are views of it (``q = out[..., 0:3]``, ``s_axis = out[..., 3:6]``, ``h = out[..., 6]``,
        ``theta = out[..., 7]``).

    Returns
    -------
    ScrewParameters
        (q, s_axis, h, theta), with properties ``d`` and ``moment``; float32 for float32 input, else float64 (a
        dask array stays lazy, an array of another library comes back in that library).

    Examples
    --------
    >>> import numpy as np
    >>> p = screw_parameters_from_dual_quaternion([0.5, 0.5, 0.5, 0.5, -2, -1.5, 0, 3.5])   # (49)
    >>> float(p.theta / np.pi), round(float(p.d * np.sqrt(3)), 12)                        # 2 pi / 3, 8 / sqrt(3)
    (0.6666666666666666, 8.0)
    >>> np.round(p.s_axis * np.sqrt(3), 12)
    array([1., 1., 1.])
    """
    _check_policy(tol, on_drift)
    res = _screw_packed(dq, tol=tol, on_drift=on_drift, out=out)
    return ScrewParameters(res[..., 0:3], res[..., 3:6], res[..., 6], res[..., 7])


def _screw_packed(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> Any:
    """(q, s_axis, h, theta) packed, (..., 8): the kernel for ``on_drift="raise"``, else the numpy path."""
    if on_drift == "raise":
        try:
            return _gu.run(_SPEC_SCREW, (dq,), tol=tol, out=out, numpy_impl=_screw_numpy, public=_screw_packed)
        except ValueError:  # the numpy path words the refusal as ever
            _screw_numpy(_gu._to_numpy(dq), tol)  # type: ignore[arg-type]
            raise
    other = _gu.elsewhere(_screw_packed, _SPEC_SCREW, (dq,), {"tol": tol, "on_drift": on_drift})
    if other is not None:
        return other
    return _into(out, _screw_numpy(dq, tol, on_drift), dq, "screw_parameters_from_dual_quaternion")


def _into(out: np.ndarray | None, res: FloatArray, x: Any, func: str) -> FloatArray:
    """The numpy path's result in the input's dtype (float32 stays float32), written to ``out`` if given."""
    res = res.astype(_gu.float_dtype(real_array(x, "input", "(...)"), func), copy=False)
    if out is None:
        return res
    if not isinstance(out, np.ndarray) or out.shape != res.shape or out.dtype != res.dtype:
        got = (getattr(out, "shape", None), getattr(out, "dtype", type(out).__name__))
        raise ValueError(f"{func}: out must be a numpy array of shape {res.shape}, dtype {res.dtype}; got {got}")
    out[...] = res
    return out


def _screw_numpy(dq: ArrayLike, tol: float, on_drift: DriftPolicy = "raise") -> FloatArray:
    """The numpy path of :func:`screw_parameters_from_dual_quaternion`: (q, s_axis, h, theta) packed, (..., 8)."""
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    flat = np.where(flat[:, :1] < 0, -flat, flat)  # q0 >= 0: theta in [0, pi]
    s = np.sqrt(np.einsum("nk,nk->n", flat[:, 1:4], flat[:, 1:4]))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # overflow is refused below
        theta, d, *nm = (np.asarray(v, dtype=float) for v in _gen.screw_map(*flat.T, s))  # type: ignore[call-arg]
    n = np.stack(np.broadcast_arrays(*nm[:3]), axis=-1)
    m = np.stack(np.broadcast_arrays(*nm[3:]), axis=-1)
    q = np.cross(n, m)
    theta = np.broadcast_to(theta, s.shape).copy()
    pure = theta < np.finfo(float).eps
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        h = np.asarray(d, dtype=float) / np.where(pure, 1.0, theta)
    if pure.any():
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused below
            t = _back_kernel(flat[pure])[:, [3, 7, 11]]  # the translation, read through F^{-1}
            dist = np.linalg.norm(t, axis=-1)
            tiny = dist < np.finfo(float).eps
            axis = np.where(tiny[:, None], np.array([1.0, 0.0, 0.0]), t / np.where(tiny, 1.0, dist)[:, None])
        n[pure], q[pure], h[pure], theta[pure] = axis, 0.0, np.inf, dist
    finite = np.isfinite(q).all(axis=1) & np.isfinite(n).all(axis=1) & ~np.isnan(h)
    _refuse_overflow(~finite, batch, "dual quaternion", "the screw axis")
    out = np.concatenate([q, n, h[:, None], theta[:, None]], axis=1)
    return out.reshape(batch + (8,))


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
