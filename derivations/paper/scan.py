r"""The scanners of a manuscript's text into its items: Markdown displays, tables and inline formulas, and LaTeX
displays, tables and inline formulas, each in one pass, linear in the input; what is not typeset (comments,
code, verbatim) is not read.  The limits of what a manuscript may hold, and :class:`ManuscriptError` when it
cannot be read at all.

>>> [(it.kind, it.number) for it in _markdown_items("$$x = 1 \\quad (3)$$ and $y$", "<text>")]
[('display', '(3)'), ('inline', None)]
"""

from __future__ import annotations

import bisect
import re

from .items import Item

__all__ = ["MAX_BYTES", "MAX_ITEMS", "MAX_INLINE", "ManuscriptError"]

#: The largest manuscript read (bytes), and the most formulas it may hold.
MAX_BYTES = 64 * 1024 * 1024
MAX_ITEMS = 100_000
#: An inline formula longer than this (characters) is taken for an unclosed ``$``.
MAX_INLINE = 20_000


class ManuscriptError(ValueError):
    """A manuscript that cannot be read at all (too large, not UTF-8 text, too many formulas)."""


class _Lines:
    """Offsets to (line, column), 1-based, by bisection on the line starts (linear to build, log per query)."""

    def __init__(self, source: str) -> None:
        self.starts = [0] + [m.end() for m in re.finditer("\n", source)]

    def at(self, offset: int) -> tuple[int, int]:
        k = bisect.bisect_right(self.starts, offset) - 1
        return k + 1, offset - self.starts[k] + 1


_NUMBER_MD = re.compile(r"\\quad\s*\((\d+)\)")
_TAG_TAIL = re.compile(r"\\quad\s*\((\d+)\)\s*$")


def _spaces(m: re.Match[str]) -> str:
    return "".join(c if c == "\n" else " " for c in m.group(0))


def _blank(text: str, a: int, b: int) -> str:
    return text[:a] + "".join(c if c == "\n" else " " for c in text[a:b]) + text[b:]


def _markdown_tag(text: str) -> tuple[str | None, str]:
    r"""The equation number of a Markdown display (its last ``\quad (N)``) and the text with that tag blanked."""
    found = list(_NUMBER_MD.finditer(text))
    if not found:
        return None, text
    m = found[-1]
    tail = text[m.end() :].strip()
    if tail and tail not in (r"\end{aligned}",):
        return None, text
    return f"({m.group(1)})", _blank(text, m.start(), m.end())


class _Collector:
    def __init__(self, source: str, name: str) -> None:
        self.source = source
        self.name = name
        self.lines = _Lines(source)
        self.items: list[Item] = []

    def add(
        self,
        kind: str,
        text: str,
        number: str | None,
        span: tuple[int, int],
        formula: str,
        cells: tuple[tuple[str, ...], ...] = (),
        cell_spans: tuple[tuple[tuple[int, int], ...], ...] = (),
    ) -> None:
        if len(self.items) >= MAX_ITEMS:
            raise ManuscriptError(
                f"{self.name}: more than {MAX_ITEMS:,} formulas: too large to read (is a '$' unbalanced?)"
            )
        line, col = self.lines.at(span[0])
        self.items.append(Item(kind, text, number, span, line, cells, cell_spans, col, formula, self.name))


def _code_spans(line: str) -> str:
    """A Markdown line with its inline code spans (`...`) blanked: what is in them is not typeset."""
    if "`" not in line:
        return line
    out, k = [], 0
    while k < len(line):
        if line[k] == "`":
            run = len(line[k:]) - len(line[k:].lstrip("`"))
            close = line.find("`" * run, k + run)
            if close < 0:
                out.append(line[k:])
                break
            out.append(" " * (close + run - k))
            k = close + run
            continue
        out.append(line[k])
        k += 1
    return "".join(out)


