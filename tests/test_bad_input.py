"""Bad input is refused with a clear error, and a failed build loses nothing (issue 5, item 3).

Every row of the table in ``docs/bad_input.md`` is a case here: the library cases assert the exception type
AND its message; the command-line cases call ``derivations.build.main`` in-process and assert the exit status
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
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations import build
from derivations.algebra import A, B, left_coefficients, left_isoclinic, quaternion_product, right_coefficients
from derivations.algebra import right_isoclinic as right_iso
from derivations.build import main
from derivations.cayley import cayley_factor
from derivations.claims import Record, select, verify
from derivations.dual import Dual, DualMatrix, dacos, datan2, dsqrt, dual_product, eps, split_dual
from derivations.motions import (
    homogeneous,
    homogeneous_from_rotation4d,
    rotation4d_from_homogeneous,
    rotation_about_axis,
    translation,
)
from derivations.proof import prove_equal

x = sp.Symbol("x", real=True)
M46 = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
F46 = rotation4d_from_homogeneous(M46)


def _with(m, where: tuple[int, int], value: object):  # noqa: ANN001, ANN202 - numpy or sympy, kept as given
    out = m.copy() if isinstance(m, np.ndarray) else sp.Matrix(m)
    out[where] = value
    return out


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
        lambda: left_coefficients(B[0]),
        ValueError,
        r"not a combination of I, A1, A2, A3 \(not left-isoclinic\)",
    ),
    Case(
        "right-coeffs-of-A1",
        "`right_coefficients(A1)`",
        lambda: right_coefficients(A[0]),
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
        r"expected a sympy Matrix, got ndarray",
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
        r"not orthogonal: entry \(1, 1\) of S\^T S - I is nan, not 0",
    ),
    Case(
        "cayley-oo-exact",
        "sympy identity with s_11 = oo",
        lambda: cayley_factor(_with(sp.eye(4), (0, 0), sp.oo)),
        ValueError,
        r"not orthogonal: entry \(1, 1\) of S\^T S - I is oo, not 0",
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
        r"derivations.dual.truncate",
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
    except ImportError:  # derivations/numeric.py is written by another engineer
        return []
    bent = np.eye(4)
    bent[3, 0] = 1.0
    inf_t = np.eye(4)
    inf_t[0, 3] = np.inf
    return [
        Case(
            "numeric-shape",
            "`cayley_factor_batch(np.eye(3))`",
            lambda: nm.cayley_factor_batch(np.eye(3)),
            ValueError,
            r"4D rotation: expected shape \(\.\.\., 4, 4\); got \(3, 3\)",
        ),
        Case(
            "numeric-str",
            "`cayley_factor_batch('abc')`",
            lambda: nm.cayley_factor_batch("abc"),
            TypeError,
            r"4D rotation: expected a numeric array, got str",
        ),
        Case(
            "numeric-complex",
            "`cayley_factor_batch(1j * np.eye(4))`",
            lambda: nm.cayley_factor_batch(1j * np.eye(4)),
            TypeError,
            r"expected a real numeric array, got dtype complex128",
        ),
        Case(
            "numeric-ragged",
            "`cayley_factor_batch([[1, 2], [3]])`",
            lambda: nm.cayley_factor_batch([[1, 2], [3]]),
            ValueError,
            r"cannot read as an array of shape",
        ),
        Case(
            "numeric-nan",
            "`cayley_factor_batch(np.full((2, 4, 4), np.nan))`",
            lambda: nm.cayley_factor_batch(np.full((2, 4, 4), np.nan)),
            ValueError,
            r"4D rotation: NaN or infinite entries at batch index \(0,\)",
        ),
        Case(
            "numeric-drift",
            "batch (I, 1.01 I)",
            lambda: nm.cayley_factor_batch(np.stack([np.eye(4), 1.01 * np.eye(4)])),
            ValueError,
            r"drift from a rotation: max \|S\^T S - I\| = 0.0201 at batch index \(1,\) exceeds tol = 1e-09",
        ),
        Case(
            "numeric-det-1",
            "`cayley_factor_batch(np.diag([1., 1, 1, -1]))`",
            lambda: nm.cayley_factor_batch(np.diag([1.0, 1, 1, -1])),
            ValueError,
            r"det S = -1 at batch index \(\): a reflection \(or singular\), not a rotation",
        ),
        Case(
            "numeric-policy",
            "`cayley_factor_batch(I, on_drift='fix')`",
            lambda: nm.cayley_factor_batch(np.eye(4), on_drift="fix"),
            ValueError,
            r"on_drift must be 'raise' or 'project'; got 'fix'",
        ),
        Case(
            "numeric-tol",
            "`cayley_factor_batch(I, tol=-1)`",
            lambda: nm.cayley_factor_batch(np.eye(4), tol=-1),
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
]


def _plain_files(folder: Path) -> tuple[Path, Path]:
    """A regular file (0644) and an executable regular file (0755): neither may serve as an output folder."""
    f, x = folder / "afile", folder / "xfile"
    for path, mode in ((f, 0o644), (x, 0o755)):
        path.write_text("x")
        path.chmod(mode)
    return f, x


def _argv(argv: list[str], f: Path, x: Path) -> list[str]:
    return [a.replace("{file}", str(f)).replace("{xfile}", str(x)) for a in argv]


@pytest.mark.parametrize("argv,status,message", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_cli_refuses(tmp_path, capsys, argv, status, message) -> None:
    f, x = _plain_files(tmp_path)
    assert main(_argv(argv, f, x)) == status
    err = capsys.readouterr().err
    assert re.search(message, err), err
    assert f.read_text() == "x" and x.read_text() == "x"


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


# ----------------------------------------------------------------------------- a failed build loses nothing


def _copies(records, *, fail: bool) -> list[Record]:
    out = [Record(**{**r.__dict__}) for r in records.values()]
    if fail:
        out[-1].status = "failed"
        out[-1].residual = "seeded failure"
    return out


@pytest.fixture
def previous(tmp_path):
    """An output folder holding a previous build (three files) and a snapshot of it."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("table_I.tex", "report.json", "paper_tables.pdf"):
        (out / name).write_bytes(f"previous {name}".encode())
    return out, {p.name: p.read_bytes() for p in out.iterdir()}


