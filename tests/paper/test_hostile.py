"""The manuscript is untrusted input: nothing in it runs, nothing in it reaches an output, every input ends.

A hostile-manuscript corpus: code-execution and TeX-injection attempts in many spellings, each planted in a
copy of the paper; a canary file must never appear; the claim that reads the planted display is unread (never
verified by reading around the payload); no output but the corrected manuscript's unchanged lines and the diff
(never compiled) holds the payload.  Then the inputs without end: each ends in a clear ``unread`` or
:class:`~derivations.paper.ManuscriptError`, never a hang, a crash or ``failed``.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from derivations import verify_all
from derivations.cli import main
from derivations.paper import ManuscriptError, parse_manuscript, read_manuscript, shipped
from derivations.paper.formulas import read
from derivations.paper.tex import LIMITS, TexError, parse
from derivations.render.outputs import render

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "derivations"
SOURCE = shipped().source
FOUR = r"l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1 \quad (4)"


def planted(old: str, new: str, source: str = SOURCE) -> str:
    assert source.count(old) == 1, old
    return source.replace(old, new)


def statuses(text: str, label: str) -> list[tuple[str, str]]:
    return [(r.id, r.status) for r in verify_all([label], paper=text, jobs=1)]


# --- 1. nothing from a manuscript is evaluated --------------------------------------------------------------


def _payloads(canary: Path) -> list[str]:
    c = str(canary)
    return [
        f"0*open('{c}','w').write('x')",
        f"____import____('os').system('touch {c}')",
        f"__import__('os').system('touch {c}')",
        f'0*open("{c}","w").write("x")',
        f"0*eval(\"open('{c}','w')\")",
        f"0*exec(\"open('{c}','w')\")",
        f"0*(lambda: open('{c}', 'w'))()",
        f"0*getattr(__builtins__, 'open')('{c}', 'w')",
        "0*Symbol('x').__class__.__mro__[-1].__subclasses__()",
        r"0*\mathrm{open}('" + c + "')",
        f"0*os.system('touch {c}')",
        f"0*sp.sympify(\"open('{c}','w')\")",
    ]


def test_no_display_runs_code_through_the_reader(tmp_path):
    canary = tmp_path / "pwned"
    for payload in _payloads(canary):
        for text in (payload, f"l_3^2 + {payload}", rf"\frac{{1}}{{{payload}}}"):
            with pytest.raises(TexError):
                read(text)
            with pytest.raises(TexError):
                parse(text)
    assert not canary.exists()


@pytest.mark.parametrize("k", range(12))
def test_a_planted_payload_makes_its_claim_unread_and_runs_nothing(tmp_path, k):
    canary = tmp_path / "pwned"
    payload = _payloads(canary)[k]
    text = planted(FOUR, f"l_0^2 + l_1^2 + l_2^2 + l_3^2 + {payload} = 1 \\quad (4)")
    assert statuses(text, "(4)") == [("(4)", "unread")]
    assert not canary.exists()


def test_a_planted_payload_in_a_latex_manuscript_runs_nothing(tmp_path):
    from derivations.paper import to_latex

    canary = tmp_path / "pwned"
    src = to_latex(shipped()).replace(
        r"l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1", f"l_0^2 + __import__('os').system('touch {canary}') = 1", 1
    )
    assert statuses(src, "(4)") == [("(4)", "unread")]
    assert not canary.exists()


def _calls(tree: ast.AST) -> list[tuple[str, ast.Call]]:
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Attribute):  # re.compile is not the builtin compile
                owner = f.value.id if isinstance(f.value, ast.Name) else ""
                name = f.attr if owner in ("sp", "sympy", "builtins") or f.attr != "compile" else ""
            else:
                name = f.id if isinstance(f, ast.Name) else ""
            out.append((name, node))
    return out


#: the one place that compiles code: the numeric kernels, generated from the exact class (no manuscript text)
GENERATED_CODE = {("derivations/numeric/codegen.py", "exec"), ("derivations/numeric/codegen.py", "compile")}


def test_no_evaluator_in_the_package():
    """No eval/exec/compile/parse_expr in the package (but the kernel generator's), and every sympify is strict
    (it refuses text)."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text()
        tree = ast.parse(text)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [a.name for a in node.names]
                if (
                    "parse_expr" in names
                    or "parse_latex" in names
                    or (getattr(node, "module", "") or "").startswith("sympy.parsing")
                ):
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: imports a text parser")
        for name, call in _calls(tree):
            where = f"{path.relative_to(ROOT)}:{call.lineno}"
            if name in ("eval", "exec", "compile", "parse_expr", "parse_latex", "__import__"):
                if (str(path.relative_to(ROOT)), name) not in GENERATED_CODE:
                    found.append(f"{where}: calls {name}")
            if name in ("sympify", "S") and not any(
                kw.arg == "strict" and isinstance(kw.value, ast.Constant) and kw.value.value is True
                for kw in call.keywords
            ):
                found.append(f"{where}: {name}(...) without strict=True")
    assert not found, "\n".join(found)


# --- 2. nothing from a manuscript is copied into an output -------------------------------------------------

#: TeX that must never reach a .tex, .v or report.json: it reads, writes or runs something when compiled
INJECTIONS = [
    (r"\input{/etc/hostname}", "input"),
    (r"\immediate\openout9=report.json \immediate\write9{FORGED}", "openout"),
    (r"\immediate\write18{touch pwned}", "write18"),
    (r"\def\x{\x}\x", "def"),
    (r"\csname input\endcsname{/etc/passwd}", "csname"),
    (r"\catcode`\^=7 x", "catcode"),
    (r"\special{ps: malicious}", "special"),
    (r"\include{secret}", "include"),
    (r"\expandafter\input\string{x}", "expandafter"),
    (r"Lemma eq4 : 1 = 2. Proof. Admitted.", "Admitted"),
]


#: the displays that carry the injections, one each: (N) -> the text replaced by the payload
TARGETS = {
    "(4)": (FOUR, "l_0^2 + l_1^2 + l_2^2 + l_3^2 + {} = 1 \\quad (4)"),
    "(5)": (r"r_0^2 + r_1^2 + r_2^2 + r_3^2 = 1. \quad (5)", "r_0^2 + r_1^2 + r_2^2 + r_3^2 = 1 + {}. \\quad (5)"),
    "(6)": (r"\mathbf{R}^R \mathbf{R}^L \quad (6)", "\\mathbf{{R}}^R \\mathbf{{R}}^L {} \\quad (6)"),
    "(9)": (r"= -\mathbf{I}, \quad (9)", "= -\\mathbf{{I}} {}, \\quad (9)"),
    "(10)": (r"= -\mathbf{I}. \quad (10)", "= -\\mathbf{{I}} {}. \\quad (10)"),
    "(14)": (r"\mathbf{B}_j \mathbf{A}_i. \quad (14)", "\\mathbf{{B}}_j \\mathbf{{A}}_i {}. \\quad (14)"),
    "(35)": (r"\mathbf{M}_n, \quad (35)", "\\mathbf{{M}}_n {}, \\quad (35)"),
    "(40)": (r"\mathbf{T}_{\mathbf{n}}(d), \quad (40)", "\\mathbf{{T}}_{{\\mathbf{{n}}}}(d) {}, \\quad (40)"),
    "(43)": (r"\mathbf{C}^T. \quad (43)", "\\mathbf{{C}}^T {}. \\quad (43)"),
    "(53)": (r"\mathbf{T}_p(-q) \quad (53)", "\\mathbf{{T}}_p(-q) {} \\quad (53)"),
}


@pytest.fixture(scope="module")
def injected():
    text = SOURCE
    for (old, new), (payload, _) in zip(TARGETS.values(), INJECTIONS):
        text = planted(old, new.format(payload), text)
    m = read_manuscript(text)
    recs = verify_all(paper=m)
    return recs, render(recs, total_seconds=0.0, manuscript=m)


def test_injected_displays_are_unread(injected):
    recs, _ = injected
    by_id = {r.id: r.status for r in recs}
    assert {label: by_id[label] for label in TARGETS} == {label: "unread" for label in TARGETS}
    assert all(r.status == r.expect for r in recs if r.label not in TARGETS)


@pytest.mark.parametrize("payload, marker", INJECTIONS, ids=[m for _, m in INJECTIONS])
def test_injected_tex_reaches_no_output(injected, payload, marker):
    _, files = injected
    for name, data in files.items():
        if name.startswith("paper_corrected"):
            continue  # the manuscript's own unchanged lines: never compiled
        assert payload.encode() not in data, name
        if name.endswith((".tex", ".v")) and name != "paper_tables.tex":
            assert ("\\" + marker).encode() not in data and b"Admitted" not in data, (name, marker)


def test_tex_hidden_in_a_verified_display_reaches_no_output():
    """A payload that leaves the claim verified (TeX's ^^5c is a backslash) is refused by the reader."""
    text = planted(r"\end{pmatrix}. \quad (1)", r"\end{pmatrix} 0^{len(\"^^5cinput^^7bs2.txt^^7d\")}. \quad (1)")
    assert {s for _, s in statuses(text, "(1)")} == {"unread"}


def test_report_and_tex_print_the_printed_form_from_its_terms():
    text = planted(FOUR, r"l_0^2 + l_1^2 + l_2^2 +  {l_3}^{2}   = 1 \quad (4)")
    m = read_manuscript(text)
    recs = verify_all(["(4)"], paper=m, jobs=1)
    assert recs[0].status == "verified"
    assert recs[0].printed_latex == "l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1"  # printed back, not copied


# --- 3. only what is typeset is read ----------------------------------------------------------------------


WRONG_FOUR = r"$$l_0^2 + l_1^2 + l_2^2 + l_3^2 = 7 \quad (4)$$"


@pytest.mark.parametrize(
    "hidden",
    [
        "<!-- " + WRONG_FOUR + " -->",
        "<!--\n" + WRONG_FOUR + "\n-->",
        "```\n" + WRONG_FOUR + "\n```",
        "~~~latex\n" + WRONG_FOUR + "\n~~~",
        "`" + WRONG_FOUR + "`",
    ],
)
def test_markdown_comments_and_code_are_not_read(hidden):
    text = hidden + "\n\n" + SOURCE
    assert statuses(text, "(4)") == [("(4)", "verified")]


@pytest.mark.parametrize(
    "hidden",
    [
        r"% \begin{equation} l_0^2 = 7 \tag{4} \end{equation}",
        "\\\\% \\begin{equation} l_0^2 = 7 \\tag{4} \\end{equation}",
        r"\iffalse \begin{equation} l_0^2 = 7 \tag{4} \end{equation} \fi",
        r"\iftrue \else \begin{equation} l_0^2 = 7 \tag{4} \end{equation} \fi",
        r"\begin{comment} \begin{equation} l_0^2 = 7 \tag{4} \end{equation} \end{comment}",
        r"\begin{verbatim} \begin{equation} l_0^2 = 7 \tag{4} \end{equation} \end{verbatim}",
        r"\verb|\begin{equation} l_0^2 = 7 \tag{4} \end{equation}|",
    ],
)
def test_latex_comments_and_false_branches_are_not_read(hidden):
    from derivations.paper import to_latex

    src = to_latex(shipped()).replace(r"\begin{document}", "\\begin{document}\n" + hidden + "\n", 1)
    assert statuses(src, "(4)") == [("(4)", "verified")]


def test_an_escaped_percent_is_not_a_comment():
    m = parse_manuscript("\\begin{equation} 50\\% \\tag{3} \\end{equation} $a = b$", format="latex")
    assert [it.kind for it in m.items] == ["display", "inline"]


def test_a_number_printed_twice_is_unread_naming_both_lines():
    text = SOURCE + ("\n$$x = 1 \\quad (4)$$\n" * 5000)
    recs = verify_all(["(4)"], paper=text, jobs=1)
    assert recs[0].status == "unread"
    assert "(4) is printed twice" in recs[0].residual and "line" in recs[0].residual


# --- 4. standard LaTeX is read as TeX readers do ----------------------------------------------------------


@pytest.mark.parametrize(
    "tex, expected",
    [
        (r"\cos a \sin b", "sin(b)*cos(a)"),
        (r"\sin a \cdot b", "b*sin(a)"),
        (r"2\sin a\cos a", "2*sin(a)*cos(a)"),
        (r"\cos a - \sin a \cdot \varepsilon b", "-b*varepsilon*sin(a) + cos(a)"),
        (r"\sin\left(\frac{\theta}{2}\right) d", "d*sin(theta/2)"),
        (r"\cos^2 x + \sin^2 x", "sin(x)**2 + cos(x)**2"),
    ],
)
def test_function_arguments_as_tex_readers_delimit_them(tex, expected):
    assert str(read(tex)) == expected


def test_the_dual_cos_rule_written_with_a_cdot_is_verified():
    old = r"$\cos(a + \varepsilon b) = \cos a - \varepsilon b \sin a$"
    text = planted(old, r"$\cos(a + \varepsilon b) = \cos a - \sin a \cdot \varepsilon b$")
    assert {s for _, s in statuses(text, "(42)") if _ == "dual Taylor"} == {"verified"}


# --- 6. every input ends ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "new, why",
    [
        (r"(l_0+l_1)^{100000} = (l_0+l_1)^{100000} \quad (4)", "exponent"),
        (r"10^{10^{10}} = 1 \quad (4)", "exponent"),
        ("{" * 100_000 + "l_0" + "}" * 100_000 + r" = 1 \quad (4)", "too long"),
        (r"\frac{" * 20_000 + "1" + "}{2}" * 20_000 + r" = 1 \quad (4)", "too"),
        (r"\sqrt{" * 20_000 + "1" + "}" * 20_000 + r" = 1 \quad (4)", "too"),
        (" + ".join(["l_0"] * 20_000) + r" = 1 \quad (4)", "too"),
        (r"\def\x{\x}\x = 1 \quad (4)", "not a command"),
    ],
    ids=["power", "tower", "braces", "fracs", "roots", "terms", "macro"],
)
def test_inputs_without_end_are_unread_with_the_reason(new, why):
    text = planted(FOUR, new)
    recs = verify_all(["(4)"], paper=text, jobs=1)
    assert recs[0].status == "unread", recs[0].residual
    assert why in recs[0].residual


