r"""Terms as Coq: a claim's printed and derived formulas over the paper's definitions, and those definitions.

A comparison made from terms (:func:`derivations.claims.compare_terms`) keeps the printed term (as read from the
manuscript), the derived term (the derivation, over the paper's named objects) and the environment that says
what the names stand for.  This module writes the same two terms as one Coq statement, ``printed = derived``,
over definitions of the named objects (:class:`Definitions`): the isoclinic matrices of (2), (3) and the motions
of Table I as functions of their parameters, A_i and B_i as the coefficient matrices (7), (8), D_i with its
inverse given by a witness (Section III), E_k by (19)-(22).  Coq unfolds the definitions and computes; the
algebra that sympy did to decide the comparison is not in the statement.

Each 4 x 4 matrix is Matrices.v's ``M4``, each 3 x 3 ``M3``, each scalar Coq's ``R``; a tuple is compared
component by component.  What has no Coq form here (dual numbers, an inverse without a witness, a block matrix,
a matrix of another shape) raises :class:`NoCoqFormError`, with what it is.

>>> from derivations.core.evaluate import Env

>>> from derivations.core.terms import Term
>>> defs = Definitions(Env())
>>> statement(Term.named("A", 1) * Term.named("A", 2), Term.named("A", 3), Env(), defs)
('(A_1 *m A_2) = A_3', 'M4')
>>> sorted(defs.used)
['A_1', 'A_2', 'A_3', 'RL']
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import sympy as sp

from derivations.core.evaluate import Env
from derivations.core.terms import Term, real_symbol

from .coq_definitions import Definitions
from .coq_text import _RESERVED, NoCoqFormError, _ident, coq_term
from .coq_writer import _unparen, statement

__all__ = ["coq_names", "TermStatement", "Refutation", "term_statement", "refutation"]


def coq_names(cert: Any) -> dict[sp.Symbol, str]:
    """The Coq text of a certificate's variables (identifiers) and atoms (``(sin x)``, ``(sqrt q)``)."""
    taken = set(_RESERVED) | {"x_"}
    names = {v: _ident(v.name, taken) for v in cert.variables()}
    for s, a in cert.atoms:
        names[s] = coq_term(a, names)
    return names


# --- the statements of a comparison -------------------------------------------------------------------

#: entries of one compared object of each kind, in the order of the proof's entries (row-major)
_ENTRIES = {"M4": 16, "M3": 9, "R": 1, "M4D": 16}


def _entry_count(kind: str) -> int:
    return int(kind.split(":")[1]) if kind.startswith("tuple:") else _ENTRIES[kind]


@dataclass(frozen=True)
class TermStatement:
    """A comparison as Coq states it over the definitions: ``goals`` (equation, kind) one per compared member,
    the ``definitions`` they use (identifier, source), the real ``variables`` (Coq identifiers) they mention.
    Data only (it travels from the worker that proved the claim to the exporter)."""

    goals: tuple[tuple[str, str], ...]
    definitions: tuple[tuple[str, str], ...]
    variables: tuple[str, ...]
    #: for each goal, (first, count) of its entries among the certificate's
    slices: tuple[tuple[int, int], ...] = ()

    def entries(self) -> int:
        """How many entries the goals have (16 per 4 x 4 matrix, one per scalar)."""
        return sum(_entry_count(k) for _, k in self.goals)


@dataclass(frozen=True)
class Refutation:
    """An erratum as Coq states it: at a rational ``point`` (satisfying ``constraints``, each ``c = 0``), the
    printed member differs from the derived one, seen in entry ``projection`` (``m23``, or "" for a scalar)."""

    statement: str
    projection: str
    constraints: tuple[str, ...]
    definitions: tuple[tuple[str, str], ...]
    point: tuple[tuple[str, str], ...]


def _flat(x: Any) -> list[Term]:
    """A term, a list of terms or a list of lists of them (the rows i of (62)), as one list."""
    if not isinstance(x, list):
        return [x]
    return [t for item in x for t in (item if isinstance(item, list) else [item])]


def _pairs(cmp: Any) -> tuple[list[Term], list[Term], Env]:
    printed, derived, env = cmp.terms
    ps, ds = _flat(printed), _flat(derived)
    if len(ps) != len(ds):
        raise NoCoqFormError("the printed and derived lists differ in length")
    return ps, ds, env


def term_statement(cmp: Any, cert: Any) -> TermStatement | None:
    """The statement of a comparison that holds, made from its terms; None when every member's two sides are
    the same Coq text (the comparison checked how the display is read, and states nothing).  NoCoqFormError when
    a term has no Coq form, or when the goals do not have the certificate's entries."""
    ps, ds, env = _pairs(cmp)
    if cert.small is not None and cert.method != "dual":
        raise NoCoqFormError("a first-order comparison (its remainder is not in the terms)")
    defs = Definitions(env)
    names = coq_names(cert)
    goals = []
    counts = []
    if cert.facts and any(_unparen(a).op == "inv" for a in ps):
        raise NoCoqFormError("an inverse under hypotheses (its witness equation is not the comparison's)")
    for a, b in zip(ps, ds):
        text, kind = statement(a, b, env, defs, names)
        goals.append((text, kind))
        counts.append(_entry_count(kind))
    texts = " ".join(text for text, _ in goals)
    if "sqrt" in texts or re.search(r"\((cos|sin) \(- ", texts):
        # sympy squares a root and moves a sign out of cos, sin as it builds them; Coq does neither
        raise NoCoqFormError("a root or an odd argument that sympy simplified as it evaluated")
    if cert.method == "dual" and (cert.facts or any(k != "M4D" for _, k in goals)):
        raise NoCoqFormError("a dual comparison under hypotheses, or of other than dual 4 x 4 matrices")
    if sum(counts) != len(cert.entries):
        raise NoCoqFormError(f"the goals have {sum(counts)} entries, the proof {len(cert.entries)}")
    kept = []
    start = 0
    for (text, kind), n in zip(goals, counts):
        lhs, _, rhs = text.partition(" = ")
        if kind.startswith("tuple") or lhs != rhs:
            kept.append(((text, kind), start, n))
        start += n
    if not kept:
        return None
    atoms = {a for a, _ in cert.atoms}
    variables = tuple(dict.fromkeys(v for s, v in names.items() if s not in atoms and v in _mentioned(goals)))
    return TermStatement(tuple(g for g, _, _ in kept), defs.items(), variables, tuple((s, n) for _, s, n in kept))


