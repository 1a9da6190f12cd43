"""The claim contract: what a claim's check returns (:class:`Outcome`, its :class:`Comparison` of derived
against printed, the :class:`Fix` of an erratum's display), a registered :class:`Claim`, and the :class:`Record`
of its proof, data only (what report.json, the LaTeX, the Coq export, the proof cache and the notebooks read).

>>> from derivations.claims import verify
>>> isinstance(verify("(9)")[0], Record)
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from derivations.paper.forms import PrintedForms
from derivations.proof import Proof
from derivations.proof.counterexample import Hypotheses

__all__ = ["Comparison", "Fix", "Outcome", "Claim", "Record"]


@dataclass
class Comparison:
    """Derived versus printed, decided exactly: the proof, and both sides kept for a counterexample.

    Made by :func:`compare`; ``printed`` and ``derived`` are the objects compared, ``options`` the
    keyword arguments of :func:`~derivations.proof.prove_equal` (constraints, angles, small).
    """

    proof: Proof
    printed: Any
    derived: Any
    options: dict[str, Any] = field(default_factory=dict)
    counterexample: dict[str, Any] | None = None
    #: the comparison as terms (printed term, derived term, the environment that defines their names), when it
    #: was made from terms: what the certificate states (:mod:`derivations.render.coq`)
    terms: tuple[Any, Any, Any] | None = None
    #: how the printed and derived lists were matched: in order, or as multisets (the layout of (61) is lost
    #: in extraction); a multiset erratum is refuted by one printed entry that differs from every derived one
    matching: str = "ordered"

    @property
    def holds(self) -> bool:
        return self.proof.holds

    @property
    def method(self) -> str:
        return self.proof.method

    @property
    def where(self) -> Any:
        return self.proof.where

    @property
    def residual(self) -> Any:
        return self.proof.residual


@dataclass(frozen=True)
class Fix:
    """How an erratum's printed form is corrected in the manuscript (see :mod:`derivations.render.correct`).

    In the claim's printed form number ``form``: either the ``matrix``-th pmatrix takes the entries of
    ``derived / factor`` where they differ from the printed ones (the other cells keep their printed text;
    ``factor`` is the scalar printed in front of the matrix), or the text at ``span`` (offsets in the form's
    text, as :meth:`~derivations.paper.forms.PrintedForm.span_of` gives them) is replaced by ``new``, LaTeX
    printed from the derived objects.
    """

    form: int = 0
    matrix: int | None = None
    derived: Any = None
    span: tuple[int, int] | None = None
    new: str = ""
    factor: Any = 1  # the printed scalar in front of the matrix: its cells are derived / factor


class Outcome:
    """What a check returns.

    ``checks``: proofs that the derivation itself holds (any failure: status ``failed``).
    ``against_print``: comparisons of derived with printed (any failure: ``erratum``, with a counterexample);
    refused when the claim has no printed form.  Either may be given as one item or a sequence.
    ``printed``: the printed form as read, for display.  ``correction``: for an erratum, what it should read.
    ``fixes``: how the erratum's display is corrected in the manuscript.
    """

    def __init__(
        self,
        derived: Any,
        checks: Proof | Sequence[Proof] = (),
        against_print: Comparison | Sequence[Comparison] = (),
        printed: Any = None,
        note: str = "",
        correction: str = "",
        fixes: Sequence[Fix] = (),
    ) -> None:
        self.derived = derived
        self.checks: list[Proof] = [checks] if isinstance(checks, Proof) else list(checks)
        self.against_print: list[Comparison] = (
            [against_print] if isinstance(against_print, Comparison) else list(against_print)
        )
        self.printed = printed
        self.note = note
        self.correction = correction
        self.fixes: list[Fix] = list(fixes)
        for c in self.against_print:
            if not isinstance(c, Comparison):
                raise TypeError(f"against_print takes comparisons made by compare(), got {type(c).__name__}")
        for p in self.checks:
            if not isinstance(p, Proof):
                raise TypeError(f"checks takes proofs, got {type(p).__name__}")


@dataclass(frozen=True)
class Claim:
    """A registered claim of the paper: its check receives the printed forms of ``printed_keys``."""

    id: str
    label: str
    section: str
    title: str
    printed_keys: tuple[str, ...]
    check: Callable[[PrintedForms], Outcome]
    kind: str  # "identity" or "definition"
    expect: str
    no_print: str = ""
    given: Hypotheses = field(default_factory=Hypotheses)
    #: printed keys the claim reads only in part, whose displays their own claims read whole
    auxiliary: tuple[str, ...] = ()
    #: the cell of a table of the paper the claim is (table, row, column): ("Table I", "R_x", "left"), or None
    cell: tuple[str, str, str] | None = None

    @property
    def printed_key(self) -> str | None:
        """The first printed key (None for a claim with no printed form)."""
        return self.printed_keys[0] if self.printed_keys else None


@dataclass
class Record:
    """The result of proving one claim: what report.json, LaTeX, tests and notebooks read."""

    id: str
    label: str
    section: str
    title: str
    status: str
    method: str
    seconds: float
    printed_latex: str | None
    note: str
    correction: str
    expect: str
    derived: Any = field(default=None, repr=False)
    printed: Any = field(default=None, repr=False)
    residual: str = ""
    counterexample: dict[str, Any] | None = None
    printed_keys: tuple[str, ...] = ()
    no_print: str = ""
    comparisons: int = 0
    fixes: list[Fix] = field(default_factory=list, repr=False)
    _derived_latex: str | None = field(default=None, repr=False)  # filled by derivations.render.latex.record_latex
    #: {"kind": "coq", "lemmas": [...]} or {"kind": "none", "reason": ...} (derivations.render.coq.claim_certificate)
    certificate: dict[str, Any] = field(default_factory=lambda: {"kind": "none", "reason": "not proved"})
    lemmas: tuple[Any, ...] = field(default=(), repr=False)  # (name, Certificate, role) for derivations.render.coq
    #: where the claim's printed forms are in the manuscript (``source:line:column``, one per form)
    located: tuple[str, ...] = ()
    #: the printed forms found under another number than the transcription's: "(8) is now (9)"
    relocated: tuple[str, ...] = ()
    #: the claim's cell of a table of the paper (table, row, column), as registered
    cell: tuple[str, str, str] | None = None
    #: what the renderers typeset from this record, kept to be reused (derivations.render.memo)
    memo: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)
