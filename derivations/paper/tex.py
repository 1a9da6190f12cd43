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
derivations.paper.lexer.TexError: column 1: \input is not a command of the paper's notation
"""

from __future__ import annotations

from .grammar import parse, parse_expression
from .grammar import parse_with_extents as parse_with_extents  # forms.py reads the extents
from .lexer import LIMITS, TexError, Token, tokens
from .printing import latex

__all__ = ["TexError", "parse", "parse_expression", "latex", "LIMITS", "tokens", "Token"]
