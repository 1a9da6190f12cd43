"""One term written as Coq text over the definitions, typed by its value under the claim's environment: the
statement ``printed = derived`` of a comparison made from terms.

>>> from derivations.core.evaluate import Env

>>> from derivations.core.terms import Term
>>> from derivations.proof.coq_definitions import Definitions
>>> statement(Term.named("A", 1) * Term.named("A", 2), Term.named("A", 3), Env(), Definitions(Env()))
('(A_1 *m A_2) = A_3', 'M4')
"""

from __future__ import annotations

import re
from typing import Any

import sympy as sp

from derivations.core.dual import eps, split_dual
from derivations.core.evaluate import Env, evaluate
from derivations.core.terms import EvaluationError, Term, key, real_symbol, symbol_name

from .coq_definitions import Definitions, _literal, kind_of
from .coq_text import _RESERVED, NoCoqFormError, _ident, coq_term

__all__ = ["statement"]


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
