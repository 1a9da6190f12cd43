"""Coq export of the certificates: one ``.v`` file per section of the paper, one lemma per proof.

Each lemma states a proof of a claim over ``R`` (Coq's Reals), entry by entry, with the claim's
constraints and the denominators that must not vanish as hypotheses, and proves each entry by
``ring``/``field`` after rewriting with the cofactors of its certificate
(:mod:`derivations.proof.certificate`): ``lhs - rhs = sum(cofactor_k * fact_k)``, each fact being 0.
No search tactic (``nsatz``, ``psatz``, ``lra``) is used; the facts come from hypotheses or from the
standard library (``sqrt_sqrt``, ``sin2_cos2``, ``sin_plus``, ...).

Lemma names follow the claim: ``(23)`` is ``eq23``, claim ``K2`` of (23) is ``eq23_K2``, ``Table I
R_x left`` is ``table_I_Rx_left``; the comparison with the printed form takes the bare name (``eq23_K2_print1``,
``eq23_K2_print2``, ... when there are several), the checks of the derivation add ``_check1``, ``_check2``, ...

>>> lemma_base("K2", "(23)"), lemma_base("Table I R_x left", "Table I"), lemma_base("(48)-(49) redundancy", "(49)")
('eq23_K2', 'table_I_Rx_left', 'eq48_eq49_redundancy')
>>> x = sp.Symbol("x", real=True)
>>> coq_term((x + 1) ** 2 / 2 - sp.sqrt(x**2 + 1), {x: "x"})
'((((x + 1) ^ 2) / 2) - (sqrt ((x ^ 2) + 1)))'
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import sympy as sp

from derivations.proof.certificate import Certificate
from derivations.proof.coq_definitions import UNIT_ORDER
from derivations.proof.coq_terms import Refutation, TermStatement, coq_names
from derivations.proof.coq_text import coq_term
from derivations.proof.lemmas import claim_certificate, lemma_base

__all__ = [
    "lemma_base",
    "coq_term",
    "lemma",
    "claim_certificate",
    "export",
    "library",
    "definitions",
    "refutation_lemma",
    "project",
    "section_source",
    "sections_of",
    "PROOFS_DIR",
    "CHECK_COMMAND",
    "STANDARD_AXIOMS",
    "audit",
]

PROOFS_DIR = "proofs"
#: the one-line check of every exported file (run in the proofs folder)
CHECK_COMMAND = 'for f in Matrices.v Defs.v section_*.v; do coqc -q -R . Paper "$f" || exit 1; done'

#: The checked-in library of matrix operations and dual numbers that Defs.v and the lemmas are stated with
MATRICES = Path(__file__).with_name("coq_lib") / "Matrices.v"

PRELUDE = """\
From Coq Require Import Reals Lra.
Require Import Matrices Defs.
Open Scope R_scope.
Open Scope M4_scope.

(* t ^ 2 + 1 is positive: the denominators of the half-angle forms (Table I) *)
Lemma sq1_pos (t : R) : 0 < t ^ 2 + 1.
Proof. apply Rplus_le_lt_0_compat. apply pow2_ge_0. apply Rlt_0_1. Qed.

(* a positive integer times powers of (t ^ 2 + 1) is positive *)
Ltac pos := repeat first [apply Rmult_lt_0_compat | apply pow_lt]; first [apply sq1_pos | apply IZR_lt; reflexivity].

(* the side conditions of field: each denominator is nonzero by an assumption in context, as written or
   equal to it by ring (field writes t ^ 2 * s ^ 2 as (t * s) ^ 2) *)
