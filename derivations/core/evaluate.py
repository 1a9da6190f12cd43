"""The exact value of a term (:mod:`derivations.core.terms`) under an environment that says what each named
object of the paper stands for: a sympy expression, an ImmutableMatrix, a tuple, or a function.

>>> from derivations.core.terms import Term
>>> evaluate(Term.named("A", 1) * Term.named("A", 1), Env()) == -sp.eye(4)
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from .algebra import basis_by_name
from .dual import dcos, dsin, dual_product, eps, has_eps, split_dual, truncate
from .terms import (
    LIMITS,
    EvaluationError,
    Term,
    UndefinedNameError,
    key,
    real_symbol,
    symbol_name,
    walk,
)

__all__ = ["Env", "evaluate"]


# --- the environment ----------------------------------------------------------------------------------


@dataclass
class Env:
    """What the named objects of a formula stand for, and how it is read.

    ``names``: key -> value (a matrix, a scalar, a tuple, or a function of the group that follows the name);
    the units I, 0, A_i, B_i, D_i, E_i default to the core's matrices.  ``scalars``: symbol key -> value
    (default: the real symbol of that name).  ``indices``: the values of the indices i, j, k of the appendix.
    ``dual``: reduce products modulo eps**2 as they are formed (dual matrices), and extend cos and sin to dual
    arguments by f(a + eps b) = f(a) + eps b f'(a).  ``bracket``: how the twofold bracket of (30) reads its
    lines (default: their product).  ``dots``: the value of the ellipsis in a product (``None``: refused).
    ``pm``: the sign a printed +- is read with (``None``: refused).  ``units``: the unit matrices (False: keep
    the units as symbols, for tables of units).
    """

    names: dict[str, Any] = field(default_factory=dict)
    scalars: dict[str, Any] = field(default_factory=dict)
    indices: dict[str, int] = field(default_factory=dict)
    dual: bool = False
    bracket: Callable[[list[Any]], Any] | None = None
    dots: Any = None
    pm: int | None = None
    units: bool = True
    #: inverses known to the claim (matrix -> inverse), used before computing one: F(M)^-1 = F(M)^T
    inverses: dict[Any, Any] = field(default_factory=dict)
    #: the spans of the leaves evaluated (what the claim read of its display)
    covered: set[tuple[int, int]] | None = None

    def with_(self, **changes: Any) -> Env:
        """A copy with some fields changed; ``names`` and ``scalars`` are merged, not replaced."""
        out = Env(**{**self.__dict__})
        for k, v in changes.items():
            if k in ("names", "scalars", "indices", "inverses"):
                setattr(out, k, {**getattr(self, k), **v})
            else:
                setattr(out, k, v)
        return out


_UNIT_BASES = {"I", "0", "A", "B", "D", "E", "Q", "K"}


def _unit_value(k: str, units: bool) -> Any:
    """The unit named by key ``k`` (``A_1``, ``I``): its matrix, or (``units`` False) its symbol."""
    name = k.replace("_", "")
    if not units:
        from .units import _ALL, unit

        return unit(name) if name in _ALL or name == "0" else None
    return basis_by_name().get(name)


_PENDING = object()


def evaluate(t: Term, env: Env) -> Any:
    """The value of ``t`` under ``env``: a sympy expression, an ImmutableMatrix, a tuple, or a function.

    >>> x = Term.sym("x")
    >>> evaluate(Term("fn", (x,), "cos") ** 2 + Term("fn", (x,), "sin") ** 2, Env())
    sin(x)**2 + cos(x)**2
    >>> evaluate(Term.named("X"), Env())
    Traceback (most recent call last):
    ...
    derivations.core.terms.UndefinedNameError: the formula names X, which is not defined here
    """
    return _Eval(env).ev(t)


def _is_matrix(x: Any) -> bool:
    return isinstance(x, sp.MatrixBase)


class _Eval:
    def __init__(self, env: Env) -> None:
        self.env = env

    def definition(self, k: str) -> Any:
        """The value of a name: a term (a definition over other names) is evaluated, once per evaluation."""
        v = self.env.names[k]
        if not isinstance(v, Term):
            return v
        cache = self.__dict__.setdefault("_defs", {})
        if k in cache:
            if cache[k] is _PENDING:
                raise EvaluationError(f"{k} is defined in terms of itself")
            return cache[k]
        cache[k] = _PENDING
        inner = _Eval(self.env.with_(covered=None))
        inner.__dict__["_defs"] = cache
        cache[k] = inner.ev(v)
        return cache[k]

    def cover(self, t: Term) -> None:
        if self.env.covered is not None and t.span is not None:
            self.env.covered.add(t.span)

    def ev(self, t: Term) -> Any:
        self.cover(t)
        method = getattr(self, "op_" + t.op, None)
        if method is None:
            raise EvaluationError(f"a {t.op} has no value")
        return method(t)

    # leaves
    def op_num(self, t: Term) -> Any:
        return t.value

    def op_const(self, t: Term) -> Any:
        return {"pi": sp.pi, "oo": sp.oo}[t.value]

    def op_eps(self, t: Term) -> Any:
        return eps

    def op_sym(self, t: Term) -> Any:
        for s in t.args:
            for n in walk(s):
                self.cover(n)
        k = key(t, self.env.indices)
        if not t.args and t.value in self.env.indices:
            return sp.Integer(self.env.indices[t.value])
        if k in self.env.scalars:
            v = self.env.scalars[k]
            return self.ev(v) if isinstance(v, Term) else v
        if k in self.env.names:  # a function letter (f, f') bound by the claim
            return self.definition(k)
        return real_symbol(symbol_name(k))

    def op_name(self, t: Term) -> Any:
        for s in t.args:
            for n in walk(s):
                self.cover(n)
        k = key(t, self.env.indices)
        if k in self.env.names:
            return self.definition(k)
        base = t.value[0]
        if base in _UNIT_BASES and not t.value[1]:
            v = _unit_value(k, self.env.units)
            if v is not None:
                return v
        raise UndefinedNameError(f"the formula names {k}, which is not defined here")

    # arithmetic
    def op_paren(self, t: Term) -> Any:
        return self.ev(t.args[0])

    def op_add(self, t: Term) -> Any:
        vals = [self.ev(a) for a in t.args]
        mats = [v for v in vals if _is_matrix(v)]
        if mats and len(mats) != len(vals):
            zeros = [v for v in vals if not _is_matrix(v) and v == 0]
            if len(zeros) + len(mats) != len(vals):
                raise EvaluationError("a sum adds a matrix and a scalar")
            vals = mats
        out = vals[0]
        for v in vals[1:]:
            if _is_matrix(out) and _is_matrix(v) and out.shape != v.shape:
                raise EvaluationError(f"a sum adds matrices of shapes {out.shape} and {v.shape}")
            out = out + v
        return ImmutableMatrix(out) if _is_matrix(out) else out

    def op_neg(self, t: Term) -> Any:
        v = self.ev(t.args[0])
        if isinstance(v, tuple):
            return tuple(-x for x in v)
        return -v

    def op_pm(self, t: Term) -> Any:
        if self.env.pm is None:
            raise EvaluationError("the formula prints +-: the claim must say which sign it reads")
        return self.env.pm * self.ev(t.args[0])

    def op_mul(self, t: Term) -> Any:
        factors = list(t.args)
        values: list[Any] = []
        k = 0
        while k < len(factors):
            f = factors[k]
            if f.op == "dots":
                self.cover(f)
                if self.env.dots is None:
                    raise EvaluationError("the product has an ellipsis: the claim must say how it reads it")
                if self.env.dots is not False:
                    values.append(self.env.dots)
                k += 1
                continue
            v = self.ev(f)
            if callable(v) and not isinstance(v, (sp.Basic, sp.MatrixBase)):
                if k + 1 >= len(factors) or factors[k + 1].op not in ("paren", "tuple"):
                    raise EvaluationError(f"{_what(f)} is a function: it must be followed by its argument in ( )")
                arg = factors[k + 1]
                self.cover(arg)
                args = [self.ev(a) for a in (arg.args if arg.op == "tuple" else arg.args[:1])]
                values.append(v(*args))
                k += 2
                continue
            values.append(v)
            k += 1
        return self.product(values)

    def product(self, values: list[Any]) -> Any:
        scalar: Any = sp.Integer(1)
        mats: list[Any] = []
        for v in values:
            if _is_matrix(v):
                mats.append(v)
            elif isinstance(v, tuple):
                raise EvaluationError("a product of a tuple")
            else:
                scalar = scalar * v
        if not mats:
            return truncate(scalar) if self.env.dual and has_eps(scalar) else scalar
        for a, b in zip(mats, mats[1:]):
            if a.shape[1] != b.shape[0]:
                raise EvaluationError(f"a product of matrices of shapes {a.shape} and {b.shape}")
        if self.env.dual:
            m = dual_product(*mats) if len(mats) > 1 else ImmutableMatrix(mats[0])
            out = ImmutableMatrix(m * scalar) if scalar != 1 else m
            return truncate(out) if has_eps(out) else out
        m = mats[0]
        for b in mats[1:]:
            m = m * b
        return ImmutableMatrix(m * scalar) if scalar != 1 else ImmutableMatrix(m)

    def op_cross(self, t: Term) -> Any:
        a, b = (self.ev(x) for x in t.args)
        if _is_matrix(a) and _is_matrix(b):
            av, bv = sp.Matrix(a), sp.Matrix(b)
            if av.shape not in ((3, 1), (1, 3)) or bv.shape not in ((3, 1), (1, 3)):
                raise EvaluationError(f"a cross product of shapes {a.shape} and {b.shape}")
            out = ImmutableMatrix(av.reshape(3, 1).cross(bv.reshape(3, 1)))
            return truncate(out) if self.env.dual and has_eps(out) else out
        return self.product([a, b])

    def op_div(self, t: Term) -> Any:
        a, b = (self.ev(x) for x in t.args)
        if _is_matrix(b):
            raise EvaluationError("a division by a matrix")
        if b == 0:
            raise EvaluationError("a division by zero")
        if self.env.dual and has_eps(b):
            b0, b1 = split_dual(b)
            if b0 == 0:
                raise EvaluationError("a division by a pure dual number")
            inv = 1 / b0 - eps * b1 / b0**2
            return self.product([a, inv])
        return ImmutableMatrix(a / b) if _is_matrix(a) else a / b

    def op_pow(self, t: Term) -> Any:
        base = self.ev(t.args[0])
        e = self.ev(t.args[1])
        if not isinstance(e, sp.Rational):
            raise EvaluationError(f"an exponent that is not a number: {e}")
        if abs(e) > LIMITS["exponent"]:
            raise EvaluationError(f"the exponent {e} is too large (at most {LIMITS['exponent']})")
        if _is_matrix(base):
            if not e.is_Integer:
                raise EvaluationError(f"a matrix raised to the power {e}")
            if base.shape[0] != base.shape[1]:
                raise EvaluationError(f"a power of a {base.shape} matrix")
            if e < 0:
                inv = self.env.inverses.get(ImmutableMatrix(base))
                return ImmutableMatrix((inv if inv is not None else base.inv()) ** int(-e))
            if self.env.dual and e > 1:
                return dual_product(*([base] * int(e)))
            return ImmutableMatrix(base ** int(e))
        if isinstance(base, sp.Integer) and e.is_Integer and e > 0 and abs(base) > 10**40:
            raise EvaluationError("a number too large to raise to a power")
        out = base**e
        if self.env.dual and has_eps(out):
            return truncate(sp.expand(out))
        return out

    def op_sqrt(self, t: Term) -> Any:
        v = self.ev(t.args[0])
        if _is_matrix(v):
            raise EvaluationError("the square root of a matrix")
        if self.env.dual and has_eps(v):
            from .dual import Dual, dsqrt

            return dsqrt(Dual(*split_dual(v))).expr
        return sp.sqrt(v)

    def op_T(self, t: Term) -> Any:
        v = self.ev(t.args[0])
        if isinstance(v, tuple):
            return ImmutableMatrix(len(v), 1, list(v))
        if not _is_matrix(v):
            raise EvaluationError("the transpose of a scalar")
        return ImmutableMatrix(v.T)

    def op_inv(self, t: Term) -> Any:
        v = self.ev(t.args[0])
        if callable(v) and not isinstance(v, (sp.Basic, sp.MatrixBase)):
            inverse = getattr(v, "inverse", None)
            if inverse is None:
                raise EvaluationError(f"{_what(t.args[0])} has no inverse defined here")
            return inverse
        if _is_matrix(v):
            known = self.env.inverses.get(ImmutableMatrix(v))
            if known is not None:
                return known
            if self.env.dual and has_eps(v):
                from .dual import DualMatrix

                dm = DualMatrix.from_matrix(v)
                inv0 = dm.real.inv()
                return ImmutableMatrix(inv0 - eps * inv0 * dm.dual * inv0).applyfunc(sp.expand)
            return ImmutableMatrix(v.inv())
        if v == 0:
            raise EvaluationError("the inverse of zero")
        return 1 / v

    def op_fn(self, t: Term) -> Any:
        v = self.ev(t.args[0])
        name = t.value
        if name == "det":
            if not _is_matrix(v):
                raise EvaluationError("the determinant of a scalar")
            d = v.det()
            return truncate(sp.expand(d)) if self.env.dual and has_eps(d) else d
        if _is_matrix(v):
            raise EvaluationError(f"{name} of a matrix")
        f = {"cos": sp.cos, "sin": sp.sin, "tan": sp.tan}[name]
        if has_eps(v) and self.env.dual:
            from .dual import Dual

            a, b = split_dual(v)
            if name == "tan":
                raise EvaluationError("tan of a dual number")
            return (dcos if name == "cos" else dsin)(Dual(a, b)).expr
        return f(v)

    def op_tuple(self, t: Term) -> Any:
        return tuple(self.ev(a) for a in t.args)

    def op_matrix(self, t: Term) -> Any:
        rows = [[self.ev(c) for c in r.args] for r in t.args]
        for r in t.args:
            self.cover(r)
        if len({len(r) for r in rows}) != 1:
            raise EvaluationError("the rows of a matrix have different lengths")
        if any(_is_matrix(c) for row in rows for c in row):  # a block matrix: scalars are 1 x 1 blocks
            blocks = [[c if _is_matrix(c) else sp.Matrix([[c]]) for c in row] for row in rows]
            try:
                return ImmutableMatrix(sp.BlockMatrix(blocks).as_explicit())
            except ValueError as exc:
                raise EvaluationError(f"the blocks of a matrix do not fit together: {exc}") from None
        return ImmutableMatrix(rows)

    def op_bracket(self, t: Term) -> Any:
        lines = [self.ev(a) for a in t.args]
        if self.env.bracket is not None:
            return self.env.bracket(lines)
        return self.product(lines)

    def op_sum(self, t: Term) -> Any:
        var, lo, hi, body = t.args
        self.cover(var)
        a, b = self.ev(lo), self.ev(hi)
        if not (isinstance(a, sp.Integer) and isinstance(b, sp.Integer)) or b - a + 1 > LIMITS["sum_terms"]:
            raise EvaluationError(f"a sum over {a}..{b}: the bounds must be integers, at most 64 terms apart")
        terms = []
        for v in range(int(a), int(b) + 1):
            inner = _Eval(self.env.with_(indices={var.value: v}))
            inner.env.covered = self.env.covered
            terms.append(inner.ev(body))
        out = terms[0]
        for x in terms[1:]:
            out = out + x
        return out

    def op_at(self, t: Term) -> Any:
        for n in walk(t.args[1]):
            self.cover(n)
        return self.ev(t.args[0])

    def op_entry(self, t: Term) -> Any:
        m = self.ev(t.args[0])
        if not _is_matrix(m):
            raise EvaluationError("an entry of something that is not a matrix")
        i, j = t.value
        return m[i, j]

    def op_dots(self, t: Term) -> Any:
        raise EvaluationError("an ellipsis outside a product")


def _what(t: Term) -> str:
    try:
        return key(t)
    except EvaluationError:
        return f"a {t.op}"
