"""What the renderers typeset from one record, kept with the record (``Record.memo``) and so with it in the proof
cache (:mod:`derivations.claims.cache`): a record reused from the cache is not typeset again either.

An entry is keyed by the function, the source of its module and of what that imports (:func:`code_hash`) and
the record's own fields that are text or numbers (a status or a note changed in a copy is another entry); the
record's sympy objects are taken as unchanged once it is proved.  Where its printed forms are (``located``,
``relocated``) is not in the key: no memoized renderer reads it (``tests/claims/test_cache.py`` checks), so a display
that only moved, or a manuscript read under another name, is not typeset again.  The value is what the
function returns, so an entry can only save time, never change an output.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from typing import Any, TypeVar

from derivations.claims.cache import code_hash

__all__ = ["memoized", "fingerprint"]

T = TypeVar("T")

_FIELDS = (
    "id",
    "label",
    "section",
    "title",
    "status",
    "method",
    "printed_latex",
    "note",
    "correction",
    "expect",
    "residual",
    "no_print",
    "comparisons",
    "printed_keys",
    "counterexample",
    "fixes",
    "certificate",
)


def fingerprint(rec: Any) -> str:
    """A digest of the record's fields that are text or numbers."""
    text = repr(tuple(getattr(rec, f, None) for f in _FIELDS))
    return hashlib.sha256(text.encode("utf-8", errors="replace")).hexdigest()[:32]


def memoized(rec: Any, name: str, module: str, compute: Callable[[], T]) -> T:
    """``compute()``, or what it gave for this record before (function ``name`` of ``module``)."""
    memo = getattr(rec, "memo", None)
    if not isinstance(memo, dict):
        return compute()
    key = f"{module}.{name}:{code_hash(module)}:{fingerprint(rec)}"
    if key in memo:
        return memo[key]
    value = compute()
    memo[key] = value
    return value
