"""Certificates: what makes an exact verdict of :func:`derivations.proof.prove_equal` checkable without sympy.

For every entry ``lhs = rhs`` of a proof the certificate keeps

* the *atoms* that are not polynomial: ``sin(x)``, ``cos(x)`` and square roots ``sqrt(q)``, each read as a
  variable of its own;
* the *facts* used, each ``f_lhs = f_rhs`` with why it holds: the hypotheses of the claim (unit norms (4), (5),
  ``c**2 + s**2 = 1``, the half-angle substitution of Table I), ``sin(x)**2 + cos(x)**2 = 1``, the addition
  theorems, and ``sqrt(q)**2 = q`` for ``q > 0``;
* one *cofactor* per fact, so that ``lhs - rhs - small**2 * witness = sum(cofactor_k * (f_lhs_k - f_rhs_k))``
  is an identity of rational functions in the variables and atoms, checked here by expansion alone;
* the *denominators*, each with why it is nonzero.

``small`` is the nilpotent eps of the dual numbers (then the witness is 0: dual entries are linear in eps) or
the small parameter of a first-order expansion (``series``): lhs and rhs agree up to ``small**2 * witness``
with a witness whose denominator does not vanish at ``small = 0``.

>>> x, y = sp.symbols("x y", real=True)
>>> cert = certify("reduce", [(x**2, 1 - y**2)], constraints=[x**2 + y**2 - 1])
>>> [str(f.lhs) + " = " + str(f.rhs) for f in cert.facts], [str(c) for c in cert.entries[0].cofactors]
(['x**2 + y**2 = 1'], ['1'])
>>> check(cert)
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import sympy as sp
from sympy.polys.rings import PolyElement

from derivations.core.decide import poly_ring, ring_element, symbols_in_order, zero_rational

__all__ = [
    "Fact",
    "Condition",
    "Entry",
    "Certificate",
    "UncertifiableError",
    "certify",
    "check",
]


class UncertifiableError(ValueError):
    """Raised when a proof has no certificate of this kind; the message says why."""


@dataclass(frozen=True)
class Fact:
    """``lhs = rhs``, over the variables and the atom symbols.

    ``kind``: ``"hypothesis"`` (stated in the lemma), ``"trig"`` (an addition theorem or
    sin**2 + cos**2 = 1 of the Reals library) or ``"sqrt"`` (sqrt(q)**2 = q for q > 0).
    """

    lhs: sp.Expr
    rhs: sp.Expr
    kind: str
    why: str

    @property
    def residual(self) -> sp.Expr:
        return self.lhs - self.rhs


@dataclass(frozen=True)
class Condition:
    """``expr != 0`` (relation ``"nonzero"``) or ``expr > 0`` (``"positive"``), with why it holds.

    ``proved`` is True when the condition holds for all real values: ``factored`` then writes ``expr`` as a
    positive integer times powers of ``v**2 + 1`` (the square root of such for a root atom); otherwise the
    condition is a hypothesis of the lemma.
    """

    expr: sp.Expr
    relation: str
    why: str
    proved: bool
    factored: sp.Expr | None = None


@dataclass(frozen=True)
class Entry:
    """One entry: ``lhs = rhs + small**2 * witness``, and the cofactors of ``Certificate.facts``."""

    where: tuple[int, ...] | None
    lhs: sp.Expr
    rhs: sp.Expr
    witness: sp.Expr
    cofactors: tuple[sp.Expr, ...]

    @property
    def trivial(self) -> bool:
        """lhs and rhs are the same expression."""
        return self.lhs == self.rhs and self.witness == 0 and not any(self.cofactors)


@dataclass(frozen=True)
class Certificate:
    """Everything a proof checker needs for one exact proof (see the module docstring)."""

    method: str
    atoms: tuple[tuple[sp.Symbol, sp.Expr], ...]
    facts: tuple[Fact, ...]
    conditions: tuple[Condition, ...]
    entries: tuple[Entry, ...]
    small: sp.Symbol | None = None
    notes: tuple[str, ...] = field(default=())

    def variables(self) -> list[sp.Symbol]:
        """The real variables the lemma quantifies over (atoms excluded), sorted by name."""
        atom_syms = {a for a, _ in self.atoms}
        found: set[sp.Symbol] = set()
        for e in self.entries:
            for x in (e.lhs, e.rhs, e.witness, *e.cofactors):
                found |= x.free_symbols
        for f in self.facts:
            found |= f.lhs.free_symbols | f.rhs.free_symbols
        for c in self.conditions:
            found |= c.expr.free_symbols
        for _, a in self.atoms:
            found |= a.free_symbols
        return sorted(found - atom_syms, key=lambda s: s.name)


# --- atoms --------------------------------------------------------------------------------------------


class _Atoms:
    """sin(x), cos(x) and sqrt(q) read as symbols of their own (named deterministically)."""

    def __init__(self) -> None:
        self.table: dict[sp.Expr, sp.Symbol] = {}

    def symbol(self, atom: sp.Expr) -> sp.Symbol:
        if atom not in self.table:
            self.table[atom] = sp.Symbol(f"_atom{len(self.table)}_", real=True)
        return self.table[atom]

    def abstract(self, e: object) -> sp.Expr:
        e = sp.sympify(e, strict=True)
        if isinstance(e, sp.MatrixBase) or not isinstance(e, sp.Expr):
            raise UncertifiableError(f"entry {e} is not a scalar expression")
        mapping: dict[sp.Expr, sp.Expr] = {}
        for a in sorted(e.atoms(sp.Function, sp.Pow), key=sp.default_sort_key):
            if isinstance(a, (sp.sin, sp.cos)):
                if a.args[0].atoms(sp.Function, sp.Pow) - {p for p in a.args[0].atoms(sp.Pow) if p.exp.is_Integer}:
                    raise UncertifiableError(f"nested atom {a}")
                mapping[a] = self.symbol(a)
            elif isinstance(a, sp.Pow):
                if a.exp.is_Integer:
                    continue
                if not (a.exp.is_Rational and a.exp.q == 2):
                    raise UncertifiableError(f"power {a} is neither integer nor half-integer")
                if a.base.atoms(sp.Function) or any(not p.exp.is_Integer for p in a.base.atoms(sp.Pow)):
                    raise UncertifiableError(f"nested atom {a}")
                mapping[a] = self.symbol(sp.sqrt(a.base)) ** a.exp.p
            elif isinstance(a, sp.Function):
                raise UncertifiableError(f"function {a.func} has no certificate (only sin, cos, sqrt)")
        return e.xreplace(mapping) if mapping else e

    def items(self) -> tuple[tuple[sp.Symbol, sp.Expr], ...]:
        return tuple((s, a) for a, s in self.table.items())


# --- conditions ---------------------------------------------------------------------------------------


def _positive_form(e: sp.Expr) -> sp.Expr | None:
    """e as c * prod((v**2 + 1)**k), c a positive integer, if it is one (the shapes the Coq prelude proves
    positive), else None."""
    if e.is_Integer:
        return e if e > 0 else None
    if _square_plus_one(e) is not None:
        return e
    if e.is_Atom or not e.free_symbols:
        return None
    try:
        c, factors = sp.factor_list(e)
    except sp.PolynomialError:
        return None
    if not (c.is_Integer and c > 0) or not factors:
        return None
    if not all(_square_plus_one(f) is not None for f, _ in factors):
        return None
    parts = [sp.Pow(f, k, evaluate=False) if k > 1 else f for f, k in factors]
    return sp.Mul(*([c] if c != 1 else []), *parts, evaluate=False)


def _always_positive(e: sp.Expr) -> bool:
    return _positive_form(e) is not None


def _square_plus_one(e: sp.Expr) -> sp.Symbol | None:
    if e.is_Add and len(e.args) == 2 and sp.S.One in e.args:
        (other,) = [a for a in e.args if a != 1]
        if other.is_Pow and other.exp == 2 and other.base.is_Symbol:
            return other.base
    return None


def _denominators(exprs: Sequence[sp.Expr]) -> list[sp.Expr]:
    """The bases b of every b**(-n) in exprs, in a deterministic order."""
    found: dict[sp.Expr, None] = {}
    for x in exprs:
        for p in sorted(x.atoms(sp.Pow), key=sp.default_sort_key):
            if p.exp.is_Integer and p.exp < 0 and not p.base.is_Number:
                found.setdefault(p.base, None)
    return list(found)


# --- the certificate ----------------------------------------------------------------------------------


def _expansion_fact(atom: sp.Expr, atoms: _Atoms) -> Fact | None:
    """sin/cos of a sum or of 2x, by the addition theorem (expand_trig), or None for a plain argument."""
    arg = atom.args[0]
    if not (arg.is_Add or (arg.is_Mul and arg.args[0] == 2)):
        return None
    value = sp.expand(sp.expand_trig(atom))
    if value == atom:
        return None
    return Fact(atoms.symbol(atom), atoms.abstract(value), "trig", f"addition theorem for {atom}")


def _lead(c: sp.Expr) -> sp.Symbol | None:
    for v in sorted(c.free_symbols, key=str):
        p = sp.Poly(c, v)
        if p.degree() == 2 and p.coeff_monomial(v**2) == 1 and p.coeff_monomial(v) == 0:
            return v
    return None


def _no_substitutions(atoms: _Atoms, angles: dict[sp.Symbol, sp.Symbol]) -> list[Fact]:
    return []


def _half_angle_facts(atoms: _Atoms, angles: dict[sp.Symbol, sp.Symbol]) -> list[Fact]:
    """cos(phi) = (1 - t^2)/(1 + t^2), sin(phi) = 2 t/(1 + t^2) for each angle the entries use (Table I)."""
    out = []
    for phi, t in angles.items():
        for f, v in ((sp.cos(phi), (1 - t**2) / (1 + t**2)), (sp.sin(phi), 2 * t / (1 + t**2))):
            if f in atoms.table:
                out.append(Fact(atoms.symbol(f), v, "hypothesis", f"{t} = tan({phi}/2) (Table I)"))
    return out


def _trig_expansion_facts(atoms: _Atoms, angles: dict[sp.Symbol, sp.Symbol]) -> list[Fact]:
    """The addition theorems of each sine and cosine the entries use, and of those they bring in."""
    out = []
    todo = list(atoms.table)
    while todo:
        a = todo.pop(0)
        if isinstance(a, (sp.sin, sp.cos)):
            before = set(atoms.table)
            f = _expansion_fact(a, atoms)
            if f is not None:
                out.append(f)
                todo.extend(k for k in atoms.table if k not in before)
    return out


@dataclass(frozen=True)
class CertificateRule:
    """How the proofs of one method are certified: the ``substitutions`` its decision made (facts beside the
    hypotheses), whether an entry with a zero residual is its own certificate (``identity``: the method found
    lhs - rhs = 0 by algebra alone), and whether eps may not divide (``dual``)."""

    substitutions: Callable[[_Atoms, dict[sp.Symbol, sp.Symbol]], list[Fact]] = _no_substitutions
    identity: bool = False
    dual: bool = False


#: From the hypotheses and the polynomial facts (square roots, sin^2 + cos^2 = 1) alone: reduce, series
PLAIN = CertificateRule()
#: The residual expands (or cancels) to zero: expand, cancel
IDENTITY = CertificateRule(identity=True)
#: Modulo eps^2, eps never in a denominator: dual
DUAL = CertificateRule(identity=True, dual=True)
#: With t = tan(phi/2): half-angle
HALF_ANGLE = CertificateRule(_half_angle_facts)
#: With the addition theorems: trig-expand
TRIG_EXPANSION = CertificateRule(_trig_expansion_facts)


def certify(
    method: str,
    pairs: Sequence[tuple[object, object]],
    *,
    rule: CertificateRule | None = None,
    constraints: Sequence[sp.Expr] = (),
    angles: dict[sp.Symbol, sp.Symbol] | None = None,
    small: sp.Symbol | None = None,
    wheres: Sequence[tuple[int, ...] | None] | None = None,
) -> Certificate:
    """The certificate of ``lhs = rhs`` for each pair (the entries of a proof that holds).

    ``rule`` is how the method's proofs are certified (its :class:`~derivations.proof.Method` carries it; by
    default, from the hypotheses and the polynomial facts alone).  Raises :class:`UncertifiableError` naming why
    there is none.  The certificate is checked by :func:`check` before it is returned.
    """
    rule = rule if rule is not None else PLAIN
    atoms = _Atoms()
    lhs_s = [atoms.abstract(a) for a, _ in pairs]
    rhs_s = [atoms.abstract(b) for _, b in pairs]
    facts: list[Fact] = []
    # hypotheses of the claim: constraints g = 0 are stated as (g + c) = c, c the constant term
    for g in constraints:
        g = sp.expand(sp.sympify(g, strict=True))
        const = g.as_coeff_Add()[0]
        facts.append(Fact(atoms.abstract(g - const), -const, "hypothesis", "a hypothesis of the claim"))
    substitutions = rule.substitutions(atoms, angles or {})
    if small is not None:
        for a in atoms.table:
            if small in a.free_symbols:
                raise UncertifiableError(
                    f"{a} depends on the small symbol {small}: a first-order Taylor step, not algebra"
                )
    # polynomial facts: the square roots and sin**2 + cos**2 = 1
    poly_facts = list(facts)
    for a, s in list(atoms.table.items()):
        if isinstance(a, sp.Pow):
            poly_facts.append(Fact(s**2, atoms.abstract(a.base), "sqrt", f"sqrt({a.base})**2 = {a.base}, {a.base} > 0"))
    args = sorted({a.args[0] for a in atoms.table if isinstance(a, (sp.sin, sp.cos))}, key=sp.default_sort_key)
    for x in args:
        if sp.sin(x) in atoms.table and sp.cos(x) in atoms.table:
            poly_facts.append(
                Fact(atoms.symbol(sp.sin(x)) ** 2 + atoms.symbol(sp.cos(x)) ** 2, sp.Integer(1), "trig", "sin2_cos2")
            )
    all_facts = substitutions + poly_facts
    polys = [sp.expand(f.residual) for f in poly_facts]
    leads = [_lead(p) for p in polys]
    if any(v is None for v in leads):
        raise UncertifiableError("a constraint is not monic in the square of one variable")
    if len(set(leads)) != len(leads) or any(
        leads[i] in polys[j].free_symbols for i in range(len(polys)) for j in range(len(polys)) if i != j
    ):
        raise UncertifiableError("the constraints share their leading variables (division would need a Groebner basis)")

    entries: list[Entry] = []
    for k, (el, er) in enumerate(zip(lhs_s, rhs_s)):
        where = wheres[k] if wheres is not None else None
        if el == er:
            entries.append(Entry(where, el, er, sp.Integer(0), (sp.Integer(0),) * len(all_facts)))
            continue
        witness, cof = _entry(el, er, where, small, rule, substitutions, polys, leads)
        entries.append(Entry(where, el, er, witness, tuple(cof)))

    # keep only the facts some entry uses
    keep = [i for i in range(len(all_facts)) if any(e.cofactors[i] != 0 for e in entries)]
    keep_hyp = [i for i, f in enumerate(all_facts) if f.kind == "hypothesis" and i not in keep]
    keep = sorted(keep + keep_hyp)  # the claim's hypotheses stay stated even where unused
    facts_kept = tuple(all_facts[i] for i in keep)
    entries = [Entry(e.where, e.lhs, e.rhs, e.witness, tuple(e.cofactors[i] for i in keep)) for e in entries]

    conditions: list[Condition] = []
    used_syms = set().union(
        *(_all_free(e) for e in entries), *(f.lhs.free_symbols | f.rhs.free_symbols for f in facts_kept)
    )
    for a, s in atoms.table.items():
        if isinstance(a, sp.Pow) and s in used_syms:
            q = atoms.abstract(a.base)
            form = _positive_form(q)
            conditions.append(Condition(q, "positive", f"sqrt({a.base}) is real", form is not None, form))
    exprs = [x for e in entries for x in (e.lhs, e.rhs, e.witness, *e.cofactors)]
    exprs += [x for f in facts_kept for x in (f.lhs, f.rhs)]
    sqrt_syms = {s: a for a, s in atoms.table.items() if isinstance(a, sp.Pow)}
    for b in _denominators(exprs):
        form = None
        if b in sqrt_syms:
            why, proved = f"sqrt({sqrt_syms[b].base}) > 0", True
        elif (form := _positive_form(b)) is not None:
            why, proved = f"{b} > 0 for every real value", True
        else:
            why, proved = "a hypothesis of the claim (the expression is undefined otherwise)", False
        if small is not None and small in b.free_symbols:
            why += f"; nonzero at {small} = 0"
        conditions.append(Condition(b, "nonzero", why, proved, form))
        if _denominators([b]):  # field asks for the numerator of a nested fraction
            cleared = sp.fraction(sp.together(b))[0]
            conditions.append(Condition(cleared, "nonzero", f"the numerator of {b}, nonzero with it", False))
    cert = Certificate(method, atoms.items(), facts_kept, tuple(conditions), tuple(entries), small)
    if not check(cert):
        raise UncertifiableError("the certificate does not check by expansion")  # pragma: no cover - a bug guard
    return cert


def _poly(e: sp.Expr, first: Sequence[sp.Symbol] = ()) -> PolyElement | None:
    """e as a sparse polynomial over QQ (lex, ``first`` leading the generators, then the others by name), or None."""
    return ring_element(e, symbols_in_order(e, first))


def _is_zero(z: sp.Expr) -> bool:
    """z is 0 as a rational function (sparse polynomial or fraction arithmetic; together() otherwise)."""
    p = _poly(z)
    if p is not None:
        return not p
    if zero_rational(z):
        return True
    return _numerator(z)[0] == 0


def _has_denominator(e: sp.Expr) -> bool:
    return any(p.exp.is_Integer and p.exp < 0 for p in e.atoms(sp.Pow))


def _numerator(e: sp.Expr, first: Sequence[sp.Symbol] = ()) -> tuple[sp.Expr, sp.Expr]:
    """(num, den) with e = num/den exactly, num expanded (a polynomial's den is 1)."""
    if not _has_denominator(e):
        p = _poly(e, first)
        if p is not None:
            return p.as_expr(), sp.Integer(1)
    gens = sorted(e.free_symbols, key=str)
    if gens:
        try:  # sparse rational-function arithmetic: far faster than together() on large sums
            f = sp.polys.fields.field(gens, sp.QQ)[0].from_expr(e)
            # the denominator factored, so that each factor's condition reads as the entry's own
            return f.numer.as_expr(), sp.factor(f.denom.as_expr())
        except (ValueError, sp.polys.polyerrors.PolynomialError):
            pass
    num, den = sp.fraction(sp.together(e))
    return sp.expand(num), den


def _entry(
    el: sp.Expr,
    er: sp.Expr,
    where: object,
    small: sp.Symbol | None,
    rule: CertificateRule,
    substitutions: Sequence[Fact],
    polys: Sequence[sp.Expr],
    leads: Sequence[sp.Symbol],
) -> tuple[sp.Expr, list[sp.Expr]]:
    """The witness and the cofactors (substitutions first, then polys) of one entry el = er."""
    cof = [sp.Integer(0)] * (len(substitutions) + len(polys))
    witness = sp.Integer(0)
    e = el - er
    if rule.identity and not substitutions and not (set(leads) & e.free_symbols):
        # no fact can apply, and the proof found lhs - rhs = 0 (dual: linear in eps, both parts 0):
        # the certificate is the identity itself, which check() verifies by expansion
        return witness, cof
    num, den = _numerator(e, [small] if small is not None else [])
    if small is not None and num != 0:
        if small in den.free_symbols:
            if sp.expand(den.subs(small, 0)) == 0:
                raise UncertifiableError(f"denominator {den} vanishes at {small} = 0")
            if rule.dual:
                raise UncertifiableError(f"eps in a denominator: {den}")
        p = _poly(num, [small])
        if p is None:
            raise UncertifiableError(f"entry {where}: the numerator is not a polynomial in {small}")
        terms = dict(p)
        if any(m[0] >= 2 for m in terms):
            high = p.ring({(m[0] - 2, *m[1:]): c for m, c in terms.items() if m[0] >= 2})
            low = {m: c for m, c in terms.items() if m[0] < 2}
            witness = high.as_expr() / den
            num = p.ring(low).as_expr() if low else sp.Integer(0)
    e = num / den
    # substitutions (atom = value): cofactor (e - e|value) / (atom - value)
    for i, f in enumerate(substitutions):
        if f.lhs not in e.free_symbols:
            continue
        after = e.subs(f.lhs, f.rhs)
        cof[i] = sp.cancel((e - after) / (f.lhs - f.rhs))
        e = after
    if any(cof):
        num, den = sp.fraction(sp.together(e))
        num = sp.expand(num)
    if num == 0:
        return witness, cof
    used = [j for j, v in enumerate(leads) if v in num.free_symbols]
    if not used:
        raise UncertifiableError(f"entry {where}: residual {num} is not zero and no fact applies")
    # each fact is monic in its own lead**2 and no other fact has that lead: successive division decides
    rest = _poly(num, [leads[used[0]]])
    if rest is None:
        raise UncertifiableError(f"entry {where}: numerator is not a polynomial")
    gens = list(
        dict.fromkeys([*rest.ring.symbols, *sorted(set().union(*(polys[j].free_symbols for j in used)), key=str)])
    )
    for j in used:
        v = leads[j]
        order = tuple([v] + [g for g in gens if g != v])
        # lex order with v first: the leading monomial of the fact is v**2, so the quotient and the remainder
        # (of v-degree < 2) are those of the division in v
        rest = rest.set_ring(poly_ring(order))
        fact = ring_element(polys[j], order)
        if fact is None:
            raise UncertifiableError(f"entry {where}: the fact {polys[j]} is not a polynomial over QQ")
        q, rest = rest.div(fact)
        cof[len(substitutions) + j] = q.as_expr() / den
        if not rest:
            break
    if rest:
        raise UncertifiableError(f"entry {where}: remainder {rest.as_expr()} modulo the facts is not zero")
    return witness, cof


def _all_free(e: Entry) -> set[sp.Symbol]:
    out: set[sp.Symbol] = set()
    for x in (e.lhs, e.rhs, e.witness, *e.cofactors):
        out |= x.free_symbols
    return out


def check(cert: Certificate) -> bool:
    """Check every entry by expansion alone: lhs - rhs - small**2 witness - sum(cofactor * fact) is 0.

    The facts themselves are the hypotheses, sqrt(q)**2 = q and the trigonometric identities; a checker
    takes those from its library (Coq: ``sqrt_sqrt``, ``sin2_cos2``, ``sin_plus``, ...).
    """
    for e in cert.entries:
        if e.trivial:
            continue
        z = e.lhs - e.rhs
        if cert.small is not None:
            z -= cert.small**2 * e.witness
        for c, f in zip(e.cofactors, cert.facts):
            if c != 0:
                z -= c * f.residual
        if not _is_zero(z):
            return False
    return True
