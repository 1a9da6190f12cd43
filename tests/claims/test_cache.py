"""The proof cache (derivations.claims.cache): it never changes a verdict, and it re-proves whatever changed.

A build with the cache gives the same report.json (times aside), .tex files and proofs/ as one without; each part
of a claim's key (its code, its printed forms, the versions of the toolkit, sympy and Python) re-proves it when
it changes; a corrupted, truncated or foreign entry is refused with one line on stderr and ignored; writes are
atomic; unchanged output files keep their modification time.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import pytest

import derivations
import derivations.claims.cache as cache_mod
from derivations import cli
from derivations.claims import registry, select, verify_all
from derivations.claims.cache import MAGIC, ProofCache, claim_key, lookup
from derivations.paper import SHIPPED, read_manuscript, shipped
from derivations.render import folder as output_folder

ROOT = Path(__file__).resolve().parents[2]
LABELS = ("(9)", "(14)")  # two quick claims that read two different displays


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache folder of the test's own, used by the command line too."""
    where = tmp_path / "cache"
    monkeypatch.setenv("DERIVATIONS_CACHE_DIR", str(where))
    monkeypatch.delenv("DERIVATIONS_NO_CACHE", raising=False)
    return where


def _warm(folder: Path) -> tuple[ProofCache, list[str]]:
    said: list[str] = []
    return ProofCache(folder, warn=said.append), said


def _same(a, b) -> bool:  # noqa: ANN001 - two lists of records, compared as report.json holds them
    from derivations.render.report import record_json

    def strip(r):  # noqa: ANN001, ANN202
        return {k: v for k, v in record_json(r).items() if k != "seconds"}

    return [strip(r) for r in a] == [strip(r) for r in b]


def test_a_second_run_reuses_every_record_and_gives_the_same_ones(folder: Path) -> None:
    plain = verify_all(LABELS, jobs=1)
    cold, said = _warm(folder)
    first = verify_all(LABELS, jobs=1, cache=cold)
    assert cold.hits == set() and cold.stored == {r.id for r in first}
    warm, said = _warm(folder)
    second = verify_all(LABELS, jobs=1, cache=warm)
    assert warm.hits == {r.id for r in second} and warm.stored == set()
    assert _same(plain, first) and _same(plain, second) and not said
    assert [r.seconds for r in second] == [r.seconds for r in first]  # the time its proof took


def test_one_changed_display_reproves_the_claims_that_read_it_only(folder: Path) -> None:
    verify_all(LABELS, jobs=1, cache=ProofCache(folder))
    text = SHIPPED.read_text(encoding="utf-8")
    edited = text.replace(
        r"\mathbf{A}_3^2 = \mathbf{A}_1 \mathbf{A}_2 \mathbf{A}_3 = -\mathbf{I}", r"\mathbf{A}_3^2 = -\mathbf{I}"
    )
    assert edited != text
    c, said = _warm(folder)
    again = verify_all(LABELS, jobs=1, cache=c, paper=edited)
    assert c.stored == {"(9)"} and c.hits == {"(14)"} and not said
    assert _same(again, verify_all(LABELS, jobs=1, paper=edited))


def test_a_display_that_only_moved_is_reused_where_it_is_now(folder: Path, tmp_path: Path) -> None:
    verify_all(LABELS, jobs=1, cache=ProofCache(folder))
    moved = tmp_path / "moved.md"
    moved.write_text("A line added above.\n\n" + SHIPPED.read_text(encoding="utf-8"), encoding="utf-8")
    c, _ = _warm(folder)
    again = verify_all(LABELS, jobs=1, cache=c, paper=moved)
    assert c.hits == set(LABELS)
    fresh = verify_all(LABELS, jobs=1, paper=moved)
    assert [r.located for r in again] == [r.located for r in fresh]
    assert all(str(moved) in w for r in again for w in r.located)
    assert _same(again, fresh)


def test_an_unread_record_that_names_its_place_is_proved_again_where_it_moved(folder: Path, tmp_path: Path) -> None:
    text = SHIPPED.read_text(encoding="utf-8").replace(
        r"\mathbf{B}_j \mathbf{A}_i. \quad (14)", r"\mathbf{B}_j \frac{. \quad (14)"
    )
    first = tmp_path / "a.md"
    first.write_text(text, encoding="utf-8")
    (rec,) = verify_all("(14)", jobs=1, cache=ProofCache(folder), paper=first)
    assert rec.status == "unread" and str(first) in rec.residual
    second = tmp_path / "b.md"
    second.write_text(text, encoding="utf-8")
    c, _ = _warm(folder)
    (again,) = verify_all("(14)", jobs=1, cache=c, paper=second)
    assert c.hits == set() and str(second) in again.residual and str(first) not in again.residual


