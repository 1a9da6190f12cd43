"""The parser's walk over the tokens of one formula: the position, the limits on depth and terms, the layout of
an ``aligned`` display (``&``, row breaks), and the small helpers that build and inspect terms."""

from __future__ import annotations

from collections.abc import Iterable

import sympy as sp

from derivations.core.terms import Term

from .lexer import _RELATIONS, LIMITS, TexError, Token


class _Cursor:
    def __init__(self, toks: list[Token], src: str) -> None:
        self.t = toks
        self.k = 0
        self.src = src
        self.depth = 0
        self.nodes = 0
        #: where the parser is: "top" (a row break is a row of the layout), "group" (inside ( ), [ ], { }: row
        #: breaks and & are layout), "env" (directly inside a matrix: they separate rows and cells)
        self.ctx: list[str] = ["top"]
        #: the source extent (start, end) of each member of the display, by the member's id
        self.extents: dict[int, tuple[int, int]] = {}

    # --- helpers ------------------------------------------------------------------------------------
    def peek(self, off: int = 0) -> Token | None:
        j = self.k + off
        return self.t[j] if j < len(self.t) else None

    def at(self, kind: str, text: str | None = None) -> bool:
        tok = self.peek()
        return tok is not None and tok.kind == kind and (text is None or tok.text == text)

    def take(self) -> Token:
        tok = self.peek()
        if tok is None:
            raise TexError("the formula ends too early", len(self.src))
        self.k += 1
        return tok

    def expect(self, kind: str, text: str) -> Token:
        tok = self.peek()
        if tok is None or tok.kind != kind or tok.text != text:
            where = tok.pos if tok else len(self.src)
            found = f"{tok.text!r}" if tok else "the end"
            raise TexError(f"expected {text!r}, found {found}", where)
        return self.take()

    def node(self, op: str, args: Iterable[Term] = (), value: object = None, tok: Token | None = None) -> Term:
        self.nodes += 1
        if self.nodes > LIMITS["nodes"]:
            raise TexError(f"too large to read: more than {LIMITS['nodes']:,} terms")
        span = (tok.pos, tok.end) if tok is not None else None
        return Term(op, tuple(args), value, span)

    def enter(self, pos: int) -> None:
        self.depth += 1
        if self.depth > LIMITS["depth"]:
            raise TexError(f"too deeply nested (more than {LIMITS['depth']} levels)", pos)

    def leave(self) -> None:
        self.depth -= 1

    def error(self, msg: str) -> TexError:
        tok = self.peek()
        return TexError(msg, tok.pos if tok else len(self.src))

    # --- layout -----------------------------------------------------------------------------------------
    def push(self, ctx: str) -> None:
        self.ctx.append(ctx)

    def pop(self) -> None:
        self.ctx.pop()

    def is_row_break(self) -> bool:
        return self.ctx[-1] == "top" and self.at("cmd", "\\")

    def skip_layout(self) -> None:
        where = self.ctx[-1]
        while True:
            tok = self.peek()
            if tok is None or where == "env":
                return
            layout = (
                tok.kind == "char" and tok.text == "&" or tok.kind == "env" and tok.text[1:] in ("aligned", "split")
            )
            if where == "group" and tok.kind == "cmd" and tok.text == "\\":
                layout = True
            if not layout:
                return
            self.take()

    def row_info(self, j: int) -> tuple[bool, bool]:
        """For the row starting at token j: (starts with a relation, has a relation before the next row)."""
        depth, first, has = 0, None, False
        while j < len(self.t):
            tok = self.t[j]
            if tok.kind == "char" and tok.text == "&" or tok.kind == "env" and tok.text[1:] in ("aligned", "split"):
                j += 1
                continue
            if depth == 0 and tok.kind == "cmd" and tok.text == "\\":
                break
            rel = self.is_relation_token(tok)
            if first is None:
                first = rel
            if depth == 0 and rel:
                has = True
            if tok.kind == "char" and tok.text in "([{" or tok.kind == "cmd" and tok.text == "{":
                depth += 1
            elif tok.kind == "char" and tok.text in ")]}" or tok.kind == "cmd" and tok.text == "}":
                depth -= 1
            elif tok.kind == "env" and tok.text[1:] not in ("aligned", "split"):
                depth += 1 if tok.text[0] == "+" else -1
            j += 1
        return bool(first), has

    @staticmethod
    def is_relation_token(tok: Token) -> bool:
        return (tok.kind == "char" and tok.text == "=") or (
            tok.kind == "cmd" and (tok.text in _RELATIONS or tok.text == "xrightarrow")
        )

    def only_layout_after(self, j: int) -> bool:
        for tok in self.t[j:]:
            if tok.kind == "char" and tok.text in "&," or tok.kind == "env" and tok.text[1:] in ("aligned", "split"):
                continue
            if tok.kind == "cmd" and tok.text == "\\":
                continue
            return False
        return True


def _plain(sub: Term) -> Term:
    r"""A subscript letter in bold reads as the letter: ``\mathbf{R}_{\mathbf{n}}`` is ``\mathbf{R}_n``."""
    if sub.op == "name" and not sub.args and not sub.value[1] and len(sub.value[0]) == 1:
        return Term("sym", (), sub.value[0], sub.span)
    return sub


def tok_span(tok: Token) -> tuple[int, int]:
    return (tok.pos, tok.end)


def _walk(t: Term) -> Iterable[Term]:
    stack = [t]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(n.args)


def _number(text: str, pos: int) -> sp.Rational:
    """A printed number, exactly: 0.5 is 1/2, 3.5 is 7/2."""
    if "." in text:
        whole, frac = text.split(".")
        return sp.Rational(int(whole + frac), 10 ** len(frac))
    return sp.Integer(int(text))