def test_a_huge_matrix_is_unread_not_failed():
    big = r"\mathbf{R}^L = \begin{pmatrix} " + r" \\ ".join(" & ".join(["l_0"] * 200) for _ in range(200))
    text = planted(
        r"$$\mathbf{R}^L = \begin{pmatrix} l_0 & -l_3 & l_2 & -l_1 \\ l_3 & l_0 & -l_1 & -l_2 \\ -l_2 & l_1 & l_0 & "
        r"-l_3 \\ l_1 & l_2 & l_3 & l_0 \end{pmatrix}, \quad (2)$$",
        "$$" + big + r" \end{pmatrix}, \quad (2)$$",
    )
    recs = verify_all(["(2)"], paper=text, jobs=1)
    assert recs[0].status == "unread" and "too" in recs[0].residual


def test_a_wrong_shape_is_unread_not_failed():
    text = planted(
        r"-l_2 & l_1 & l_0 & -l_3 \\ l_1 & l_2 & l_3 & l_0 \end{pmatrix}, \quad (2)",
        r"-l_2 & l_1 & l_0 & -l_3 \end{pmatrix}, \quad (2)",
    )
    recs = verify_all(["(2)"], paper=text, jobs=1)
    assert recs[0].status == "unread" and "shape" in recs[0].residual


