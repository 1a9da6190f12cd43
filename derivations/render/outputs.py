"""Every output file of a build from its records, as bytes (the PDF aside, which is compiled where the files are
written): the LaTeX fragments and document, report.json, the Coq files, the corrected manuscript and its diff.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from typing import Any

from derivations.claims import Record
from derivations.claims.cache import ProofCache
from derivations.core.parallel import default_jobs, fork_map
from derivations.paper import Manuscript, shipped

from .coq import PROOFS_DIR, section_file
from .coq import library as coq_library
from .coq import project as coq_project
from .coq import section_source as coq_section
from .coq import sections_of as coq_sections
from .correct import corrected_manuscript, diff_name, read_as_written, unified_diff
from .latex import FRAGMENT_ORDER, document, fragment
from .report import report_json

__all__ = ["PAPER", "render"]

PAPER = 'F. Thomas, "Approaching Dual Quaternions From Matrix Algebra", IEEE Transactions on Robotics'


def render(
    records: Sequence[Record],
    *,
    total_seconds: float,
    manuscript: Manuscript | None = None,
    jobs: int | None = None,
    original: str | None = None,
    cache: ProofCache | None = None,
) -> dict[str, bytes]:
    """Every output file (name -> bytes) except the PDF: LaTeX, report.json, the Coq files and the corrected
    manuscript.  The files are independent, so ``jobs`` forked workers share them (default as for the
    claims); the bytes are the same for any ``jobs``.

    ``original`` is the manuscript's text as its file holds it (default: read again from the file when it
    still matches, see :func:`~derivations.render.correct.read_as_written`): the corrected manuscript keeps
    its line endings, and ``paper_corrected.diff`` (naming the input file) applies to it with ``patch -p1``.

    With ``cache`` (the proof cache the records came from or went to), a section's Coq file made from the same
    records by the same code is taken from it, and what the renderers typeset is kept in the records' memos.
    """
    m = manuscript if manuscript is not None else shipped()
    if original is None:
        original = read_as_written(m) if m.name != "<text>" else None
    if original is None:
        original = m.source
    sections = {section_file(s): s for s in coq_sections(records)}  # proofs/section_II.v -> "II"
    names = ["report.json", *sections, *FRAGMENT_ORDER]

    stored = {name: _section_key(cache, records, name, section) for name, section in sections.items()}
    kept = {name: cache.get_bytes(key) for name, key in stored.items() if cache is not None and key is not None}

    def output(name: str) -> bytes:
        if name == "report.json":
            return report_json(records, manuscript=m, total_seconds=total_seconds, paper=PAPER)
        if name.startswith(PROOFS_DIR + "/"):
            return kept.get(name) or coq_section(records, sections[name])
        return fragment(records, name).encode("utf-8")

    def one(name: str) -> tuple[bytes, dict[int, dict[str, Any]]]:
        """The file, and what its renderer typeset into the records' memos (sent back from a worker)."""
        memos = [getattr(r, "memo", None) for r in records]
        before = [set(memo or ()) for memo in memos]
        data = output(name)
        added = {k: {e: memo[e] for e in set(memo) - before[k]} for k, memo in enumerate(memos) if memo}
        return data, {k: v for k, v in added.items() if v}

    built = {}
    for name, (data, added) in zip(names, fork_map(one, names, jobs=default_jobs(len(records), jobs))):
        built[name] = data
        for k, entries in added.items():
            records[k].memo.update(entries)  # type: ignore[attr-defined]
    for name, key in stored.items():
        if cache is not None and key is not None and kept.get(name) is None:
            cache.put_bytes(key, built[name])
    files = {name: built[name] for name in FRAGMENT_ORDER}
    files["paper_tables.tex"] = document(PAPER).encode("utf-8")
    corrected, uncorrected = corrected_manuscript(m, records, original=original)
    ext = ".tex" if m.format == "latex" else ".md"
    files[f"paper_corrected{ext}"] = corrected.encode("utf-8")
    header = "".join(f"# not corrected: {u}\n" for u in uncorrected)
    name = f"paper{ext}" if m is shipped() else diff_name(m, f"paper{ext}")  # the transcription: a fixed name
    files["paper_corrected.diff"] = (header + unified_diff(original, corrected, name)).encode("utf-8")
    files["report.json"] = built["report.json"]
    files.update({name: built[name] for name in sections})  # proofs/: derivations.render.coq
    files.update(coq_library(records))
    files.update(coq_project(list(sections.values())))
    return files


def _section_key(cache: ProofCache | None, records: Sequence[Record], name: str, section: str) -> str | None:
    """The key of a section's Coq file in the proof cache: its name, the exporter's code and the keys and
    fingerprints of the section's records (None unless the cache holds every one of them)."""
    if cache is None:
        return None
    from derivations.claims.cache import code_hash

    from .memo import fingerprint

    parts = [name, code_hash("derivations.render.coq")]
    for r in records:
        if r.section == section:
            key = cache.key_of(r.id)
            if key is None:
                return None
            parts += [key, fingerprint(r)]
    return hashlib.sha256("\0".join(parts).encode("utf-8")).hexdigest()
