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

>>> from derivations.core.terms import Env, Term
>>> defs = Definitions(Env())
>>> statement(Term.named("A", 1) * Term.named("A", 2), Term.named("A", 3), Env(), defs)
('(A_1 *m A_2) = A_3', 'M4')
>>> sorted(defs.used)
['A_1', 'A_2', 'A_3', 'RL']
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from derivations.core.algebra import E_SIGNS, left_isoclinic, right_isoclinic
from derivations.core.dual import eps, has_eps, split_dual
from derivations.core.terms import Env, EvaluationError, Term, evaluate, key, real_symbol, symbol_name

__all__ = [
    "NoCoqFormError",
    "Definitions",
    "statement",
    "coq_ident",
    "kind_of",
    "coq_term",
    "coq_names",
    "TermStatement",
    "Refutation",
    "term_statement",
    "refutation",
    "UNIT_ORDER",
]


class NoCoqFormError(ValueError):
    """A term (or a value) that has no Coq form in the certificates: the message says what it is."""


_NAME_CHARS = re.compile(r"[^A-Za-z0-9_]")


def coq_ident(k: str) -> str:
    """The Coq identifier of a name key: ``A_1`` stays, ``R_x^L`` is ``R_x_L``, ``T~_n`` is ``Ttilde_n``.

    >>> coq_ident("R_x^L"), coq_ident("T~_n"), coq_ident("RL")
    ('R_x_L', 'Ttilde_n', 'RL')
    """
    s = k.replace("~", "tilde").replace("^", "_").replace("{", "").replace("}", "").replace(",", "_")
    s = _NAME_CHARS.sub("_", s)
    return s if s[:1].isalpha() else "n_" + s


def kind_of(v: Any) -> str:
    """The Coq type of a value: ``M4``, ``M3``, ``R``, ``tuple`` or ``fn`` (NoCoqFormError for anything else)."""
    if isinstance(v, sp.MatrixBase):
        if v.shape == (4, 4):
            kind = "M4"
        elif v.shape == (3, 3):
            kind = "M3"
        else:
            raise NoCoqFormError(f"a {v.shape[0]} x {v.shape[1]} matrix")
        if any(has_eps(x) for x in v):
            if kind != "M4":
                raise NoCoqFormError("a dual 3 x 3 matrix")
            return "M4D"
        return kind
    if isinstance(v, tuple):
        return "tuple"
    if callable(v) and not isinstance(v, sp.Basic):
        return "fn"
    if isinstance(v, sp.Basic):
        if has_eps(v):
            return "D"
        if v.has(sp.zoo, sp.oo, sp.nan, sp.I):
            raise NoCoqFormError(f"the value {v}")
        return "R"
    raise NoCoqFormError(f"a value of type {type(v).__name__}")


#: The unit matrices of Section II and III by their definitions: A_i, B_i the coefficient matrices of l_i in
#: (2) and of r_i in (3) (that is, (7), (8)), D_i = +-A_i B_i^-1 with B_i^-1 = B_i^T (the witness, proved), and
#: E_k = (1/4)(s_0 I + s_1 D_1 + s_2 D_2 + s_3 D_3) with the signs of (19)-(22).
_UNIT_DEFINITIONS: dict[str, str] = {
    "I": "I4",
    "0": "O4",
    **{f"A_{i}": f"RL {' '.join('1' if k == i else '0' for k in range(4))}" for i in (1, 2, 3)},
    **{f"B_{i}": f"RR {' '.join('1' if k == i else '0' for k in range(4))}" for i in (1, 2, 3)},
    **{f"Binv_{i}": f"mtr B_{i}" for i in (1, 2, 3)},
    "D_1": "A_1 *m Binv_1",
    "D_2": "mneg (A_2 *m Binv_2)",
    "D_3": "A_3 *m Binv_3",
    **{
        f"E_{k}": "(1 / 4) *s ("
        + " +m ".join(f"({s}) *s {m}" for s, m in zip(signs, ("I4", "D_1", "D_2", "D_3")))
        + ")"
        for k, signs in enumerate(E_SIGNS, 1)
    },
}
#: The order in which the units are defined (each after what its definition names)
UNIT_ORDER: tuple[str, ...] = tuple(_UNIT_DEFINITIONS)
#: What each unit's definition names (so that the definitions are written in order), read off the definitions
_UNIT_USES = {
    k: tuple(n for n in ("RL", "RR", *UNIT_ORDER[2:]) if re.search(rf"\b{n}\b", text))
    for k, text in _UNIT_DEFINITIONS.items()
}
#: The functions of the paper's environment whose definitions come from the core: (2), (3).
_CORE_FUNCTIONS: dict[str, Callable[..., Any]] = {
    "RL": lambda *q: left_isoclinic(q),
    "RR": lambda *q: right_isoclinic(q),
}