def _markdown_items(src: str, name: str) -> list[Item]:
    col = _Collector(src, name)
    table: list[tuple[int, str]] = []  # (offset, line)

    def flush_table(number: str | None) -> None:
        if not table:
            return
        cells, spans = [], []
        for off, line in table:
            row, row_spans, k = [], [], off
            for p in line.split("\t"):
                row.append(p)
                row_spans.append((k, k + len(p)))
                k += len(p) + 1
            while row and row[-1] == "":  # the extraction ends each row with a tab
                row.pop()
                row_spans.pop()
            cells.append(tuple(row))
            spans.append(tuple(row_spans))
        start, end = table[0][0], table[-1][0] + len(table[-1][1])
        text = "\n".join(line for _, line in table)
        col.add("table", text, number, (start, end), text, tuple(cells), tuple(spans))
        table.clear()

    pos = 0
    in_comment = False
    fence = ""
    display_start: int | None = None  # offset after an opening $$ that is not closed on its line
    for raw in src.split("\n"):
        off = pos
        pos += len(raw) + 1
        line = raw
        if in_comment:
            end = line.find("-->")
            if end < 0:
                continue
            line = " " * (end + 3) + line[end + 3 :]
            in_comment = False
        stripped = line.strip()
        if fence:
            if stripped.startswith(fence):
                fence = ""
            continue
        if display_start is None and (stripped.startswith("```") or stripped.startswith("~~~")):
            if len(line) - len(line.lstrip(" ")) < 4:
                flush_table(None)
                fence = stripped[:3]
                continue
        # HTML comments in the line (one that does not close here runs on)
        k = line.find("<!--")
        while k >= 0:
            end = line.find("-->", k + 4)
            if end < 0:
                line = line[:k] + " " * (len(line) - k)
                in_comment = True
                break
            line = line[:k] + " " * (end + 3 - k) + line[end + 3 :]
            k = line.find("<!--", end + 3)
        line = _code_spans(line)
        stripped = line.strip()
        if display_start is None and "\t" in line and not stripped.startswith("$$"):
            table.append((off, raw))
            continue
        if table:
            if not stripped:
                continue
            m = re.fullmatch(r"\((\d+)\)", stripped)
            flush_table(f"({m.group(1)})" if m else None)
            if m:
                continue
        if not stripped:
            continue
        # displays ($$ ... $$, possibly over several lines) and inline formulas ($ ... $) outside them
        k = 0
        prose: list[tuple[int, int]] = []
        while k <= len(line):
            if display_start is not None:
                end = _dollars(line, k)
                if end < 0:
                    break
                start = display_start
                text = src[start : off + end]
                display_start = None
                number, formula = _markdown_tag(text)
                col.add("display", text, number, (start, start + len(text)), formula)
                k = end + 2
                continue
            nxt = _dollars(line, k)
            prose.append((k, nxt if nxt >= 0 else len(line)))
            if nxt < 0:
                break
            display_start = off + nxt + 2
            k = nxt + 2
        for a, b in prose:
            _inline(col, src, line, off, a, b)
    if display_start is not None:
        _, column = col.lines.at(display_start)
        raise ManuscriptError(
            f"{name}:{col.lines.at(display_start)[0]}:{column - 2}: a display opened with $$ is never closed"
        )
    flush_table(None)
    return col.items


def _dollars(line: str, k: int) -> int:
    """The offset of the next unescaped ``$$`` in line from k, or -1."""
    while True:
        j = line.find("$$", k)
        if j < 0:
            return -1
        if j > 0 and line[j - 1] == "\\" and not (j > 1 and line[j - 2] == "\\"):
            k = j + 2
            continue
        return j


def _inline(col: _Collector, src: str, line: str, off: int, a: int, b: int) -> None:
    """The inline formulas ``$...$`` of line[a:b] (no ``$$`` in it)."""
    k = a
    while k < b:
        j = line.find("$", k, b)
        if j < 0:
            return
        if j > 0 and line[j - 1] == "\\":
            k = j + 1
            continue
        end = j + 1
        while True:
            end = line.find("$", end, b)
            if end < 0 or line[end - 1] != "\\":
                break
            end += 1
        if end < 0:
            return
        text = src[off + j : off + end + 1]
        if len(text) <= MAX_INLINE and text.strip("$").strip():
            col.add("inline", text, None, (off + j, off + end + 1), " " + text[1:-1] + " ")
        k = end + 1


# --- LaTeX ---------------------------------------------------------------------------------------------

_SKIP_ENVS = ("comment", "verbatim", "verbatim*", "Verbatim", "lstlisting", "minted", "alltt")
_MASK = re.compile(
    r"(?P<pair>\\\\)|(?P<escaped>\\[%$])|(?P<comment>%)|(?P<iffalse>\\iffalse(?![A-Za-z@]))"
    r"|(?P<iftrue>\\iftrue(?![A-Za-z@]))|(?P<if>\\if[A-Za-z@]*)|(?P<else>\\else(?![A-Za-z@]))"
    r"|(?P<fi>\\fi(?![A-Za-z@]))|(?P<skip>\\begin\{(?P<env>" + "|".join(re.escape(e) for e in _SKIP_ENVS) + r")\})"
    r"|(?P<verb>\\verb\*?(?P<delim>[^A-Za-z\s]))"
)


