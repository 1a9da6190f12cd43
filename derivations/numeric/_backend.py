"""The generated numpy block programs and the backend choice of homogeneous -> dual quaternion (numba or numpy).

The programs are read from the generated module :mod:`derivations.numeric._generated`; :func:`backend` decides
whether the per-element numba kernel or the numpy block path runs (the ski-rental rule).
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Callable
from functools import cache
from typing import Any, Literal, NamedTuple

import numpy as np

from . import _generated as _gen
from ._checks import FloatArray

#: Elements per block of the numpy kernels (the temporaries of one block stay in the L2 cache).
_BLOCK = 4096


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


def _count_numpy(n: int) -> None:
    """Add ``n`` elements to those this process has sent down the numpy path (read by :func:`backend`)."""
    global _numpy_elements
    _numpy_elements += n


def _blocks(n: int) -> range:
    return range(0, n, _BLOCK)


def _transpose_into(buf: FloatArray, x: FloatArray) -> FloatArray:
    """x (n, k) -> the component-major view buf[:, :n] (k, n)."""
    xt = buf[:, : x.shape[0]]
    np.copyto(xt, x.T)
    return xt
