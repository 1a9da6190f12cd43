"""The registry of the paper's claims, and the runner that proves them.

A claim is registered by a section module with :func:`claim`.  Its check
function derives the claim from the definitions (using the core), reads the
printed forms (resolved by the runner from the manuscript and passed in as a
:class:`~derivations.paper.forms.PrintedForms`), and returns an :class:`Outcome`:
the derived object, the ``checks`` that the derivation itself holds, and the
``against_print`` comparisons of derived against printed.

Status, decided here and nowhere else:

``failed``      a check of the derivation does not hold, the check raised, a comparison was made for a
                claim with no printed form, or printed and derived were neither proved equal nor
                shown different (undecided): the toolkit's problem, never the paper's;
``unread``      a printed form is missing from the manuscript or cannot be read (the reason is kept);
``definition``  a definition (its ``kind``): its checks hold and its printed form reads as derived;
``erratum``     the derivation holds and the printed form differs, shown by an exact counterexample
                (both forms kept, with the correction);
``verified``    the derivation holds and equals the printed form.

Each claim also declares the status it is expected to reach (``expect``); the
test suite pins the two together, so a sign flipped anywhere (core, printed
data, tables) changes a status and fails CI.

>>> from derivations.claims import verify
>>> [rec.status for rec in verify("(9)")]
['verified']
"""

from __future__ import annotations

from .compare import all_of, compare, compare_terms, prove, prove_terms, up_to_sign
from .contract import Claim, Comparison, Fix, Outcome, Record
from .registry import SECTION_ORDER, STATUSES, claim, labels, registry, section_modules, select
from .runner import CLAIM_SECONDS, manuscript_of, run_claim, summary, timed_out, verify, verify_all

__all__ = [
    "CLAIM_SECONDS",
    "timed_out",
    "Claim",
    "Comparison",
    "Fix",
    "Outcome",
    "all_of",
    "compare",
    "compare_terms",
    "prove_terms",
    "prove",
    "up_to_sign",
    "Record",
    "STATUSES",
    "claim",
    "registry",
    "verify",
    "verify_all",
    "labels",
    "SECTION_ORDER",
    "section_modules",
    "select",
    "manuscript_of",
    "run_claim",
    "summary",
]
