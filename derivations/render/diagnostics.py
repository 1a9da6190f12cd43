"""What an author sees: the claims that are not verified, as a compiler reports errors.

:func:`findings` turns records into :class:`Finding`\\ s, one per erratum, unread or failed claim, each at the
manuscript's file, line and column (of the printed form, from ``Record.located``); the formats print them:

- :func:`text`: one line each, ``paper.tex:240:5: erratum (26) entry (3,2): printed -t/sqrt(t^2 + 1), derived
  t/sqrt(t^2 + 1); at t = 3/4: -3/5 vs 3/5``, then a summary line;
- :func:`github`: GitHub workflow annotations (``::error file=...,line=...,col=...::message``);
- :func:`sarif`: SARIF 2.1.0 (code-scanning tools), one result per finding;
- :func:`json_report`: the findings as data.

Indices are 1-based everywhere (rows, columns, members, components), as the paper numbers them.

Nothing of the manuscript's text is copied: a message is made of the claim's id and title (the registry's), the
location, and the printed and derived values as sympy prints them (the printed ones evaluated from the parsed
terms); only an ``unread`` reason may quote the one token the reader stopped at, as the reader's message does,
with every control character escaped.

>>> from derivations.claims import verify
>>> findings(verify("(9)"))
[]
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path, PurePath, PurePosixPath
from typing import Any

import sympy as sp

from derivations import __version__
from derivations.claims import STATUSES, Record, summary
from derivations.paper import LOCATORS, Manuscript, UnreadError
from derivations.paper.tex import TexError, tokens

__all__ = ["Finding", "FORMATS", "findings", "text", "github", "sarif", "json_report", "render", "summary_line"]

#: the output formats of :func:`render` (``--format``)
FORMATS = ("text", "json", "github", "sarif")

#: the severity of each status that is a finding (verified and definition are not)
SEVERITY = {"erratum": "error", "failed": "error", "unread": "warning"}

#: what each kind of finding means (the SARIF rules)
RULES = {
    "erratum": "The printed form differs from the derived one: an exact point of the hypotheses where they differ.",
    "unread": "A printed form the claim reads is missing from the manuscript or cannot be read: the claim is not "
    "checked.",
    "failed": "The toolkit could not decide the claim (a check of the derivation failed or raised): not a finding "
    "about the manuscript.",
}

#: longest printed or derived entry shown in a message (a longer one is left to report.json and the PDF)
MAX_EXPR = 160


@dataclass(frozen=True)
class Finding:
    """One claim that is not verified, where it is printed, and what differs.

    ``file`` is the manuscript as the records name it, ``line`` and ``column`` 1-based (None when the printed
    form was not found); ``entry`` says which entry differs (``entry (3,2)``), ``printed`` and ``derived`` the
    entry as sympy prints it, ``point`` the values of the counterexample and ``values`` the printed and the
    derived value there.
    """

    file: str
    line: int | None
    column: int | None
    status: str
    severity: str
    id: str
    label: str
    title: str
    message: str
    entry: str = ""
    printed: str = ""
    derived: str = ""
    point: dict[str, str] = field(default_factory=dict)
    values: tuple[str, str] | None = None

    def where(self) -> str:
        """``file:line:column`` (as far as known)."""
        return ":".join([self.file, *(str(n) for n in (self.line, self.column) if n is not None)])


def _clean(s: str) -> str:
    """A string safe on one line of a terminal or a CI log: control characters (escape sequences, newlines)
    escaped as Python writes them."""
    return re.sub(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]", lambda m: m.group(0).encode("unicode_escape").decode(), s)


def _known(tex: str) -> bool:
    """Whether a piece of text reads as tokens of the paper's notation (the grammar's, never the manuscript's)."""
    try:
        tokens(tex)
    except TexError:
        return False
    return True


def _reason(residual: str) -> str:
    r"""A reader's reason with what the manuscript may have put in it left out: a command outside the paper's
    notation (``\input``), a quoted piece longer than one character that is not notation, an environment's name.

    >>> _reason("(4) (p.md:13:25): \\input is not a command of the paper's notation")
    "(4) (p.md:13:25): a command is not one of the paper's notation"
    >>> _reason("unexpected '&' at p.md:3:4; 'l_0' at p.md:3:9; 'rm -rf /' at p.md:4:1")
    "unexpected '&' at p.md:3:4; 'l_0' at p.md:3:9; '...' at p.md:4:1"
    """
    out = re.sub(r"\\[A-Za-z]+ is not a command of", "a command is not one of", residual)
    out = re.sub(r"\\[A-Za-z]+", lambda m: m.group(0) if _known(m.group(0)) else "a command", out)
    out = re.sub(
        r"(?<![A-Za-z])'((?:[^'\\]|\\.)*)'",
        lambda m: m.group(0) if len(m.group(1)) <= 1 or _known(m.group(1)) else "'...'",
        out,
    )
    out = re.sub(r"the environment \S+ is not", "the environment is not", out)
    return _clean(out)


