"""report.json: every claim's record as data, with the versions and the source commit that produced it.

The format lives here, in one place: :data:`REPORT_FIELDS` names what each claim carries, :func:`record_json`
writes one record, :func:`report_json` the whole file (byte-identical for the same records, times aside).

Indices are 1-based, as the paper numbers rows, columns and members: an erratum's ``counterexample.where`` is
``[row, column]`` of the entry that differs (``[member, row, column]`` when the claim compares several matrices,
``[component]`` for a tuple), e.g. ``[2, 3, 2]`` for the (3,2) entry of the display's second member;
``located`` holds ``file:line:column`` (1-based) of each printed form.  The records themselves
(:class:`~derivations.claims.Record`) keep Python's 0-based indices.

>>> from derivations.claims import verify
>>> rec = record_json(verify("(23)")[0])
>>> rec["status"], sorted(set(REPORT_FIELDS) - set(rec))
('verified', [])
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from derivations import __version__
from derivations.claims import Record, summary
from derivations.paper import Manuscript, shipped
from derivations.render.latex import record_latex
from derivations.render.memo import memoized

__all__ = ["REPORT_FIELDS", "record_json", "report_json", "provenance"]

#: The fields of each claim in report.json.
REPORT_FIELDS = (
    "label",
    "section",
    "title",
    "status",
    "method",
    "seconds",
    "printed_latex",
    "derived_latex",
    "note",
    "counterexample",
    "printed_srepr",
    "derived_srepr",
    "no_printed_form",
    "located",
    "relocated",
)


def record_json(rec: Record) -> dict[str, Any]:
    """One claim of report.json: the record's fields, both forms as LaTeX and as ``srepr``."""
    return {
        "id": rec.id,
        "label": rec.label,
        "section": rec.section,
        "title": rec.title,
        "status": rec.status,
        "method": rec.method,
        "seconds": round(rec.seconds, 6),
        "printed_latex": rec.printed_latex,
        "derived_latex": record_latex(rec),
        "note": rec.note,
        "correction": rec.correction,
        "counterexample": _counterexample(rec.counterexample),
        "certificate": rec.certificate,
        "printed_srepr": memoized(rec, "printed_srepr", __name__, lambda: _srepr(rec.printed)),
        "derived_srepr": memoized(rec, "derived_srepr", __name__, lambda: _srepr(rec.derived)),
        "no_printed_form": (rec.no_print or "no reason given") if rec.printed_latex is None else None,
        "located": list(rec.located),
        "relocated": list(rec.relocated),
    }


def report_json(records: Sequence[Record], *, manuscript: Manuscript, total_seconds: float, paper: str) -> bytes:
    """The bytes of report.json for these records, checked against ``manuscript`` (of ``paper``)."""
    m = manuscript
    report = {
        "paper": paper,
        "manuscript": {"name": "shipped transcription" if m is shipped() else Path(m.name).name, "format": m.format},
        "generated_by": f"derivations {__version__} (build_paper_tables.py)",
        **provenance(),
        "claims": [record_json(r) for r in records],
        "summary": {**summary(records)["counts"], "claims": len(records), "total_seconds": round(total_seconds, 3)},
    }
    return (json.dumps(report, indent=2, sort_keys=False, ensure_ascii=False) + "\n").encode("utf-8")


def provenance() -> dict[str, Any]:
    """The versions of Python, sympy and the toolkit, and the source commit ("unknown" outside a git checkout)."""
    import platform

    import sympy

    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=Path(__file__).parent, capture_output=True, text=True, timeout=10
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    versions = {"python": platform.python_version(), "sympy": sympy.__version__, "derivations": __version__}
    return {"versions": versions, "source_commit": commit or "unknown"}


def _counterexample(ce: dict[str, Any] | None) -> dict[str, Any] | None:
    """The record's counterexample for report.json: its ``where`` 1-based, the sympy objects left out."""
    if not ce:
        return ce
    out = {k: v for k, v in ce.items() if k != "values"}
    if out.get("where") is not None:
        out["where"] = [int(k) + 1 for k in out["where"]]
    return out


def _srepr(obj: Any) -> str | None:
    """``sympy.srepr`` of a printed or derived object (None when absent), so a program can rebuild it."""
    if obj is None:
        return None
    import sympy

    return sympy.srepr(getattr(obj, "expr", obj))