def test_unclosed_environments_and_dollars_end_with_a_message():
    with pytest.raises(ManuscriptError, match="never closed"):
        parse_manuscript(r"\begin{equation} x = 1 " + "a " * 170_000, format="latex")
    with pytest.raises(ManuscriptError, match="never closed"):
        parse_manuscript("$$ x = 1\n" + "a\n" * 1000, format="markdown")


def test_too_many_formulas_is_refused_with_a_message():
    with pytest.raises(ManuscriptError, match="formulas"):
        parse_manuscript("$a$ " * 800_000, format="markdown")


def test_a_file_too_large_is_refused_before_it_is_read(tmp_path):
    from derivations.paper import MAX_BYTES

    path = tmp_path / "big.md"
    with path.open("wb") as f:
        f.truncate(MAX_BYTES + 1)
    with pytest.raises(ManuscriptError, match="too large"):
        read_manuscript(path)


@pytest.mark.slow
def test_a_50_mb_manuscript_is_read_in_one_pass():
    prose = "The quick brown fox jumps over the lazy dog. " * 20 + "\n"
    filler = prose * (25_000_000 // len(prose))
    m = parse_manuscript(filler + SOURCE + filler, format="markdown")
    assert m.display("(4)").formula.strip() == FOUR.replace(r" \quad (4)", "")
    assert m.display("(4)").line > 25_000


def test_the_limits_are_stated():
    assert LIMITS["length"] >= 10_000 and LIMITS["depth"] >= 32 and LIMITS["matrix_side"] >= 8


def test_no_tex_payload_in_the_shipped_build(records):
    """The goldens' own outputs hold no TeX that reads or writes a file."""
    files = render(list(records.values()), total_seconds=0.0, jobs=1)
    bad = re.compile(rb"\\(input|include|openout|write|immediate|special|catcode|csname|def)\b")
    for name, data in files.items():
        if name.endswith(".tex") and name != "paper_tables.tex":
            assert not bad.search(data), (name, bad.search(data))


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_claim_past_its_time_limit_is_unread(jobs):
    records = verify_all("(23)", jobs=jobs, timeout=1e-3)
    assert records and {r.status for r in records} == {"unread"}
    assert all(r.residual == "too large to read: stopped after its time limit of 0.001 s" for r in records)


@pytest.mark.parametrize("value", ["0", "-1", "inf", "nan", "soon"])
def test_the_time_limit_must_be_a_positive_number(value, capsys):
    assert main(["--claim-seconds", value, "--only", "(23)", "--no-pdf"]) == 2
    err = capsys.readouterr().err
    assert "--claim-seconds" in err and "number of seconds" in err
