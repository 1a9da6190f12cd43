r"""The grammar of a display: statements of members joined by relations, laid out in rows; and :func:`parse`.

>>> t = parse(r"a = b, c = d")
>>> [s.op for s in t.args]
['chain', 'chain']
"""

from __future__ import annotations

from derivations.core.terms import Term, flatten

from .expressions import _Expressions
from .lexer import _RELATIONS, TexError, tokens

__all__ = ["parse", "parse_with_extents", "parse_expression"]


class _Parser(_Expressions):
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

    >>> from derivations.paper.printing import latex
    >>> latex(parse_expression(r"-\mathbf{A}_3"))
    '-\\mathbf{A}_3'
    """
    d = parse(src)
    if len(d.args) != 1 or len(d.args[0].args) != 1:
        raise TexError("expected one formula, found a relation or a list")
    return d.args[0].args[0]
