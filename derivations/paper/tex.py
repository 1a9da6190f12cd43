r"""The reader of the paper's LaTeX: a grammar of the subset the paper uses, from tokens to :class:`Term` s.

Nothing read is ever evaluated as code: the tokenizer knows a fixed set of commands, the parser builds terms from
its own tokens, and anything outside the grammar is refused with :class:`TexError` naming the problem and its
column.  The same terms are printed back by :func:`latex` (so every output is printed from parsed objects, never
copied from the manuscript).

The grammar, in short: a display is statements separated by ``,`` or ``\text{and}``; a statement is members
joined by relations (``=``, ``\simeq``, ``\iff``, ``\parallel``, ``\xrightarrow[..]{..}``); in an ``aligned``
layout ``&`` is ignored and a row break ``\\`` either continues the chain (the next row starts with a relation),
starts a statement (the next row has a left-hand side and a relation of its own), or continues the expression.
A member is a sum of products; ``a/2\delta`` is a / (2 delta) (a slash divides whole products); a function
written without parentheses takes the atoms that follow it up to the next operator, ``\cdot`` or function (``\cos
a \sin b`` is cos(a) sin(b)), as TeX readers do.  Notation variants read alike: ``\mathbf``, ``\boldsymbol`` and
``\bm``; ``\frac``, ``\tfrac``, ``\dfrac``; ``\tilde``, ``\widetilde``; ``\phi``, ``\varphi``; ``\left``/``\right``
and the spacing commands are dropped.

>>> t = parse(r"\mathbf{R}^L = l_0 \mathbf{I} + l_1 \mathbf{A}_1")
>>> [m.op for m in t.args[0].args]
['name', 'add']
>>> latex(parse(r"\cos a \sin b"))
'\\cos a \\sin b'
>>> [f.op for f in parse(r"2\sin a\cos a").args[0].args[0].args]
['num', 'fn', 'fn']
>>> parse(r"\input{x}")
Traceback (most recent call last):
...
derivations.paper.tex.TexError: column 1: \input is not a command of the paper's notation
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

import sympy as sp

from derivations.core.terms import Term, flatten

__all__ = ["TexError", "parse", "parse_expression", "latex", "LIMITS", "tokens", "Token"]


class TexError(ValueError):
    """A printed formula outside the grammar, or beyond a limit; the message names the column."""

    def __init__(self, message: str, offset: int | None = None) -> None:
        self.offset = offset
        super().__init__(f"column {offset + 1}: {message}" if offset is not None else message)


#: What one printed formula may hold: characters, tokens, nesting depth, terms, matrix side, digits, exponent.
LIMITS = {
    "length": 60_000,
    "tokens": 20_000,
    "depth": 64,
    "nodes": 20_000,
    "matrix_side": 12,
    "digits": 30,
    "exponent": 64,
}

_GREEK = {
    "alpha", "beta", "gamma", "delta", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu", "nu", "xi",
    "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi",
    "Sigma", "Phi", "Psi", "Omega",
}  # fmt: skip
_VARIANT = {"varphi": "phi", "vartheta": "theta", "varrho": "rho", "varsigma": "sigma"}
_FUNCTIONS = {"cos", "sin", "tan", "det"}
_BOLD = {"mathbf", "boldsymbol", "bm", "mathbfit", "pmb"}
_FRAC = {"frac", "tfrac", "dfrac", "cfrac"}
_ACCENTS = {"hat": "hat", "widehat": "hat", "tilde": "~", "widetilde": "~", "bar": "bar", "overline": "bar"}
_SPACES = {",", ";", ":", "!", " ", "quad", "qquad", "enspace", "thinspace", "medspace", "thickspace"}
_SIZES = {"left", "right", "big", "Big", "bigg", "Bigg", "bigl", "bigr", "Bigl", "Bigr", "biggl", "biggr"}
_SIZES |= {"Biggl", "Biggr", "middle"}
_RELATIONS = {"=": "=", "simeq": "~=", "approx": "~=", "iff": "<=>", "Leftrightarrow": "<=>"}
_RELATIONS |= {"Longleftrightarrow": "<=>", "parallel": "||"}
_DOTS = {"cdots", "ldots", "dots", "dotsb", "dotsm"}
_ENVS = {"pmatrix", "bmatrix", "matrix", "aligned", "split"}
_WORDS = {"and", "where", "with", "or"}
_TOKEN = re.compile(
    r"(?P<ws>\s+)|(?P<cmd>\\(?:[A-Za-z]+|[^A-Za-z]))|(?P<num>\d+(?:\.\d+)?)|(?P<letter>[A-Za-z])"
    r"|(?P<char>[-+=/^_()\[\]{}&,.|'*<>:;!])"
)


@dataclass(frozen=True)
class Token:
    kind: str  # cmd (name without the backslash), num, letter, char, env (\begin{x}: text "+x"; \end{x}: "-x"), word
    text: str
    pos: int
    end: int = -1  # the offset after the token in the source


def tokens(src: str) -> list[Token]:
    r"""The tokens of a printed formula; TexError on a character or command outside the notation.

    >>> [t.text for t in tokens(r"\mathbf{A}_1^2")]
    ['mathbf', '{', 'A', '}', '_', '1', '^', '2']
    >>> tokens("a ^^5c b")
    Traceback (most recent call last):
    ...
    derivations.paper.tex.TexError: column 3: ^^ (a TeX character code) is not in the paper's notation
    """
    if len(src) > LIMITS["length"]:
        raise TexError(f"too long to read: {len(src):,} characters (at most {LIMITS['length']:,})")
    out: list[Token] = []
    pos, n = 0, len(src)
    sized: int | None = None
    while pos < n:
        m = _TOKEN.match(src, pos)
        if m is None:
            raise TexError(f"the character {src[pos]!r} is not in the paper's notation", pos)
        kind = m.lastgroup
        text = m.group(0)
        if kind == "ws":
            pos = m.end()
            continue
        if kind == "cmd":
            name = text[1:]
            if name in ("begin", "end"):
                e = re.compile(r"\s*\{([A-Za-z]+\*?)\}").match(src, m.end())
                if e is None:
                    raise TexError(f"\\{name} without an environment name", pos)
                env = e.group(1)
                if env not in _ENVS:
                    raise TexError(f"the environment {env} is not in the paper's notation", pos)
                out.append(Token("env", ("+" if name == "begin" else "-") + env, pos, e.end()))
                pos = e.end()
                continue
            if name == "text" or name == "mathrm" or name == "textrm":
                e = re.compile(r"\s*\{\s*([A-Za-z ]*?)\s*\}").match(src, m.end())
                if e is None or e.group(1) not in _WORDS:
                    raise TexError(f"\\{name} holds only the words {', '.join(sorted(_WORDS))} here", pos)
                out.append(Token("word", e.group(1), pos, e.end()))
                pos = e.end()
                continue
            if name in _SPACES:
                pos = m.end()
                continue
            if name in _SIZES and not _size_bar(src, m.end()):
                sized = pos if sized is None else sized  # \left( is one token with its delimiter
                pos = m.end()
                continue
            name = _VARIANT.get(name, name)
            known = (
                name in _GREEK or name in _FUNCTIONS or name in _BOLD or name in _FRAC or name in _ACCENTS
                or name in _RELATIONS or name in _DOTS
                or name in {"sqrt", "mathcal", "varepsilon", "epsilon", "pi", "infty", "cdot", "times", "pm", "mp",
                            "xrightarrow", "rightarrow", "to", "sum", "\\", "{", "}", "|", "Big", "Bigg", "big",
                            "bigg", "ell"}
            )  # fmt: skip
            if not known:
                raise TexError(f"\\{name} is not a command of the paper's notation", pos)
            out.append(Token("cmd", name, pos, m.end()))
        elif kind == "num":
            digits = text.replace(".", "")
            if len(digits) > LIMITS["digits"]:
                raise TexError(f"a number of {len(digits)} digits (at most {LIMITS['digits']})", pos)
            out.append(Token("num", text, pos, m.end()))
        elif kind == "char" and text == "^" and src.startswith("^^", pos):
            raise TexError("^^ (a TeX character code) is not in the paper's notation", pos)
        else:
            out.append(Token(kind, text, pos, m.end()))  # type: ignore[arg-type]
        if sized is not None:
            last = out[-1]
            out[-1] = Token(last.kind, last.text, sized, last.end)
            sized = None
        if len(out) > LIMITS["tokens"]:
            raise TexError(f"too large to read: more than {LIMITS['tokens']:,} tokens")
        pos = m.end()
    return out


def _size_bar(src: str, at: int) -> bool:
    r"""A size command before ``|`` or ``_`` is the bar of an evaluation (``\Big|_{\delta \to \infty}``)."""
    rest = src[at : at + 8].lstrip()
    return rest.startswith("|") or rest.startswith("_")


_STOP_CHARS = {"+", "-", "=", ",", ")", "]", "}", "&", "/", "|"}


class _Parser:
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

    # --- display ----------------------------------------------------------------------------------------
    def display(self) -> Term:
        statements: list[Term] = []
        members: list[Term] = []
        rels: list[Term] = []
        pending_rel = False

        def close() -> None:
            nonlocal members, rels, pending_rel
            if members:
                statements.append(Term("chain", tuple(members), tuple(rels)))
            elif rels:
                raise self.error("a relation with nothing on either side")
            members, rels, pending_rel = [], [], False

        while True:
            self.skip_layout()
            tok = self.peek()
            if tok is None:
                break
            if self.is_row_break():
                self.take()
                self.skip_layout()
                nxt = self.peek()
                if nxt is None:
                    break
                starts_rel, has_rel = self.row_info(self.k)
                if members and not pending_rel and not starts_rel and has_rel:
                    close()  # the row has a left-hand side and a relation of its own: a new statement
                elif members and not pending_rel and not starts_rel:
                    members[-1] = self.continue_member(members[-1])
                continue
            if tok.kind == "char" and tok.text == "," or tok.kind == "word":
                self.take()
                close()
                continue
            if tok.kind == "char" and tok.text == "." and self.only_layout_after(self.k + 1):
                self.take()
                continue
            if self.is_relation_token(tok):
                rel = self.relation()
                if pending_rel:
                    if rel.value == "=" and rels[-1].value == "=":
                        continue  # "&= \\ &=": the extraction's empty member between two equals signs
                    raise TexError("two relations with nothing between them", tok.pos)
                if not members:
                    raise TexError("a relation with no left-hand side", tok.pos)
                rels.append(rel)
                pending_rel = True
                continue
            if members and not pending_rel:
                raise self.error("two formulas with no relation or comma between them")
            members.append(self.member())
            pending_rel = False
        if pending_rel:
            raise TexError("the formula ends with a relation", len(self.src))
        close()
        if not statements:
            raise TexError("an empty formula")
        return Term("display", tuple(statements))

    def only_layout_after(self, j: int) -> bool:
        for tok in self.t[j:]:
            if tok.kind == "char" and tok.text in "&," or tok.kind == "env" and tok.text[1:] in ("aligned", "split"):
                continue
            if tok.kind == "cmd" and tok.text == "\\":
                continue
            return False
        return True

    def relation(self) -> Term:
        tok = self.take()
        if tok.kind == "char":
            return self.node("rel", (), "=", tok)
        if tok.text == "xrightarrow":
            below: tuple[Term, ...] = ()
            if self.at("char", "["):
                self.take()
                self.push("group")
                below = (self.expression(stop={"]"}),)
                self.pop()
                self.expect("char", "]")
            above = self.group_required("the label of the arrow")
            return self.node("rel", (above, *below), "->", tok)
        return self.node("rel", (), _RELATIONS[tok.text], tok)

    def member(self) -> Term:
        first = self.k
        e = self._member()
        self.extents[id(e)] = (self.t[first].pos, self.t[self.k - 1].end)
        return e

    def _member(self) -> Term:
        e = self.expression()
        while self.at("cmd", "Big") or self.at("cmd", "Bigg") or self.at("cmd", "big") or self.at("cmd", "bigg"):
            bar = self.take()
            if self.at("char", "|"):
                self.take()
            self.expect("char", "_")
            cond = self.group_required("the condition of the evaluation")
            e = self.node("at", (e, cond), None, bar)
        return e

    def continue_member(self, last: Term) -> Term:
        """The row continues the expression of the previous one: a sum (it starts with + or -) or a product
        (its first term multiplies the last term of the previous row: a line break is only layout)."""
        signed = self.at("char", "+") or self.at("char", "-") or self.at("cmd", "pm")
        rest = self.expression()
        last_terms = list(last.args if last.op == "add" else (last,))
        rest_terms = list(rest.args if rest.op == "add" else (rest,))
        if not signed:
            head = last_terms.pop()
            first = rest_terms.pop(0)
            last_terms.append(Term("mul", (*flatten("mul", head), *flatten("mul", first))))
        terms = last_terms + rest_terms
        return terms[0] if len(terms) == 1 else Term("add", tuple(terms))

    # --- expressions --------------------------------------------------------------------------------------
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


def parse(src: str) -> Term:
    r"""A printed display or inline formula (without its ``$`` and equation tag) as a ``display`` term.

    >>> t = parse(r"\mathbf{A}_1^2 = \mathbf{A}_2^2 = -\mathbf{I},")
    >>> len(t.args), len(t.args[0].args)
    (1, 3)
    """
    return parse_with_extents(src)[0]


def parse_with_extents(src: str) -> tuple[Term, dict[int, tuple[int, int]]]:
    """The display and the source extent (start, end) of each of its members, keyed by the member's ``id``."""
    if not isinstance(src, str):
        raise TypeError(f"parse takes the formula's text, got {type(src).__name__}")
    p = _Parser(tokens(src), src)
    return p.display(), p.extents