_WHAT = {
    "RL": "(2): the left-isoclinic matrix R^L",
    "RR": "(3): the right-isoclinic matrix R^R",
    **{f"R_{a}": f"Table I: the rotation about the {a} axis" for a in "xyz"},
    **{f"T_{a}": f"Table II: the translation along the {a} axis" for a in "xyz"},
    "T": "the translation T(t) of a point by t",
    "calF": "(33): the map F of a homogeneous matrix to a dual 4D rotation, eps its dual part",
    "approx": "(50): F of (33) with eps replaced by 1/delta",
    "W": "(61): the matrix w = 4 l r^T of a 4D rotation S = R^L R^R, linear in the entries of S",
}


def _unit_matrix(k: str) -> sp.ImmutableMatrix | None:
    """The matrix of unit ``k`` (A_1, ..., E_4) as the core derives it, for its ``_entries`` lemma."""
    from derivations.core.algebra import basis_by_name

    return basis_by_name().get(k.replace("_", "")) if not k.startswith("Binv") else None


@dataclass
class Definitions:
    """The Coq definitions a build's statements use, written once (``Defs.v``).

    ``functions`` records, for each function of the environment a statement applies, its arity; ``used`` the
    names the statements refer to.  :meth:`source` writes them, each before what uses it, each function as the
    matrix of its value at fresh real parameters (the entries printed from sympy expressions of those
    parameters, never from manuscript text).
    """

    env: Env
    used: set[str] = field(default_factory=set)
    functions: dict[str, tuple[tuple[str, ...], Callable[..., Any]]] = field(default_factory=dict)

    def unit(self, k: str) -> str:
        if k not in _UNIT_DEFINITIONS:
            raise NoCoqFormError(f"{k} has no definition in the certificates")
        if k in ("I", "0"):
            return _UNIT_DEFINITIONS[k]
        self._use(k)
        return k

    def _use(self, k: str) -> None:
        if k in self.used:
            return
        self.used.add(k)
        for dep in _UNIT_USES.get(k, ()):
            if dep in _CORE_FUNCTIONS:
                self.function(dep, ("R",) * 4, _CORE_FUNCTIONS[dep])
            else:
                self._use(dep)

    def function(self, k: str, kinds: tuple[str, ...], f: Callable[..., Any]) -> str:
        """The Coq name of function ``k`` of the environment, applied to arguments of ``kinds`` (``R`` or
        ``M4``); its definition is written from its value at fresh parameters."""
        ident = coq_ident(k)
        known = self.functions.get(ident)
        if known is not None and known[0] != kinds:
            raise NoCoqFormError(f"{k} is applied to arguments of kinds {kinds} and {known[0]}")
        if known is None:
            try:
                value = f(*_parameters(kinds)[0])
            except (ValueError, TypeError, ArithmeticError, IndexError, EvaluationError) as exc:
                raise NoCoqFormError(f"{k} has no value at symbolic parameters: {exc}") from None
            if not isinstance(value, sp.MatrixBase) or kind_of(sp.ImmutableMatrix(value)) not in ("M4", "M3", "M4D"):
                raise NoCoqFormError(f"{k} is not a square matrix")
            self.functions[ident] = (kinds, f)
        self.used.add(ident)
        return ident

    def items(self) -> tuple[tuple[str, str], ...]:
        """``(identifier, Coq source)`` of each definition used: the functions (by name), then the units in the
        order of their definitions (each after what it names)."""
        out: list[tuple[str, str]] = []
        for ident in sorted(self.functions):
            kinds, f = self.functions[ident]
            params, names, binders = _parameters(kinds)
            value = sp.ImmutableMatrix(f(*params))
            typ = kind_of(value)
            if set(kinds) == {"R"}:
                binders = "(" + " ".join(f"x{i}" for i in range(1, len(kinds) + 1)) + " : R)"
            what = _WHAT.get(ident, f"{ident} of the paper, as a function of its parameters")
            text = [f"(* {what} *)"]
            if typ in ("M4", "M3"):
                side = value.shape[0]
                text.append(f"Definition {ident} {binders} : {typ} := mk{typ}")
                rows = [" ".join(coq_term(value[i, j], names) for j in range(side)) for i in range(side)]
                text.extend("  " + r for r in rows[:-1])
                text.append("  " + rows[-1] + ".")
            else:
                text.append(f"Definition {ident} {binders} : {typ} :=")
                text.append("  " + _literal(value, names) + ".")
            out.append((ident, "\n".join(text)))
        for k in _UNIT_DEFINITIONS:
            if k not in self.used or k in ("I", "0"):
                continue
            text = [f"Definition {k} : M4 := {_UNIT_DEFINITIONS[k]}."]
            value = _unit_matrix(k)
            if value is not None:  # its entries, computed by Coq from the definition: what the lemmas rewrite with
                cells = " ".join(coq_term(x, {}) for x in value)
                text.append(f"Lemma {k}_entries : {k} = mkM4 {cells}.")
                text.append(f"Proof. unfold {k}; apply M4_ext; cbn; field. Qed.")
            if k.startswith("Binv_"):
                b = k.replace("inv", "")
                text.insert(0, f"(* the inverse of {b} is its transpose: the witness of the definition of D_{k[-1]} *)")
                text.append(f"Lemma {k}_inverse : {b} *m {k} = I4.")
                text.append(f"Proof. unfold {k}, {b}, RR; apply M4_ext; cbn; ring. Qed.")
            out.append((k, "\n".join(text)))
        return tuple(out)