def _expr(obj: Any) -> str:
    """A value as sympy prints it, with ``^`` for powers (as one writes it in a message)."""
    s = obj if isinstance(obj, str) else sp.sstr(obj)
    return _clean(s.replace("**", "^"))


def _at(obj: Any, index: Sequence[int]) -> Any:
    """The entry of a matrix, a list of them or a tuple at a 0-based index (None when there is none)."""
    try:
        if not index:
            return None if isinstance(obj, (sp.MatrixBase, list, tuple, dict)) else obj
        if isinstance(obj, sp.MatrixBase):
            if len(index) == 2 and 0 <= index[0] < obj.rows and 0 <= index[1] < obj.cols:
                return obj[index[0], index[1]]
            return None
        if isinstance(obj, (list, tuple)) and 0 <= index[0] < len(obj):
            return _at(obj[index[0]], index[1:])
    except (TypeError, IndexError):
        return None
    return None


def _describe(index: Sequence[int]) -> str:
    """A 0-based index in the paper's 1-based words: ``entry (3,2)``, ``member 2, entry (3,2)``."""
    w = [int(k) + 1 for k in index]
    if len(w) == 3:
        return f"member {w[0]}, entry ({w[1]},{w[2]})"
    if len(w) == 2:
        return f"entry ({w[0]},{w[1]})"
    if len(w) == 1:
        return f"component {w[0]}"
    return "at " + ", ".join(map(str, w)) if w else ""


def _entry(rec: Record) -> tuple[str, str, str]:
    """(which entry, printed entry, derived entry) of an erratum, the entries as sympy prints them (empty when
    the compared objects are not the record's)."""
    ce = rec.counterexample or {}
    where = [int(k) for k in (ce.get("where") or [])]
    tries = [where, where[1:]] if len(where) > 1 else [where]
    for idx in tries:
        p, d = _at(rec.printed, idx), _at(rec.derived, idx)
        if idx and p is not None and d is not None and p != d:
            ps, ds = _expr(p), _expr(d)
            if len(ps) > MAX_EXPR or len(ds) > MAX_EXPR:
                return _describe(idx), "", ""
            return _describe(idx), ps, ds
    if not where and rec.printed is not None and _at(rec.printed, []) is not None:
        ps, ds = _expr(rec.printed), _expr(rec.derived)
        if len(ps) <= MAX_EXPR and len(ds) <= MAX_EXPR and ps != ds:
            return "", ps, ds
    return _describe(where), "", ""


def _location(located: str) -> tuple[str, int | None, int | None]:
    """``source:line:column`` (the source may hold colons) as (source, line, column), the source relative to
    the current folder when it lies inside it (as CI annotations and SARIF want it: relative to the checkout)."""
    parts = located.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
        return _relative(parts[0]), int(parts[1]), int(parts[2])
    return _relative(located), None, None


def _relative(file: str) -> str:
    p = Path(file)
    if not p.is_absolute():
        return file
    try:
        return p.relative_to(Path.cwd()).as_posix()
    except (ValueError, OSError):
        return file


def _looked_for(key: str, m: Manuscript | None) -> tuple[str, str | None]:
    """What a printed key is looked for as (in words), and the place it is looked for after (``file:line:col``
    of the preceding display, when the manuscript has it)."""
    after: str | None = None
    if key.startswith("sentence: "):
        what = f"the sentence of {key[len('sentence: ') :]}"
    elif re.fullmatch(r"\(\d+\)", key):
        n = int(key[1:-1])
        after = f"({n - 1})" if n > 1 else None
        what = f"display {key}" + (f" after {after}" if after else "")
    else:
        loc = LOCATORS.get(key)
        kind = {"row": "table row", "inline": "inline formula"}.get(loc.kind, loc.kind) if loc else "form"
        after = loc.after if loc else None
        what = f"the {kind} {key!r}" + (f" after {after}" if after else "")
    place = None
    if m is not None and after is not None:
        try:
            it = m.numbered(after)
        except UnreadError:
            it = None
        if it is not None:
            place = it.where()
    return what, place


