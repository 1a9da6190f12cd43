"""derivations.numeric._transforms: the projection of drifted elements and the report of a faulty one."""

from __future__ import annotations

import numpy as np
import pytest


def test_drift_is_projected_beyond_the_first_block():
    """Kills transforms/_drifted/const#2: with more elements than one block, a drifted element after the first
    block is projected like the same element alone (R replaced by the nearest rotation U V^T)."""
    import numpy as np

    import derivations.numeric as nm
    from derivations.numeric import _backend

    bent = np.eye(4)
    bent[:3, 3] = (1.0, 2.0, 3.0)
    bent[0, 1] = 1e-3
    n = _backend._BLOCK + 10
    batch = np.tile(np.eye(4), (n, 1, 1))
    batch[n - 3] = bent
    alone = nm.dual_quaternion_from_homogeneous(bent, on_drift="project")
    out = nm.dual_quaternion_from_homogeneous(batch, on_drift="project")
    assert np.allclose(out[n - 3], alone, rtol=0, atol=1e-12)
    assert np.allclose(out[: n - 3], [1, 0, 0, 0, 0, 0, 0, 0], rtol=0, atol=0)


def test_an_overflow_is_reported_as_overflow_even_when_a_later_element_is_nan():
    """Kills transforms/_refuse_fault/const#2: the faulty element is checked alone."""
    from derivations import numeric

    T = np.stack([np.eye(4) * 1e200, np.full((4, 4), np.nan)])
    T[0, 3, 3] = 1
    with pytest.raises(ValueError, match=r"overflow \(entries too large for float64 arithmetic\)"):
        numeric.dual_quaternion_from_homogeneous(T)