def _parameters(kinds: tuple[str, ...]) -> tuple[list[Any], dict[sp.Symbol, str], str]:
    """Fresh parameters of a function of ``kinds``: the sympy arguments, the Coq text of their symbols, the
    binders (``(x1 x2 : R)``, ``(M1 : M4)``)."""
    args: list[Any] = []
    names: dict[sp.Symbol, str] = {}
    binders: list[str] = []
    for i, kind in enumerate(kinds, 1):
        if kind == "R":
            x = sp.Symbol(f"x{i}", real=True)
            args.append(x)
            names[x] = x.name
            binders.append(f"({x.name} : R)")
        elif kind == "M4":
            cells = [sp.Symbol(f"M{i}_{r}{c}", real=True) for r in range(1, 5) for c in range(1, 5)]
            args.append(sp.ImmutableMatrix(4, 4, cells))
            names.update({x: f"(m{x.name[-2:]} M{i})" for x in cells})
            binders.append(f"(M{i} : M4)")
        else:
            raise NoCoqFormError(f"a function of a {kind}")
    return args, names, " ".join(binders)


def _literal(m: sp.MatrixBase, names: dict[sp.Symbol, str]) -> str:
    """A matrix as ``mkM4 ...``, ``mkM3 ...`` or, with entries a + eps b, ``mkM4D (mkM4 a...) (mkM4 b...)``."""
    typ = kind_of(m)
    if typ == "M4D":
        parts = [split_dual(sp.expand(x)) for x in m]
        re_ = " ".join(coq_term(a, names) for a, _ in parts)
        du = " ".join(coq_term(b, names) for _, b in parts)
        return f"(mkM4D (mkM4 {re_}) (mkM4 {du}))"
    return f"(mk{typ} " + " ".join(coq_term(x, names) for x in m) + ")"


def _is_fn(v: Any) -> bool:
    return callable(v) and not isinstance(v, (sp.Basic, sp.MatrixBase))


