"""The lemmas of one claim: which of its proofs and comparisons carry a Coq lemma, under which name, and the
``certificate`` field of its record that says so (``coq``, ``partial`` or ``none``, with the reason).

>>> lemma_base("K2", "(23)"), lemma_base("Table I R_x left", "Table I")
('eq23_K2', 'table_I_Rx_left')
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

from .certificate import Certificate

__all__ = ["lemma_base", "claim_certificate"]


def lemma_base(claim_id: str, label: str) -> str:
    """The Coq name of a claim: its id (prefixed by its equation label when the id does not say it)."""

    def words(text: str) -> list[str]:
        text = re.sub(r"\((\d+)\)", r" eq\1 ", text)
        out = []
        for w in re.split(r"[\s,\-]+", text):
            w = re.sub(r"[^A-Za-z0-9]", "", w)
            if w:
                out.append("table" if w == "Table" else w)
        return out

    base = words(claim_id)
    lab = words(label)
    if re.fullmatch(r"\(\d+\)", label) and not any(re.fullmatch(r"eq\d+", w) for w in base):
        base = lab + base
    name = "_".join(base) or "claim"
    return name if name[0].isalpha() else "c_" + name


def claim_certificate(
    claim_id: str, label: str, status: str, checks: Sequence[Any], against_print: Sequence[Any]
) -> tuple[dict[str, Any], tuple[tuple[str, Certificate | None, str, Any], ...]]:
    """The ``certificate`` field of a claim's record and its lemmas (name, certificate, role, statement).

    ``checks`` are the proofs of the derivation, ``against_print`` the comparisons with the printed form.  A
    comparison made from terms is stated over the paper's definitions (``statement``: a
    :class:`~derivations.proof.coq_terms.TermStatement`, the certificate giving only the proof's cofactors);
    one whose members read the same on both sides checked how the display is read and states nothing (no
    lemma); an erratum's comparison becomes its counterexample (a
    :class:`~derivations.proof.coq_terms.Refutation`, no certificate).  Other proofs state their entries as
    sympy evaluated them (``statement`` None), except those whose every entry is the same on both sides, which
    would certify nothing.  The field is ``{"kind": "coq", "lemmas": [...]}`` when every proof and every
    refuted comparison has a lemma; ``{"kind": "partial", "lemmas": [...], "reason": ...}`` when some have and
    the reason names the others; else ``{"kind": "none", "reason": ...}``.
    """
    from derivations.proof.coq_terms import refutation, term_statement
    from derivations.proof.coq_text import NoCoqFormError

    base = lemma_base(claim_id, label)
    proofs: list[tuple[str, Any, str, Any]] = [
        (f"{base}_check{k}", p, f"check {k}", p if getattr(p, "terms", None) is not None else None)
        for k, p in enumerate(checks, 1)
    ]
    for k, cmp in enumerate(against_print, 1):
        name = base if len(against_print) == 1 else f"{base}_print{k}"
        proofs.append((name, cmp.proof, "derived against printed" + ("" if len(against_print) == 1 else f" {k}"), cmp))
    if not proofs:
        return {"kind": "none", "reason": "no proof (nothing to compare)"}, ()
    lemmas: list[tuple[str, Certificate | None, str, Any]] = []
    missing: list[str] = []
    skipped: list[str] = []  # proofs with no statement over the definitions, which sympy reduced to X = X
    for name, p, role, cmp in proofs:
        if not p.holds:
            try:
                given = tuple((p.counterexample or {}).get("values", {}).get("constraints") or ())
                lemmas.append((f"{name}_refuted", None, f"{role}: the printed form differs", refutation(cmp, given)))
            except NoCoqFormError as exc:
                missing.append(f"{role}: the counterexample has no Coq statement ({exc})")
            except (AttributeError, TypeError):  # cmp.terms is None
                missing.append(
                    f"{role}: not compared as terms, so its counterexample has no statement over the definitions"
                )
            continue
        parts = p.parts or (p,)
        for j, part in enumerate(parts, 1):
            part_name = name if len(parts) == 1 else f"{name}_part{j}"
            part_role = role if len(parts) == 1 else f"{role}, part {j}"
            cert = part.certificate
            if cert is None:
                missing.append(f"{part_role} ({part.method}): {part.uncertified or 'no certificate'}")
                continue
            stmt = None
            why = "not made from terms"
            if cmp is not None and getattr(cmp, "terms", None) is not None and len(parts) == 1:
                try:
                    stmt = term_statement(cmp, cert)
                    if stmt is None:  # the members read as the derivation names them: a reading, no statement
                        continue
                except NoCoqFormError as exc:
                    why = str(exc)
            if stmt is None and all(e.trivial for e in cert.entries):  # the same on both sides as sympy left them
                skipped.append(f"{part_role} ({part.method}): {why}")
                continue
            lemmas.append((part_name, cert, part_role, stmt))
    names = [n for n, _, _, _ in lemmas]
    if lemmas and not missing and not skipped:
        return {"kind": "coq", "lemmas": names}, tuple(lemmas)
    reasons = missing + (
        [
            "no statement over the definitions, and as sympy evaluated them both sides are the same expression: "
            + "; ".join(skipped)
        ]
        if skipped
        else []
    )
    out: dict[str, Any] = {"kind": "partial" if names else "none", "reason": "; ".join(reasons)}
    if names:
        out["lemmas"] = names
    return out, tuple(lemmas)
