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

The code lives in private modules, one job each: ``_checks`` (input checks and refusals), ``_backend`` (the
generated programs and the numba/numpy choice), ``_normalize`` (the dual normalization and the unit conditions),
``_rotation4d`` (Cayley's factorization of 4D rotations), ``_transforms`` (homogeneous transforms <-> dual
quaternions) and ``_screw`` (screw parameters); :mod:`derivations.numeric.dual_quaternion` is the algebra.  This
module only imports what they export.
"""

from __future__ import annotations

from ._backend import NUMBA_BREAK_EVEN, backend, generated_source
from ._checks import DEFAULT_TOL, PROJECTION_LIMIT, real_array
from ._normalize import dual_quaternion_normalize
from ._rotation4d import cayley_factors_from_rotation4d
from ._screw import ScrewParameters, screw_parameters_from_dual_quaternion
from ._transforms import dual_quaternion_from_homogeneous, homogeneous_from_dual_quaternion, random_transforms
from .dual_quaternion import (
    check_unit_dual_quaternion,
    dual_quaternion_adjoint,
    dual_quaternion_apply,
    dual_quaternion_apply_line,
    dual_quaternion_conjugate,
    dual_quaternion_exp,
    dual_quaternion_from_pq,
    dual_quaternion_from_screw_parameters,
    dual_quaternion_left_matrix,
    dual_quaternion_log,
    dual_quaternion_power,
    dual_quaternion_product,
    dual_quaternion_right_matrix,
    dual_quaternion_sclerp,
    is_unit_dual_quaternion,
    pq_from_dual_quaternion,
)

__all__ = [
    "random_transforms",
    "DEFAULT_TOL",
    "PROJECTION_LIMIT",
    "NUMBA_BREAK_EVEN",
    "ScrewParameters",
    "backend",
    "cayley_factors_from_rotation4d",
    "dual_quaternion_from_homogeneous",
    "homogeneous_from_dual_quaternion",
    "screw_parameters_from_dual_quaternion",
    "dual_quaternion_normalize",
    "generated_source",
    "real_array",
    # the dual-quaternion algebra of derivations.numeric.dual_quaternion
    "dual_quaternion_product",
    "dual_quaternion_conjugate",
    "dual_quaternion_apply",
    "dual_quaternion_exp",
    "dual_quaternion_log",
    "dual_quaternion_power",
    "dual_quaternion_sclerp",
    "dual_quaternion_from_screw_parameters",
    "dual_quaternion_from_pq",
    "pq_from_dual_quaternion",
    "dual_quaternion_apply_line",
    "dual_quaternion_left_matrix",
    "dual_quaternion_right_matrix",
    "dual_quaternion_adjoint",
    "check_unit_dual_quaternion",
    "is_unit_dual_quaternion",
]