class _Writer:
    """Writes one term as Coq text, typed by its value under the environment."""

    def __init__(self, env: Env, defs: Definitions, names: dict[sp.Symbol, str]) -> None:
        self.env = env.with_(covered=None)
        self.defs = defs
        self.names = names
        self.taken = set(_RESERVED) | {"x_"} | set(names.values())
        self.values: dict[tuple[int, tuple[tuple[str, int], ...]], tuple[Term, Any]] = {}

    def value(self, t: Term) -> Any:
        """The value of ``t`` (what its Coq type is read from), evaluated once per term of this writer and
        values of the indices (a sum's body is written once per value of its index)."""
        at = (id(t), tuple(sorted(self.env.indices.items())))
        hit = self.values.get(at)
        if hit is not None and hit[0] is t:
            return hit[1]
        try:
            v = evaluate(t, self.env)
        except (EvaluationError, ZeroDivisionError, ValueError, TypeError) as exc:
            raise NoCoqFormError(f"a term without a value: {exc}") from None
        self.values[at] = (t, v)  # the term is kept, so its id is not reused while the writer lives
        return v

    def kind(self, t: Term) -> str:
        return kind_of(self.value(t))

    def scalar(self, e: Any) -> str:
        e = sp.sympify(e, strict=True)
        for s in sorted(e.free_symbols, key=lambda x: x.name):
            if s not in self.names:
                self.names[s] = _ident(s.name, self.taken)
        return coq_term(e, self.names)

    def literal(self, m: sp.MatrixBase) -> str:
        for x in m:
            self.scalar(sp.expand(x).subs(eps, 0))  # name the symbols
        return _literal(m, self.names)

    def write(self, t: Term) -> str:
        if not isinstance(t, Term):
            raise NoCoqFormError(f"a {type(t).__name__} where a term was expected")
        if self.kind(t) == "D":
            return self.dual_number(t)
        method = getattr(self, "op_" + t.op, None)
        if method is None:
            raise NoCoqFormError(f"a {t.op} (no Coq form here)")
        return method(t)

    # leaves
    def op_num(self, t: Term) -> str:
        return self.scalar(self.value(t))

    def op_const(self, t: Term) -> str:
        v = self.value(t)
        if v is not sp.pi:
            raise NoCoqFormError(f"the constant {v}")
        return "PI"

    def op_sym(self, t: Term) -> str:
        k = key(t, self.env.indices)
        if k in self.env.scalars:
            v = self.env.scalars[k]
            return self.write(v) if isinstance(v, Term) else self.scalar(v)
        if k in self.env.names:
            return self.named(k, t)
        return self.scalar(real_symbol(symbol_name(k)))

    def op_name(self, t: Term) -> str:
        return self.named(key(t, self.env.indices), t)

    def named(self, k: str, t: Term) -> str:
        if k in self.env.names:
            v = self.env.names[k]
            if isinstance(v, Term):  # its definition, inline (compound terms are written parenthesized)
                return self.write(v)
            if _is_fn(v):
                raise NoCoqFormError(f"{k} is a function: it must be applied")
            if isinstance(v, sp.MatrixBase):
                return self.literal(v)
            return self.scalar(v)
        if self.env.units is False:
            raise NoCoqFormError("units as symbols")
        return self.defs.unit(k)

    # arithmetic
    def op_paren(self, t: Term) -> str:
        return self.write(t.args[0])

    def op_add(self, t: Term) -> str:
        kind = self.kind(t)
        parts = [(a, self.write(a)) for a in t.args]
        if kind == "R":  # a - b as Coq's Rminus, the form the certificate's atoms (cos (u - v)) are written in
            out = parts[0][1]
            for a, text in parts[1:]:
                out += f" - {self.write(a.args[0])}" if a.op == "neg" else f" + {text}"
            return f"({out})"
        if kind == "M4D":
            acc: str | None = None
            for a, text in parts:
                if self.kind(a) == "R":
                    continue  # a printed 0 beside matrices, as read
                text = self.dual(a, text)
                acc = text if acc is None else f"(dmadd {acc} {text})"
            return acc or "DO4"
        add = {"M4": "madd", "M3": "m3add"}[kind]
        mats = [s for a, s in parts if self.kind(a) == kind]  # a printed 0 beside matrices is dropped, as read
        out = mats[0]
        for s in mats[1:]:
            out = f"({add} {out} {s})"
        return out

    def op_neg(self, t: Term) -> str:
        kind = self.kind(t)
        inner = self.write(t.args[0])
        if kind == "R":
            return f"(- {inner})"
        if kind == "M4":
            return f"(mneg {inner})"
        if kind == "M4D":
            return f"(dmscale (mkD (- 1) 0) {inner})"
        raise NoCoqFormError(f"the negation of a {kind}")

    def dual_number(self, t: Term) -> str:
        """A printed dual number a + eps b with rational a, b (the (0.5 + 2 eps) of (48)): ``(mkD a b)``."""
        a, b = split_dual(sp.expand(self.value(t)))
        if not (sp.sympify(a, strict=True).is_Rational and sp.sympify(b, strict=True).is_Rational):
            raise NoCoqFormError("a dual number of symbols")
        return f"(mkD {coq_term(a, {})} {coq_term(b, {})})"

    def dual(self, t: Term, text: str) -> str:
        """A 4 x 4 matrix written as a dual one (a real matrix has dual part 0)."""
        return f"(mkM4D {text} O4)" if self.kind(t) == "M4" else text

    def op_mul(self, t: Term) -> str:
        factors = list(t.args)
        texts: list[tuple[str, str]] = []
        k = 0
        while k < len(factors):
            f = factors[k]
            if f.op == "dots":
                raise NoCoqFormError("a product with an ellipsis")
            if f.op in ("name", "sym"):
                fk = key(f, self.env.indices)
                v = self.env.names.get(fk)
                if v is not None and _is_fn(v):
                    arg = factors[k + 1]
                    args = list(arg.args if arg.op == "tuple" else arg.args[:1])
                    ident = self.defs.function(fk, tuple(self.kind(a) for a in args), v)
                    texts.append((f"({ident} " + " ".join(self.write(a) for a in args) + ")", self.kind_call(f, arg)))
                    k += 2
                    continue
            texts.append((self.write(f), self.kind(f)))
            k += 1
        scalars = [s for s, kd in texts if kd in ("R", "D")]
        mats = [(s, kd) for s, kd in texts if kd not in ("R", "D")]
        duals = any(kd == "D" for _, kd in texts)
        if mats and (duals or any(kd == "M4D" for _, kd in mats)):
            if any(kd not in ("M4", "M4D") for _, kd in mats):
                raise NoCoqFormError("a product of a dual matrix and another shape")
            ds = [s if kd == "M4D" else f"(mkM4D {s} O4)" for s, kd in mats]
            out = ds[0]
            for s in ds[1:]:
                out = f"({out} *md {s})"
            coeffs = [s if kd == "D" else f"(mkD {s} 0)" for s, kd in texts if kd in ("R", "D")]
            if coeffs:
                c = coeffs[0]
                for x in coeffs[1:]:
                    c = f"(dmul {c} {x})"
                out = f"(dmscale {c} {out})"
            return out
        if duals:
            raise NoCoqFormError("a product of dual numbers")
        if any(kd not in ("M4", "M3") for _, kd in mats):
            raise NoCoqFormError("a product of a tuple")
        if len({kd for _, kd in mats}) > 1:
            raise NoCoqFormError("a product of matrices of different sizes")
        if not mats:
            return "(" + " * ".join(scalars) + ")" if len(scalars) > 1 else scalars[0]
        mul, scale = ("mmul", "mscale") if mats[0][1] == "M4" else ("m3mul", "m3scale")
        out = mats[0][0]
        for s, _ in mats[1:]:
            out = f"({out} *m {s})" if mul == "mmul" else f"({mul} {out} {s})"
        if scalars:
            c = " * ".join(scalars)
            out = f"({scale} ({c}) {out})"
        return out

    def kind_call(self, f: Term, arg: Term) -> str:
        return kind_of(self.value(Term("mul", (f, arg))))

    def op_div(self, t: Term) -> str:
        a, b = t.args
        if self.kind(b) != "R":
            raise NoCoqFormError("a division by a matrix")
        ka = self.kind(a)
        if ka == "R":
            return f"({self.write(a)} / {self.write(b)})"
        if ka == "M4":
            return f"(mscale (/ {self.write(b)}) {self.write(a)})"
        raise NoCoqFormError(f"a {ka} divided")

    def op_pow(self, t: Term) -> str:
        base, ex = t.args
        e = self.value(ex)
        if not (isinstance(e, sp.Integer) and e > 0):
            if self.kind(base) == "R" and isinstance(e, sp.Integer) and e < 0:
                return f"(/ ({self.write(base)} ^ {int(-e)}))"
            raise NoCoqFormError(f"a power {e}")
        kb = self.kind(base)
        b = self.write(base)
        if kb == "R":
            return f"({b} ^ {int(e)})"
        if kb == "M4":
            out = b
            for _ in range(int(e) - 1):
                out = f"({out} *m {b})"
            return out
        raise NoCoqFormError(f"a power of a {kb}")

    def op_sqrt(self, t: Term) -> str:
        if self.kind(t.args[0]) != "R":
            raise NoCoqFormError("the square root of a matrix")
        return f"(sqrt {self.write(t.args[0])})"

    def op_T(self, t: Term) -> str:
        k = self.kind(t.args[0])
        if k == "M4":
            return f"(mtr {self.write(t.args[0])})"
        if k == "M3":
            return f"(m3tr {self.write(t.args[0])})"
        raise NoCoqFormError(f"the transpose of a {k}")

    def op_fn(self, t: Term) -> str:
        name = t.value
        inner = self.write(t.args[0])
        if name in ("cos", "sin"):
            if self.kind(t.args[0]) != "R":
                raise NoCoqFormError(f"{name} of a matrix")
            return f"({name} {inner})"
        if name == "det":
            k = self.kind(t.args[0])
            return f"({'det4' if k == 'M4' else 'det3'} {inner})"
        raise NoCoqFormError(f"the function {name}")

    def op_inv(self, t: Term) -> str:
        """B_i^{-1} as the witness of Defs.v (``Binv_i := mtr B_i``, with its lemma ``B_i *m Binv_i = I4``)."""
        inner = _unparen(t.args[0])
        if inner.op == "name" and not self.env.names.get(key(inner, self.env.indices)):
            k = key(inner, self.env.indices)
            if re.fullmatch(r"B_[123]", k):
                return self.defs.unit(f"Binv_{k[-1]}")
        raise NoCoqFormError("an inverse (no Coq form here but B_i's witness)")

    def op_sum(self, t: Term) -> str:
        """A sum over an index (the sum_j of (62)), written out term by term as it is evaluated."""
        if self.kind(t) != "R":
            raise NoCoqFormError("a sum of matrices")
        var, lo, hi, body = t.args
        outer = self.env
        parts = []
        try:
            for v in range(int(self.value(lo)), int(self.value(hi)) + 1):
                self.env = outer.with_(indices={var.value: v})
                parts.append(self.write(body))
        finally:
            self.env = outer
        return "(" + " + ".join(parts) + ")"

    def op_at(self, t: Term) -> str:
        """x evaluated at a limit (the |_{delta -> oo} of Table II): the expression compared, as evaluated."""
        return self.write(t.args[0])

    def op_entry(self, t: Term) -> str:
        k = self.kind(t.args[0])
        i, j = t.value
        if k not in ("M4", "M3"):
            raise NoCoqFormError(f"an entry of a {k}")
        return f"({'m' if k == 'M4' else 'n'}{i + 1}{j + 1} {self.write(t.args[0])})"

    def op_matrix(self, t: Term) -> str:
        v = self.value(t)
        typ = kind_of(v)
        if typ == "M4D":  # a printed dual matrix: each cell a + eps b as read, split into the two parts
            return self.literal(v)
        cells = [c for r in t.args for c in r.args]
        if any(self.kind(c) != "R" for c in cells):
            raise NoCoqFormError("a block matrix")
        return f"(mk{typ} " + " ".join(self.write(c) for c in cells) + ")"