def parse_expression(src: str) -> Term:
    r"""One expression (no relation, no comma), e.g. a table cell.

    >>> latex(parse_expression(r"-\mathbf{A}_3"))
    '-\\mathbf{A}_3'
    """
    d = parse(src)
    if len(d.args) != 1 or len(d.args[0].args) != 1:
        raise TexError("expected one formula, found a relation or a list")
    return d.args[0].args[0]


# --- printing ---------------------------------------------------------------------------------------------

_PREC = {"add": 1, "pm": 1, "neg": 1, "div": 2, "mul": 3, "cross": 3, "sum": 3, "fn": 4, "pow": 5, "T": 5, "inv": 5}


def _script(t: Term) -> str:
    s = latex(t)
    return s if len(s) == 1 and s.isalnum() else "{" + s + "}"


def _base_tex(base: str) -> str:
    if base in _GREEK:
        return "\\" + base
    return base


def _name_tex(base: str) -> str:
    if base.startswith("cal"):
        return "\\mathcal{" + base[3:] + "}"
    tildes = len(base) - len(base.rstrip("~"))
    core = base.rstrip("~")
    hat = core.endswith("hat") and len(core) > 3
    if hat:
        core = core[:-3]
    out = "\\mathbf{" + core + "}"
    if hat:
        out = "\\hat{" + out + "}"
    for _ in range(tildes):
        out = "\\tilde{" + out + "}"
    return out


