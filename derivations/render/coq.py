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
from typing import Any

import sympy as sp

from derivations.proof.certificate import Certificate, claim_certificate, lemma_base

__all__ = [
    "lemma_base",
    "coq_term",
    "lemma",
    "claim_certificate",
    "export",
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
CHECK_COMMAND = 'for f in *.v; do coqc -q "$f" || exit 1; done'

PRELUDE = """\
Require Import Reals.
Open Scope R_scope.

(* t ^ 2 + 1 is positive: the denominators of the half-angle forms (Table I) *)
Lemma sq1_pos (t : R) : 0 < t ^ 2 + 1.
Proof. apply Rplus_le_lt_0_compat. apply pow2_ge_0. apply Rlt_0_1. Qed.

(* a positive integer times powers of (t ^ 2 + 1) is positive *)
Ltac pos := repeat first [apply Rmult_lt_0_compat | apply pow_lt]; first [apply sq1_pos | apply IZR_lt; reflexivity].

(* the side conditions of field: each denominator is nonzero by an assumption in context, as written or
   equal to it by ring (field writes t ^ 2 * s ^ 2 as (t * s) ^ 2) *)
Ltac nz1 := match goal with H : ?Y <> 0 |- ?X <> 0 => replace X with Y by ring; exact H end.
Ltac nz := repeat split; first [assumption | nz1].
"""

_RESERVED = {"R", "S", "O", "sin", "cos", "sqrt", "PI", "exp", "ln", "pow", "fun", "forall", "let", "in", "if"}
_RESERVED |= {"then", "else", "match", "end", "Type", "Prop", "Set", "as", "at", "with", "return", "Rsqr", "IZR"}


def _ident(name: str, taken: set[str]) -> str:
    base = name if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name) and name not in _RESERVED else None
    if base is None:
        base = "v_" + (re.sub(r"[^A-Za-z0-9_]", "_", name) or "x")
    out, k = base, 1
    while out in taken:
        k += 1
        out = f"{base}{k}"
    taken.add(out)
    return out


def coq_term(e: sp.Expr, names: dict[sp.Symbol, str], memo: dict[sp.Expr, str] | None = None) -> str:
    """e as a Coq term over R (compound terms parenthesized); ``names`` maps symbols to Coq text.

    ``memo`` (for one ``names``) keeps the terms already written: a certificate repeats its subterms.

    >>> x = sp.Symbol("x")
    >>> coq_term(x**2 / 3 - 1, {x: "x"})
    '(((x ^ 2) / 3) - 1)'
    """
    e = sp.sympify(e, strict=True)
    if memo is None:
        memo = {}
    hit = memo.get(e)
    if hit is None:
        hit = memo[e] = _coq_term(e, names, memo)
    return hit


def _coq_term(e: sp.Expr, names: dict[sp.Symbol, str], memo: dict[sp.Expr, str]) -> str:
    if e.is_Symbol:
        return names[e]
    if e.is_Integer:
        return str(int(e)) if e >= 0 else f"(- {-int(e)})"
    if e.is_Rational:
        s = f"({abs(e.p)} / {e.q})"
        return s if e.p > 0 else f"(- {s})"
    if e is sp.pi:
        return "PI"
    if e.is_Add:
        terms = e.as_ordered_terms()
        out = coq_term(terms[0], names, memo)
        for t in terms[1:]:
            if t.could_extract_minus_sign():
                out += " - " + coq_term(-t, names, memo)
            else:
                out += " + " + coq_term(t, names, memo)
        return f"({out})"
    if e.is_Mul:
        c, rest = e.as_coeff_Mul()
        if c < 0:
            return f"(- {coq_term(-e, names, memo)})"
        num: list[str] = [] if c.p == 1 else [str(c.p)]
        den: list[str] = [] if c.q == 1 else [str(c.q)]
        for f in sp.Mul.make_args(rest):
            if f.is_Pow and f.exp.is_Integer and f.exp < 0:
                den.append(coq_term(f.base ** (-f.exp), names, memo))
            else:
                num.append(coq_term(f, names, memo))
        top = " * ".join(num) if num else "1"
        if not den:
            return f"({top})" if len(num) > 1 else top
        bottom = " * ".join(den)
        return f"({top} / {bottom if len(den) == 1 else '(' + bottom + ')'})"
    if e.is_Pow:
        b, x = e.args
        if x.is_Integer:
            if x > 0:
                return f"({coq_term(b, names, memo)} ^ {int(x)})"
            return f"(/ {coq_term(b ** (-x), names, memo)})"
        if x == sp.Rational(1, 2):
            return f"(sqrt {coq_term(b, names, memo)})"
        if x.is_Rational and x.q == 2:
            return coq_term(sp.sqrt(b) ** x.p, names, memo)
    if isinstance(e, (sp.sin, sp.cos)):
        return f"({type(e).__name__} {coq_term(e.args[0], names, memo)})"
    raise ValueError(f"no Coq term for {e!r}")


def _names(cert: Certificate) -> dict[sp.Symbol, str]:
    taken = set(_RESERVED) | {"x_"}
    names = {v: _ident(v.name, taken) for v in cert.variables()}
    for s, a in cert.atoms:
        names[s] = coq_term(a, names)
    return names


def lemma(name: str, cert: Certificate, comment: str = "") -> str:
    """The Coq lemma (statement and proof) of one certificate."""
    names = _names(cert)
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
    repeated = {g for g in goals if goals.count(g) > 1}
    tactics: list[str] = []
    proved: dict[str, str] = {}  # an entry stated more than once is proved once (an assert), then reused
    for e, goal in zip(cert.entries, goals):
        if e.trivial:
            tactics.append("reflexivity")
            continue
        if goal in proved:
            tactics.append(f"exact {proved[goal]}")
            continue
        used = [(c, g) for c, g in zip(e.cofactors, fact_names) if c != 0]
        rf = "field; nz" if "/" in goal or any("/" in t(c) for c, _ in used) else "ring"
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


def section_source(records: Iterable[Any], section: str) -> bytes:
    """The .v file of one section: the prelude, then one lemma per certificate of its claims."""
    lemmas = [
        lemma(name, cert, f"{r.label}, claim {r.id!r}: {role}; method {cert.method}")
        for r in records
        if r.section == section
        for name, cert, role in getattr(r, "lemmas", ())
    ]
    head = f"(* Section {section} of the paper: certificates exported by derivations.render.coq *)\n\n" + PRELUDE
    return (head + "\n" + "\n".join(lemmas)).encode("utf-8")


def project(sections: Sequence[str]) -> dict[str, bytes]:
    """The _CoqProject and Makefile that check the sections' files."""
    vs = sorted(section_file(s).split("/", 1)[1] for s in sections)
    return {
        f"{PROOFS_DIR}/_CoqProject": ("-R . Paper\n" + "\n".join(vs) + "\n").encode("utf-8"),
        f"{PROOFS_DIR}/Makefile": (
            "# check every certificate: make (or, without make: " + CHECK_COMMAND + ")\n"
            "COQC ?= coqc\n"
            "all: " + " ".join(v[:-2] + ".vo" for v in vs) + "\n"
            "%.vo: %.v\n\t$(COQC) -q $<\n"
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
    """{relative path: bytes} of ``proofs/``: one .v per section, a _CoqProject and a Makefile; each .v
    passes :func:`audit`."""
    sections = sections_of(records)
    files = {section_file(s): section_source(records, s) for s in sections}
    for path, data in files.items():
        audit(path, data.decode("utf-8"))
    return {**files, **project(sections)}
