"""Every erratum of the paper differs from what is proved exactly in the entries where it is known to."""

from __future__ import annotations

import pytest
import sympy as sp


def _entries(x, where=()):  # noqa: ANN001, ANN202
    if isinstance(x, sp.MatrixBase):
        for i in range(x.shape[0]):
            for j in range(x.shape[1]):
                yield where + (i, j), x[i, j]
    elif isinstance(x, (list, tuple)):
        for k, v in enumerate(x):
            yield from _entries(v, where + (k,))
    else:
        yield where, x


#: Where each erratum's printed form differs from the derived one, every entry (not only the first).
ERRATUM_ENTRIES = {
    "D_i": {(1, k, k) for k in range(4)} | {(2, k, k) for k in range(4)},  # D2 and D3 printed negated
    "(19)": {(0, 0), (3, 3)},
    "(20)": {(1, 1), (2, 2)},
    "(21)": {(1, 1), (2, 2)},
    "(22)": {(0, 0), (3, 3)},
    "Table I R_y transformation": {(0, 2)},
    "(29)": {(2, 2)},
    "SVD of T_x": {(0, 0), (3, 3)},
    "det (50)": {()},
    "screw moment": {(0,), (1,), (2,)},
    "(64)": {(0,), (1,), (2,), (3,)},
    "(65)": {(0,), (1,), (2,), (3,)},
}


@pytest.mark.parametrize("claim_id", sorted(ERRATUM_ENTRIES))
def test_every_erratum_differs_exactly_where_it_is_known_to(records, claim_id):
    """Kills printed/DISPLAYS[D matrices]/D3/flip11 and printed/TABLE_ROWS[Table I R_y]/flip-2t-31 by the proof.

    A second wrong sign in a display that already holds an erratum keeps the status 'erratum' and the first
    differing entry (which the note reports); only comparing every entry catches it.  ((61), whose printed
    layout is scrambled, is pinned by its count of matching entries in tests/claims/test_claims.py.)
    """
    rec = records[claim_id]
    printed, derived = dict(_entries(rec.printed)), dict(_entries(rec.derived))
    assert set(printed) == set(derived)
    differ = {k for k in printed if sp.cancel(sp.expand(sp.sympify(printed[k]) - sp.sympify(derived[k]))) != 0}
    assert differ == ERRATUM_ENTRIES[claim_id]


def test_every_expected_erratum_but_61_is_pinned_entry_by_entry():
    from derivations.claims import registry

    assert {c.id for c in registry() if c.expect == "erratum"} - {"(61)"} == set(ERRATUM_ENTRIES)
