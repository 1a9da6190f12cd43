r"""Where the unnumbered forms a claim reads are found: :data:`LOCATORS` (each form located by what it is about)
and :data:`SENTENCES` (the sentences of the text a claim reads, as :func:`prose_words` reads them)."""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Locator", "LOCATORS", "SENTENCES", "prose_words"]


@dataclass(frozen=True)
class Locator:
    """Where an unnumbered form is found: the ``nth`` item of ``kind`` after the numbered item ``after``
    whose text, without blanks, matches ``anchor`` at its start (``$`` delimiters and a leading
    ``\\begin{aligned}`` ignored).  The anchor names what the form is about (its left-hand side), not
    what it asserts, so a revision's changed right-hand side is still found."""

    kind: str
    after: str | None
    anchor: str
    nth: int = 0


def _al(lhs: str) -> str:
    return re.escape(lhs.replace(" ", ""))


#: The unnumbered forms the claims read, each located by what it is about.
LOCATORS: dict[str, Locator] = {
    "A, B matrices": Locator("display", "(8)", _al(r"\mathbf{A}_1 &= \begin{pmatrix}")),
    "D matrices": Locator("display", "(15)", _al(r"\mathbf{D}_1 &=")),
    "B from D": Locator("display", "(17)", _al(r"\mathbf{B}_1 =")),
    "D inverse": Locator("inline", "(17)", _al(r"\mathbf{D}_i =")),
    "Q of (18)": Locator("display", "(18)", _al(r"\mathbf{Q}_0 &=")),
    "E-basis table": Locator("table", "(22)", _al(r"\mathbf{E}_1 \mathbf{E}_2")),
    "inversion of (19)-(22)": Locator("display", "(22)", _al(r"\mathbf{I} &=")),
    "K1": Locator("display", "(23)", _al(r"\mathbf{K}_1 &=")),
    "K2": Locator("display", "(23)", _al(r"\mathbf{K}_2 &=")),
    "K3": Locator("display", "(23)", _al(r"\mathbf{K}_3 &=")),
    "K4": Locator("display", "(23)", _al(r"\mathbf{K}_4 &=")),
    "Cardan product": Locator(
        "display", "(27)", _al(r"\mathbf{R}_x(\phi_1)\mathbf{R}_y(\phi_2)\mathbf{R}_z(\phi_3) &=")
    ),
    "Q1 of (28)": Locator("display", "(28)", _al(r"\mathbf{Q}_1 &=")),
    "Q2 of (28)": Locator("display", "(28)", _al(r"\mathbf{Q}_2 &=")),
    "Table I R_x": Locator("row", "(29)", _al(r"\mathbf{R}_x(\phi) =")),
    "Table I R_y": Locator("row", "(29)", _al(r"\mathbf{R}_y(\phi) =")),
    "Table I R_z": Locator("row", "(29)", _al(r"\mathbf{R}_z(\phi) =")),
    "p of (30)": Locator("display", "(29)", _al(r"p_0 &=")),
    "SVD of T_x": Locator("display", "(30)", _al(r"\begin{pmatrix} 1 & 0 & 0 & d/\delta"), 0),
    "nearest rotation to T_x": Locator("display", "(30)", _al(r"\begin{pmatrix} 1 & 0 & 0 & d/\delta"), 1),
    "Table II T_x": Locator("row", "(30)", _al(r"\mathbf{T}_x\left(\frac{d}{\delta}\right)")),
    "Table II T_y": Locator("row", "(30)", _al(r"\mathbf{T}_y\left(\frac{d}{\delta}\right)")),
    "Table II T_z": Locator("row", "(30)", _al(r"\mathbf{T}_z\left(\frac{d}{\delta}\right)")),
    "infinitesimal translation product": Locator(
        "display", "(30)", _al(r"\mathbf{T}_x\left(\frac{t_x}{\delta}\right)"), 0
    ),
    "infinitesimal translation result": Locator(
        "display", "(30)", _al(r"\mathbf{T}_x\left(\frac{t_x}{\delta}\right)"), 1
    ),
    "F homomorphism": Locator("inline", "(33)", _al(r"\mathcal{F}(\mathbf{M}_1\mathbf{M}_2) =")),
    "F inverse": Locator("inline", "(33)", _al(r"\mathcal{F}(\mathbf{M}^{-1}) =")),
    "dual Taylor": Locator("inline", "(41)", _al(r"f(a + \varepsilon b)")),
    "dual Taylor result": Locator("inline", "(41)", _al(r"f(a) + \varepsilon b")),
    "dual sin": Locator("inline", "(41)", _al(r"\sin(a + \varepsilon b) =")),
    "dual cos": Locator("inline", "(41)", _al(r"\cos(a + \varepsilon b) =")),
    "theta hat (42)": Locator("inline", "(42)", _al(r"\hat{\theta} =")),
    "M tilde product": Locator("display", "(49)", _al(r"\widetilde{\mathbf{M}} &= \widetilde{\mathbf{M}}^L")),
    "det (50)": Locator("inline", "(50)", _al(r"\det(")),
    "theta hat (54)": Locator("inline", "(54)", _al(r"\hat{\theta} =")),
    "n hat (55)": Locator("inline", "(55)", _al(r"\hat{\mathbf{n}} =")),
    "screw theta (56)": Locator("inline", "(59)", _al(r"\hat{\theta} = \theta + \varepsilon d =")),
    "screw n (57)-(59)": Locator("inline", "(59)", _al(r"\mathbf{n} =")),
    "screw moment (57)-(59)": Locator("inline", "(59)", _al(r"q\mathbf{p} \times \mathbf{n} =")),
}


#: The sentences of the text that state, in words, what a claim checks (the claims' printed keys
#: ``"sentence: ..."``): the words that identify each, as they read after :func:`prose_words`.
SENTENCES: dict[str, str] = {
    "sentence: property 1": "the product of two right- (left-) isoclinic matrices is a right- (left-) isoclinic matrix",
    "sentence: property 2": "the product of a right- and a left-isoclinic matrix is commutative",
    "sentence: property 3": "can be decomposed into the product of a right- and a left-isoclinic matrix",
    "sentence: E_i R": "these four quaternions operate independently",
    "sentence: (30) Cayley": "cayley's factorization gives the axis-angle representation",
    "sentence: (38)-(39) exchange": "can be obtained from the other by exchanging a_i and b_i and changing the sign of "
    "the dual symbol",
    "sentence: (48)-(49) redundancy": "this double quaternion representation is redundant as one quaternion can be "
    "deduced from the other",
    "sentence: uniqueness": "cayley's factorization is unique up to a sign change",
    "sentence: two factorizations": "into isoclinic rotations can either be expressed as",
}


def prose_words(text: str) -> str:
    r"""Text as the sentence locator compares it: lower case, ``\mathbf{A}`` as ``a``, other markup, ``$`` and
    braces dropped, quotes and spaces made plain.

    >>> prose_words(r"Cayley’s  *factorization* of $\mathbf{A}_i$")
    "cayley's factorization of a_i"
    """
    text = re.sub(r"\\mathbf\{(\w)\}", r"\1", text)
    text = re.sub(r"\\[A-Za-z]+\*?", " ", text)
    text = text.replace("’", "'").replace("‘", "'")
    text = re.sub(r"[${}*_`]", lambda m: "_" if m.group(0) == "_" else "", text)
    return re.sub(r"\s+", " ", text).strip().lower()


def _flat(s: str) -> str:
    s = re.sub(r"\s+", "", s)
    s = s.strip("$")
    if s.startswith(r"\begin{aligned}"):
        s = s[len(r"\begin{aligned}") :]
    return s
