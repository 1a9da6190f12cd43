"""The grammar of one expression: sums of slash terms, products, functions, scripts, atoms and matrices."""

from __future__ import annotations

from derivations.core.terms import Term

from .cursor import _Cursor, _number, _plain, _walk, tok_span
from .lexer import _ACCENTS, _BOLD, _DOTS, _FRAC, _FUNCTIONS, _GREEK, LIMITS, TexError, Token

_STOP_CHARS = {"+", "-", "=", ",", ")", "]", "}", "&", "/", "|"}


class _Expressions(_Cursor):
    def expression(self, stop: set[str] | None = None) -> Term:
        """A sum of slash terms; stops at a relation, a comma, a closing delimiter, a row break, ``stop``."""
        head = self.peek()
        self.enter(head.pos if head is not None else 0)
        terms: list[Term] = []
        sign: Token | None = None
        first = True
        while True:
            self.skip_layout()
            tok = self.peek()
            if tok is None:
                break
            if stop and tok.kind == "char" and tok.text in stop:
                break
            if tok.kind == "char" and tok.text in "+-" or tok.kind == "cmd" and tok.text in ("pm", "mp"):
                sign = self.take()
                if self.peek() is None:
                    raise TexError("the formula ends after a sign", len(self.src))
            elif not first:
                break
            term = self.slash_term()
            if sign is not None:
                op = {"+": None, "-": "neg", "pm": "pm", "mp": "mp"}[sign.text]
                if op == "mp":
                    raise TexError("\\mp is not read", sign.pos)
                if op is not None:
                    term = self.node(op, (term,), None, sign)
                sign = None
            terms.append(term)
            first = False
            self.skip_layout()
            tok = self.peek()
            if tok is None or not (tok.kind == "char" and tok.text in "+-" or tok.kind == "cmd" and tok.text == "pm"):
                break
        self.leave()
        if not terms:
            raise self.error("expected a formula")
        return terms[0] if len(terms) == 1 else Term("add", tuple(terms))

    def slash_term(self) -> Term:
        t = self.product()
        while self.at("char", "/"):
            tok = self.take()
            t = self.node("div", (t, self.product()), None, tok)
        return t

    def product_stops(self, tok: Token | None) -> bool:
        if tok is None:
            return True
        if tok.kind == "char" and tok.text in _STOP_CHARS:
            return True
        if tok.kind == "char" and tok.text == "." and self.only_layout_after(self.k + 1):
            return True
        if self.is_relation_token(tok) or tok.kind == "word":
            return True
        if tok.kind == "cmd" and tok.text in ("\\", "}", "pm", "mp", "rightarrow", "to", "Big", "Bigg", "big", "bigg"):
            return True
        if tok.kind == "env" and tok.text[0] == "-":
            return True
        return tok.kind == "env" and tok.text[1:] in ("aligned", "split")

    def product(self) -> Term:
        """Factors by juxtaposition; ``\\cdot`` splits the product into groups (kept: Tables I and II write
        each factorization as ``left \\cdot right``), ``\\times`` makes a cross product of its neighbours."""
        groups: list[list[Term]] = [[]]
        while True:
            self.skip_layout()
            tok = self.peek()
            if self.product_stops(tok):
                break
            assert tok is not None
            factors = groups[-1]
            if tok.kind == "cmd" and tok.text == "cdot":
                self.take()
                if not factors or self.product_stops(self.peek()):
                    raise TexError("\\cdot needs a factor on each side", tok.pos)
                groups.append([])
                continue
            if tok.kind == "cmd" and tok.text == "times":
                self.take()
                if not factors:
                    raise TexError("\\times needs a factor on each side", tok.pos)
                right = self.unary()
                left = factors.pop()
                factors.append(self.node("cross", (left, right), None, tok))
                continue
            factors.append(self.unary())
        if not groups[0]:
            raise self.error("expected a formula")
        terms = [g[0] if len(g) == 1 else Term("mul", tuple(g)) for g in groups]
        return terms[0] if len(terms) == 1 else Term("mul", tuple(terms), "cdot")

    def unary(self) -> Term:
        tok = self.peek()
        assert tok is not None
        if tok.kind == "cmd" and tok.text == "sum":
            return self.summation()
        if tok.kind == "cmd" and tok.text in _FUNCTIONS:
            return self.function()
        return self.postfix(self.atom())

    def summation(self) -> Term:
        tok = self.take()
        self.expect("char", "_")
        self.expect("char", "{")
        self.push("group")
        var_tok = self.take()
        if var_tok.kind != "letter":
            raise TexError("a sum runs over a letter", var_tok.pos)
        var = self.node("sym", (), var_tok.text, var_tok)
        self.expect("char", "=")
        lo = self.expression(stop={"}"})
        self.pop()
        self.expect("char", "}")
        self.expect("char", "^")
        hi = self.script_argument()
        self.enter(tok.pos)
        body = self.product()
        self.leave()
        return self.node("sum", (var, lo, hi, body), None, tok)

    def function(self) -> Term:
        tok = self.take()
        power = None
        if self.at("char", "^"):
            self.take()
            power = self.script_argument()
        self.enter(tok.pos)
        if self.at("char", "(") or self.at("char", "["):
            arg = self.postfix(self.atom())
        else:
            run: list[Term] = []
            while True:
                nxt = self.peek()
                if self.product_stops(nxt) or nxt is None:
                    break
                if nxt.kind == "cmd" and nxt.text in _FUNCTIONS | {"cdot", "times", "sum"}:
                    break
                run.append(self.postfix(self.atom()))
            if not run:
                raise TexError(f"\\{tok.text} without an argument", tok.pos)
            arg = run[0] if len(run) == 1 else Term("mul", tuple(run))
        self.leave()
        out = self.node("fn", (arg,), tok.text, tok)
        return self.node("pow", (out, power)) if power is not None else out

    def postfix(self, base: Term) -> Term:
        while True:
            tok = self.peek()
            if tok is None:
                return base
            if tok.kind == "char" and tok.text == "_":
                self.take()
                if base.op not in ("sym", "name") or base.args:
                    raise TexError("a subscript on something that is not a name", tok.pos)
                subs = tuple(_plain(x) for x in self.subscripts())
                base = Term(base.op, subs, base.value, base.span)
                continue
            if tok.kind == "char" and tok.text == "^":
                self.take()
                base = self.superscript(base, tok)
                continue
            if tok.kind == "char" and tok.text == "'":
                self.take()
                if base.op != "sym" or base.args:
                    raise TexError("a prime on something that is not a letter", tok.pos)
                base = Term("sym", (), base.value + "'", base.span)
                continue
            return base

    def subscripts(self) -> tuple[Term, ...]:
        if self.at("char", "{"):
            self.take()
            self.push("group")
            subs = [self.expression(stop={",", "}"})]
            while self.at("char", ","):
                self.take()
                subs.append(self.expression(stop={",", "}"}))
            self.pop()
            self.expect("char", "}")
            return tuple(subs)
        return (self.single_token_atom(),)

    def script_argument(self) -> Term:
        if self.at("char", "{"):
            tok = self.take()
            self.push("group")
            self.enter(tok.pos)
            e = self.expression(stop={"}"})
            self.leave()
            self.pop()
            self.expect("char", "}")
            return e
        return self.single_token_atom()

    def single_token_atom(self) -> Term:
        tok = self.peek()
        if tok is None:
            raise TexError("a script without an argument", len(self.src))
        if tok.kind == "num":
            self.take()
            if len(tok.text) > 1 and "." not in tok.text:  # TeX takes one digit: x^23 is x^2 3
                self.t.insert(self.k, Token("num", tok.text[1:], tok.pos + 1, tok.end))
                tok = Token("num", tok.text[0], tok.pos, tok.pos + 1)
            return self.node("num", (), _number(tok.text, tok.pos), tok)
        if tok.kind == "letter":
            self.take()
            return self.node("sym", (), tok.text, tok)
        if tok.kind == "cmd" and (tok.text in _GREEK or tok.text in ("infty", "pi") or tok.text in _BOLD):
            return self.atom()
        raise TexError("a script takes one token or a group in braces", tok.pos)

    def superscript(self, base: Term, tok: Token) -> Term:
        arg = self.script_argument()
        if base.op == "name" and arg.op == "sym" and not arg.args and arg.value in ("L", "R") and not base.value[1]:
            return Term("name", base.args, (base.value[0], arg.value), base.span)
        if arg.op == "sym" and not arg.args and arg.value == "T":
            return self.node("T", (base,), None, tok)
        if arg.op == "neg" and arg.args[0].op == "num" and arg.args[0].value == 1:
            return self.node("inv", (base,), None, tok)
        for n in _walk(arg):
            if n.op == "num" and abs(n.value) > LIMITS["exponent"]:
                raise TexError(f"the exponent {n.value} is too large (at most {LIMITS['exponent']})", tok.pos)
        return self.node("pow", (base, arg), None, tok)

    def group_required(self, what: str) -> Term:
        if not self.at("char", "{"):
            raise self.error(f"{what} must be in braces")
        tok = self.take()
        self.push("group")
        self.enter(tok.pos)
        if self.at("char", "}"):
            raise TexError(f"{what} is empty", tok.pos)
        if self.peek_relation_inside():
            left = self.expression(stop={"}"})
            arrow = self.take()
            if not (arrow.kind == "cmd" and arrow.text in ("rightarrow", "to")):
                raise TexError("expected \\rightarrow in the condition", arrow.pos)
            right = self.expression(stop={"}"})
            e = self.node("rel", (left, right), "to", arrow)
        else:
            e = self.expression(stop={"}"})
        self.leave()
        self.pop()
        self.expect("char", "}")
        return e

    def peek_relation_inside(self) -> bool:
        depth = 0
        for tok in self.t[self.k :]:
            if tok.kind == "char" and tok.text == "{":
                depth += 1
            elif tok.kind == "char" and tok.text == "}":
                if depth == 0:
                    return False
                depth -= 1
            elif depth == 0 and tok.kind == "cmd" and tok.text in ("rightarrow", "to"):
                return True
        return False

    # --- atoms ------------------------------------------------------------------------------------------
    def atom(self) -> Term:
        tok = self.peek()
        if tok is None:
            raise TexError("expected a formula, found the end", len(self.src))
        self.enter(tok.pos)
        try:
            return self._atom(tok)
        finally:
            self.leave()

    def _atom(self, tok: Token) -> Term:
        if tok.kind == "num":
            self.take()
            return self.node("num", (), _number(tok.text, tok.pos), tok)
        if tok.kind == "letter":
            self.take()
            return self.node("sym", (), tok.text, tok)
        if tok.kind == "char" and tok.text in "([":
            return self.paren_group()
        if tok.kind == "char" and tok.text == "{":
            self.take()
            self.push("group")
            e = self.expression(stop={"}"})
            self.pop()
            self.expect("char", "}")
            return e
        if tok.kind == "env":
            return self.environment()
        if tok.kind != "cmd":
            raise TexError(f"unexpected {tok.text!r}", tok.pos)
        name = tok.text
        if name in _GREEK:
            self.take()
            return self.node("sym", (), name, tok)
        if name in ("varepsilon", "epsilon"):
            self.take()
            return self.node("eps", (), None, tok)
        if name in ("pi", "infty"):
            self.take()
            return self.node("const", (), "pi" if name == "pi" else "oo", tok)
        if name == "ell":
            self.take()
            return self.node("sym", (), "l", tok)
        if name in _BOLD:
            return self.bold()
        if name == "mathcal":
            self.take()
            letter = self.braced_letter()
            return self.node("name", (), ("cal" + letter.text, ""), tok)
        if name in _ACCENTS:
            return self.accent()
        if name in _FRAC:
            self.take()
            num = self.script_argument()
            den = self.script_argument()
            return self.node("div", (num, den), "frac", tok)
        if name == "sqrt":
            self.take()
            if self.at("char", "["):
                raise TexError("only square roots are read (\\sqrt[n] is not)", tok.pos)
            return self.node("sqrt", (self.script_argument(),), None, tok)
        if name in _DOTS:
            self.take()
            return self.node("dots", (), None, tok)
        if name == "{":
            raise TexError("\\{ is not in the paper's notation", tok.pos)
        raise TexError(f"unexpected \\{name}", tok.pos)

    def braced_letter(self) -> Token:
        self.expect("char", "{")
        letter = self.take()
        if letter.kind not in ("letter", "num") or len(letter.text) != 1:
            raise TexError("a single letter is expected here", letter.pos)
        self.expect("char", "}")
        return letter

    def bold(self) -> Term:
        tok = self.take()
        letter = self.braced_letter()
        return self.node("name", (), (letter.text, ""), tok)

    def accent(self) -> Term:
        tok = self.take()
        mark = _ACCENTS[tok.text]
        self.expect("char", "{")
        self.push("group")
        inner = self.atom()
        if self.at("char", "_") and inner.op in ("sym", "name"):  # \hat{n_x}
            self.take()
            inner = Term(inner.op, self.subscripts(), inner.value, inner.span)
        self.pop()
        self.expect("char", "}")
        if inner.op == "sym":
            return Term("sym", inner.args, inner.value + ("hat" if mark == "hat" else mark), tok_span(tok))
        if inner.op == "name":
            base, sup = inner.value
            return Term("name", inner.args, (base + ("hat" if mark == "hat" else mark), sup), tok_span(tok))
        raise TexError(f"\\{tok.text} on something that is not a letter", tok.pos)

    def paren_group(self) -> Term:
        tok = self.take()
        close = ")" if tok.text == "(" else "]"
        self.push("group")
        items = [self.expression(stop={",", close})]
        while self.at("char", ","):
            self.take()
            items.append(self.expression(stop={",", close}))
        self.pop()
        if not self.at("char", close):
            raise self.error(f"expected {close!r} to close the {tok.text!r} at column {tok.pos + 1}")
        self.take()
        if len(items) > 1:
            if len(items) > LIMITS["matrix_side"]:
                raise TexError(f"a tuple of {len(items)} entries (at most {LIMITS['matrix_side']})", tok.pos)
            return self.node("tuple", items, None, tok)
        return self.node("paren", items, tok.text, tok)

    def environment(self) -> Term:
        tok = self.take()
        env = tok.text[1:]
        if tok.text[0] == "-":
            raise TexError(f"\\end{{{env}}} without its \\begin", tok.pos)
        if env in ("aligned", "split"):
            raise TexError("an aligned layout inside a formula", tok.pos)
        self.push("env")
        rows: list[list[Term]] = [[]]
        while True:
            nxt = self.peek()
            if nxt is None:
                raise TexError(f"\\begin{{{env}}} is not closed", tok.pos)
            if nxt.kind == "env" and nxt.text == "-" + env:
                self.take()
                break
            if nxt.kind == "cmd" and nxt.text == "\\":
                self.take()
                rows.append([])
                continue
            if nxt.kind == "char" and nxt.text == "&":
                self.take()
                if not rows[-1]:
                    raise TexError("an empty cell", nxt.pos)
                rows[-1].append(Term("sep"))
                continue
            cell = self.expression(stop={"&"})
            if rows[-1] and rows[-1][-1].op != "sep":
                raise TexError("two formulas in one cell", nxt.pos)
            rows[-1].append(cell)
        self.pop()
        table = [[c for c in r if c.op != "sep"] for r in rows]
        table = [r for r in table if r]
        if not table:
            raise TexError(f"an empty {env}", tok.pos)
        side = max(len(table), max(len(r) for r in table))
        if side > LIMITS["matrix_side"]:
            raise TexError(
                f"too large to read: a {len(table)} x {max(len(r) for r in table)} matrix "
                f"(at most {LIMITS['matrix_side']} x {LIMITS['matrix_side']})",
                tok.pos,
            )
        if env == "bmatrix":
            if any(len(r) != 1 for r in table):
                raise TexError("a bracket of the paper holds one formula a line", tok.pos)
            return self.node("bracket", [r[0] for r in table], None, tok)
        if len({len(r) for r in table}) != 1:
            raise TexError("the rows of the matrix have different lengths", tok.pos)
        return self.node("matrix", [Term("row", tuple(r)) for r in table], "pmatrix", tok)
