"""Bad input is refused with a clear error (that a failed or interrupted build loses nothing is
tests/cli/test_build_failures.py).

Every row of the table in ``docs/bad_input.md`` is a case here: the library cases assert the exception type
AND its message; the command-line cases call ``derivations.cli.main`` in-process and assert the exit status
and the message on stderr.  Regenerate the table from the real behaviour with::

    python tests/test_bad_input.py > docs/bad_input.md

Package bugs these tests found (NaN / inf translations passed the map F, complex float arrays passed
Cayley's factorization, a write error while moving the outputs into place left a half-replaced output
folder, an executable file as parent of --out was accepted, a negative tol was read as a tolerance) are
fixed; their cases (``F-nan-translation``, ``F-oo-translation``, ``cayley-complex-float``,
``cayley-negative-tol``, ``out-under-an-executable-file``,
``test_a_failure_while_moving_outputs_into_place_leaves_them_as_they_were``) pass like the others.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations import cli as build
from derivations.claims import select, verify
from derivations.cli import main
from derivations.core.algebra import A_, B_, left_coefficients, left_isoclinic, quaternion_product, right_coefficients
from derivations.core.algebra import right_isoclinic as right_iso
from derivations.core.cayley import cayley_factor
from derivations.core.dual import Dual, DualMatrix, dacos, datan2, dsqrt, dual_product, eps, split_dual, truncate
from derivations.core.motions import (
    homogeneous,
    homogeneous_from_rotation4d,
    rotation4d_from_homogeneous,
    rotation_about_axis,
    rotation_x,
    translation,
)
from derivations.proof import is_provably_zero, prove_equal

x = sp.Symbol("x", real=True)


M46 = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])


F46 = rotation4d_from_homogeneous(M46)


def _with(m, where: tuple[int, int], value: object):  # noqa: ANN001, ANN202 - numpy or sympy, kept as given
    out = m.copy() if isinstance(m, np.ndarray) else sp.Matrix(m)
    out[where] = value
    return out


def _complex_orthogonal() -> sp.Matrix:
    """diag(C, I_2) with C = (5/4, -3i/4; 3i/4, 5/4): S^T S = I and det S = 1 over the complex numbers."""
    c = sp.Matrix([[sp.Rational(5, 4), -3 * sp.I / 4], [3 * sp.I / 4, sp.Rational(5, 4)]])
    return sp.diag(c, sp.eye(2))


def _float_rotation(lq, rq) -> np.ndarray:  # noqa: ANN001
    """S = R^L(l) R^R(r), the product taken in floats, for unit l, r."""
    return np.array(left_isoclinic(lq), dtype=float) @ np.array(right_iso(rq), dtype=float)


#: l = (2/3, 0, 1/3, 2/3): the computed l_1 is 5.6e-17, zero up to rounding; the pivot (2, 2) divides by it.
TINY_L1 = _float_rotation([2 / 3, 0, 1 / 3, 2 / 3], [0.5, 0.5, 0.5, 0.5])


def _dual_reflection() -> sp.Matrix:
    """diag(1, 1, 1, -1)(I + eps K), K antisymmetric: orthogonal modulo eps**2, det -1."""
    k = sp.Matrix(4, 4, lambda i, j: (i - j) * (1 if (i + j) % 2 else 2))
    return sp.diag(1, 1, 1, -1) * (sp.eye(4) + eps * (k - k.T) / 2)


@dataclass(frozen=True)
class Case:
    id: str
    what: str  # the input tried, for the table
    call: Callable[[], object]
    exc: type[BaseException]
    match: str  # regex searched in str(exception)


SHEAR = homogeneous(sp.Matrix([[1, x, 0], [0, 1, 0], [0, 0, 1]]))


PHI = sp.Symbol("phi", real=True)


def _half_angle_rotations() -> sp.Matrix:
    """R_x(phi_1) R_y(phi_2) R_z(phi_3) with cos/sin written in t_k = tan(phi_k/2) (Table I)."""
    from derivations.core.motions import half_angle, rotation_y, rotation_z

    t = sp.symbols("t_1:4", real=True)
    out = sp.eye(4)
    for k, rot in enumerate((rotation_x, rotation_y, rotation_z)):
        out = out * half_angle(rot(PHI), PHI, t[k])
    return sp.Matrix(out)


THREE_ROTATIONS = _half_angle_rotations()


CASES: list[Case] = [
    # --------------------------------------------------------------- wrong shapes and types
    Case(
        "iso-3-coeffs",
        "`left_isoclinic((1, 2, 3))`",
        lambda: left_isoclinic((1, 2, 3)),
        ValueError,
        r"left_isoclinic coefficients must be a sequence of 4 coefficients \(q0, q1, q2, q3\), got \(1, 2, 3\)",
    ),
    Case(
        "iso-string",
        "`left_isoclinic('abcd')`",
        lambda: left_isoclinic("abcd"),
        ValueError,
        r"must be a sequence of 4 coefficients .*got 'abcd'",
    ),
    Case(
        "iso-scalar",
        "`right_isoclinic(5)`",
        lambda: right_iso(5),
        ValueError,
        r"right_isoclinic coefficients must be a sequence of 4 coefficients .*got 5",
    ),
    Case(
        "qprod-short",
        "`quaternion_product((1, 2), (1, 2, 3, 4))`",
        lambda: quaternion_product((1, 2), (1, 2, 3, 4)),
        ValueError,
        r"p must be a sequence of 4 coefficients",
    ),
    Case(
        "left-coeffs-of-B1",
        "`left_coefficients(B1)` (not in the span of I, A_i)",
        lambda: left_coefficients(B_[1]),
        ValueError,
        r"not a combination of I, A1, A2, A3 \(not left-isoclinic\)",
    ),
    Case(
        "right-coeffs-of-A1",
        "`right_coefficients(A1)`",
        lambda: right_coefficients(A_[1]),
        ValueError,
        r"not a combination of I, B1, B2, B3 \(not right-isoclinic\)",
    ),
    Case(
        "cayley-3x3",
        "`cayley_factor(sp.eye(3))`",
        lambda: cayley_factor(sp.eye(3)),
        ValueError,
        r"a 4D rotation must be a 4x4 matrix; got shape \(3, 3\)",
    ),
    Case(
        "cayley-5x5-float",
        "`cayley_factor(np.eye(5))`",
        lambda: cayley_factor(np.eye(5)),
        ValueError,
        r"a 4D rotation must be a 4x4 matrix; got shape \(5, 5\)",
    ),
    Case(
        "cayley-3x3-nocheck",
        "`cayley_factor(sp.eye(3), check=False)`",
        lambda: cayley_factor(sp.eye(3), check=False),
        ValueError,
        r"must be a 4x4 matrix; got shape \(3, 3\)",
    ),
    Case(
        "cayley-str",
        "`cayley_factor('abcd')`",
        lambda: cayley_factor("abcd"),
        TypeError,
        r"expected a sympy Matrix or a numeric array, got str of <U4",
    ),
    Case(
        "cayley-none",
        "`cayley_factor(None)`",
        lambda: cayley_factor(None),
        TypeError,
        r"expected a sympy Matrix or a numeric array, got NoneType of object",
    ),
    Case(
        "cayley-bool",
        "`cayley_factor(np.eye(4, dtype=bool))`",
        lambda: cayley_factor(np.eye(4, dtype=bool)),
        TypeError,
        r"expected a sympy Matrix or a numeric array, got ndarray of bool",
    ),
    Case(
        "F-ndarray",
        "`rotation4d_from_homogeneous(np.eye(4))`",
        lambda: rotation4d_from_homogeneous(np.eye(4)),
        TypeError,
        r"expected a sympy Matrix, got ndarray; for float arrays use derivations.numeric \(dual_quaternion_from_",
    ),
    Case(
        "F-list",
        "`rotation4d_from_homogeneous(nested list)`",
        lambda: rotation4d_from_homogeneous(np.eye(4).tolist()),
        TypeError,
        r"expected a sympy Matrix, got list",
    ),
    Case(
        "F-3x3",
        "`rotation4d_from_homogeneous(sp.eye(3))`",
        lambda: rotation4d_from_homogeneous(sp.eye(3)),
        ValueError,
        r"a homogeneous transform is 4x4; got shape \(3, 3\)",
    ),
    Case(
        "Finv-ndarray",
        "`homogeneous_from_rotation4d(np.eye(4))`",
        lambda: homogeneous_from_rotation4d(np.eye(4)),
        TypeError,
        r"expected a sympy Matrix, got ndarray",
    ),
    Case(
        "Finv-3x3",
        "`homogeneous_from_rotation4d(sp.eye(3))`",
        lambda: homogeneous_from_rotation4d(sp.eye(3)),
        ValueError,
        r"F\(M\) is 4x4; got shape \(3, 3\)",
    ),
    Case(
        "axis-2-vector",
        "`rotation_about_axis((1, 0), 1)`",
        lambda: rotation_about_axis((1, 0), 1),
        ValueError,
        r"n must be a 3-vector, got \(1, 0\)",
    ),
    Case(
        "translation-2-vector",
        "`translation((1, 2))`",
        lambda: translation((1, 2)),
        ValueError,
        r"t must be a 3-vector, got \(1, 2\)",
    ),
    Case(
        "dual-product-empty",
        "`dual_product()`",
        lambda: dual_product(),
        ValueError,
        r"dual_product needs at least one factor",
    ),
    Case(
        "prove-shapes",
        "`prove_equal(eye(2), eye(3), 'expand')`",
        lambda: prove_equal(sp.eye(2), sp.eye(3), "expand"),
        ValueError,
        r"cannot compare objects of different shapes: \(2, 2\) vs \(3, 3\)",
    ),
    Case(
        "prove-method",
        "`prove_equal(1, 1, 'simplify')`",
        lambda: prove_equal(1, 1, "simplify"),
        ValueError,
        r"unknown proof method 'simplify'; expected one of expand, cancel",
    ),
    # --------------------------------------------------------------- not orthogonal
    Case(
        "cayley-scaled-exact",
        "`cayley_factor(2 * sp.eye(4))`",
        lambda: cayley_factor(2 * sp.eye(4)),
        ValueError,
        r"not orthogonal: entry \(1, 1\) of S\^T S - I is 3, not 0",
    ),
    Case(
        "cayley-shear-exact",
        "exact 4x4 shear (I with s_12 = 1/2)",
        lambda: cayley_factor(_with(sp.eye(4), (0, 1), sp.Rational(1, 2))),
        ValueError,
        r"not orthogonal: entry \(1, 2\) of S\^T S - I is 1/2, not 0",
    ),
    Case(
        "cayley-drift-float",
        "`cayley_factor(1.001 * np.eye(4))`",
        lambda: cayley_factor(1.001 * np.eye(4)),
        ValueError,
        r"not orthogonal: max \|S\^T S - I\| = 0.002 exceeds tol = 1e-09",
    ),
    Case(
        "cayley-dual-scaled",
        "`cayley_factor((1 + eps) * sp.eye(4))` (orthogonal only at eps = 0)",
        lambda: cayley_factor((1 + eps) * sp.eye(4)),
        ValueError,
        r"not orthogonal: entry \(1, 1\) of S\^T S - I \(eps part\) is 2, not 0",
    ),
    Case(
        "cayley-negative-tol",
        "`cayley_factor(np.eye(4), tol=-1)`",
        lambda: cayley_factor(np.eye(4), tol=-1),
        ValueError,
        r"tol must be a number >= 0, got -1",
    ),
    # --------------------------------------------------------------- determinant -1
    Case(
        "cayley-det-1-exact",
        "`cayley_factor(sp.diag(1, 1, 1, -1))`",
        lambda: cayley_factor(sp.diag(1, 1, 1, -1)),
        ValueError,
        r"determinant is -1: a reflection, not a rotation \(Cayley's factorization needs det \+1\)",
    ),
    Case(
        "cayley-det-1-float",
        "`cayley_factor(np.diag([1., 1, 1, -1]))`",
        lambda: cayley_factor(np.diag([1.0, 1, 1, -1])),
        ValueError,
        r"determinant is -1: a reflection",
    ),
    Case(
        "cayley-det-1-dual",
        "dual reflection diag(1, 1, 1, -1)(I + eps K), K antisymmetric",
        lambda: cayley_factor(_dual_reflection()),
        ValueError,
        r"determinant is -1: a reflection",
    ),
    Case(
        "F-reflection",
        "`rotation4d_from_homogeneous(homogeneous(diag(1, 1, -1)))`",
        lambda: rotation4d_from_homogeneous(homogeneous(sp.diag(1, 1, -1))),
        ValueError,
        r"3x3 block is not a rotation: det R is not 1 \(a reflection\?\)",
    ),
    # --------------------------------------------------------------- NaN / inf
    Case(
        "cayley-nan-float",
        "`cayley_factor(np.full((4, 4), np.nan))`",
        lambda: cayley_factor(np.full((4, 4), np.nan)),
        ValueError,
        r"matrix has NaN or infinite entries",
    ),
    Case(
        "cayley-inf-float",
        "float identity with s_11 = inf",
        lambda: cayley_factor(_with(np.eye(4), (0, 0), np.inf)),
        ValueError,
        r"matrix has NaN or infinite entries",
    ),
    Case(
        "cayley-nan-exact",
        "sympy identity with s_11 = nan",
        lambda: cayley_factor(_with(sp.eye(4), (0, 0), sp.nan)),
        ValueError,
        r"matrix has NaN or infinite entries: entry \(1, 1\) is nan",
    ),
    Case(
        "cayley-oo-exact",
        "sympy identity with s_11 = oo",
        lambda: cayley_factor(_with(sp.eye(4), (0, 0), sp.oo)),
        ValueError,
        r"matrix has NaN or infinite entries: entry \(1, 1\) is oo",
    ),
    Case(
        "F-nan-last-row",
        "homogeneous matrix of NaNs",
        lambda: rotation4d_from_homogeneous(sp.Matrix(4, 4, [sp.nan] * 16)),
        ValueError,
        r"last row of a homogeneous transform must be \(0, 0, 0, 1\); entry \(4, 1\) is nan",
    ),
    Case(
        "F-nan-translation",
        "`rotation4d_from_homogeneous(homogeneous(eye(3), (nan, 0, 0)))`",
        lambda: rotation4d_from_homogeneous(homogeneous(sp.eye(3), (sp.nan, 0, 0))),
        ValueError,
        r"homogeneous transform has a NaN or infinite entry at \(1, 4\): nan",
    ),
    Case(
        "F-oo-translation",
        "`rotation4d_from_homogeneous(homogeneous(eye(3), (0, oo, 0)))`",
        lambda: rotation4d_from_homogeneous(homogeneous(sp.eye(3), (0, sp.oo, 0))),
        ValueError,
        r"homogeneous transform has a NaN or infinite entry at \(2, 4\): oo",
    ),
    Case(
        "cayley-complex-float",
        "`cayley_factor(S)`, S a complex array with an orthogonal real part (`s_12 = 1e-3j`)",
        lambda: cayley_factor(_with(np.eye(4, dtype=complex), (0, 1), 1e-3j)),
        TypeError,
        r"complex entries: a 4D rotation is a real matrix",
    ),
    # --------------------------------------------------------------- strings (sympify would evaluate them as code)
    Case(
        "dual-str",
        "`Dual('x')`",
        lambda: Dual("x"),
        TypeError,
        r"Dual: got the string 'x'; pass a number or a sympy expression .*evaluated as Python code by sympify",
    ),
    Case(
        "split-dual-str",
        "`split_dual(\"__import__('os').getcwd()\")`",
        lambda: split_dual("__import__('os').getcwd()"),
        TypeError,
        r"split_dual: got the string",
    ),
    Case("truncate-str", "`truncate('eps**2')`", lambda: truncate("eps**2"), TypeError, r"truncate: got the string"),
    Case(
        "translation-str", "`translation('abc')`", lambda: translation("abc"), TypeError, r"translation: got the string"
    ),
    Case(
        "translation-str-entries",
        "`translation(('1', '2', '3'))`",
        lambda: translation(("1", "2", "3")),
        TypeError,
        r"translation: got the string '1'",
    ),
    Case("rotation-x-str", "`rotation_x('phi')`", lambda: rotation_x("phi"), TypeError, r"rotation_x: got the string"),
    Case(
        "prove-equal-str",
        "`prove_equal('x', 'x', 'expand')`",
        lambda: prove_equal("x", "x", "expand"),
        TypeError,
        r"prove_equal: got the string 'x'",
    ),
    Case(
        "is-provably-zero-str",
        "`is_provably_zero('x - x')`",
        lambda: is_provably_zero("x - x"),
        TypeError,
        r"is_provably_zero: got the string",
    ),
    # --------------------------------------------------------------- complex exact matrices (as the float path)
    Case(
        "cayley-complex-exact",
        "`cayley_factor(diag(C, I))`, C = (5/4, -3i/4; 3i/4, 5/4) complex orthogonal, det 1",
        lambda: cayley_factor(_complex_orthogonal()),
        TypeError,
        r"complex entries: a 4D rotation is a real matrix; entry \(1, 2\) is -3\*I/4",
    ),
    Case(
        "cayley-complex-exact-nocheck",
        "`cayley_factor(diag(C, I), check=False)`",
        lambda: cayley_factor(_complex_orthogonal(), check=False),
        TypeError,
        r"complex entries: a 4D rotation is a real matrix",
    ),
    Case(
        "F-complex-translation",
        "`rotation4d_from_homogeneous(translation((I, 0, 0)))`",
        lambda: rotation4d_from_homogeneous(translation((sp.I, 0, 0))),
        TypeError,
        r"complex entries: a homogeneous transform is a real matrix; entry \(1, 4\) is I",
    ),
    Case(
        "Finv-complex",
        "`homogeneous_from_rotation4d(F(T((I, 0, 0))))` (F applied unchecked)",
        lambda: homogeneous_from_rotation4d(rotation4d_from_homogeneous(translation((sp.I, 0, 0)), check=False)),
        TypeError,
        r"complex entries: F\(M\) is a real matrix; entry \(1, 4\) is I\*varepsilon",
    ),
    # --------------------------------------------------------------- float pivots zero up to rounding
    Case(
        "pivot-rounding-row-float",
        "`cayley_factor(S, (2, 2))`, S = R^L(l) R^R(r) in floats, l = (2/3, 0, 1/3, 2/3): computed l_1 = 5.6e-17",
        lambda: cayley_factor(TINY_L1, (2, 2)),
        ValueError,
        r"pivot row i = 2: l_1 = [\d.e-]+ is zero up to rounding: below FLOAT_PIVOT_FLOOR = 1e-06, .*pivot='largest'",
    ),
    Case(
        "pivot-rounding-column-float",
        "`cayley_factor(S, (1, 4))`, S float, r = (2/3, 1/3, 2/3, 0): computed r_3 = -2.8e-17",
        lambda: cayley_factor(_float_rotation([0.5, 0.5, 0.5, 0.5], [2 / 3, 1 / 3, 2 / 3, 0]), (1, 4)),
        ValueError,
        r"pivot column j = 4: r_3 = -?[\d.e-]+ is zero up to rounding",
    ),
    # --------------------------------------------------------------- the wrong kind of matrix, and what to do
    Case(
        "cayley-homogeneous",
        "`cayley_factor(M)`, M the homogeneous transform (46)",
        lambda: cayley_factor(M46),
        ValueError,
        r"not orthogonal: .* \(this looks like a homogeneous transform \(R t; 0 1\): apply the map F of \(33\) "
        r"first, cayley_factor\(rotation4d_from_homogeneous\(M\)\)",
    ),
    Case(
        "cayley-homogeneous-float",
        "`cayley_factor(np.array(M, dtype=float))`, M as (46)",
        lambda: cayley_factor(np.array(M46, dtype=float)),
        ValueError,
        r"not orthogonal: max .* \(this looks like a homogeneous transform .*dual_quaternion_from_homogeneous",
    ),
    Case(
        "cayley-cos-sin",
        "`cayley_factor(R_x(phi))`, entries cos(phi), sin(phi)",
        lambda: cayley_factor(sp.Matrix(rotation_x(PHI))),
        ValueError,
        r"no row with l_\{i-1\} provably nonzero; the entries use cos/sin of phi, .*substitute t = tan\(phi/2\).*"
        r"cayley_factor\(half_angle\(S, phi, t\)\)",
    ),
    Case(
        "cayley-product-of-three",
        "`cayley_factor(R_x R_y R_z)`, each written with t_k = tan(phi_k/2)",
        lambda: cayley_factor(THREE_ROTATIONS),
        ValueError,
        r"no row with l_\{i-1\} provably nonzero: each l_\{i-1\}\*\*2 of \(62\) may vanish .*l_0\*\*2 = "
        r"\(t_1\*t_2\*t_3 - 1\)\*\*2/.*factor each S_k and multiply",
    ),
    # --------------------------------------------------------------- undecidable symbolic input
    Case(
        "cayley-undecidable",
        "`cayley_factor(sp.diag(x, 1, 1, 1))`, x a symbol",
        lambda: cayley_factor(sp.diag(x, 1, 1, 1)),
        ValueError,
        r"cannot decide orthogonality: entry \(1, 1\) of S\^T S - I is x\*\*2 - 1; substitute values or use a "
        r"rational parametrization",
    ),
    Case(
        "F-undecidable",
        "homogeneous shear with symbolic entry x",
        lambda: rotation4d_from_homogeneous(SHEAR),
        ValueError,
        r"3x3 block is not a rotation: entry \(1, 2\) of R\^T R - I cannot be shown to be 0: x",
    ),
    # --------------------------------------------------------------- non-rigid homogeneous matrices
    Case(
        "F-last-row",
        "last row (0, 0, 1, 1)",
        lambda: rotation4d_from_homogeneous(_with(sp.eye(4), (3, 2), 1)),
        ValueError,
        r"last row of a homogeneous transform must be \(0, 0, 0, 1\); entry \(4, 3\) is 1",
    ),
    Case(
        "F-w-2",
        "entry (4, 4) = 2",
        lambda: rotation4d_from_homogeneous(_with(sp.eye(4), (3, 3), 2)),
        ValueError,
        r"last row .*; entry \(4, 4\) is 2",
    ),
    Case(
        "F-scale",
        "`homogeneous(2 * eye(3))`",
        lambda: rotation4d_from_homogeneous(homogeneous(2 * sp.eye(3))),
        ValueError,
        r"3x3 block is not a rotation: entry \(1, 1\) of R\^T R - I is 3",
    ),
    Case(
        "F-of-F",
        "`rotation4d_from_homogeneous(F(M))` (eps entries)",
        lambda: rotation4d_from_homogeneous(F46),
        ValueError,
        r"a homogeneous transform has no eps entries \(did you pass F\(M\) instead of M\?\)",
    ),
    Case(
        "Finv-eps-in-R",
        "`homogeneous_from_rotation4d(I + eps I)`",
        lambda: homogeneous_from_rotation4d(sp.eye(4) + eps * sp.eye(4)),
        ValueError,
        r"not in the image of F: the 3x3 block has eps terms",
    ),
    Case(
        "Finv-real-column",
        "`homogeneous_from_rotation4d(M)` (a real translation column)",
        lambda: homogeneous_from_rotation4d(M46),
        ValueError,
        r"not in the image of F: the last row and column must be pure eps multiples",
    ),
    Case(
        "Finv-w",
        "`homogeneous_from_rotation4d(diag(1, 1, 1, 2))`",
        lambda: homogeneous_from_rotation4d(sp.diag(1, 1, 1, 2)),
        ValueError,
        r"not in the image of F: entry \(4, 4\) must be 1",
    ),
    Case(
        "Finv-last-row",
        "F(M) with eps added to entry (4, 1)",
        lambda: homogeneous_from_rotation4d(_with(F46, (3, 0), F46[3, 0] + eps)),
        ValueError,
        r"not in the image of F: entry \(4, 1\) is not -eps t\^T R",
    ),
    Case(
        "Finv-scaled-R",
        "`homogeneous_from_rotation4d(diag(2, 2, 2, 1))`",
        lambda: homogeneous_from_rotation4d(sp.diag(2, 2, 2, 1)),
        ValueError,
        r"3x3 block is not a rotation: entry \(1, 1\) of R\^T R - I is 3",
    ),
    # --------------------------------------------------------------- dual matrices carrying eps**2 (or worse)
    Case(
        "cayley-eps2",
        "`cayley_factor(I + eps**2 E_12)`",
        lambda: cayley_factor(_with(sp.eye(4), (0, 1), eps**2)),
        ValueError,
        r"entry \(1, 2\): eps\*\*2 term in varepsilon\*\*2: dual entries are linear in eps; reduce with "
        r"derivations.core.dual.truncate",
    ),
    Case(
        "dualmatrix-eps2",
        "`DualMatrix.from_matrix([[1, eps**2]])`",
        lambda: DualMatrix.from_matrix(sp.Matrix([[1, eps**2]])),
        ValueError,
        r"entry \(1, 2\): eps\*\*2 term",
    ),
    Case(
        "dual-product-eps2",
        "`dual_product(Matrix([[eps**2]]))`",
        lambda: dual_product(sp.Matrix([[eps**2]])),
        ValueError,
        r"entry \(1, 1\): eps\*\*2 term",
    ),
    Case(
        "Finv-eps2",
        "`homogeneous_from_rotation4d(F(M) + eps**2 E_11)`",
        lambda: homogeneous_from_rotation4d(_with(F46, (0, 0), eps**2)),
        ValueError,
        r"entry \(1, 1\): eps\*\*2 term",
    ),
    Case(
        "split-eps3",
        "`split_dual(eps**3)`",
        lambda: split_dual(eps**3),
        ValueError,
        r"eps\*\*3 term in varepsilon\*\*3",
    ),
    Case(
        "split-not-poly",
        "`split_dual(1 / (1 + eps))`",
        lambda: split_dual(1 / (1 + eps)),
        ValueError,
        r"1/\(varepsilon \+ 1\) is not a polynomial in eps",
    ),
    Case(
        "dualmatrix-sin-eps",
        "`DualMatrix.from_matrix([[1, sin(eps)]])`",
        lambda: DualMatrix.from_matrix(sp.Matrix([[1, sp.sin(eps)]])),
        ValueError,
        r"entry \(1, 2\): sin\(varepsilon\) is not a polynomial in eps",
    ),
    # --------------------------------------------------------------- dual numbers
    Case(
        "dual-pow-float",
        "`Dual(1, 2) ** 0.5`",
        lambda: Dual(1, 2) ** 0.5,
        TypeError,
        r"Dual \*\* n takes an integer n; use Dual.apply for other functions",
    ),
    Case(
        "dual-inverse-0",
        "`Dual(0, 1).inverse()`",
        lambda: Dual(0, 1).inverse(),
        ZeroDivisionError,
        r"dual number Dual\(0, 1\) has a real part that is not provably nonzero",
    ),
    Case(
        "dual-divide-by-eps",
        "`Dual(1) / Dual(0, 1)`",
        lambda: Dual(1) / Dual(0, 1),
        ZeroDivisionError,
        r"has a real part that is not provably nonzero",
    ),
    Case(
        "dual-inverse-symbol",
        "`Dual(x, 1).inverse()`, x a real symbol",
        lambda: Dual(x, 1).inverse(),
        ZeroDivisionError,
        r"dual number Dual\(x, 1\) has a real part that is not provably nonzero",
    ),
    Case(
        "dsqrt-0",
        "`dsqrt(Dual(0, 1))`",
        lambda: dsqrt(Dual(0, 1)),
        ValueError,
        r"sqrt of dual number Dual\(0, 1\): its real part is not provably nonzero",
    ),
    Case(
        "datan2-0-0",
        "`datan2(Dual(0, 1), Dual(0, 2))`",
        lambda: datan2(Dual(0, 1), Dual(0, 2)),
        ValueError,
        r"atan2 of dual numbers with both real parts zero",
    ),
    Case(
        "dacos-1",
        "`dacos(Dual(1, 1))`",
        lambda: dacos(Dual(1, 1)),
        ValueError,
        r"acos of Dual\(1, 1\): derivative undefined where the real part is \+-1",
    ),
    # --------------------------------------------------------------- bad options (library)
    Case(
        "pivot-0",
        "`cayley_factor(I, (0, 1))`",
        lambda: cayley_factor(sp.eye(4), (0, 1)),
        ValueError,
        r"pivot must be 'appendix', 'largest' or \(i, j\) with i, j in 1..4; got \(0, 1\)",
    ),
    Case(
        "pivot-name",
        "`cayley_factor(I, 'middle')`",
        lambda: cayley_factor(sp.eye(4), "middle"),
        ValueError,
        r"pivot must be .*; got 'middle'",
    ),
    Case(
        "pivot-list",
        "`cayley_factor(I, [1, 1])` (a list, not a tuple)",
        lambda: cayley_factor(sp.eye(4), [1, 1]),
        ValueError,
        r"pivot must be .*; got \[1, 1\]",
    ),
    Case(
        "pivot-largest-exact",
        "`cayley_factor(sp.eye(4), 'largest')`",
        lambda: cayley_factor(sp.eye(4), "largest"),
        ValueError,
        r"pivot 'largest' compares magnitudes: use it with float input, or give \(i, j\)",
    ),
    Case(
        "pivot-largest-dual",
        "`cayley_factor(F(M), 'largest')`",
        lambda: cayley_factor(F46, "largest"),
        ValueError,
        r"pivot 'largest' compares magnitudes",
    ),
    Case(
        "pivot-zero-row-exact",
        "`cayley_factor(sp.eye(4), (2, 1))` (l_1 = 0)",
        lambda: cayley_factor(sp.eye(4), (2, 1)),
        ValueError,
        r"pivot row i = 2: l_1 is zero",
    ),
    Case(
        "pivot-zero-column-exact",
        "`cayley_factor(sp.eye(4), (1, 2))` (r_1 = 0)",
        lambda: cayley_factor(sp.eye(4), (1, 2)),
        ValueError,
        r"pivot column j = 2: r_1 is zero",
    ),
    Case(
        "pivot-zero-row-float",
        "`cayley_factor(np.eye(4), (2, 1))`",
        lambda: cayley_factor(np.eye(4), (2, 1)),
        ValueError,
        r"pivot row i = 2: l_1 is zero",
    ),
    Case(
        "pivot-zero-row-dual",
        "`cayley_factor(F(T(1, 2, 3)), (2, 1))`",
        lambda: cayley_factor(rotation4d_from_homogeneous(translation((1, 2, 3))), (2, 1)),
        ValueError,
        r"pivot row i = 2: the real part of l_1 is not provably nonzero",
    ),
    Case(
        "select-unknown",
        "`select(['(99)'])`",
        lambda: select(["(99)"]),
        ValueError,
        r"unknown label\(s\): \(99\); labels look like '\(23\)', 'Table I', '\(12\)'",
    ),
    Case(
        "verify-unknown",
        "`verify('Table IX')`",
        lambda: verify("Table IX"),
        ValueError,
        r"unknown label\(s\): Table IX",
    ),
]


def _numeric_cases() -> list[Case]:
    try:
        from derivations import numeric as nm
    except ImportError:  # derivations/numeric/__init__.py is written by another engineer
        return []
    bent = np.eye(4)
    bent[3, 0] = 1.0
    inf_t = np.eye(4)
    inf_t[0, 3] = np.inf
    return [
        Case(
            "numeric-shape",
            "`cayley_factors_from_rotation4d(np.eye(3))`",
            lambda: nm.cayley_factors_from_rotation4d(np.eye(3)),
            ValueError,
            r"4D rotation: expected shape \(\.\.\., 4, 4\); got \(3, 3\)",
        ),
        Case(
            "numeric-str",
            "`cayley_factors_from_rotation4d('abc')`",
            lambda: nm.cayley_factors_from_rotation4d("abc"),
            TypeError,
            r"4D rotation: expected a numeric array, got str",
        ),
        Case(
            "numeric-complex",
            "`cayley_factors_from_rotation4d(1j * np.eye(4))`",
            lambda: nm.cayley_factors_from_rotation4d(1j * np.eye(4)),
            TypeError,
            r"expected a real numeric array, got dtype complex128",
        ),
        Case(
            "numeric-ragged",
            "`cayley_factors_from_rotation4d([[1, 2], [3]])`",
            lambda: nm.cayley_factors_from_rotation4d([[1, 2], [3]]),
            ValueError,
            r"cannot read as an array of shape",
        ),
        Case(
            "numeric-nan",
            "`cayley_factors_from_rotation4d(np.full((2, 4, 4), np.nan))`",
            lambda: nm.cayley_factors_from_rotation4d(np.full((2, 4, 4), np.nan)),
            ValueError,
            r"4D rotation: NaN or infinite entries at batch index \(0,\)",
        ),
        Case(
            "numeric-drift",
            "batch (I, 1.01 I)",
            lambda: nm.cayley_factors_from_rotation4d(np.stack([np.eye(4), 1.01 * np.eye(4)])),
            ValueError,
            r"drift from a rotation: max \|S\^T S - I\| = 0.0201 at batch index \(1,\) exceeds tol = 1e-09",
        ),
        Case(
            "numeric-det-1",
            "`cayley_factors_from_rotation4d(np.diag([1., 1, 1, -1]))`",
            lambda: nm.cayley_factors_from_rotation4d(np.diag([1.0, 1, 1, -1])),
            ValueError,
            r"det S = -1 at batch index \(\): a reflection \(or singular\), not a rotation",
        ),
        Case(
            "numeric-policy",
            "`cayley_factors_from_rotation4d(I, on_drift='fix')`",
            lambda: nm.cayley_factors_from_rotation4d(np.eye(4), on_drift="fix"),
            ValueError,
            r"on_drift must be 'raise' or 'project'; got 'fix'",
        ),
        Case(
            "numeric-tol",
            "`cayley_factors_from_rotation4d(I, tol=-1)`",
            lambda: nm.cayley_factors_from_rotation4d(np.eye(4), tol=-1),
            ValueError,
            r"tol must be a number >= 0; got -1",
        ),
        Case(
            "numeric-last-row",
            "`dual_quaternion_from_homogeneous` with last row (1, 0, 0, 1)",
            lambda: nm.dual_quaternion_from_homogeneous(bent),
            ValueError,
            r"last row of a homogeneous transform must be \(0, 0, 0, 1\); at batch index \(\) it is",
        ),
        Case(
            "numeric-inf-t",
            "`dual_quaternion_from_homogeneous` with t_x = inf",
            lambda: nm.dual_quaternion_from_homogeneous(inf_t),
            ValueError,
            r"homogeneous transform: NaN or infinite entries at batch index \(\)",
        ),
        Case(
            "numeric-reflection",
            "`dual_quaternion_from_homogeneous(np.diag([1., 1, -1, 1]))`",
            lambda: nm.dual_quaternion_from_homogeneous(np.diag([1.0, 1, -1, 1])),
            ValueError,
            r"homogeneous transform: det R = -1 at batch index \(\): a reflection",
        ),
        Case(
            "numeric-not-unit",
            "`homogeneous_from_dual_quaternion([2, 0, 0, 0, 0, 0, 0, 0])`",
            lambda: nm.homogeneous_from_dual_quaternion([2.0, 0, 0, 0, 0, 0, 0, 0]),
            ValueError,
            r"not a unit dual quaternion: .* = 3 at batch index \(\) exceeds tol = 1e-09",
        ),
        Case(
            "numeric-dq-shape",
            "`homogeneous_from_dual_quaternion(np.zeros(7))`",
            lambda: nm.homogeneous_from_dual_quaternion(np.zeros(7)),
            ValueError,
            r"dual quaternion: expected shape \(\.\.\., 8\); got \(7,\)",
        ),
        Case(
            "numeric-normalize-0",
            "`dual_quaternion_normalize(np.zeros(8))`",
            lambda: nm.dual_quaternion_normalize(np.zeros(8)),
            ValueError,
            r"dual quaternion with zero real part at batch index \(\)",
        ),
    ]


NUMERIC_CASES = _numeric_cases()


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_refused(case: Case) -> None:
    with pytest.raises(case.exc, match=case.match):
        case.call()


@pytest.mark.parametrize("case", NUMERIC_CASES, ids=[c.id for c in NUMERIC_CASES])
def test_numeric_refused(case: Case) -> None:
    pytest.importorskip("derivations.numeric")
    with pytest.raises(case.exc, match=case.match):
        case.call()


def test_case_ids_are_unique() -> None:
    ids = [c.id for c in CASES + NUMERIC_CASES]
    assert len(ids) == len(set(ids))


# ----------------------------------------------------------------------------- what is accepted, for contrast


def test_well_formed_input_of_every_kind_is_accepted() -> None:
    assert cayley_factor(sp.eye(4)) == ((1, 0, 0, 0), (1, 0, 0, 0))
    assert np.allclose(cayley_factor(np.eye(4).tolist()).l, [1, 0, 0, 0])  # a nested list is read as floats
    assert cayley_factor(F46).r[2] == sp.Rational(1, 2)  # dual input, (49)
    phi = sp.Symbol("phi", real=True)
    rot = homogeneous(sp.Matrix([[sp.cos(phi), -sp.sin(phi), 0], [sp.sin(phi), sp.cos(phi), 0], [0, 0, 1]]))
    assert homogeneous_from_rotation4d(rotation4d_from_homogeneous(rot)) == rot  # decidable by sin^2 + cos^2 = 1


def test_verify_all_takes_one_label_as_a_string() -> None:
    from derivations.claims import verify_all

    recs = verify_all("(23)")
    assert recs and {r.label for r in recs} == {"(23)"}


@pytest.mark.parametrize("tol", [np.float32(1e-6), np.float64(1e-9), np.int64(1)], ids=["float32", "float64", "int64"])
def test_numpy_scalar_tolerances_are_accepted(tol) -> None:
    assert np.allclose(cayley_factor(np.eye(4), tol=tol).l, [1, 0, 0, 0])


def test_a_users_varepsilon_is_not_the_dual_unit() -> None:
    mine = sp.Symbol("varepsilon")
    assert mine != eps
    assert split_dual(1 + 2 * mine) == (1 + 2 * mine, 0)
    assert truncate(mine**2) == mine**2 and truncate(eps**2) == 0
    assert split_dual(1 + 2 * eps) == (1, 2)


def test_the_appendix_pivot_skips_a_row_that_is_zero_up_to_rounding() -> None:
    """l_0 = 1e-11: dividing by it lost accuracy (1.4e-6); 'appendix' now takes the first row >= FLOAT_PIVOT_FLOOR."""
    lq = np.array([1e-11, 0.6, 0.8, 0.0])
    lq /= np.linalg.norm(lq)
    rq = np.array([0.5, 0.5, 0.5, 0.5])
    s = _float_rotation(lq, rq)
    got = cayley_factor(s, "appendix")
    assert got.l[1] > 0  # the pivot row is 2: l_1 > 0 by the sign convention
    assert np.max(np.abs(got.l - lq)) < 1e-14 and np.max(np.abs(got.r - rq)) < 1e-14


def test_constraints_for_a_symbolic_unit_axis() -> None:
    """R about the unit axis (n_x, n_y, 0), cos/sin in t = tan(theta/2): decidable only with n_x^2 + n_y^2 = 1."""
    nx, ny, t = sp.symbols("n_x n_y t", real=True)
    c, s = (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)
    n = sp.Matrix([nx, ny, 0])
    cross = sp.Matrix([[0, 0, ny], [0, 0, -nx], [-ny, nx, 0]])
    m = homogeneous(c * sp.eye(3) + s * cross + (1 - c) * n * n.T)
    unit = [nx**2 + ny**2 - 1]
    with pytest.raises(ValueError, match="cannot decide orthogonality"):
        cayley_factor(m)
    root = sp.sqrt(t**2 + 1)
    half = (1 / root, nx * t / root, ny * t / root, 0)  # cos(theta/2), sin(theta/2) n
    assert cayley_factor(m, constraints=unit) == (half, half)
    moved = m * translation((1, 2, 3))
    back = homogeneous_from_rotation4d(rotation4d_from_homogeneous(moved, constraints=unit), constraints=unit)
    assert prove_equal(back, moved, "reduce", constraints=unit).holds


def test_a_large_symbolic_input_is_announced_before_the_work_starts() -> None:
    import warnings

    from derivations.core.inputs import SymbolicCostWarning

    big = sp.Matrix(4, 4, lambda i, j: sum(sp.symbols(f"a_{i}{j}_0:200")))
    with warnings.catch_warnings():
        warnings.simplefilter("error", SymbolicCostWarning)
        with pytest.raises(SymbolicCostWarning, match=r"cayley_factor: exact computation .* may take minutes"):
            cayley_factor(big)
        with pytest.raises(SymbolicCostWarning, match=r"rotation4d_from_homogeneous: exact computation"):
            rotation4d_from_homogeneous(big)


def test_three_symbolic_rotations_are_refused_in_seconds_and_factor_one_by_one() -> None:
    """What the refusal of cayley-product-of-three advises: factor each rotation, multiply the quaternions."""
    from derivations.core.algebra import quaternion_product
    from derivations.core.motions import half_angle, rotation_y, rotation_z

    t = sp.symbols("t_1:4", real=True)
    parts = [
        cayley_factor(sp.Matrix(half_angle(rot(PHI), PHI, tk)))
        for rot, tk in zip((rotation_x, rotation_y, rotation_z), t)
    ]
    lq, rq = parts[0]
    for pl, pr in parts[1:]:
        lq, rq = quaternion_product(lq, pl), quaternion_product(rq, pr)
    assert prove_equal(left_isoclinic(lq) * right_iso(rq), THREE_ROTATIONS, "cancel").holds


# ----------------------------------------------------------------------------- the command line


CLI_CASES = [
    ("unknown-label", ["--only", "(99)", "--quiet"], 2, r"error: unknown label\(s\): \(99\)"),
    ("unknown-label-among-known", ["--only", "(9)", "Table IX", "--quiet"], 2, r"unknown label\(s\): Table IX"),
    ("bad-option", ["--frobnicate"], 2, r"error: unrecognized arguments: --frobnicate"),
    ("only-without-label", ["--only"], 2, r"error: argument --only: expected at least one argument"),
    ("out-without-folder", ["--out"], 2, r"error: argument --out: expected one argument"),
    ("out-is-a-file", ["--out", "{file}", "--quiet"], 2, r"error: cannot write to .*afile: exists and is not a folder"),
    (
        "out-under-a-file",
        ["--out", "{file}/sub", "--quiet"],
        2,
        r"error: cannot write to .*afile/sub: .*afile is not a folder",
    ),
    (
        "out-under-an-executable-file",
        ["--out", "{xfile}/sub/deeper", "--quiet"],
        2,
        r"error: cannot write to .*xfile/sub/deeper: .*xfile is not a folder",
    ),
    ("out-too-long", ["--out", "{tmp}/" + "x" * 300, "--quiet"], 2, r"cannot write to .*: the path is too long"),
    ("out-in-proc", ["--out", "/proc/derivations-out", "--quiet"], 2, r"cannot write to /proc/derivations-out: "),
    ("out-dangling-symlink", ["--out", "{dangling}", "--quiet"], 2, r"cannot write to .*dangling: a dangling symlink"),
    ("out-symlink-loop", ["--out", "{loop}", "--quiet"], 2, r"cannot write to .*loop: a symlink loop"),
    (
        "check-missing-folder",
        ["--check", "--out", "{tmp}/nothing", "--quiet"],
        2,
        r"error: --check: .*nothing does not exist: nothing to compare with",
    ),
    (
        "check-with-only",
        ["--check", "--only", "(9)", "--out", "{tmp}", "--quiet"],
        2,
        r"error: --check compares every table with DIR, --only builds none: use one or the other",
    ),
]


def _plain_files(folder: Path) -> tuple[Path, Path]:
    """A regular file (0644) and an executable regular file (0755): neither may serve as an output folder."""
    f, x = folder / "afile", folder / "xfile"
    for path, mode in ((f, 0o644), (x, 0o755)):
        path.write_text("x")
        path.chmod(mode)
    return f, x


def _places(folder: Path) -> dict[str, str]:
    """What the placeholders of CLI_CASES stand for, created in folder."""
    f, x = _plain_files(folder)
    (folder / "dangling").symlink_to(folder / "no-such-target")
    (folder / "loop").symlink_to(folder / "loop2")
    (folder / "loop2").symlink_to(folder / "loop")
    return {"{file}": str(f), "{xfile}": str(x), "{dangling}": str(folder / "dangling"), "{loop}": str(folder / "loop")}


def _argv(argv: list[str], places: dict[str, str], tmp: Path) -> list[str]:
    out = []
    for a in argv:
        for k, v in places.items():
            a = a.replace(k, v)
        out.append(a.replace("{tmp}", str(tmp)))
    return out


def _must_not_prove(*args: object, **kwargs: object) -> object:
    raise AssertionError("the command line ran the proofs before refusing its arguments")


@pytest.mark.parametrize("argv,status,message", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_cli_refuses(tmp_path, capsys, monkeypatch, argv, status, message) -> None:
    """Each refusal comes before any proof runs (verify_all would raise) and writes nothing."""
    places = _places(tmp_path)
    monkeypatch.setattr(build, "verify_all", _must_not_prove)
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(_argv(argv, places, tmp_path)) == status
    err = capsys.readouterr().err
    assert re.search(message, err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert Path(places["{file}"]).read_text() == "x" and Path(places["{xfile}"]).read_text() == "x"


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root can write to a read-only folder")
def test_cli_refuses_a_read_only_folder(tmp_path, capsys) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        assert main(["--out", str(ro / "out"), "--quiet"]) == 2
        assert re.search(r"cannot write to .*ro/out: .*ro is not writable", capsys.readouterr().err)
    finally:
        ro.chmod(0o700)


def test_help_is_plain_text_with_the_documented_metavars(capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0
    text = capsys.readouterr().out
    assert "``" not in text and "`" not in text, text
    assert "--out DIR" in text and "--only LABEL [LABEL ...]" in text and "--out OUT" not in text


def test_a_second_build_into_the_same_folder_is_refused(tmp_path, monkeypatch, capsys) -> None:
    import fcntl

    out = tmp_path / "out"
    monkeypatch.setattr(build, "verify_all", _must_not_prove)
    with open(tmp_path / ".build-out.lock", "w") as held:  # what a running build holds
        held.write("4242\n")
        held.flush()
        fcntl.flock(held, fcntl.LOCK_EX)
        assert main(["--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "error: another build (pid 4242) is writing to" in err and "choose another --out" in err
    assert not out.exists()


# ----------------------------------------------------------------------------- the table of docs/bad_input.md


def _outcome(call: Callable[[], object]) -> str:
    try:
        call()
    except Exception as exc:  # noqa: BLE001 - reported as it is
        return f"`{type(exc).__name__}`: {str(exc).splitlines()[0]}"
    return "accepted (no error)"


def _cli_outcome(argv: list[str]) -> str:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = main(argv)
    lines = [ln for ln in err.getvalue().splitlines() if not ln.startswith(("usage:", " "))]
    return f"exit {status}: {' / '.join(lines)}"


@contextlib.contextmanager
def _not_proving():  # noqa: ANN202
    real = build.verify_all
    build.verify_all = _must_not_prove
    try:
        yield
    finally:
        build.verify_all = real


def _cell(s: str) -> str:
    return s.replace("|", "\\|")


BUILD_ROWS = [
    (
        "a claim fails (seeded `failed` record)",
        "exit 1: `FAILED <label> (<id>): seeded failure` / `claims failed: outputs left as they were`; "
        "every earlier output byte-identical, no `.build-*` left",
        "test_a_failed_claim_leaves_every_output_as_it_was",
    ),
    (
        "a write error (ENOSPC) on the 5th file written to `.build-out.new`",
        "exit 1: `derivations: [Errno 28] No space left on device` / `outputs in DIR left as they "
        "were`; every earlier output byte-identical, no `.build-*` left",
        "test_a_write_error_leaves_every_output_as_it_was",
    ),
    (
        "pdflatex fails (an undefined command in errata.tex)",
        "exit 1: `derivations: pdflatex failed on paper_tables.tex:` + log tail / `outputs in DIR left "
        "as they were`; every earlier output byte-identical",
        "test_a_latex_error_leaves_every_output_as_it_was",
    ),
    (
        "an I/O error, or Ctrl-C, on the rename that swaps the new folder in",
        "exit 1 (EIO) or 130 (Ctrl-C): `... left as they were`; DIR put back, byte-identical, no `.build-*` left",
        "test_a_failure_while_swapping_the_outputs_in_leaves_them_as_they_were",
    ),
    (
        "SIGTERM between the two renames of the swap",
        "held back until the swap is complete, then exit 143; DIR is wholly the new build, no `.build-*` left",
        "test_sigterm_during_the_swap_waits_for_it_to_complete",
    ),
    (
        "DIR holds files the build does not write (`notebooks/`, `notes.txt`)",
        "kept (hard-linked into the new folder before the swap)",
        "test_files_the_build_does_not_write_are_kept",
    ),
    (
        "an earlier `paper_tables.pdf`, then a build with `--no-pdf` or without pdflatex (`--quiet`)",
        "exit 0; the PDF removed; stderr: the summary line, `pdflatex not found: ...`, `removed the earlier "
        "DIR/paper_tables.pdf (...)`",
        "test_no_stale_pdf_survives_a_build",
    ),
    (
        "`--out LINK`, LINK a symlink to a folder on a tmpfs (`/dev/shm`); `--out` on the tmpfs itself",
        "exit 0: the new folder is built beside the symlink's target (same file system), the symlink kept",
        "test_out_through_a_symlink_to_another_file_system",
    ),
    (
        "`--out` a mount point (a docker volume; simulated), then an I/O error or Ctrl-C on the 7th rename",
        "exit 0: entries swapped one rename each in `DIR/.build-new`, other files kept; on the error exit 1 / 130 "
        "and every entry put back",
        "test_out_a_mount_point_is_written_entry_by_entry",
    ),
    (
        "a second build into a DIR whose `.build-NAME.lock` another build holds",
        "exit 2 before any proof: `error: another build (pid N) is writing to DIR; wait for it or choose "
        "another --out`",
        "test_a_second_build_into_the_same_folder_is_refused",
    ),
    (
        "Ctrl-C to the process group, SIGINT or SIGTERM to the main process, during the proofs (2 workers)",
        "exit 130 / 143 within 2 s, every worker gone, DIR byte-identical, no `.build-*` left",
        "test_an_interrupt_during_the_proofs_stops_everything",
    ),
    (
        "SIGTERM during pdflatex (a stand-in that writes half a PDF and sleeps)",
        "exit 143 within 2 s, pdflatex killed, DIR byte-identical (no partial PDF), no `.build-*` left",
        "test_sigterm_during_pdflatex_leaves_no_partial_pdf",
    ),
    (
        "SIGKILL during pdflatex, then the next build",
        "the killed build leaves `.build-out.new` (with the partial PDF) and its lock beside DIR, DIR untouched; "
        "the next build removes both",
        "test_sigkill_during_pdflatex_is_repaired_by_the_next_build",
    ),
]


HEADER = """# Bad input: what was tried and what it gets

