"""What a build writes and keeps: the user's files in proofs/, the manuscript's line endings in the corrected
manuscript and a diff that ``patch -p1`` applies, an output folder that cannot be written refused before any
proof (real read-only mounts and immutable folders), a writable mount point inside a read-only folder.

The proofs are not run here: ``verify_all`` is replaced by copies of the session's records (the shipped
transcription's, which are the records of any manuscript with the same text up to line endings).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from derivations import cli as build
from derivations.claims import Record, verify
from derivations.cli import main
from derivations.paper import read_manuscript, shipped
from derivations.render import outputs
from derivations.render.correct import corrected_manuscript, unified_diff

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def _copies(records) -> list[Record]:  # noqa: ANN001
    return [Record(**{**r.__dict__}) for r in records.values()]


def _must_not_prove(*args: object, **kwargs: object) -> object:
    raise AssertionError("the proofs ran before the output folder was found unwritable")


@pytest.fixture
def proving(records, monkeypatch):  # noqa: ANN001, ANN201
    """The build's proofs, replaced by copies of the session's records; the slow renderers of the LaTeX
    fragments, report.json and the Coq sections by stand-ins (the same file names, a line each).  The
    corrected manuscript and its diff are the real ones."""
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records))
    monkeypatch.setattr(outputs, "fragment", lambda recs, name: f"% {name}\n")
    monkeypatch.setattr(outputs, "report_json", lambda recs, **kw: b"{}\n")
    monkeypatch.setattr(outputs, "coq_section", lambda recs, section: f"(* section {section} *)\n".encode())


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _no_leftovers(out: Path) -> None:
    left = [p.name for p in (*out.parent.iterdir(), *out.iterdir()) if p.name.startswith(".build-")]
    assert not left, f"temporary files left behind: {left}"


# ----------------------------------------------------------------------------- real mounts


def _run(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(list(argv), capture_output=True, text=True, timeout=60)


@contextlib.contextmanager
def _mounted(where: Path, *how: str) -> Iterator[Path]:
    """``mount how... where`` for the test; skipped (with the reason) where mounting is impossible."""
    where.mkdir(parents=True, exist_ok=True)
    if shutil.which("mount") is None:
        pytest.skip("no mount command: cannot make a real read-only location")
    done = _run("mount", *how, str(where))
    if done.returncode != 0:
        pytest.skip(f"cannot mount here (needs root with CAP_SYS_ADMIN): {done.stderr.strip()}")
    try:
        yield where
    finally:
        _run("umount", "-l", str(where))


def _read_only(where: Path) -> None:
    done = _run("mount", "-o", "remount,ro", str(where))
    assert done.returncode == 0, done.stderr
    with pytest.raises(OSError, match="Read-only file system"):
        (where / "probe").write_text("x")


def _tmpfs(where: Path) -> contextlib.AbstractContextManager[Path]:
    return _mounted(where, "-t", "tmpfs", "-o", "size=64m", "tmpfs")


# ----------------------------------------------------------------------------- 1. proofs/ keeps the user's files


def _user_files(out: Path) -> dict[str, bytes]:
    mine = {
        "proofs/mine.v": b"Lemma mine : True. Proof. exact I. Qed.\n",
        "proofs/sub/keep.txt": b"kept\n",
        "proofs/section_II.vo": b"a compiled file the user made",
        "notes.txt": b"kept too\n",
    }
    for name, data in mine.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_bytes(data)
    return mine


def _check_rebuild(out: Path) -> None:
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    built = _tree(out)
    section = next(n for n in built if re.fullmatch(r"proofs/section_\w+\.v", n))
    (out / section).write_bytes(b"tampered")
    (out / "proofs" / "Makefile").write_bytes(b"tampered")
    mine = _user_files(out)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    after = _tree(out)
    for name, data in mine.items():
        assert after.get(name) == data, f"{name} was not kept"
    for name, data in built.items():
        assert after[name] == data, f"{name} is not the build's"
    assert set(after) == set(built) | set(mine)
    _no_leftovers(out)


def test_a_rebuild_keeps_the_users_files_in_proofs(tmp_path, proving) -> None:
    _check_rebuild(tmp_path / "out")


def test_a_rebuild_into_a_mount_point_keeps_the_users_files_in_proofs(tmp_path, proving) -> None:
    with _tmpfs(tmp_path / "mnt") as out:
        _check_rebuild(out)


def test_a_symlink_in_proofs_is_kept_as_a_symlink(tmp_path, proving) -> None:
    out = tmp_path / "out"
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    (out / "proofs" / "elsewhere").symlink_to(tmp_path)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    assert os.readlink(out / "proofs" / "elsewhere") == str(tmp_path)


# ----------------------------------------------------------------------------- 2. line endings and the diff


def _endings(text: bytes) -> list[bytes]:
    return re.findall(rb"\r\n|\r|\n", text)


def _patch_or_skip() -> str:
    exe = shutil.which("patch")
    if exe is None:
        pytest.skip("GNU patch is not installed: cannot apply the diff")
    return exe


def _patched(folder: Path, diff: Path) -> subprocess.CompletedProcess[str]:
    with diff.open("rb") as f:
        return subprocess.run(
            [_patch_or_skip(), "-p1", "--batch"], cwd=folder, stdin=f, capture_output=True, text=True, timeout=60
        )


def _with_endings(text: str, endings: list[str]) -> str:
    lines = text.split("\n")
    assert len(lines) == len(endings) + 1
    return "".join(line + end for line, end in zip(lines, [*endings, ""]))


@pytest.mark.parametrize("style", ["crlf", "mixed", "mixed-no-final-newline"])
def test_the_corrected_manuscript_keeps_the_line_endings_and_the_diff_applies(
    tmp_path, proving, monkeypatch, style
) -> None:
    source = shipped().source
    n = source.count("\n")
    if style == "crlf":
        ends = ["\r\n"] * n
    else:
        ends = [("\r\n", "\n", "\r")[k % 3] for k in range(n)]
    text = _with_endings(source, ends)
    if style == "mixed-no-final-newline":
        text = text.rstrip("\r\n") + " "
        source = source.rstrip("\n") + " "
        ends = ends[: source.count("\n")]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "drafts").mkdir()
    paper = Path("drafts") / "revision 2.md"  # relative, with a space: the diff names it as given
    paper.write_bytes(text.encode("utf-8"))
    assert main(["--paper", str(paper), "--out", "out", "--quiet", "--no-pdf"]) == 0
    corrected = (tmp_path / "out" / "paper_corrected.md").read_bytes()
    lf = (GOLDEN / "paper_corrected.md").read_text(encoding="utf-8")
    if style == "mixed-no-final-newline":
        lf = lf.rstrip("\n") + " "
    assert corrected == _with_endings(lf, ends).encode("utf-8")  # byte for byte, every line keeps its ending
    assert _endings(corrected) == _endings(text.encode())
    diff = (tmp_path / "out" / "paper_corrected.diff").read_bytes()
    assert diff.startswith(b"--- a/drafts/revision 2.md\t\n+++ b/drafts/revision 2.md\t\n")
    done = _patched(tmp_path, tmp_path / "out" / "paper_corrected.diff")
    assert done.returncode == 0, done.stdout + done.stderr
    assert paper.read_bytes() == corrected
    assert read_manuscript(paper).source == lf or style != "crlf"


def test_a_multi_line_display_keeps_its_crlf_inside() -> None:
    """The corrected lines of a display written over several lines keep their CRLF, and so do its other lines:
    the erratum (29), its matrix rows one per line."""
    ref = shipped()
    item = ref.resolve("(29)")
    lines = item.text.replace(" \\\\ ", " \\\\\n")
    assert lines.count("\n") > 4
    src = ref.source[: item.span[0]] + lines + ref.source[item.span[1] :]
    m = read_manuscript(src)
    records = verify("(29)", paper=m)
    assert [r.status for r in records] == ["erratum"]
    raw = src.replace("\n", "\r\n")
    out, uncorrected = corrected_manuscript(m, records, original=raw)
    assert uncorrected == [] and out != raw
    assert re.findall(r"\r\n|\r|\n", out) == re.findall(r"\r\n|\r|\n", raw)  # every line keeps its CRLF
    changed = [d for d in unified_diff(raw, out, "p.md").splitlines(keepends=True)[2:] if d[0] in "+-"]
    assert changed and all(d.endswith("\r\n") for d in changed)
    assert len(changed) < lines.count("\n")  # only the corrected rows change, not the whole display


def test_a_latex_manuscript_with_crlf(tmp_path, proving) -> None:
    from derivations.paper import to_latex

    paper = tmp_path / "paper.tex"
    lf = to_latex(shipped())
    paper.write_bytes(lf.replace("\n", "\r\n").encode())
    out = tmp_path / "out"
    assert main(["--paper", str(paper), "--out", str(out), "--quiet", "--no-pdf"]) == 0
    corrected = (out / "paper_corrected.tex").read_bytes()
    assert b"\r\n" in corrected and not re.search(rb"(?<!\r)\n", corrected)
    assert (out / "paper_corrected.diff").read_bytes().startswith(b"--- a/paper.tex\n+++ b/paper.tex\n")
    assert _patched(tmp_path, out / "paper_corrected.diff").returncode == 0
    assert paper.read_bytes() == corrected


def test_the_shipped_transcription_keeps_its_fixed_name(records, proving) -> None:
    files = outputs.render(_copies(records), total_seconds=0.0)
    assert files["paper_corrected.diff"].startswith(b"--- a/paper.md\n+++ b/paper.md\n")


@pytest.mark.parametrize(
    "name,header",
    [
        ("rev.md", "a/rev.md"),
        ("my paper.md", "a/my paper.md\t"),
        ('odd"name\\.md', '"a/odd\\"name\\\\.md"'),
        ("tab\there.md", '"a/tab\\there.md"'),
    ],
)
def test_the_diff_names_the_input_so_that_patch_finds_it(tmp_path, proving, monkeypatch, name, header) -> None:
    monkeypatch.chdir(tmp_path)
    Path(name).write_text(shipped().source, encoding="utf-8")
    assert main(["--paper", name, "--out", "out", "--quiet", "--no-pdf"]) == 0
    diff = (tmp_path / "out" / "paper_corrected.diff").read_text(encoding="utf-8")
    assert diff.startswith(f"--- {header}\n")
    done = _patched(tmp_path, tmp_path / "out" / "paper_corrected.diff")
    assert done.returncode == 0, done.stdout + done.stderr
    assert Path(name).read_bytes() == (tmp_path / "out" / "paper_corrected.md").read_bytes()


def test_an_absolute_path_is_named_by_its_file_name(tmp_path, proving) -> None:
    paper = tmp_path / "abs.md"
    paper.write_text(shipped().source, encoding="utf-8")
    assert main(["--paper", str(paper), "--out", str(tmp_path / "out"), "--quiet", "--no-pdf"]) == 0
    assert (tmp_path / "out" / "paper_corrected.diff").read_text().startswith("--- a/abs.md\n+++ b/abs.md\n")


# ----------------------------------------------------------------------------- 4. unwritable output folders


def test_a_read_only_tmpfs_is_refused_before_any_proof(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(build, "verify_all", _must_not_prove)
    with _tmpfs(tmp_path / "ro") as ro:
        (ro / "table_I.tex").write_text("previous")
        _read_only(ro)
        for out in (ro, ro / "new", ro / "a" / "b"):
            assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 2
            err = capsys.readouterr().err
            assert re.search(rf"error: cannot write to {re.escape(str(out))}: .*Read-only file system", err), err
        assert sorted(p.name for p in ro.iterdir()) == ["table_I.tex"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".build-")]


def test_a_read_only_bind_mount_is_refused_before_any_proof(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(build, "verify_all", _must_not_prove)
    src = tmp_path / "src"
    src.mkdir()
    (src / "report.json").write_text("previous")
    with _mounted(tmp_path / "out", "--bind", str(src)) as out:
        done = _run("mount", "-o", "remount,ro,bind", str(out))
        assert done.returncode == 0, done.stderr
        assert main(["--out", str(out), "--quiet"]) == 2
        assert "Read-only file system" in capsys.readouterr().err
        assert (out / "report.json").read_text() == "previous"


def test_an_immutable_folder_is_refused_before_any_proof(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(build, "verify_all", _must_not_prove)
    out = tmp_path / "out"
    out.mkdir()
    if shutil.which("chattr") is None or _run("chattr", "+i", str(out)).returncode != 0:
        pytest.skip("chattr +i is not possible here (needs root and a file system with the immutable flag)")
    try:
        assert main(["--out", str(out), "--quiet"]) == 2
        assert re.search(r"cannot write to .*out: .*Operation not permitted", capsys.readouterr().err)
    finally:
        _run("chattr", "-i", str(out))


def test_a_writable_mount_point_in_a_read_only_folder_is_built_in_place(tmp_path, proving) -> None:
    """A docker volume in a read-only root: the lock and the new outputs stay inside the mount point."""
    with _tmpfs(tmp_path / "root") as root:
        (root / "out").mkdir()
        _read_only(root)
        with _tmpfs(root / "out") as out:
            (out / "notes.txt").write_text("kept")
            assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
            assert (out / "report.json").is_file() and (out / "notes.txt").read_text() == "kept"
            assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
            _no_leftovers(out)