def _point(ce: dict[str, Any]) -> dict[str, str]:
    return {_clean(str(k)): _expr(str(v)) for k, v in (ce.get("point") or {}).items()}


def finding(rec: Record, manuscript: Manuscript | None = None, *, source: str | None = None) -> Finding | None:
    """The finding of one record (None for a verified claim or a definition)."""
    if rec.status not in SEVERITY:
        return None
    file, line, col = _location(rec.located[0]) if rec.located else (source or _source(manuscript), None, None)
    head = f"{rec.status} {_clean(rec.id)}"
    if rec.status == "erratum":
        ce = rec.counterexample or {}
        entry, printed, derived = _entry(rec)
        point = _point(ce)
        values = (_expr(str(ce.get("printed", ""))), _expr(str(ce.get("derived", ""))))
        msg = head + (f" {entry}" if entry else "") + ": "
        at = ", ".join(f"{k} = {v}" for k, v in point.items())
        if printed:
            msg += f"printed {printed}, derived {derived}"
            if any(values) and (at or values != (printed, derived)):
                msg += f"; at {at}: {values[0]} vs {values[1]}" if at else f"; {values[0]} vs {values[1]}"
        elif any(values):
            msg += (f"at {at}: " if at else "") + f"printed {values[0]}, derived {values[1]}"
        else:
            msg += _clean(rec.title)
        cons = [_expr(str(c)) for c in ce.get("constraints") or []]
        if cons:
            msg += " (where " + ", ".join(cons) + ")"
        return Finding(
            file, line, col, rec.status, SEVERITY[rec.status], rec.id, rec.label, rec.title, msg,
            entry=entry, printed=printed, derived=derived, point=point, values=values if any(values) else None,
        )  # fmt: skip
    if rec.status == "unread":
        looked = [_looked_for(k, manuscript) for k in rec.printed_keys]
        if rec.located:  # found, not read: at the token the reader stopped at, when it says which
            what = "; ".join(w.split(" after ")[0] for w, _ in looked)
            found = re.search(r"\(([^()]*):(\d+):(\d+)\)", rec.residual)
            reason = rec.residual
            if found and found.group(1) == rec.located[0].rsplit(":", 2)[0]:
                line, col = int(found.group(2)), int(found.group(3))
                reason = reason.replace(f" ({found.group(1)}:{found.group(2)}:{found.group(3)})", "", 1)
            msg = f"{head}: cannot read {what}: {_reason(reason)}"
        else:
            what = "; ".join(w + (f" (at {p})" if p else "") for w, p in looked) or "no printed form"
            places = [p for _, p in looked if p]
            if places:
                file, line, col = _location(places[0])
            msg = f"{head}: looked for {what}: {_reason(rec.residual)}"
        return Finding(file, line, col, rec.status, SEVERITY[rec.status], rec.id, rec.label, rec.title, msg)
    msg = f"{head}: {_clean(rec.title)}: {_reason(rec.residual)} (the toolkit's problem, not the manuscript's)"
    return Finding(file, line, col, rec.status, SEVERITY[rec.status], rec.id, rec.label, rec.title, msg)


def _source(m: Manuscript | None) -> str:
    if m is None or not m.name or m.name == "<text>":
        return "<manuscript>"
    return _relative(m.name)


def findings(records: Iterable[Record], manuscript: Manuscript | None = None) -> list[Finding]:
    """The findings of these records (errata, unread and failed claims), in the paper's order."""
    out = []
    for rec in records:
        f = finding(rec, manuscript)
        if f is not None:
            out.append(f)
    return out


def summary_line(records: Sequence[Record], manuscript: Manuscript | None = None) -> str:
    """``paper.md: 122 claims: 1 erratum, 0 unread, 0 failed (111 verified, 10 definitions)``."""
    c = summary(records)["counts"]

    def n(k: str, one: str, many: str) -> str:
        return f"{c[k]} {one if c[k] == 1 else many}"

    return (
        f"{_source(manuscript)}: {len(records)} claim{'s' if len(records) != 1 else ''}: "
        f"{n('erratum', 'erratum', 'errata')}, {n('unread', 'unread', 'unread')}, "
        f"{n('failed', 'failed', 'failed')} ({n('verified', 'verified', 'verified')}, "
        f"{n('definition', 'definition', 'definitions')})"
    )