def _mentioned(goals: list[tuple[str, str]]) -> set[str]:
    return {w for text, _ in goals for w in re.findall(r"[A-Za-z_][A-Za-z0-9_']*", text)}


def refutation(cmp: Any, constraints: tuple[sp.Expr, ...] = ()) -> Refutation:
    """The Coq statement of an erratum's counterexample: the member of the printed display where it was found,
    both sides written at the point.  NoCoqFormError when the point is not rational or a term has no Coq form."""
    if getattr(cmp, "matching", "ordered") == "multiset":
        return _multiset_refutation(cmp)
    ps, ds, env = _pairs(cmp)
    cex = cmp.proof.counterexample
    if not cex:
        raise NoCoqFormError("no counterexample")
    values = cex.get("values", {})
    point = values.get("point", {})
    if values.get("order"):
        raise NoCoqFormError("a counterexample of a first-order expansion")
    where = list(cex.get("where") or [])
    member = 0
    printed = cmp.terms[0]
    if isinstance(printed, list) and where:
        member, where = where[0], where[1:]
        if isinstance(printed[member], list):  # a list of lists: the member's place in the flat list
            member, where = sum(len(x) for x in printed[:member]) + where[0], where[1:]
    names: dict[sp.Symbol, str] = {}
    shown = []
    for s, v in sorted(point.items(), key=lambda kv: str(kv[0])):
        sym = s if isinstance(s, sp.Symbol) else real_symbol(str(s))
        v = sp.sympify(v, strict=True)
        if not v.is_Rational:
            raise NoCoqFormError(f"the point has the irrational coordinate {sym} = {v}")
        names[sym] = coq_term(v, {})
        shown.append((sym.name, names[sym]))
    defs = Definitions(env)
    text, kind = statement(ps[member], ds[member], env, defs, names)
    if kind.startswith("tuple"):
        raise NoCoqFormError("a tuple refuted")
    if kind == "R":
        projection = ""
    else:
        if len(where) != 2:
            raise NoCoqFormError(f"the counterexample's entry {cex.get('where')} is not an entry of a matrix")
        projection = f"m{where[0] + 1}{where[1] + 1}" if kind == "M4" else f"n{where[0] + 1}{where[1] + 1}"
    loose = sorted((s for s in names if s.name not in dict(shown)), key=str)
    if loose:
        # the values compared do not depend on them (sympy's values do not mention them), but Coq's terms do
        # (w_{i,j} of (64) as an entry of W(S), S over all of l and r): they are set to 1, and Coq computes
        if any(c.free_symbols & set(loose) for c in map(sp.sympify, constraints)):
            raise NoCoqFormError(f"the point does not fix {', '.join(map(str, loose))}, which the constraints use")
        for sym in loose:
            names[sym] = "1"
            shown.append((sym.name, "1"))
        defs = Definitions(env)
        text, kind = statement(ps[member], ds[member], env, defs, names)
    cons = []
    for c in constraints:
        c = sp.sympify(c, strict=True)
        if c.free_symbols - set(names):
            raise NoCoqFormError("a constraint in a variable the point does not fix")
        cons.append(coq_term(c, names) + " = 0")
    lhs, _, rhs = text.partition(" = ")
    return Refutation(f"{lhs} <> {rhs}", projection, tuple(cons), defs.items(), tuple(shown))


def _multiset_refutation(cmp: Any) -> Refutation:
    """The counterexample of a multiset comparison: at the rational point, the printed entry that matches no
    derived one differs from each of them (a conjunction of inequalities, each computed by Coq)."""
    printed, derived, env = cmp.terms
    cex = cmp.counterexample or {}
    values = cex.get("values", {})
    member = values.get("member")
    coordinates = values.get("coordinates") or {}
    if member is None or not coordinates:
        raise NoCoqFormError("a multiset counterexample without its entry and point")
    names: dict[sp.Symbol, str] = {}
    shown = []
    for s, v in sorted(coordinates.items(), key=lambda kv: str(kv[0])):
        v = sp.sympify(v, strict=True)
        if not v.is_Rational:
            raise NoCoqFormError(f"the point has the irrational coordinate {s} = {v}")
        names[s] = coq_term(v, {})
        shown.append((s.name, names[s]))
    defs = Definitions(env)
    parts = []
    for d in derived:
        text, kind = statement(printed[member], d, env, defs, names)
        if kind != "R":
            raise NoCoqFormError("a multiset of other than scalars")
        lhs, _, rhs = text.partition(" = ")
        parts.append(f"{lhs} <> {rhs}")
    loose = sorted(str(s) for s in names if s.name not in dict(shown))
    if loose:
        raise NoCoqFormError(f"the point does not fix {', '.join(loose)}")
    return Refutation(" /\\\n  ".join(parts), "", (), defs.items(), tuple(shown))
