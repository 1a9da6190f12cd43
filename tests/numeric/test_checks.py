"""derivations.numeric._checks: the refusals of non-finite input, tolerances and drift."""

from __future__ import annotations

import numpy as np
import pytest


def test_a_nan_is_named_at_its_batch_index():
    """Kills checks/_check_finite/binop#1 (offset - k): the refusal names the first element with a NaN."""
    import numpy as np

    import derivations.numeric as nm

    q = np.zeros((2, 3, 8))
    q[..., 0] = 1.0
    q[1, 2, 5] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite entries at batch index \(1, 2\)"):
        nm.dual_quaternion_normalize(q)


def test_a_zero_tolerance_is_accepted():
    """Kills checks/_check_policy/cmp#2 (tol > 0): tol must be >= 0, and 0 admits exact input only."""
    import numpy as np

    import derivations.numeric as nm

    assert nm.dual_quaternion_from_homogeneous(np.eye(4), tol=0.0).tolist() == [1, 0, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match="tol must be a number >= 0"):
        nm.dual_quaternion_from_homogeneous(np.eye(4), tol=-1e-9)


def test_a_nan_in_a_4d_rotation_batch_is_named_at_its_index():
    """Kills checks/_refuse_nonfinite/const#1 (the default offset): the first element is index 0."""
    from derivations import numeric

    S = np.stack([np.eye(4), np.eye(4)])
    S[0, 1, 1] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite entries at batch index \(0,\)"):
        numeric.cayley_factors_from_rotation4d(S)


def test_drift_counts_only_the_elements_beyond_tol():
    """Kills checks/_raise_drift/cmp#1: with tol = 0 an exact rotation (error exactly 0) is not beyond tol."""
    from derivations import numeric

    S = np.stack([np.eye(4), np.eye(4)])
    S[1, 0, 1] = 0.01
    with pytest.raises(ValueError, match=r"\(1 element\(s\) beyond tol\)"):
        numeric.cayley_factors_from_rotation4d(S, tol=0)


def test_drift_exactly_at_the_projection_limit_is_still_drift():
    """Kills checks/_raise_drift_at/cmp#1: max |R^T R - I| = 0.1 = PROJECTION_LIMIT exactly (R = I but for
    R[0, 1] = 0.1: R^T R - I has entries 0.1 and 0.01) is drift, projected on request, not refused."""
    from derivations import numeric

    T = np.eye(4)
    T[0, 1] = numeric.PROJECTION_LIMIT
    with pytest.raises(ValueError, match="drift from a rotation: max"):
        numeric.dual_quaternion_from_homogeneous(T)
    assert np.isfinite(numeric.dual_quaternion_from_homogeneous(T, on_drift="project")).all()