Generated by `python tests/test_bad_input.py > docs/bad_input.md`: every outcome in the first three tables
was obtained by running the input when the file was generated (messages are the first line of the
exception).  Each row is a test in `tests/test_bad_input.py` (those of the last table in
`tests/cli/test_build_failures.py`) that asserts the exception type **and** the
message (`pytest.raises(..., match=...)`), or, for the command line, the exit status and the message on
stderr (`derivations.cli.main([...])` called in-process, its proofs replaced by a function that fails
the test if called: every refusal comes before any proof).  Exit status of the command line: 2 for bad
arguments, 1 for a failed claim, a failed `--check` or a failed write, 130 after Ctrl-C, 143 after SIGTERM,
0 otherwise.

"""


FOOTER = """
## Hostile input: what is guaranteed

A manuscript is untrusted input (an author's CI checks pull requests from anyone).  The guarantees, each kept by
tests in `tests/paper/test_hostile.py` (a corpus of code-execution and TeX-injection attempts, a canary file that must
never appear) and `tests/claims/test_no_false_verdict.py`:

1. **Nothing from a manuscript is evaluated.** A formula is tokenized and parsed by the reader's own grammar of
   the paper's LaTeX (`derivations/paper/tex.py`) into terms, which are evaluated exactly
   (`derivations/core/terms.py`); no text reaches `eval`, `exec`, `compile`, `parse_expr`, `parse_latex` or a
   non-strict `sympify` (a test parses the package and fails on one).  A command outside the notation
   (`\\input`, `\\write18`, `\\def`, `^^5c`, `__import__`) makes the claim `unread`, naming it and its column.
2. **Nothing from a manuscript is copied into an output.** The `.tex` files, the PDF, `report.json` and the Coq
   files print the printed forms back from their terms; a corrected display is printed from the derived objects.
   The one place the manuscript's own text appears is the corrected manuscript's unchanged lines and its diff,
   which are never compiled.  pdflatex runs in a folder of its own, with shell escape off and `openout_any=p`.
3. **Only what is typeset is read.** LaTeX comments (`%`, not `\\%`), `\\iffalse`/`\\iftrue ... \\else`
   branches, `comment`, `verbatim` and listing environments, `\\verb`, Markdown comments, code fences and code
   spans are skipped; a number printed on two displays is `unread`, naming both lines.
4. **Every input ends.** A manuscript of more than 64 MiB or 100,000 formulas is refused before it is read; a
   formula is at most 60,000 characters and 20,000 tokens or terms, nested at most 64 deep, with matrices of at
   most 12 x 12, numbers of 30 digits and exponents of 64; an unclosed `$$` or environment ends with its line
   and column.  Each limit ends in `unread` ("too large to read: ...") or a `ManuscriptError`, never a hang; a
   printed form of the wrong shape is `unread`, never `failed`.  The reader is one pass over the text.
5. **No verdict rests on part of a display.** The runner refuses a claim that leaves a token of its display
   uncompared; every comparison decides under the claim's declared hypotheses; a counterexample is a checked
   point of those hypotheses.

## Package bugs found by these tests (all fixed)

1. `check_homogeneous` did not look at the translation column: a NaN or infinite translation passed the map F.
   Now: `ValueError: homogeneous transform has a NaN or infinite entry at (1, 4): nan`
   (`test_refused[F-nan-translation]`, `test_refused[F-oo-translation]`).
2. `cayley_factor` admitted complex float arrays (the imaginary part was dropped with a warning). Now:
   `TypeError: complex entries: a 4D rotation is a real matrix` (`test_refused[cayley-complex-float]`).
3. `write_outputs` moved the finished files into DIR one by one; an `OSError` mid-way left a half-replaced
   folder. Now the new outputs are built in `.build-NAME.new` beside DIR and swapped in by renaming
   (`test_a_failure_while_swapping_the_outputs_in_leaves_them_as_they_were`).
4. `--out afile/sub` with `afile` a regular file (execute bit set) proved every claim before failing with
   `[Errno 17]`; now refused up front, exit 2: `cannot write to afile/sub: afile is not a folder`
   (`test_cli_refuses[out-under-an-executable-file]`).
5. `cayley_factor(..., tol=-1)` refused the identity as "not orthogonal"; now `ValueError: tol must be a
   number >= 0, got -1` (`test_refused[cayley-negative-tol]`).

## Faults and inputs of the hardening pass (each test failed before its fix)

6. Ctrl-C to the process group hung the build in `pool.join()`; SIGINT to the main process waited ~54 s for
   the workers. Now the workers ignore SIGINT and are terminated by the parent: exit 130 / 143 within 2 s,
   every worker gone (`test_an_interrupt_during_the_proofs_stops_everything`).
7. An interrupt while the outputs were moved into place left a mix of old and new files; SIGTERM left
   temporary folders; SIGTERM/SIGKILL during pdflatex left `.build-*` (not in `.gitignore`) with a truncated
   PDF. Now: one sibling folder, swapped by two renames with SIGINT/SIGTERM held back, `.build-*` removed on
   signals (repaired by the next build after SIGKILL) and ignored by git
   (`test_sigterm_during_the_swap_waits_for_it_to_complete`, `test_sigterm_during_pdflatex_leaves_no_partial_pdf`,
   `test_sigkill_during_pdflatex_is_repaired_by_the_next_build`).
8. `--out` on another file system (a tmpfs, a symlink to one) failed with `[Errno 18] Invalid cross-device
   link`; a mount point cannot be renamed at all. Now the new folder is built beside the real target, and a
   mount point is written entry by entry inside it (`test_out_through_a_symlink_to_another_file_system`,
   `test_out_a_mount_point_is_written_entry_by_entry`).
9. Two concurrent builds into one DIR could fail with `FileNotFoundError`; now the second is refused, naming
   the first (`test_a_second_build_into_the_same_folder_is_refused`).
10. With pdflatex missing and `--quiet` the build printed nothing and kept an older `paper_tables.pdf`;
    `--no-pdf` kept it too. Now it is removed and stderr says so, with the summary line
    (`test_no_stale_pdf_survives_a_build`).
11. A too-long `--out` crashed with a traceback; `/proc/...`, a dangling symlink and a symlink loop proved
    121 claims before failing with a bare errno; `--check` of a missing folder proved everything to report
    23 differences; `--check --only` compared nothing and exited 0. All now exit 2 before any proof
    (`test_cli_refuses[out-too-long]` ... `[check-with-only]`); `--help` shows no RST backticks and
    `--out DIR` (`test_help_is_plain_text_with_the_documented_metavars`).
12. Float `cayley_factor` with an explicit pivot zero up to rounding returned wrong factors (residual 0.68);
    now refused below `FLOAT_PIVOT_FLOOR = 1e-6`, and 'appendix' skips such rows (l_0 = 1e-11 lost accuracy to
    1.4e-6; now 1e-16) (`test_refused[pivot-rounding-row-float]`,
    `test_the_appendix_pivot_skips_a_row_that_is_zero_up_to_rounding`).
13. Exact paths accepted complex matrices (`test_refused[cayley-complex-exact]`, `[F-complex-translation]`,
    `[Finv-complex]`); strings reached `sympify`, which evaluates them as code (`test_refused[dual-str]` ...
    `[is-provably-zero-str]`); a user's `Symbol('varepsilon')` was the dual unit
    (`test_a_users_varepsilon_is_not_the_dual_unit`); numpy scalar `tol` values were refused
    (`test_numpy_scalar_tolerances_are_accepted`); `verify_all("(23)")` read the string as four labels
    (`test_verify_all_takes_one_label_as_a_string`).
14. `cayley_factor` of three symbolic plane rotations ran for over 300 s (expand + cancel); large rational
    inputs are now brought to lowest terms in QQ(symbols) and refused in about 5 s with what to do instead,
    inputs above 2000 expression nodes get a `SymbolicCostWarning` first, and Ctrl-C stops the work
    (`test_refused[cayley-product-of-three]`, `test_a_large_symbolic_input_is_announced_before_the_work_starts`,
    `test_a_slow_symbolic_factorization_stops_on_ctrl_c`). Rotations written with cos/sin of a symbol get the
    half-angle route (`test_refused[cayley-cos-sin]`); symbolic unit axes are accepted with `constraints=`
    (`test_constraints_for_a_symbolic_unit_axis`); a homogeneous matrix or a numpy array gets told to apply F
    or use `derivations.numeric` (`test_refused[cayley-homogeneous]`, `[F-ndarray]`).
"""


def markdown_table() -> str:
    """docs/bad_input.md, every outcome of the first tables obtained by running the input now."""
    import tempfile

    out = [HEADER, "## Library\n", "| input tried | what it gets | test |", "|---|---|---|"]
    for c in CASES:
        out.append(f"| {_cell(c.what)} | {_cell(_outcome(c.call))} | `test_refused[{c.id}]` |")
    for c in NUMERIC_CASES:
        out.append(f"| numeric: {_cell(c.what)} | {_cell(_outcome(c.call))} | `test_numeric_refused[{c.id}]` |")
    out += ["", "## Command line (`derivations`, also run as `build_paper_tables.py`)\n"]
    out += ["| input tried | what it gets | test |", "|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp, _not_proving():
        places = _places(Path(tmp))
        for cid, argv, _, _ in CLI_CASES:
            real = _argv(argv, places, Path(tmp))
            shown = " ".join(a.replace(str(tmp), "TMP").replace("x" * 300, "x...x (300 x)") for a in real)
            got = _cli_outcome(real).replace(str(tmp), "TMP").replace("x" * 300, "x...x (300 x)")
            out.append(f"| `derivations {_cell(shown)}` | {_cell(got)} | `test_cli_refuses[{cid}]` |")
    out.append(
        "| `--out RO/out`, RO a read-only folder (non-root only) | exit 2: `derivations: error: cannot "
        "write to RO/out: RO is not writable` | `test_cli_refuses_a_read_only_folder` |"
    )
    out += ["", "## A failed build leaves earlier outputs as they were\n", "| what fails | what it gets | test |"]
    out.append("|---|---|---|")
    out += [f"| {_cell(a)} | {_cell(b)} | `{c}` |" for a, b, c in BUILD_ROWS]
    return "\n".join(out) + "\n" + FOOTER


def test_docs_bad_input_md_is_the_table_these_cases_generate() -> None:
    doc = Path(__file__).resolve().parents[1] / "docs" / "bad_input.md"
    assert doc.read_text(encoding="utf-8") == markdown_table(), (
        "docs/bad_input.md is stale: regenerate with python tests/test_bad_input.py > docs/bad_input.md"
    )


if __name__ == "__main__":  # pragma: no cover - regenerates the table of docs/bad_input.md
    sys.stdout.write(markdown_table())
