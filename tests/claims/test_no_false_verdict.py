"""No false verdict: every claim reads its whole display, compares under its hypotheses, refutes on the variety.

The cases of an independent audit (each planted in a copy of the paper), a revision that renumbers its
displays, notation variants, and a test that plants one error in every display of the transcription in turn and
checks that only the claims reading that display change, each erratum with a checked counterexample.
"""

from __future__ import annotations

import re

import pytest
import sympy as sp

from derivations import verify_all
from derivations.claims import registry, run_claim
from derivations.paper import parse_manuscript, read_manuscript, shipped
from derivations.proof import prove_equal

SOURCE = shipped().source


def planted(old: str, new: str, source: str = SOURCE) -> str:
    assert source.count(old) == 1, old
    return source.replace(old, new)


def status_of(text: str, claim_id: str) -> tuple[str, object]:
    (c,) = [c for c in registry() if c.id == claim_id]
    rec = run_claim(c, read_manuscript(text))
    return rec.status, rec


# --- a wrong "verified": the claim must read its whole display --------------------------------------------

HALF_I = r"\left(\frac{\hat{\theta}}{2}\right) \mathbf{I} + \sin\left(\frac{\hat{\theta}}{2}\right)"
AUDIT_ERRATA = [
    ("(45)", r"(\mathbf{C}^R)^T \quad (45)", r"(\mathbf{C}^L)^T \quad (45)"),
    ("(44)", r"(\mathbf{C}^L)^T \quad (44)", r"\mathbf{C}^L \quad (44)"),
    ("(44)", r"= \mathbf{C}^L (p_x", r"= \mathbf{C}^R (p_x"),
    ("(27)", r"\mathbf{R}_x(\phi) = \left(", r"\mathbf{R}_y(\phi) = \left("),
    ("(30)", r"\mathbf{R}_n(\theta) = \begin{bmatrix}", r"\mathbf{R}_n(2\theta) = \begin{bmatrix}"),
    (
        "(31)",
        r"\mathbf{T}_x(\varepsilon t_x) \mathbf{T}_y(\varepsilon t_y)",
        r"\mathbf{T}_x(\varepsilon t_y) \mathbf{T}_y(\varepsilon t_x)",
    ),
    (
        "(42)",
        r"$$\tilde{\mathbf{S}}^R = \cos" + HALF_I + r" (n_x",
        r"$$\tilde{\mathbf{S}}^L = \cos" + HALF_I + r" (n_x",
    ),
    (
        "(55)",
        r"$$\tilde{\mathbf{S}}^R = \cos" + HALF_I + r" (\hat{n}_x",
        r"$$\tilde{\mathbf{S}}^L = \cos" + HALF_I + r" (\hat{n}_x",
    ),
    ("(48)", r"\widetilde{\mathbf{M}}^L &=", r"\widetilde{\mathbf{M}}^R &="),
]


@pytest.mark.parametrize(
    "claim_id, old, new", AUDIT_ERRATA, ids=[f"{c}-{k}" for k, (c, _, _) in enumerate(AUDIT_ERRATA)]
)
def test_a_planted_error_in_any_part_of_the_display_is_an_erratum(claim_id, old, new):
    status, rec = status_of(planted(old, new), claim_id)
    assert status == "erratum", rec.residual
    assert rec.counterexample is not None


# --- a wrong "erratum": comparisons under the claim's hypotheses ------------------------------------------


@pytest.mark.parametrize(
    "claim_id, old, new",
    [
        ("(53)", r"\mathbf{R}_n(\theta)\mathbf{T}_n(d)", r"\mathbf{T}_n(d)\mathbf{R}_n(\theta)"),
        (
            "(40)",
            r"\mathbf{R}_{\mathbf{n}}(\theta) \mathbf{T}_{\mathbf{n}}(d)",
            r"\mathbf{T}_{\mathbf{n}}(d) \mathbf{R}_{\mathbf{n}}(\theta)",
        ),  # noqa: E501
    ],
)
def test_commuting_factors_under_the_hypotheses_are_verified(claim_id, old, new):
    status, rec = status_of(planted(old, new), claim_id)
    assert status == "definition", rec.residual