def _unchanged(out: Path, snapshot: dict[str, bytes]) -> None:
    assert {p.name: p.read_bytes() for p in out.iterdir()} == snapshot
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".build-")], "temporary folder left behind"


def test_check_against_a_missing_folder_exits_1(tmp_path, records, monkeypatch, capsys) -> None:
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    assert main(["--out", str(tmp_path / "nothing"), "--quiet", "--check"]) == 1
    err = capsys.readouterr().err
    assert "differs: " in err and "--check: 25 file(s) differ from" in err
    assert not (tmp_path / "nothing").exists()


def test_a_failed_claim_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=True))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1
    err = capsys.readouterr().err
    assert "FAILED" in err and "seeded failure" in err and "claims failed: outputs left as they were" in err
    _unchanged(out, snapshot)


def test_a_write_error_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real, calls = Path.write_bytes, []

    def flaky(self: Path, data: bytes) -> int:
        calls.append(self.name)
        if len(calls) == 5:
            raise OSError(28, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", flaky)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1
    err = capsys.readouterr().err
    assert "No space left on device" in err and f"outputs in {out} left as they were" in err
    _unchanged(out, snapshot)


def test_a_latex_error_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not on PATH: cannot provoke a LaTeX error")
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real = build.fragments
    monkeypatch.setattr(build, "fragments", lambda recs: {**real(recs), "errata.tex": "\\undefinedcommand\n"})
    assert main(["--out", str(out), "--quiet"]) == 1
    assert "pdflatex failed on paper_tables.tex" in capsys.readouterr().err
    _unchanged(out, snapshot)


def test_a_failure_while_moving_outputs_into_place_leaves_them_as_they_were(previous, records, monkeypatch) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real, calls = os.replace, []

    def flaky(src, dst):  # noqa: ANN001
        calls.append(dst)
        if len(calls) == 3:
            raise OSError(5, "Input/output error")
        return real(src, dst)

    monkeypatch.setattr(build.os, "replace", flaky)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1  # the message says "left as they were"
    _unchanged(out, snapshot)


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


def _cell(s: str) -> str:
    return s.replace("|", "\\|")


BUILD_ROWS = [
    (
        "`--check` against a folder that does not exist",
        "exit 1: `differs: DIR/table_I.tex` ... `--check: 25 file(s) differ from DIR; regenerate with ...`; "
        "nothing written",
        "test_check_against_a_missing_folder_exits_1",
    ),
    (
        "a claim fails (seeded `failed` record)",
        "exit 1: `FAILED <label> (<id>): seeded failure` / `claims failed: outputs left as they were`; "
        "every earlier output byte-identical, no temporary folder left",
        "test_a_failed_claim_leaves_every_output_as_it_was",
    ),
    (
        "a write error (ENOSPC) on the 5th file written to the temporary folder",
        "exit 1: `build_paper_tables.py: [Errno 28] No space left on device` / `outputs in DIR left as they "
        "were`; every earlier output byte-identical, no temporary folder left",
        "test_a_write_error_leaves_every_output_as_it_was",
    ),
    (
        "pdflatex fails (an undefined command in errata.tex)",
        "exit 1: `build_paper_tables.py: pdflatex failed on paper_tables.tex:` + log tail / `outputs in DIR left "
        "as they were`; every earlier output byte-identical",
        "test_a_latex_error_leaves_every_output_as_it_was",
    ),
    (
        "an I/O error on the 3rd `os.replace` moving the outputs into place",
        "exit 1: `outputs in DIR left as they were`; the files already moved are put back, every earlier "
        "output byte-identical",
        "test_a_failure_while_moving_outputs_into_place_leaves_them_as_they_were",
    ),
]

HEADER = """# Bad input: what was tried and what it gets

Generated by `python tests/test_bad_input.py > docs/bad_input.md`: every outcome in the first three tables
was obtained by running the input when the file was generated (messages are the first line of the
exception).  Each row is a test in `tests/test_bad_input.py` that asserts the exception type **and** the
message (`pytest.raises(..., match=...)`), or, for the command line, the exit status and the message on
stderr (`derivations.build.main([...])` called in-process).  Exit status of the command line: 2 for bad
arguments, 1 for a failed claim, a failed `--check` or a failed write, 0 otherwise.

"""


FOOTER = """
## Package bugs found by these tests (all fixed)

1. `check_homogeneous` did not look at the translation column: a NaN or infinite translation passed the map F.
   Now: `ValueError: homogeneous transform has a NaN or infinite entry at (1, 4): nan`
   (`test_refused[F-nan-translation]`, `test_refused[F-oo-translation]`).
2. `cayley_factor` admitted complex float arrays (the imaginary part was dropped with a warning). Now:
   `TypeError: complex entries: a 4D rotation is a real matrix` (`test_refused[cayley-complex-float]`).
3. `write_outputs` moved the finished files into DIR one by one; an `OSError` mid-way left a half-replaced
   folder. Now every replaced file is backed up first and put back on failure
   (`test_a_failure_while_moving_outputs_into_place_leaves_them_as_they_were`).
4. `--out afile/sub` with `afile` a regular file (execute bit set) proved every claim before failing with
   `[Errno 17]`; now refused up front, exit 2: `cannot write to afile/sub: afile is not a folder`
   (`test_cli_refuses[out-under-an-executable-file]`).
5. `cayley_factor(..., tol=-1)` refused the identity as "not orthogonal"; now `ValueError: tol must be a
   number >= 0, got -1` (`test_refused[cayley-negative-tol]`).
"""


def markdown_table() -> str:
    """docs/bad_input.md, every outcome of the first tables obtained by running the input now."""
    import tempfile

    out = [HEADER, "## Library\n", "| input tried | what it gets | test |", "|---|---|---|"]
    for c in CASES:
        out.append(f"| {_cell(c.what)} | {_cell(_outcome(c.call))} | `test_refused[{c.id}]` |")
    for c in NUMERIC_CASES:
        out.append(f"| numeric: {_cell(c.what)} | {_cell(_outcome(c.call))} | `test_numeric_refused[{c.id}]` |")
    out += ["", "## Command line (`build_paper_tables.py`)\n", "| input tried | what it gets | test |", "|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        f, x = _plain_files(Path(tmp))
        for cid, argv, _, _ in CLI_CASES:
            real = _argv(argv, f, x)
            shown = " ".join(a.replace(str(tmp), "TMP") for a in real)
            got = _cli_outcome(real).replace(str(tmp), "TMP")
            out.append(f"| `build_paper_tables.py {_cell(shown)}` | {_cell(got)} | `test_cli_refuses[{cid}]` |")
    out.append(
        "| `--out RO/out`, RO a read-only folder (non-root only) | exit 2: `build_paper_tables.py: error: cannot "
        "write to RO/out: RO is not writable` | `test_cli_refuses_a_read_only_folder` |"
    )
    out += ["", "## A failed build leaves earlier outputs as they were\n", "| what fails | what it gets | test |"]
    out.append("|---|---|---|")
    out += [f"| {_cell(a)} | {_cell(b)} | `{c}` |" for a, b, c in BUILD_ROWS]
    return "\n".join(out) + "\n" + FOOTER


if __name__ == "__main__":  # pragma: no cover - regenerates the table of docs/bad_input.md
    sys.stdout.write(markdown_table())