Ltac nz1 := match goal with H : ?Y <> 0 |- ?X <> 0 => replace X with Y by ring; exact H end.
(* Coq computes a statement over the definitions: unfold them, reduce the entries, keep powers, roots and
   sines as written (the certificate's facts name them so); cos (PI / 2) and sin (PI / 2) by the Reals' lemmas;
   then drop the products by the units' zeros and ones (ring takes a fifth of the time on what is left) *)
Ltac drop_units := rewrite ?Rmult_0_l, ?Rmult_0_r, ?Rplus_0_l, ?Rplus_0_r, ?Rmult_1_l, ?Rmult_1_r.
Ltac compute_entries := unfold det4, det3; cbn -[pow sqrt sin cos]; rewrite ?cos_PI2, ?sin_PI2; drop_units.
Ltac compute_entries_in H := unfold det4, det3 in H; cbn -[pow sqrt sin cos] in H; rewrite ?cos_PI2, ?sin_PI2 in H.

Ltac nz := repeat split; first [assumption | nz1 | discrR].
"""


def lemma(name: str, cert: Certificate, comment: str = "", statement: TermStatement | None = None) -> str:
    """The Coq lemma (statement and proof) of one certificate.

    With ``statement`` (the comparison's terms over the paper's definitions) the lemma states it, and the
    certificate gives the proof: its hypotheses, its facts and, entry by entry, the cofactors that ``ring`` or
    ``field`` checks after Coq has unfolded the definitions and computed.  Without, it states the certificate's
    entries (the derivation's own checks, which sympy evaluated)."""
    names = coq_names(cert)
    memo: dict[sp.Expr, str] = {}

    def t(e: sp.Expr) -> str:
        return coq_term(e, names, memo)

    variables = [names[v] for v in cert.variables()]
    hyps: list[tuple[str, str]] = []  # (name, statement) of the lemma's hypotheses
    steps: list[str] = []  # the asserts of the proof
    pos_of: dict[sp.Expr, str] = {}
    for k, c in enumerate(cert.conditions, 1):
        if c.relation == "positive":
            h = f"pos{k}"
            pos_of[c.expr] = h
            stmt = f"0 < {t(c.expr)}"
            if not c.proved:
                hyps.append((h, stmt))
            else:
                steps.append(f"assert ({h} : {stmt}) by ({_positive_tactic(c, t)}).  (* {c.why} *)")
    sqrt_base = {s: a.base for s, a in cert.atoms if isinstance(a, sp.Pow)}
    for k, c in enumerate(cert.conditions, 1):
        if c.relation != "nonzero":
            continue
        h, stmt = f"nz{k}", f"{t(c.expr)} <> 0"
        if not c.proved:
            hyps.append((h, stmt))
        elif c.expr in sqrt_base:
            q = _abstract_base(cert, c.expr)
            steps.append(f"assert ({h} : {stmt}) by (apply Rgt_not_eq; apply sqrt_lt_R0; exact {pos_of[q]}).")
        else:
            tac = f"apply Rgt_not_eq; unfold Rgt; {_positive_tactic(c, t)}"
            steps.append(f"assert ({h} : {stmt}) by ({tac}).  (* {c.why} *)")
    fact_names: list[str] = []
    for k, f in enumerate(cert.facts, 1):
        g = f"fact{k}"
        fact_names.append(g)
        stmt = f"{t(f.lhs)} - {t(f.rhs)} = 0"
        if f.kind == "hypothesis":
            h = f"hyp{k}"
            hyps.append((h, f"{t(f.lhs)} = {t(f.rhs)}"))
            tac = f"apply Rminus_diag_eq; exact {h}"
        elif f.kind == "sqrt":
            (s,) = [s for s in f.lhs.free_symbols if s in sqrt_base]
            q = _abstract_base(cert, s)
            tac = (
                f"transitivity ({names[s]} * {names[s]} - {t(f.rhs)}); [ring | apply Rminus_diag_eq; "
                f"apply sqrt_sqrt; apply Rlt_le; exact {pos_of[q]}]"
            )
        elif f.why == "sin2_cos2":
            (arg,) = {a.args[0] for s, a in cert.atoms if s in f.lhs.free_symbols}
            x = coq_term(arg, names)
            tac = (
                f"transitivity (Rsqr (sin {x}) + Rsqr (cos {x}) - 1); "
                f"[unfold Rsqr; ring | apply Rminus_diag_eq; apply sin2_cos2]"
            )
        else:  # an addition theorem
            tac = "rewrite ?sin_plus, ?cos_plus, ?sin_minus, ?cos_minus, ?sin_2a, ?cos_2a, ?sin_neg, ?cos_neg; ring"
        steps.append(f"assert ({g} : {stmt}) by ({tac}).  (* {f.why} *)")

    def goal_of(e: Any) -> str:
        rhs = t(e.rhs)
        if e.witness != 0:
            rhs = f"{rhs} + {names[cert.small]} ^ 2 * {t(e.witness)}"  # type: ignore[index]
        return f"{t(e.lhs)} = {rhs}"

    goals = [goal_of(e) for e in cert.entries]
    repeated = {g for g in goals if goals.count(g) > 1} if statement is None else set()
    tactics: list[str] = []
    proved: dict[str, str] = {}  # an entry stated more than once is proved once (an assert), then reused
    closed = not variables and not hyps and not cert.facts and (statement is None or not statement.variables)
    for e, goal in zip(cert.entries, goals):
        if e.trivial and statement is None:
            tactics.append("reflexivity")
            continue
        if goal in proved:
            tactics.append(f"exact {proved[goal]}")
            continue
        used = [(c, g) for c, g in zip(e.cofactors, fact_names) if c != 0]
        divides = "/" in goal or any("/" in t(c) for c, _ in used)
        if statement is not None:
            goals_text = " ".join(g for g, _ in statement.goals).replace("(PI / 2)", "")  # cos, sin of it: 0, 1
            divides = divides or "/" in goals_text or any(map(_divides, statement.definitions))
        # a closed statement (the examples of Section VII) is rational arithmetic: lra decides it faster than
        # field, which would normalize each product of fractions
        rf = ("lra" if closed else "field; nz") if divides else "ring"
        if not used:
            tac = rf
        else:
            combo = " + ".join(f"{t(c)} * ({t(f.lhs)} - {t(f.rhs)})" for c, f in zip(e.cofactors, cert.facts) if c != 0)
            rewrites = ", ".join(g for _, g in used)
            tac = f"apply Rminus_diag_uniq; transitivity ({combo}); [{rf} | rewrite {rewrites}; ring]"
        if goal in repeated:
            proved[goal] = f"entry{len(proved) + 1}"
            steps.append(f"assert ({proved[goal]} : {goal}) by ({tac}).")
            tac = f"exact {proved[goal]}"
        tactics.append(tac)
    if statement is not None:
        goals, tactics = _term_goals(statement, tactics)
        said = " ".join(goals + [h for _, h in hyps] + steps)
        variables = [v for v in dict.fromkeys(variables + list(statement.variables)) if re.search(rf"\b{v}\b", said)]
    out = []
    if comment:
        out.append(f"(* {comment} *)")
    head = f"Lemma {name} :"
    if variables:
        head += " forall " + " ".join(variables) + " : R,"
    out.append(head)
    for _, stmt in hyps:
        out.append(f"  {stmt} ->")
    out.append("  " + " /\\\n  ".join(goals) + ".")
    out.append("Proof.")
    intro = variables + [h for h, _ in hyps]
    if intro:
        out.append("  intros " + " ".join(intro) + ".")
    out.extend("  " + s for s in steps)
    for k, tac in enumerate(tactics):
        if k < len(tactics) - 1:
            out.append(f"  split; [{tac} |].")
        else:
            out.append(f"  {tac}.")
    out.append("Qed.")
    return "\n".join(out) + "\n"


def _term_goals(statement: TermStatement, entry_tactics: list[str]) -> tuple[list[str], list[str]]:
    """The goals of a term statement (a tuple's components each a goal) and the tactic of each: unfold the
    definitions and compute (``apply M4_ext; cbn``), then the tactic of each entry, in row-major order."""
    goals: list[str] = []
    tactics: list[str] = []
    # the units by their entries, each proved from its definition in Defs.v (products of E's computed from
    # D_i = A_i B_i^T through R^L, R^R would take field minutes)
    units = [k for k, _ in statement.definitions if k in UNIT_ORDER and k[0] in "ABDE" and not k.startswith("Binv")]
    for (text, kind), (first, count) in zip(statement.goals, statement.slices):
        entry = entry_tactics[first : first + count]
        used = [k for k in units if re.search(rf"\b{k}\b", text)]
        if used:
            rewrite = "rewrite " + ", ".join(f"?{k}_entries" for k in used) + "; "
        else:
            rewrite = ""
        if kind.startswith("tuple"):
            goals.extend(text.split(" /\\ "))
            tactics.extend(f"{rewrite}compute_entries; {t}" for t in entry)
            continue
        goals.append(text)
        if kind == "R":
            tactics.append(f"{rewrite}compute_entries; {entry[0]}")
            continue
        if kind == "M4D":  # the real part's 16 entries, then the dual part's, each by the same tactic
            tactics.append(f"{rewrite}apply M4D_ext; apply M4_ext; compute_entries; {_group(entry[0])}")
            continue
        ext = "M4_ext" if kind == "M4" else "M3_ext"
        if len(set(entry)) == 1:
            tac = f"{rewrite}apply {ext}; compute_entries; {_group(entry[0])}"
        else:
            tac = f"{rewrite}apply {ext}; compute_entries; [" + " | ".join(entry) + "]"
        if kind == "M4" and _regrouped(text):  # (15): the same product, grouped otherwise
            tac = "rewrite ?mmul_assoc; reflexivity"
        tactics.append(tac)
    return goals, tactics


def _regrouped(text: str) -> bool:
    """Whether an equation of products of matrices has the same factors in the same order on both sides, only
    grouped otherwise: associativity proves it (``rewrite ?mmul_assoc``), without computing an entry."""
    lhs, eq, rhs = text.partition(" = ")
    if not eq or not re.fullmatch(r"[A-Za-z_0-9 ()*]*", lhs + rhs) or "*m" not in lhs + rhs:
        return False
    return lhs.replace("(", "").replace(")", "").split() == rhs.replace("(", "").replace(")", "").split()


def _divides(definition: tuple[str, str]) -> bool:
    """Whether a definition brings a division into the goals: a unit by its entries (which the lemmas rewrite
    with: E_k's are 0 and 1 although its definition has 1/4), anything else by its text."""
    ident, text = definition
    entries = [row for row in text.splitlines() if row.startswith(f"Lemma {ident}_entries :")]
    return "/" in (entries[0] if entries and ident in UNIT_ORDER else text)


def _group(tac: str) -> str:
    return f"({tac})" if ";" in tac else tac


def refutation_lemma(name: str, ref: Refutation, comment: str = "") -> str:
    """The Coq lemma of an erratum: at the counterexample's rational point the constraints hold and the printed
    member differs from the derived one (Coq computes both from the definitions; ``lra`` closes the rational
    arithmetic of a closed statement)."""
    parts = [*ref.constraints, f"{ref.statement}"]
    out = [f"(* {comment} *)"] if comment else []
    if ref.point:
        out.append("(* at " + ", ".join(f"{v} = {x}" for v, x in ref.point) + " *)")
    out.append(f"Lemma {name} :")
    out.append("  " + " /\\\n  ".join(parts) + ".")
    out.append("Proof.")
    for _ in ref.constraints:
        out.append("  split; [field |].")
    project = f"apply (f_equal {ref.projection}) in H; " if ref.projection else ""
    every = "repeat split; " if " /\\" in ref.statement else ""  # a multiset: each inequality the same way
    out.append(f"  {every}intro H; {project}compute_entries_in H; lra.")
    out.append("Qed.")
    return "\n".join(out) + "\n"


def _positive_tactic(c: Any, t: Any) -> str:
    """Proves 0 < c.expr from its factored form (a positive integer times powers of v ^ 2 + 1)."""
    form = c.factored if c.factored is not None else c.expr
    if form == c.expr or t(form) == t(c.expr):
        return "pos"
    return f"replace ({t(c.expr)}) with ({t(form)}) by ring; pos"


def _abstract_base(cert: Certificate, s: sp.Symbol) -> sp.Expr:
    """The radicand of sqrt atom s, over the atom symbols (as the conditions state it)."""
    inverse = {a: sym for sym, a in cert.atoms}
    (a,) = [a for sym, a in cert.atoms if sym == s]
    return a.base.xreplace(inverse)


def section_file(section: str) -> str:
    """The exported file of a section: ``proofs/section_II.v``."""
    return f"{PROOFS_DIR}/section_{re.sub(r'[^A-Za-z0-9]', '_', section)}.v"


def sections_of(records: Iterable[Any]) -> list[str]:
    """The sections with at least one lemma, in the order of the records."""
    return list(dict.fromkeys(r.section for r in records if getattr(r, "lemmas", ())))


def _lemma_text(r: Any, name: str, cert: Certificate | None, role: str, statement: Any) -> str:
    where = f"{r.label}, claim {r.id!r}: {role}"
    if isinstance(statement, Refutation):
        return refutation_lemma(name, statement, f"{where}; the counterexample, computed by Coq")
    if cert is None:
        raise ValueError(f"lemma {name} has neither a certificate nor a refutation")
    how = "stated over the definitions" if statement is not None else "as sympy evaluated the two sides"
    return lemma(name, cert, f"{where}; method {cert.method}, {how}", statement)


def section_source(records: Iterable[Any], section: str) -> bytes:
    """The .v file of one section: the prelude, then one lemma per certificate of its claims."""
    lemmas = [_lemma_text(r, *item) for r in records if r.section == section for item in getattr(r, "lemmas", ())]
    head = f"(* Section {section} of the paper: certificates exported by derivations.render.coq *)\n\n" + PRELUDE
    text = head + "\n" + "\n".join(lemmas)
    audit(section_file(section), text)
    return text.encode("utf-8")


def definitions(records: Iterable[Any]) -> list[tuple[str, str]]:
    """The definitions every exported lemma is stated over, merged from the records: the functions (by name),
    then the units in the order of their definitions.  ValueError when two claims define a name differently."""
    merged: dict[str, str] = {}
    for r in records:
        for item in getattr(r, "lemmas", ()):
            stmt = item[3]
            for ident, text in getattr(stmt, "definitions", ()):
                if merged.setdefault(ident, text) != text:
                    raise ValueError(f"{ident} is defined in two ways (claim {r.id!r} and an earlier one)")
    units = [k for k in UNIT_ORDER if k in merged]
    return [(k, merged[k]) for k in sorted(set(merged) - set(units))] + [(k, merged[k]) for k in units]


DEFS_HEAD = """\
(* Defs.v: the paper's objects that the exported lemmas are stated over, written by derivations.render.coq
   from the derivation's definitions: the isoclinic matrices (2), (3) and the motions of Table I as functions of
   their parameters, A_i and B_i as the coefficient matrices (7), (8), D_i with the witness of the inverse it
   names, E_k by (19)-(22). *)

From Coq Require Import Reals.
Require Import Matrices.
Open Scope R_scope.
Open Scope M4_scope.

"""


def defs_source(records: Iterable[Any]) -> bytes:
    """Defs.v: :func:`definitions`, each once (it passes :func:`audit`)."""
    text = DEFS_HEAD + "\n\n".join(text for _, text in definitions(records)) + "\n"
    audit(f"{PROOFS_DIR}/Defs.v", text)
    return text.encode("utf-8")


def library(records: Iterable[Any]) -> dict[str, bytes]:
    """``proofs/Matrices.v`` (the checked-in library of matrix operations) and ``proofs/Defs.v``."""
    return {f"{PROOFS_DIR}/Matrices.v": MATRICES.read_bytes(), f"{PROOFS_DIR}/Defs.v": defs_source(records)}


def project(sections: Sequence[str]) -> dict[str, bytes]:
    """The _CoqProject and Makefile that check the library, the definitions and the sections' files."""
    vs = sorted(section_file(s).split("/", 1)[1] for s in sections)
    return {
        f"{PROOFS_DIR}/_CoqProject": ("-R . Paper\nMatrices.v\nDefs.v\n" + "\n".join(vs) + "\n").encode("utf-8"),
        f"{PROOFS_DIR}/Makefile": (
            "# check every certificate: make -j2 (or, without make: " + CHECK_COMMAND + ")\n"
            "COQC ?= coqc\n"
            "all: " + " ".join(v[:-2] + ".vo" for v in vs) + "\n"
            "Defs.vo: Matrices.vo\n"
            + "".join(f"{v[:-2]}.vo: Defs.vo\n" for v in vs)
            + "%.vo: %.v\n\t$(COQC) -q -R . Paper $<\n"
            "clean:\n\trm -f *.vo *.vok *.vos *.glob .*.aux\n"
        ).encode("utf-8"),
    }


#: What ``Print Assumptions`` may list for an exported lemma: the axioms of Coq's classical Reals, nothing else.
STANDARD_AXIOMS = frozenset(
    {
        "ClassicalDedekindReals.sig_forall_dec",
        "ClassicalDedekindReals.sig_not_dec",
        "FunctionalExtensionality.functional_extensionality_dep",
    }
)

#: Vernacular that would let a file claim what it does not prove (or declare what it should define).
_FORBIDDEN = re.compile(
    r"\b(Admitted|Admit|admit|Abort|Axiom|Axioms|Conjecture|Parameter|Parameters|Hypothesis|Hypotheses|"
    r"Variable|Variables|Context|Declare|Extract|Load|Cd|Redirect|Drop)\b"
)


def audit(name: str, text: str) -> None:
    """Refuse an exported file that could pass without proving its lemmas: a comment that is not closed or a
    ``*)`` outside any comment (a break-out), or, outside comments and strings, ``Admitted``, ``Axiom``,
    ``Parameter``, ``Abort`` and the like (ValueError naming the file, line and word).

    >>> audit("ok.v", "(* a (* nested *) comment *) Lemma x : 1 = 1. Proof. reflexivity. Qed.")
    >>> audit("bad.v", "(* closed *) *) Axiom x : False.")
    Traceback (most recent call last):
    ...
    ValueError: bad.v:1: '*)' outside any comment
    """
    code = []
    depth, i, line = 0, 0, 1
    while i < len(text):
        two = text[i : i + 2]
        if two == "(*":
            depth, i = depth + 1, i + 2
            continue
        if two == "*)":
            if depth == 0:
                raise ValueError(f"{name}:{line}: '*)' outside any comment")
            depth, i = depth - 1, i + 2
            continue
        ch = text[i]
        line += ch == "\n"
        if ch == '"' and depth == 0:
            raise ValueError(f"{name}:{line}: a string in an exported file")
        code.append(ch if depth == 0 or ch == "\n" else " ")
        i += 1
    if depth:
        raise ValueError(f"{name}: a comment is not closed")
    for n, row in enumerate("".join(code).split("\n"), 1):
        m = _FORBIDDEN.search(row)
        if m:
            raise ValueError(f"{name}:{n}: {m.group(0)!r} in an exported file")


def export(records: Sequence[Any]) -> dict[str, bytes]:
    """{relative path: bytes} of ``proofs/``: the library (Matrices.v, checked in), the definitions (Defs.v),
    one .v per section, a _CoqProject and a Makefile; each generated .v passes :func:`audit`."""
    sections = sections_of(records)
    files = {**library(records), **{section_file(s): section_source(records, s) for s in sections}}
    return {**files, **project(sections)}