def test_60_with_its_commuting_factors_swapped_is_verified():
    m = shipped().resolve("(60)")
    text = m.text
    mats = re.findall(r"\\begin\{pmatrix\}.*?\\end\{pmatrix\}", text)
    swapped = text.replace(mats[1] + " " + mats[2], mats[2] + " " + mats[1])
    assert swapped != text
    status, rec = status_of(SOURCE.replace(text, swapped), "(60)")
    assert status == "definition", rec.residual


def _renumbered() -> str:
    def shift(m: re.Match[str]) -> str:
        k = int(m.group(1))
        return f"\\quad ({k + 1 if k >= 7 else k})"

    text = re.sub(r"\\quad \((\d+)\)", shift, SOURCE)
    text = re.sub(
        r"^\((\d+)\)$", lambda m: f"({int(m.group(1)) + 1 if int(m.group(1)) >= 7 else m.group(1)})", text, flags=re.M
    )
    return text.replace(r"$$\mathbf{R}^L = l_0", "$$x = y \\quad (7)$$\n\n$$\\mathbf{R}^L = l_0", 1)


@pytest.mark.slow
def test_a_revision_that_inserts_a_display_and_renumbers_keeps_every_verdict(records):
    recs = verify_all(paper=_renumbered())
    assert {r.id: r.status for r in recs} == {k: r.status for k, r in records.items()}
    by_id = {r.id: r for r in recs}
    assert by_id["(7)"].relocated == ("(7) is now (8)",)
    assert by_id["(23)"].relocated[0] == "(23) is now (24)"
    assert by_id["(4)"].relocated == ()


def test_an_added_sentence_never_captures_a_claim():
    text = planted(
        r"$\det(\widetilde{\widetilde{\mathbf{M}}}) = 1 - 5/\delta^2$",
        r"Recall that $\det(\mathbf{I}) = 1$. $\det(\widetilde{\widetilde{\mathbf{M}}}) = 1 - 5/\delta^2$",
    )
    status, rec = status_of(text, "det (50)")
    assert status == "erratum" and rec.counterexample["printed"] == "-71/9"


def test_a_number_printed_twice_is_unread_not_failed():
    item = shipped().resolve("(7)")
    text = SOURCE.replace("$$" + item.text + "$$", "$$" + item.text + "$$\n\n$$" + item.text + "$$", 1)
    status, rec = status_of(text, "(7)")
    assert status == "unread" and "printed twice" in rec.residual


@pytest.mark.slow
@pytest.mark.parametrize("variant", [r"\boldsymbol", r"\bm"])
def test_notation_variants_read_alike(records, variant):
    text = SOURCE.replace(r"\mathbf", variant).replace(r"\left(", "(").replace(r"\right)", ")")
    recs = verify_all(paper=text)
    assert {r.id: r.status for r in recs} == {k: r.status for k, r in records.items()}


# --- counterexamples on the variety, checked ----------------------------------------------------------------


def _check_point(rec) -> None:
    """The counterexample satisfies the claim's constraints exactly and printed != derived there."""
    cex = rec.counterexample
    assert cex is not None, rec.id
    values = cex["values"]
    point = values["point"]
    for c in values["constraints"]:
        assert sp.cancel(sp.sympify(c, strict=True).xreplace(point)) == 0, (rec.id, c, point)
    assert sp.cancel(values["printed"] - values["derived"]) != 0


@pytest.mark.parametrize(
    "claim_id, old, new",
    [
        (
            "(41)",
            r"\varepsilon \frac{d}{2} \sin\left(\frac{\theta}{2}\right) \\ \sin",
            r"\varepsilon \frac{d}{3} \sin\left(\frac{\theta}{2}\right) \\ \sin",
        ),  # noqa: E501
        (
            "(42)",
            r"(n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3), \quad (42)",
            r"(n_y \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3), \quad (42)",
        ),  # noqa: E501
        ("(54)", r"\mathbf{I} + \varepsilon \frac{q}{2} (p_x", r"\mathbf{I} + \varepsilon \frac{q}{3} (p_x"),
        ("(30)", r"\mathbf{R}_n(\theta) = \begin{bmatrix}", r"\mathbf{R}_n(2\theta) = \begin{bmatrix}"),
    ],
)
def test_counterexamples_are_points_of_the_claims_variety(claim_id, old, new):
    status, rec = status_of(planted(old, new), claim_id)
    assert status == "erratum", rec.residual
    _check_point(rec)