def statement(printed: Term, derived: Term, env: Env, defs: Definitions, names: dict[sp.Symbol, str] | None = None):  # noqa: ANN201
    """``(coq text, kind)`` of ``printed = derived`` over ``defs``: one equation, or for tuples the conjunction
    of the components' equations (kind ``tuple:n``).  NoCoqFormError when either has none."""
    w = _Writer(env, defs, names if names is not None else {})
    kp, kd = w.kind(printed), w.kind(derived)
    if kp != kd:
        raise NoCoqFormError(f"the printed form is a {kp}, the derived one a {kd}")
    if kp == "tuple":
        ps, ds = _components(printed), _components(derived)
        if len(ps) != len(ds):
            raise NoCoqFormError("tuples of different lengths")
        eqs = []
        for a, b in zip(ps, ds):
            text, kind = statement(a, b, env, defs, w.names)
            if kind != "R":
                raise NoCoqFormError("a tuple of matrices")
            eqs.append(text)
        return " /\\ ".join(eqs), f"tuple:{len(eqs)}"
    if kp in ("fn", "D"):
        raise NoCoqFormError(f"a {'function' if kp == 'fn' else 'dual number'} compared")
    inverted = _unparen(printed)
    if inverted.op == "inv" and kp == "M4":  # X^{-1} = Y, stated by its witness: X Y = I
        return f"({w.write(inverted.args[0])} *m {w.write(derived)}) = I4", kp
    return f"{w.write(printed)} = {w.write(derived)}", kp


def _unparen(t: Term) -> Term:
    while t.op == "paren" and len(t.args) == 1:
        t = t.args[0]
    return t


def _components(t: Term) -> list[Term]:
    while t.op == "paren":
        t = t.args[0]
    if t.op != "tuple":
        raise NoCoqFormError("a tuple written as an expression")
    return list(t.args)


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


def coq_names(cert: Any) -> dict[sp.Symbol, str]:
    """The Coq text of a certificate's variables (identifiers) and atoms (``(sin x)``, ``(sqrt q)``)."""
    taken = set(_RESERVED) | {"x_"}
    names = {v: _ident(v.name, taken) for v in cert.variables()}
    for s, a in cert.atoms:
        names[s] = coq_term(a, names)
    return names


# --- sympy expressions as Coq text --------------------------------------------------------------------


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