def _sym_tex(base: str) -> str:
    prime = base.endswith("'")
    core = base.rstrip("'")
    for mark, cmd in (("hat", "\\hat"), ("~", "\\tilde"), ("bar", "\\bar")):
        if core.endswith(mark) and len(core) > len(mark):
            return cmd + "{" + _sym_tex(core[: -len(mark)]) + "}" + ("'" if prime else "")
    return _base_tex(core) + ("'" if prime else "")


def latex(t: Term) -> str:
    r"""The LaTeX of a term, printed from the term (never from the text it was read from).

    >>> latex(parse(r"\frac{1}{\sqrt{t^2 + 1}} (\mathbf{I} + t\mathbf{A}_1) \quad"))
    '\\frac{1}{\\sqrt{t^2 + 1}} (\\mathbf{I} + t \\mathbf{A}_1)'
    >>> latex(parse(r"\mathbf{T}_{\mathbf{x}}(4) \mathbf{R}_y\left(\frac{\pi}{2}\right)"))
    '\\mathbf{T}_x(4) \\mathbf{R}_y\\left(\\frac{\\pi}{2}\\right)'
    """
    op = t.op
    if op == "display":
        return ", ".join(latex(s) for s in t.args)
    if op == "chain":
        out = latex(t.args[0])
        for rel, m in zip(t.value, t.args[1:]):
            out += " " + _rel_tex(rel) + " " + latex(m)
        return out
    if op == "rel":
        return _rel_tex(t)
    if op == "num":
        v = t.value
        if v.is_Integer:
            return str(v)
        for digits in range(1, 13):  # a decimal fraction is printed as the paper prints it: 0.5, 3.5, 0.5204
            if 10**digits % v.q == 0:
                whole, frac = divmod(abs(v.p) * (10**digits // v.q), 10**digits)
                return ("-" if v < 0 else "") + f"{whole}.{str(frac).rjust(digits, '0')}"
        return f"\\frac{{{v.p}}}{{{v.q}}}" if v > 0 else f"-\\frac{{{-v.p}}}{{{v.q}}}"
    if op == "const":
        return "\\pi" if t.value == "pi" else "\\infty"
    if op == "eps":
        return "\\varepsilon"
    if op == "sym":
        out = _sym_tex(t.value)
        if t.args:
            out += "_" + _subs_tex(t.args)
        return out
    if op == "name":
        base, sup = t.value
        out = _name_tex(base)
        if t.args:
            out += "_" + _subs_tex(t.args)
        if sup:
            out += "^" + sup
        return out
    if op == "add":
        out = latex(t.args[0])
        for a in t.args[1:]:
            if a.op == "neg":
                out += " - " + _wrap(a.args[0], 1)
            elif a.op == "pm":
                out += " \\pm " + _wrap(a.args[0], 1)
            else:
                out += " + " + latex(a)
        return out
    if op == "neg":
        return "-" + _wrap(t.args[0], 2)
    if op == "pm":
        return "\\pm " + _wrap(t.args[0], 2)
    if op == "mul":
        if t.value == "cdot":
            return " \\cdot ".join(_wrap(a, 3) for a in t.args)
        out = ""
        for k, a in enumerate(t.args):
            s = _wrap(a, 3)
            applied = k > 0 and t.args[k - 1].op == "name" and a.op in ("paren", "tuple")  # R_x(\phi), F(M)
            out += s if k == 0 or applied else " " + s
        return out
    if op == "cross":
        return _wrap(t.args[0], 3) + " \\times " + _wrap(t.args[1], 4)
    if op == "div":
        if t.value == "frac":
            return "\\frac{" + latex(t.args[0]) + "}{" + latex(t.args[1]) + "}"
        return _wrap(t.args[0], 3) + "/" + _wrap(t.args[1], 3)
    if op == "pow":
        return _wrap(t.args[0], 6) + "^" + _script(t.args[1])
    if op == "T":
        return _wrap(t.args[0], 6) + "^T"
    if op == "inv":
        return _wrap(t.args[0], 6) + "^{-1}"
    if op == "sqrt":
        return "\\sqrt{" + latex(t.args[0]) + "}"
    if op == "fn":
        arg = t.args[0]
        inner = latex(arg)
        if arg.op in ("paren", "tuple"):
            return "\\" + t.value + inner
        return "\\" + t.value + " " + (inner if arg.op in ("sym", "num", "name", "div") else "(" + inner + ")")
    if op == "paren":
        o, c = {"(": ("(", ")"), "[": ("[", "]"), "{": ("{", "}")}[t.value]
        if any(n.op in ("div", "matrix", "sqrt", "bracket", "sum") for n in _walk(t.args[0])):
            o, c = "\\left" + o, "\\right" + c  # sized to what they hold, as the paper's \left( \right)
        return o + latex(t.args[0]) + c
    if op == "tuple":
        return "(" + ", ".join(latex(a) for a in t.args) + ")"
    if op == "matrix":
        rows = [" & ".join(latex(c) for c in r.args) for r in t.args]
        return "\\begin{pmatrix} " + " \\\\ ".join(rows) + " \\end{pmatrix}"
    if op == "bracket":
        return "\\begin{bmatrix} " + " \\\\ ".join(latex(a) for a in t.args) + " \\end{bmatrix}"
    if op == "sum":
        var, lo, hi, body = t.args
        return f"\\sum_{{{latex(var)}={latex(lo)}}}^{_script(hi)} {_wrap(body, 3)}"
    if op == "dots":
        return "\\cdots"
    if op == "at":
        return latex(t.args[0]) + " \\Big|_{" + latex(t.args[1]) + "}"
    if op == "row":
        return " & ".join(latex(c) for c in t.args)
    raise ValueError(f"no LaTeX for a {op}")


def _subs_tex(subs: tuple[Term, ...]) -> str:
    return _subs_tex_spaced(subs).replace(" - ", "-").replace(" + ", "+")


def _subs_tex_spaced(subs: tuple[Term, ...]) -> str:
    if len(subs) == 1:
        s = subs[0]
        if s.op == "name" and not s.args and not s.value[1]:
            return s.value[0] if len(s.value[0]) == 1 else "{" + latex(s) + "}"
        if s.op == "cross":
            return "{" + latex(s.args[0]) + " \\times " + latex(s.args[1]) + "}"
        return _script(s)
    return "{" + ",".join(latex(s) for s in subs) + "}"


def _wrap(t: Term, level: int) -> str:
    s = latex(t)
    prec = _PREC.get(t.op, 9)
    if t.op == "div" and t.value == "frac":
        prec = 9
    if t.op == "num" and t.value < 0:
        prec = 1
    return "(" + s + ")" if prec < level else s


def _rel_tex(rel: Term) -> str:
    v = rel.value
    if v == "=":
        return "="
    if v == "~=":
        return "\\simeq"
    if v == "<=>":
        return "\\iff"
    if v == "||":
        return "\\parallel"
    if v == "->":
        if len(rel.args) == 2:
            above, below = rel.args
            return "\\xrightarrow[" + latex(below) + "]{" + latex(above) + "}"
        return "\\xrightarrow{" + latex(rel.args[0]) + "}"
    if v == "to":
        return latex(rel.args[0]) + " \\rightarrow " + latex(rel.args[1])
    raise ValueError(f"no LaTeX for the relation {v!r}")