def text(records: Sequence[Record], manuscript: Manuscript | None = None) -> str:
    """One line per finding (``file:line:col: message``), then the summary line."""
    lines = [f"{f.where()}: {f.message}" for f in findings(records, manuscript)]
    return "\n".join([*lines, summary_line(records, manuscript)]) + "\n"


def _escape_data(s: str) -> str:
    return s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(s: str) -> str:
    return _escape_data(s).replace(":", "%3A").replace(",", "%2C")


def github(records: Sequence[Record], manuscript: Manuscript | None = None) -> str:
    """GitHub workflow commands: ``::error file=F,line=L,col=C,title=T::message`` per finding, then a notice
    with the summary (the values escaped as the runner expects, so no message can start another command)."""
    out = []
    for f in findings(records, manuscript):
        props = [f"file={_escape_property(f.file)}"]
        if f.line is not None:
            props.append(f"line={f.line}")
        if f.column is not None:
            props.append(f"col={f.column}")
        props.append(f"title={_escape_property(f'{f.status} {f.id}')}")
        out.append(f"::{f.severity} {','.join(props)}::{_escape_data(f.message)}")
    out.append(f"::notice::{_escape_data(summary_line(records, manuscript))}")
    return "\n".join(out) + "\n"


def _uri(file: str) -> str:
    """The SARIF artifact URI of a manuscript path: relative (to the folder the check ran in) or file://."""
    p = PurePath(file)
    if p.is_absolute():
        return PurePosixPath(p.as_posix()).as_uri()
    from urllib.parse import quote

    return quote(p.as_posix())


def sarif_log(records: Sequence[Record], manuscript: Manuscript | None = None) -> dict[str, Any]:
    """The SARIF 2.1.0 log (a dict) of the findings: one run, one result per finding."""
    rule_ids = [s for s in STATUSES if s in SEVERITY]
    results = []
    for f in findings(records, manuscript):
        region: dict[str, int] = {}
        if f.line is not None:
            region["startLine"] = f.line
            if f.column is not None:
                region["startColumn"] = f.column
        physical: dict[str, Any] = {"artifactLocation": {"uri": _uri(f.file)}}
        if region:
            physical["region"] = region
        props: dict[str, Any] = {"claim": f.id, "label": f.label, "title": f.title}
        if f.entry:
            props["entry"] = f.entry
        if f.printed:
            props["printed"], props["derived"] = f.printed, f.derived
        if f.point:
            props["point"] = f.point
        if f.values:
            props["values"] = {"printed": f.values[0], "derived": f.values[1]}
        results.append(
            {
                "ruleId": f.status,
                "ruleIndex": rule_ids.index(f.status),
                "level": f.severity,
                "message": {"text": f.message},
                "locations": [{"physicalLocation": physical}],
                "partialFingerprints": {"claim/v1": f.id},
                "properties": props,
            }
        )
    rules = [
        {
            "id": s,
            "name": s.capitalize(),
            "shortDescription": {"text": RULES[s]},
            "defaultConfiguration": {"level": SEVERITY[s]},
        }
        for s in rule_ids
    ]
    return {
        "$schema": "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json",
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "derivations",
                        "version": __version__,
                        "rules": rules,
                    }
                },
                "results": results,
                "properties": {"summary": summary_line(records, manuscript)},
            }
        ],
    }


def sarif(records: Sequence[Record], manuscript: Manuscript | None = None) -> str:
    """The SARIF 2.1.0 log as JSON text."""
    return json.dumps(sarif_log(records, manuscript), indent=2, ensure_ascii=False) + "\n"


def json_report(records: Sequence[Record], manuscript: Manuscript | None = None) -> str:
    """The findings as JSON: ``{"manuscript", "findings": [...], "summary": {...}}``."""
    items = []
    for f in findings(records, manuscript):
        d = asdict(f)
        d["values"] = {"printed": f.values[0], "derived": f.values[1]} if f.values else None
        items.append(d)
    c = summary(records)["counts"]
    doc = {"manuscript": _source(manuscript), "findings": items, "summary": {**c, "claims": len(records)}}
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def render(records: Sequence[Record], fmt: str = "text", manuscript: Manuscript | None = None) -> str:
    """The findings in one of :data:`FORMATS`."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}; expected one of {', '.join(FORMATS)}")
    return {"text": text, "json": json_report, "github": github, "sarif": sarif}[fmt](records, manuscript)
