r"""The tokens of a printed formula: the fixed vocabulary of the paper's notation, the limits of what one formula may
hold, and :class:`TexError`, the refusal that names the problem and its column.

Nothing read is ever evaluated as code: the tokenizer knows a fixed set of commands, and any other character or
command is refused.

>>> [t.kind for t in tokens(r"\cos a")]
['cmd', 'letter']
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["TexError", "LIMITS", "Token", "tokens"]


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
    derivations.paper.lexer.TexError: column 3: ^^ (a TeX character code) is not in the paper's notation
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
