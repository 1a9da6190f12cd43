"""The paper's objects as Coq definitions (``Defs.v``): the units A_i, B_i of (7), (8) as the coefficient matrices
of (2), (3), B_i^-1 by its witness, D_i and E_k by their defining formulas, and each function of a claim's
environment (R^L, R^R, the motions of Table I, the map F of (33), W of (61)) written as the matrix of its value at
fresh parameters; and the Coq type of a value (:func:`kind_of`).

>>> from derivations.core.evaluate import Env
>>> defs = Definitions(Env())
>>> defs.unit("A_1"), sorted(defs.used)
('A_1', ['A_1', 'RL'])
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from derivations.core.algebra import E_SIGNS, left_isoclinic, right_isoclinic
from derivations.core.dual import has_eps, split_dual
from derivations.core.evaluate import Env
from derivations.core.terms import EvaluationError

from .coq_text import NoCoqFormError, coq_ident, coq_term

__all__ = ["Definitions", "kind_of", "UNIT_ORDER"]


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