def _key(c, m=None) -> str:  # noqa: ANN001
    key = claim_key(c, m or shipped())
    assert key is not None
    return key


@pytest.mark.parametrize("part", ["derivations", "sympy", "python", "code", "form"])
def test_each_part_of_the_key_reproves(
    part: str, folder: Path, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    verify_all("(9)", jobs=1, cache=ProofCache(folder))
    paper = None
    cache_mod.forget_code()
    try:
        if part == "derivations":
            monkeypatch.setattr(derivations, "__version__", derivations.__version__ + ".post1")
        elif part == "sympy":
            import sympy

            monkeypatch.setattr(sympy, "__version__", sympy.__version__ + ".post1")
        elif part == "python":
            monkeypatch.setattr(sys, "version", sys.version + " (another build)")
        elif part == "code":  # a comment added to a module the claim imports, in a copy of the package
            copy = tmp_path / "derivations"
            shutil.copytree(ROOT / "derivations", copy, ignore=shutil.ignore_patterns("__pycache__"))
            with open(copy / "core" / "algebra.py", "a", encoding="utf-8") as f:
                f.write("\n# a comment\n")
            monkeypatch.setattr(cache_mod, "_PACKAGE", copy)
        else:
            paper = SHIPPED.read_text(encoding="utf-8").replace(
                r"= -\mathbf{I}, \quad (9)", r"= -\mathbf{I} , \quad (9)"
            )
        c, _ = _warm(folder)
        (rec,) = verify_all("(9)", jobs=1, cache=c, paper=paper)
        assert c.hits == set() and c.stored == {"(9)"} and rec.status == "verified"
    finally:
        cache_mod.forget_code()


def test_the_key_follows_the_claims_own_imports(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A change to a renderer or to another section leaves a claim's key; one to its section, or to the core it
    imports, changes it."""
    (rot,) = [c for c in registry() if c.check.__module__.endswith(".rotations")][:1]
    (tra,) = [c for c in registry() if c.check.__module__.endswith(".translations")][:1]
    before = {c.id: _key(c) for c in (rot, tra)}
    copy = tmp_path / "derivations"
    shutil.copytree(ROOT / "derivations", copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(cache_mod, "_PACKAGE", copy)

    def keys_after(rel: str) -> dict[str, str]:
        with open(copy / rel, "a", encoding="utf-8") as f:
            f.write("\n# changed\n")
        cache_mod.forget_code()
        return {c.id: _key(c) for c in (rot, tra)}

    try:
        assert keys_after("render/latex.py") == before
        after = keys_after("claims/sections/rotations.py")
        assert after[rot.id] != before[rot.id] and after[tra.id] == before[tra.id]
        after = keys_after("proof/__init__.py")
        assert after[rot.id] != before[rot.id] and after[tra.id] != before[tra.id]
    finally:
        cache_mod.forget_code()


def _entry(folder: Path, claim: str = "(9)") -> Path:
    (c,) = select(claim)
    return folder / f"{_key(c)}.proof"


@pytest.mark.parametrize("damage", ["flip", "truncate", "foreign", "empty", "other-secret", "planted-pickle"])
def test_a_damaged_or_foreign_entry_is_refused_with_one_line_and_ignored(damage: str, folder: Path) -> None:
    (good,) = verify_all("(9)", jobs=1, cache=ProofCache(folder))
    path = _entry(folder)
    data = path.read_bytes()
    if damage == "flip":
        path.write_bytes(data[:-100] + bytes([data[-100] ^ 1]) + data[-99:])
    elif damage == "truncate":
        path.write_bytes(data[: len(data) // 2])
    elif damage == "foreign":
        path.write_bytes(b"\x89PNG\r\n\x1a\n" + os.urandom(200))
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "other-secret":  # an entry signed by another user's secret
        (folder / "secret").unlink()
    else:  # a pickle that would run code, with a well-formed header and a made-up signature
        import pickle

        evil = pickle.dumps(os.system)
        path.write_bytes(data[: data.index(b"\n", len(MAGIC) + 2) + 1] + b"\0" * 32 + evil)
    c, said = _warm(folder)
    (rec,) = verify_all("(9)", jobs=1, cache=c)
    assert c.hits == set() and rec.status == good.status == "verified"
    assert len(said) == 1 and "ignored 1 proof cache entry" in said[0] and "proved again" in said[0]
    again, said = _warm(folder)  # the entry was written anew
    verify_all("(9)", jobs=1, cache=again)
    assert again.hits == {"(9)"} and not said


def test_a_secret_others_may_read_disables_the_cache(folder: Path) -> None:
    verify_all("(9)", jobs=1, cache=ProofCache(folder))
    os.chmod(folder / "secret", 0o644)
    c, said = _warm(folder)
    (rec,) = verify_all("(9)", jobs=1, cache=c)
    assert rec.status == "verified" and c.hits == set() and c.stored == set()
    assert len(said) == 1 and "is not used" in said[0] and "read or written by others" in said[0]


def test_the_folder_and_secret_are_private_and_no_temporary_file_is_left(folder: Path) -> None:
    verify_all(LABELS, jobs=1, cache=ProofCache(folder))
    assert folder.stat().st_mode & 0o077 == 0 and (folder / "secret").stat().st_mode & 0o777 == 0o600
    names = sorted(p.name for p in folder.iterdir())
    assert names[-1] == "secret" and all(n.endswith(".proof") for n in names[:-1]) and len(names) == 3


def test_prune_keeps_the_most_recently_used(folder: Path) -> None:
    verify_all(LABELS, jobs=1, cache=ProofCache(folder))
    c = ProofCache(folder)
    lookup(c, select("(14)"), shipped())
    os.utime(_entry(folder, "(9)"), (1, 1))
    c.prune(keep=1)
    assert not _entry(folder, "(9)").exists() and _entry(folder, "(14)").exists()


def test_no_cache_on_the_command_line_neither_reads_nor_writes(
    folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = str(tmp_path / "out")
    assert cli.main(["--only", "(9)", "--quiet", "--no-cache", "--out", out]) == 0
    assert not folder.exists()
    assert cli.main(["check", "--only", "(9)", "--no-cache"]) == 0
    assert not folder.exists()
    assert cli.main(["--only", "(9)", "--quiet", "--out", out]) == 0
    assert "(1 from the proof cache)" not in capsys.readouterr().err and len(list(folder.glob("*.proof"))) == 1
    assert cli.main(["check", "--only", "(9)"]) == 0
    assert cli.main(["--only", "(9)", "--quiet", "--out", out]) == 0
    assert "(1 from the proof cache)" in capsys.readouterr().err


def test_a_corrupted_entry_on_the_command_line_is_one_warning(folder: Path, capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["check", "--only", "(9)"]) == 0
    _entry(folder).write_bytes(b"garbage")
    capsys.readouterr()
    assert cli.main(["check", "--only", "(9)"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert [line for line in err if "proof cache" in line] == [
        f"derivations: ignored 1 proof cache entry in {folder}: {_entry(folder).name}: not a proof cache entry; "
        "proved again"
    ]


def test_unchanged_output_files_keep_their_modification_time(tmp_path: Path) -> None:
    out = tmp_path / "out"
    files = {"proofs/section_II.v": b"Lemma a.\n", "proofs/Defs.v": b"Definition b.\n", "report.json": b"{}\n"}
    with output_folder.output_lock(out):
        output_folder.write_outputs(files, out, pdf=False, say=print)
    for p in (out / "proofs").iterdir():
        os.utime(p, ns=(10**18, 10**18))
    with output_folder.output_lock(out):
        output_folder.write_outputs({**files, "proofs/Defs.v": b"Definition c.\n"}, out, pdf=False, say=print)
    assert (out / "proofs" / "section_II.v").stat().st_mtime_ns == 10**18
    assert (out / "proofs" / "Defs.v").stat().st_mtime_ns != 10**18
    assert (out / "proofs" / "Defs.v").read_bytes() == b"Definition c.\n"


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _without_times(report: bytes) -> dict:
    data = json.loads(report)
    for c in data["claims"]:
        c.pop("seconds")
    data["summary"].pop("total_seconds")
    return data


@pytest.mark.slow
def test_a_build_from_the_cache_is_the_build_without_it(folder: Path, tmp_path: Path, records) -> None:  # noqa: ANN001
    """Byte for byte: .tex, proofs/, the corrected manuscript; report.json but for its times.  The cache is filled
    from the session's records (what run_claim gave), then a build without it and one from it are compared; the
    second build writes into the first's folder, and the Coq files it leaves unchanged keep their times."""
    c = ProofCache(folder)
    _, keys = lookup(c, registry(), shipped())
    for cid, key in keys.items():
        c.put(key, records[cid])
    out = tmp_path / "out"
    assert cli.main(["--out", str(out), "--quiet", "--no-pdf", "--no-cache"]) == 0
    without = _tree(out)
    times = {p.name: p.stat().st_mtime_ns for p in (out / "proofs").iterdir()}
    warm, said = _warm(folder)
    assert cli.main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    with_cache = _tree(out)
    assert set(without) == set(with_cache)
    differ = [n for n in without if n != "report.json" and without[n] != with_cache[n]]
    assert differ == []
    assert _without_times(without["report.json"]) == _without_times(with_cache["report.json"])
    assert {p.name: p.stat().st_mtime_ns for p in (out / "proofs").iterdir()} == times


def test_the_cache_in_a_manuscript_copy_is_keyed_by_content_not_name(folder: Path, tmp_path: Path) -> None:
    verify_all(LABELS, jobs=1, cache=ProofCache(folder))
    copy = tmp_path / "paper.md"
    copy.write_bytes(SHIPPED.read_bytes())
    m = read_manuscript(copy)
    c = ProofCache(folder)
    found, _ = lookup(c, select(list(LABELS)), m)
    assert sorted(found) == sorted(c.id for c in select(list(LABELS)))


def test_the_memoized_renderers_do_not_read_where_the_forms_are() -> None:
    """The memo's key leaves out located and relocated (a moved display is not typeset again): the renderers
    whose results it keeps must not read them."""
    renderers = sorted((ROOT / "derivations" / "render" / "latex").glob("*.py"))
    for path in [*renderers, ROOT / "derivations" / "render" / "coq.py", ROOT / "derivations" / "render" / "memo.py"]:
        source = path.read_text(encoding="utf-8")
        assert "located" not in source.replace("``located``", "").replace("``relocated``", ""), path.name
    from derivations.render.memo import _FIELDS

    assert "located" not in _FIELDS and "relocated" not in _FIELDS


def test_a_write_that_fails_leaves_no_entry_and_no_temporary_file(
    folder: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def fail(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    c, said = _warm(folder)
    monkeypatch.setattr(cache_mod.os, "replace", fail)
    (rec,) = verify_all("(9)", jobs=1, cache=c)
    monkeypatch.undo()
    assert rec.status == "verified" and c.stored == set()
    assert sorted(p.name for p in folder.iterdir()) == ["secret"]
    assert said == [
        f"could not write 1 proof cache entry to {folder}: No space left on device; the records were not stored"
    ]


def test_concurrent_runs_sharing_the_folder_leave_valid_entries(folder: Path) -> None:
    import subprocess

    env = {**os.environ, "PYTHONPATH": str(ROOT), "DERIVATIONS_CACHE_DIR": str(folder)}
    env.pop("DERIVATIONS_NO_CACHE", None)
    argv = [sys.executable, "-m", "derivations", "check", "--only", *LABELS]
    runs = [subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(3)]
    for p in runs:
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0 and b"proof cache" not in err, err
    c, said = _warm(folder)
    verify_all(LABELS, jobs=1, cache=c)
    assert c.hits == {r.id for r in select(list(LABELS))} and not said
    assert not [p.name for p in folder.iterdir() if p.name.startswith(".")]


def test_a_record_that_took_longer_than_the_time_limit_now_is_proved_again(folder: Path) -> None:
    """With a time limit below the time its proof took, the claim is run again under it, as without the cache."""
    (first,) = verify_all("(9)", jobs=1, cache=ProofCache(folder))
    c, _ = _warm(folder)
    limit = first.seconds / 2
    (again,) = verify_all("(9)", jobs=1, cache=c, timeout=limit)
    assert c.hits == set()
    assert again.status == "unread" or again.seconds < limit  # run under the limit: stopped, or within it