def _mask(src: str) -> str:
    """The source with what TeX does not typeset blanked (same length): comments, the false branches of
    ``\\iffalse``/``\\iftrue ... \\else``, comment/verbatim/listing environments, ``\\verb``.  A conditional
    that cannot be evaluated here (``\\ifx``, ...) is read in both branches."""
    out = list(src)

    def blank(a: int, b: int) -> None:
        for i in range(a, min(b, len(out))):
            if out[i] != "\n":
                out[i] = " "

    stack: list[bool | None] = []  # per open conditional: its branch is typeset (None: cannot be evaluated)

    def active() -> bool:
        return all(x is not False for x in stack)

    hidden_from = 0
    pos = 0
    while True:
        m = _MASK.search(src, pos)
        if m is None:
            break
        kind = m.lastgroup
        kind = {"env": "skip", "delim": "verb"}.get(kind or "", kind)
        if kind == "comment":  # TeX drops comments even in a false branch: a % hides a \\fi
            end = src.find("\n", m.start())
            end = len(src) if end < 0 else end
            blank(m.start(), end)
            pos = end
            continue
        if kind in ("iffalse", "iftrue", "if", "else", "fi"):
            before = active()
            if kind == "iffalse":
                stack.append(False)
            elif kind == "iftrue":
                stack.append(True)
            elif kind == "if":
                stack.append(None)
            elif kind == "else" and stack and stack[-1] is not None:
                stack[-1] = not stack[-1]
            elif kind == "fi" and stack:
                stack.pop()
            after = active()
            if before and not after:
                hidden_from = m.start()
            elif after and not before:
                blank(hidden_from, m.end())
            pos = m.end()
            continue
        if not active():
            pos = m.end()
            continue
        if kind == "skip":
            end_tok = "\\end{" + m.group("env") + "}"
            end = src.find(end_tok, m.end())
            end = len(src) if end < 0 else end + len(end_tok)
            blank(m.start(), end)
            pos = end
            continue
        if kind == "verb":
            end = src.find(m.group("delim"), m.end())
            nl = src.find("\n", m.end())
            if end < 0 or 0 <= nl < end:
                end = m.end() - 1
            blank(m.start(), end + 1)
            pos = end + 1
            continue
        pos = m.end()
    if not active():
        blank(hidden_from, len(src))
    return "".join(out)


_DISPLAY_ENVS = ("equation", "align", "gather", "multline", "eqnarray", "flalign", "alignat")
_LATEX_TOKEN = re.compile(
    r"(?P<pair>\\\\)|(?P<escaped>\\\$)|\\begin\{(?P<begin>(?:"
    + "|".join(_DISPLAY_ENVS)
    + r")\*?|displaymath|tabular)\}"
    r"|\\end\{(?P<end>(?:" + "|".join(_DISPLAY_ENVS) + r")\*?|displaymath|tabular)\}"
    r"|(?P<bopen>\\\[)|(?P<bclose>\\\])|(?P<popen>\\\()|(?P<pclose>\\\))|(?P<dd>\$\$)|(?P<d>\$)"
)
_TAG = re.compile(r"\\tag\*?\{([^{}]*)\}")
_META = re.compile(r"\\(?:tag\*?\{[^{}]*\}|label\{[^{}]*\}|notag\b|nonumber\b)")