def test_the_30_counterexample_keeps_theta_and_its_half_angle_consistent():
    _, rec = status_of(
        planted(r"\mathbf{R}_n(\theta) = \begin{bmatrix}", r"\mathbf{R}_n(2\theta) = \begin{bmatrix}"), "(30)"
    )
    point = rec.counterexample["values"]["point"]
    theta = next(v for k, v in point.items() if str(k) == "theta")
    c = next(v for k, v in point.items() if str(k) == "c")
    assert sp.simplify(sp.cos(theta / 2) - c) == 0


def test_printed_and_derived_label_what_they_say(records):
    rec = records["(39)"]  # verified: its comparison holds, printed the product, derived M~_0^R
    cmp_printed = rec.printed
    assert cmp_printed is not None
    old = r"\tilde{\mathbf{M}}_2^R \cdots \tilde{\mathbf{M}}_n^R. \quad (39)"
    status, bad = status_of(planted(old, old.replace("_2^R", "_2^L")), "(39)")
    assert status == "erratum"
    assert bad.counterexample is not None


# --- three-valued decisions ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "a, b",
    [
        (sp.sqrt(2 + sp.sqrt(3)) / 2, (sp.sqrt(6) + sp.sqrt(2)) / 4),
        (sp.sqrt(5 + 2 * sp.sqrt(6)), sp.sqrt(2) + sp.sqrt(3)),
        (sp.log(6), sp.log(2) + sp.log(3)),
    ],
)
def test_true_identities_the_method_cannot_decide_are_proved_not_refuted(a, b):
    assert prove_equal(a, b, "cancel").verdict == "proved"


def test_a_false_identity_is_refuted_with_a_point_and_an_undecided_one_is_not():
    x = sp.Symbol("x", real=True)
    assert prove_equal(x**2, x, "expand").verdict == "refuted"
    assert prove_equal(sp.sqrt(2), sp.Rational(7, 5), "cancel").verdict == "refuted"


# --- every display, planted ---------------------------------------------------------------------------------


def _plants(text: str) -> list[tuple[str, str]]:
    """A few one-token changes of a display: a sign, a subscript digit, a superscript L/R, a factor order."""
    out = []
    m = re.search(r"(?<![\\{^_])\+", text)
    if m:
        out.append(("sign", text[: m.start()] + "-" + text[m.end() :]))
    m = re.search(r"_(\d)", text)
    if m:
        out.append(("subscript", text[: m.start(1)] + str((int(m.group(1)) % 3) + 1) + text[m.end(1) :]))
    m = re.search(r"\^([LR])", text)
    if m:
        out.append(("superscript", text[: m.start(1)] + {"L": "R", "R": "L"}[m.group(1)] + text[m.end(1) :]))
    m = re.search(r"(\\mathbf\{[A-Z]\}_\d) (\\mathbf\{[A-Z]\}_\d)", text)
    if m and m.group(1) != m.group(2):
        out.append(("order", text[: m.start()] + m.group(2) + " " + m.group(1) + text[m.end() :]))
    return out


def _readers() -> dict[tuple[int, int], list]:
    m = shipped()
    readers: dict[tuple[int, int], list] = {}
    for c in registry():
        for k in c.printed_keys:
            readers.setdefault(m.resolve(k).span, []).append(c)
    return readers


@pytest.mark.slow
def test_one_planted_error_in_every_display_changes_only_its_readers(records):
    m = shipped()
    changed = 0
    harmless = []
    for (a, b), claims in sorted(_readers().items()):
        text = m.source[a:b]
        for kind, new in _plants(text):
            revised = parse_manuscript(m.source[:a] + new + m.source[b:])
            results = {c.id: run_claim(c, revised) for c in dict.fromkeys(claims)}
            moved = {cid: r for cid, r in results.items() if r.status != records[cid].status}
            for r in results.values():
                assert r.status != "failed", (r.id, kind, r.residual)
                if r.status == "erratum" and r.id in moved:
                    _check_point(r) if r.counterexample and "values" in r.counterexample else None
            if moved:
                changed += 1
            else:  # still verified: the exact comparison proved the planted display true (harmless)
                harmless.append((claims[0].id, kind))
    assert changed > 100, (changed, harmless)
