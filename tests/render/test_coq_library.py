"""The checked-in Coq library of the paper's objects (derivations/render/coq_lib/Paper.v).

It compiles with coqc, uses no command that assumes or abandons a statement and no search tactic, its lemmas for
(9) and for the commutativity of left- and right-isoclinic matrices rest only on the standard library's axioms
of the real numbers, and a copy with one entry of A_1 changed is rejected.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

COQC = shutil.which("coqc")
needs_coq = pytest.mark.skipif(COQC is None, reason="coqc not on PATH (Debian's coq package provides it)")

LIBRARY = Path(__file__).resolve().parents[2] / "derivations" / "render" / "coq_lib" / "Paper.v"
#: the matrix operations and dual numbers Paper.v is stated over (compiled first)
MATRICES = LIBRARY.with_name("Matrices.v")
TIMEOUT = 120

#: Commands that would let a statement stand without proof, and the search tactics the library does without.
FORBIDDEN = ("Admitted", "Axiom", "Parameter", "Abort", "Hypothesis", "nsatz", "psatz", "lra", "nra", "lia", "nia")

#: Where the axioms of Coq's standard real numbers live (Coq 8.16: Coq.Reals.* and what Reals imports).
REALS_AXIOM_PREFIXES = (
    "ClassicalDedekindReals.",
    "FunctionalExtensionality.",
    "Rdefinitions.",
    "Raxioms.",
    "ConstructiveCauchyReals.",
    "Coq.Reals.",
)

#: Objects the library must define, named as in the paper.
NAMES = (
    "Record M4",
    "Lemma M4_ext",
    "Definition mmul",
    "Definition madd",
    "Definition msub",
    "Definition mneg",
    "Definition mscale",
    "Definition mtr",
    "Definition I4",
    "Definition O4",
    "Ltac mat_ring",
    "Ltac mat_field",
    "Record M3",
    "Definition m3mul",
    "Definition m3tr",
    "Definition I3",
    "Definition det3",
    "Definition det4",
    "Record D",
    "Lemma D_ext",
    "Definition dmul",
    "Definition eps",
    "Lemma eps_sq",
    "Ltac dual_ring",
    "Record M4D",
    "Lemma M4D_ext",
    "Definition dmmul",
    "Definition RL",
    "Definition RR",
    "Definition A1",
    "Definition A2",
    "Definition A3",
    "Definition B1",
    "Definition B2",
    "Definition B3",
    "Lemma eq7",
    "Lemma eq8",
    "Lemma eq9",
    "Lemma eq10",
    "Lemma eq11",
    "Lemma prop2_RL_RR_comm",
)


def _coqc(folder: Path, *args: str) -> list[str]:
    assert COQC is not None
    return [COQC, "-q", "-R", str(folder), "Paper", *args]


def _tampered(text: str) -> str:
    """The library with entry (1, 4) of A_1 changed from -1 to 1."""
    new, count = re.subn(r"(Definition A1 : M4 := mkM4\n  0 0 0 )\(-1\)", r"\g<1>1", text)
    assert count == 1, "A_1's first row not found as expected"
    return new


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """Compile the library, and (in parallel, on a second core) the tampered copy."""
    good = tmp_path_factory.mktemp("coq_lib")
    bad = tmp_path_factory.mktemp("coq_lib_tampered")
    text = LIBRARY.read_text(encoding="utf-8")
    for folder in (good, bad):
        (folder / "Matrices.v").write_text(MATRICES.read_text(encoding="utf-8"), encoding="utf-8")
        subprocess.run(_coqc(folder, "Matrices.v"), cwd=folder, check=True, capture_output=True, timeout=TIMEOUT)
    (good / "Paper.v").write_text(text, encoding="utf-8")
    (bad / "Paper.v").write_text(_tampered(text), encoding="utf-8")
    tampered = subprocess.Popen(
        _coqc(bad, "Paper.v"), cwd=bad, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        result = subprocess.run(_coqc(good, "Paper.v"), cwd=good, capture_output=True, text=True, timeout=TIMEOUT)
        yield good, result, tampered
    finally:
        if tampered.poll() is None:
            tampered.kill()
        tampered.communicate()


def test_the_library_names_the_papers_objects():
    text = LIBRARY.read_text(encoding="utf-8") + MATRICES.read_text(encoding="utf-8")
    missing = [n for n in NAMES if not re.search(rf"^{re.escape(n)}\b", text, re.MULTILINE)]
    assert not missing, missing


@pytest.mark.parametrize("library", [LIBRARY, MATRICES], ids=lambda p: p.name)
def test_no_forbidden_command_or_search_tactic(library):
    text = library.read_text(encoding="utf-8")
    found = [(w, text[: m.start()].count("\n") + 1) for w in FORBIDDEN for m in re.finditer(rf"\b{w}\b", text)]
    assert not found, f"forbidden words (word, line): {found}"


@needs_coq
def test_the_library_compiles(compiled):
    folder, result, _ = compiled
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert (folder / "Paper.vo").exists()


def _axioms(output: str) -> list[str]:
    """The axiom names in Print Assumptions output: the lines that start in column 0 (types are indented)."""
    return [
        line.strip()
        for line in output.splitlines()
        if line.strip() and not line[0].isspace() and line.strip() not in ("Axioms:", "Closed under the global context")
    ]


@needs_coq
def test_lemmas_rest_only_on_the_reals_axioms(compiled):
    folder, result, _ = compiled
    assert result.returncode == 0, result.stderr[-3000:]
    check = folder / "Assumptions.v"
    check.write_text(
        "From Paper Require Import Paper.\nPrint Assumptions eq9.\nPrint Assumptions prop2_RL_RR_comm.\n",
        encoding="utf-8",
    )
    out = subprocess.run(_coqc(folder, "Assumptions.v"), cwd=folder, capture_output=True, text=True, timeout=TIMEOUT)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    reports = out.stdout.count("Axioms:") + out.stdout.count("Closed under the global context")
    assert reports == 2, out.stdout
    names = _axioms(out.stdout)
    foreign = [n for n in names if not n.startswith(REALS_AXIOM_PREFIXES)]
    assert not foreign, f"assumptions outside Coq's standard Reals axioms: {foreign}\n{out.stdout}"
    assert not any(n.startswith(("Paper.", "Top.")) for n in names), names


@needs_coq
def test_a_tampered_basis_matrix_is_rejected(compiled):
    _, _, tampered = compiled
    stdout, stderr = tampered.communicate(timeout=TIMEOUT)
    assert tampered.returncode != 0, "coqc accepted a copy with A_1's entry (1, 4) changed"
    lines = [int(n) for n in re.findall(r"line (\d+)", stdout + stderr)]
    first_use = LIBRARY.read_text(encoding="utf-8").splitlines().index("Lemma eq7 : forall l0 l1 l2 l3 : R,") + 1
    assert lines and min(lines) >= first_use, f"rejected before any lemma about A_1:\n{stdout}{stderr}"