def _latex_items(src: str, name: str) -> list[Item]:
    clean = _mask(src)
    col = _Collector(src, name)
    counter = 0
    pos = 0
    while True:
        m = _LATEX_TOKEN.search(clean, pos)
        if m is None:
            break
        kind = m.lastgroup
        if kind in ("pair", "escaped", "end", "bclose", "pclose"):
            pos = m.end()
            continue
        if kind == "begin" and m.group("begin") == "tabular":
            close = clean.find("\\end{tabular}", m.end())
            if close < 0:
                _unclosed(col, m.start(), "\\begin{tabular}")
            body_start = _after_spec(clean, m.end())
            cells, spans = _latex_rows(clean[body_start:close], body_start)
            text = clean[body_start:close]
            col.add("table", text.strip(), None, (body_start, close), text, cells, spans)
            pos = close + len("\\end{tabular}")
            continue
        if kind == "begin":
            env = m.group("begin")
            close_tok = "\\end{" + env + "}"
            close = clean.find(close_tok, m.end())
            if close < 0:
                _unclosed(col, m.start(), f"\\begin{{{env}}}")
            start, end = m.end(), close
            numbered_env = not env.endswith("*") and env != "displaymath"
            pos = close + len(close_tok)
        elif kind in ("bopen", "dd"):
            close_tok = "\\]" if kind == "bopen" else "$$"
            close = _find_unescaped(clean, close_tok, m.end())
            if close < 0:
                _unclosed(col, m.start(), "\\[" if kind == "bopen" else "$$")
            start, end, numbered_env = m.end(), close, False
            pos = close + len(close_tok)
        else:  # inline: $...$ or \(...\)
            close_tok = "$" if kind == "d" else "\\)"
            close = _find_unescaped(clean, close_tok, m.end())
            if close < 0 or close - m.end() > MAX_INLINE:
                pos = m.end()
                continue
            text = src[m.start() : close + len(close_tok)]
            formula = " " * len(m.group(0)) + clean[m.end() : close] + " " * len(close_tok)
            if formula.strip():
                col.add("inline", text, None, (m.start(), close + len(close_tok)), formula)
            pos = close + len(close_tok)
            continue
        body = clean[start:end]
        tag = _TAG.search(body)
        unnumbered = not numbered_env or re.search(r"\\(notag|nonumber)\b", body)
        if tag:
            number: str | None = f"({tag.group(1).strip()})"
        elif unnumbered:
            number = None
        else:
            counter += 1
            number = f"({counter})"
        formula = _META.sub(lambda x: " " * len(x.group(0)), body)
        text = src[start:end]
        arr = re.fullmatch(r"\s*\\begin\{array\}\{[^{}]*\}(.*)\\end\{array\}\s*", formula, flags=re.S)
        if arr and re.search(r"\\hline|\\\\", arr.group(1)):
            inner = start + arr.start(1)
            cells, spans = _latex_rows(arr.group(1), inner)
            col.add("table", text.strip(), number, (start, end), formula, cells, spans)
        else:
            col.add("display", text, number, (start, end), formula)
    return col.items


def _unclosed(col: _Collector, at: int, what: str) -> None:
    line, column = col.lines.at(at)
    raise ManuscriptError(f"{col.name}:{line}:{column}: {what} is never closed")


def _find_unescaped(s: str, tok: str, k: int) -> int:
    while True:
        j = s.find(tok, k)
        if j < 0 or j == 0 or s[j - 1] != "\\" or (j > 1 and s[j - 2] == "\\"):
            return j
        k = j + 1


def _after_spec(s: str, k: int) -> int:
    """Past the column specification ``{lcr}`` of a tabular (nested braces allowed)."""
    while k < len(s) and s[k].isspace():
        k += 1
    if k < len(s) and s[k] == "{":
        depth = 0
        for j in range(k, min(len(s), k + 2000)):
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            if depth == 0:
                return j + 1
    return k


def _split_top(s: str, sep: str) -> list[tuple[int, int]]:
    """Spans of the pieces of s split at ``sep`` outside braces and environments."""
    out, depth, env, start, k = [], 0, 0, 0, 0
    n = len(s)
    while k < n:
        c = s[k]
        if c == "\\" and s.startswith("\\begin", k):
            env += 1
        elif c == "\\" and s.startswith("\\end", k):
            env -= 1
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif depth == 0 and env == 0 and s.startswith(sep, k) and (k == 0 or s[k - 1] != "\\" or sep == "\\\\"):
            out.append((start, k))
            start = k + len(sep)
            k = start
            continue
        if c == "\\" and k + 1 < n and not s[k + 1].isalpha():
            k += 2  # \\, \&, \{ are one token
            continue
        k += 1
    out.append((start, n))
    return out


def _latex_rows(body: str, offset: int) -> tuple[tuple[tuple[str, ...], ...], tuple]:
    rows, spans = [], []
    for a, b in _split_top(body, "\\\\"):
        row_text = body[a:b]
        if not row_text.replace("\\hline", "").strip():
            continue
        cells, cspans = [], []
        for ca, cb in _split_top(row_text, "&"):
            raw = row_text[ca:cb]
            cell = raw.replace("\\hline", "").strip()
            lead = raw.find(cell) if cell else 0
            s0 = offset + a + ca + lead
            cells.append(cell)
            cspans.append((s0, s0 + len(cell)))
        rows.append(tuple(cells))
        spans.append(tuple(cspans))
    return tuple(rows), tuple(spans)


def _looks_like_latex(text: str) -> bool:
    return bool(re.search(r"\\begin\{(document|equation|align|gather)\*?\}|\\tag\{|\\documentclass", text[:2_000_000]))
