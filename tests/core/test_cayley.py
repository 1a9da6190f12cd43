"""derivations.core.cayley: the choice of the pivot row and column in Cayley's factorization."""

from __future__ import annotations

import pytest
import sympy as sp

from derivations import cayley_factor, left_isoclinic


def test_exact_pivot_row_must_be_provably_nonzero():
    """Kills cayley/exact/pivot-first-row: a row whose l_{i-1} is not provably nonzero is never the pivot.

    For R^L(q) with q = ((1 - t^2), 2t, 0, 0) / (1 + t^2), l_0 vanishes at t = 1 and l_1 at t = 0, so no
    row can be chosen without a case split; the factorization refuses rather than divide by a possible zero.
    """
    t = sp.Symbol("t", real=True)
    q = [(1 - t**2) / (1 + t**2), 2 * t / (1 + t**2), 0, 0]
    with pytest.raises(ValueError, match=r"no row with l_\{i-1\} provably nonzero"):
        cayley_factor(left_isoclinic(q))
    l, r = cayley_factor(left_isoclinic(q).subs(t, sp.Rational(1, 3)))  # any value decides it
    assert l == (sp.Rational(4, 5), sp.Rational(3, 5), 0, 0) and r == (1, 0, 0, 0)


def test_an_explicit_pivot_column_is_the_column_asked_for():
    """Kills cayley/dual/pivot-col and cayley/float/pivot-col: (i, j) = (1, 2) uses column 2, not column 1.

    For a pure translation (dual) and for the identity (float) r = (1, 0, 0, 0): column 2 has r_1 = 0 and
    must be refused, while column 1 (what the mutants read from the row index) would be accepted.
    """
    import numpy as np

    from derivations import rotation4d_from_homogeneous
    from derivations.core.motions import translation

    x = rotation4d_from_homogeneous(translation((1, 2, 3)))
    with pytest.raises(ValueError, match=r"pivot column j = 2: the real part of r_1 is not provably nonzero"):
        cayley_factor(x, (1, 2))
    with pytest.raises(ValueError, match=r"pivot column j = 2: r_1 is zero"):
        cayley_factor(np.eye(4), (1, 2))
    with pytest.raises(ValueError, match=r"pivot column j = 2: r_1 is zero"):
        cayley_factor(sp.eye(4), (1, 2))


def test_float_appendix_pivot_is_the_first_nonzero_row():
    """Kills cayley/float/appendix-row: 'appendix' takes the first row with l_{i-1} != 0, as the exact path does.

    With l = (1/3, -2/3, 2/3, 0) the first nonzero row (l_0 > 0) and the largest row (l_1 < 0) give opposite
    signs, so the float result equals the exact one only with the appendix's choice.
    """
    import numpy as np

    from derivations import right_isoclinic

    lq = (sp.Rational(1, 3), sp.Rational(-2, 3), sp.Rational(2, 3), 0)
    rq = (sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7), 0)
    s = left_isoclinic(lq) * right_isoclinic(rq)
    assert cayley_factor(s) == (lq, rq)
    fl, fr = cayley_factor(np.array(s, dtype=float), "appendix")
    assert np.allclose(fl, np.array(lq, dtype=float)) and np.allclose(fr, np.array(rq, dtype=float))
    gl, gr = cayley_factor(np.array(s, dtype=float))  # 'largest': row 2, l_1 made positive
    assert np.allclose(gl, -np.array(lq, dtype=float)) and np.allclose(gr, -np.array(rq, dtype=float))
