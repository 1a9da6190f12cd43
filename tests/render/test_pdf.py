r"""pdflatex in its sandbox: a document that tries to write outside (``\openout`` to ``../x``, to an absolute
path, with ``TEXMFOUTPUT`` pointing outside), to read outside (``\input`` and ``\openin`` of an absolute path,
of ``..``, of a file of the output folder that is not a fragment) or to run a command (``\write18``) has no
effect outside the sandbox: the output folder's other files are unchanged, no file appears anywhere else, the
sandbox is removed.  Only the PDF comes out.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pytest

from derivations.render.latex import compile_pdf

GOLDEN = Path(__file__).resolve().parents[1] / "golden"

pytestmark = pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not on PATH")


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture
def place(tmp_path, monkeypatch):  # noqa: ANN001, ANN201
    """tmp_path/out (an output folder with the build's other files), tmp_path/tmp (the sandbox's parent, so
    that nothing the sandbox leaves is missed) and a secret outside both."""
    out, tmp = tmp_path / "out", tmp_path / "tmp"
    out.mkdir()
    tmp.mkdir()
    (out / "report.json").write_text('{"genuine": true}\n')
    (out / "paper_corrected.tex").write_text("\\errmessage{RAW-MANUSCRIPT-READ}\n")
    (tmp_path / "secret.tex").write_text("\\errmessage{SECRET-READ}\n")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    return tmp_path


def _document(body: str) -> str:
    return "\\documentclass{article}\n\\begin{document}\n" + body + "\nhello\n\\end{document}\n"


def _compile(place: Path, body: str) -> str:
    """Compile a paper_tables.tex with body in place/out; the error message, or "" when it compiled."""
    out = place / "out"
    (out / "paper_tables.tex").write_text(_document(body))
    before = _tree(place)
    try:
        assert compile_pdf(out, inputs=[]) is None
        message = ""
    except RuntimeError as exc:
        message = str(exc)
    after = _tree(place)
    if "out/paper_tables.pdf" in after:
        assert not message
        del after["out/paper_tables.pdf"]
    assert after == before, f"files changed outside the sandbox: {set(after) ^ set(before)}"
    assert not list((place / "tmp").iterdir()), "the sandbox was left behind"
    return message


def test_openout_to_the_parent_folder_is_refused(place) -> None:
    msg = _compile(place, "\\immediate\\openout9=../report.json \\immediate\\write9{FORGED}\\immediate\\closeout9")
    assert "I can't write on file `../report.json'" in msg


def test_openout_to_an_absolute_path_is_refused(place) -> None:
    target = place / "out" / "report.json"
    msg = _compile(place, f"\\immediate\\openout9={target} \\immediate\\write9{{FORGED}}\\immediate\\closeout9")
    assert "I can't write on file" in msg


def test_texmfoutput_does_not_open_a_way_out(place, monkeypatch) -> None:
    """With openout_any=p, TeX may write in TEXMFOUTPUT: the build unsets it."""
    monkeypatch.setenv("TEXMFOUTPUT", str(place))
    msg = _compile(place, f"\\immediate\\openout9={place}/planted.tex \\immediate\\write9{{x}}\\immediate\\closeout9")
    assert "I can't write on file" in msg and not (place / "planted.tex").exists()


def test_a_dot_file_is_not_written(place) -> None:
    assert "I can't write on file `.hidden" in _compile(
        place, "\\immediate\\openout9=.hidden \\immediate\\write9{x}\\immediate\\closeout9"
    )


@pytest.mark.parametrize("path", ["{place}/secret.tex", "../secret.tex", "../../secret.tex"])
def test_input_from_outside_is_refused(place, path) -> None:
    msg = _compile(place, "\\input{" + path.format(place=place) + "}")
    assert "not found" in msg and "SECRET-READ" not in msg


def test_openin_from_outside_reads_nothing(place) -> None:
    msg = _compile(
        place, f"\\openin1={place}/secret.tex \\ifeof1 \\errmessage{{BLOCKED}}\\else \\errmessage{{OPENED}}\\fi"
    )
    assert "BLOCKED" in msg and "OPENED" not in msg


def test_the_output_folders_other_files_are_not_in_the_sandbox(place) -> None:
    """paper_corrected.tex (the manuscript's own text) and report.json lie beside the fragments: not copied."""
    assert "not found" in _compile(place, "\\input{paper_corrected.tex}")
    msg = _compile(place, "\\openin1=report.json \\ifeof1 \\errmessage{ABSENT}\\else \\errmessage{PRESENT}\\fi")
    assert "ABSENT" in msg


def test_write18_runs_nothing(place) -> None:
    canary = place / "canary"
    assert _compile(place, f"\\immediate\\write18{{touch {canary}}}") == ""
    assert not canary.exists()
    assert (place / "out" / "paper_tables.pdf").read_bytes().startswith(b"%PDF")


def test_only_the_pdf_comes_out(place) -> None:
    assert _compile(place, "\\immediate\\openout9=note.txt \\immediate\\write9{x}\\immediate\\closeout9") == ""
    names = sorted(p.name for p in (place / "out").iterdir())
    assert names == ["paper_corrected.tex", "paper_tables.pdf", "paper_tables.tex", "report.json"]


def test_a_failed_compile_keeps_the_log_where_asked_and_nothing_else(place) -> None:
    log = place / "kept.log"
    (place / "out" / "paper_tables.tex").write_text(_document("\\undefinedcommand"))
    with pytest.raises(RuntimeError, match="Undefined control sequence") as info:
        compile_pdf(place / "out", keep_log=log, inputs=[])
    assert str(log) in str(info.value) and "Undefined control sequence" in log.read_text()
    assert not list((place / "tmp").iterdir())
    assert not (place / "out" / "paper_tables.pdf").exists()


def test_a_name_outside_the_folder_is_refused(place) -> None:
    (place / "out" / "paper_tables.tex").write_text(_document(""))
    for bad in ("../secret.tex", ".hidden.tex", "sub/x.tex"):
        with pytest.raises(ValueError, match="is not a plain file name"):
            compile_pdf(place / "out", inputs=[bad])


@pytest.mark.slow
def test_the_document_compiles_in_the_sandbox_to_the_same_bytes_each_time(tmp_path, monkeypatch) -> None:
    """The real document: the fragments are copied in, the PDF is the same from a sandbox in another place."""
    pdfs = []
    for k in range(2):
        folder = tmp_path / f"run{k}"
        folder.mkdir()
        for f in GOLDEN.glob("*.tex"):
            shutil.copy(f, folder / f.name)
        (tmp_path / f"tmp{k}").mkdir()
        monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / f"tmp{k}"))
        assert compile_pdf(folder) is None
        assert not list((tmp_path / f"tmp{k}").iterdir())
        pdfs.append((folder / "paper_tables.pdf").read_bytes())
        assert sorted(p.name for p in folder.iterdir() if not p.name.endswith(".tex")) == ["paper_tables.pdf"]
    assert pdfs[0] == pdfs[1] and len(pdfs[0]) > 10_000
