"""The paper's printed forms, transcribed verbatim: data, no logic.

Every string below is copied character for character from the text of
F. Thomas, "Approaching Dual Quaternions From Matrix Algebra", as extracted from
the PDF (``shared/paper/000_a42d5af4fc59ebc4.txt``), including whatever looks
wrong: the derivation decides, and a difference is recorded as an erratum.
``tests/test_printed.py`` asserts that each string occurs in the paper text.

Displays are keyed by their equation number as printed, ``"(23)"``; unnumbered
displays by a short name.  Tables are the tab-separated rows of the extraction.
Where the extraction scrambled a display (the matrix of (61), the two-line
brackets of (41)), the string is still the extraction's; how it is read is
decided, and documented, in :mod:`derivations.transcription`.
"""

# ruff: noqa: E501
# fmt: off

#: Displayed equations, keyed by "(N)" or by a name for unnumbered displays.
DISPLAYS: dict[str, str] = {
    '(1)': r"""\begin{pmatrix} \cos \alpha_1 & -\sin \alpha_1 & 0 & 0 \\ \sin \alpha_1 & \cos \alpha_1 & 0 & 0 \\ 0 & 0 & \cos \alpha_2 & -\sin \alpha_2 \\ 0 & 0 & \sin \alpha_2 & \cos \alpha_2 \end{pmatrix}. \quad (1)""",
    '(2)': r"""\mathbf{R}^L = \begin{pmatrix} l_0 & -l_3 & l_2 & -l_1 \\ l_3 & l_0 & -l_1 & -l_2 \\ -l_2 & l_1 & l_0 & -l_3 \\ l_1 & l_2 & l_3 & l_0 \end{pmatrix}, \quad (2)""",
    '(3)': r"""\mathbf{R}^R = \begin{pmatrix} r_0 & -r_3 & r_2 & r_1 \\ r_3 & r_0 & -r_1 & r_2 \\ -r_2 & r_1 & r_0 & r_3 \\ -r_1 & -r_2 & -r_3 & r_0 \end{pmatrix}, \quad (3)""",
    '(4)': r"""l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1 \quad (4)""",
    '(5)': r"""r_0^2 + r_1^2 + r_2^2 + r_3^2 = 1. \quad (5)""",
    '(6)': r"""\mathbf{R} = \mathbf{R}^L \mathbf{R}^R = \mathbf{R}^R \mathbf{R}^L \quad (6)""",
    '(7)': r"""\mathbf{R}^L = l_0 \mathbf{I} + l_1 \mathbf{A}_1 + l_2 \mathbf{A}_2 + l_3 \mathbf{A}_3 \quad (7)""",
    '(8)': r"""\mathbf{R}^R = r_0 \mathbf{I} + r_1 \mathbf{B}_1 + r_2 \mathbf{B}_2 + r_3 \mathbf{B}_3, \quad (8)""",
    'A, B matrices': r"""\begin{aligned} \mathbf{A}_1 &= \begin{pmatrix} 0 & 0 & 0 & -1 \\ 0 & 0 & -1 & 0 \\ 0 & 1 & 0 & 0 \\ 1 & 0 & 0 & 0 \end{pmatrix}, & \mathbf{A}_2 &= \begin{pmatrix} 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & -1 \\ -1 & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \end{pmatrix}, \\ \mathbf{A}_3 &= \begin{pmatrix} 0 & -1 & 0 & 0 \\ 1 & 0 & 0 & 0 \\ 0 & 0 & 0 & -1 \\ 0 & 0 & 1 & 0 \end{pmatrix}, & \mathbf{B}_1 &= \begin{pmatrix} 0 & 0 & 0 & 1 \\ 0 & 0 & -1 & 0 \\ 0 & 1 & 0 & 0 \\ -1 & 0 & 0 & 0 \end{pmatrix}, \\ \mathbf{B}_2 &= \begin{pmatrix} 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \\ -1 & 0 & 0 & 0 \\ 0 & -1 & 0 & 0 \end{pmatrix}, & \mathbf{B}_3 &= \begin{pmatrix} 0 & -1 & 0 & 0 \\ 1 & 0 & 0 & 0 \\ 0 & 0 & 0 & 1 \\ 0 & 0 & -1 & 0 \end{pmatrix}. \end{aligned}""",
    '(9)': r"""\mathbf{A}_1^2 = \mathbf{A}_2^2 = \mathbf{A}_3^2 = \mathbf{A}_1 \mathbf{A}_2 \mathbf{A}_3 = -\mathbf{I}, \quad (9)""",
    '(10)': r"""\mathbf{B}_1^2 = \mathbf{B}_2^2 = \mathbf{B}_3^2 = \mathbf{B}_1 \mathbf{B}_2 \mathbf{B}_3 = -\mathbf{I}. \quad (10)""",
    '(11)': r"""\begin{aligned} \mathbf{A}_1 \mathbf{A}_2 &= \mathbf{A}_3, & \mathbf{A}_2 \mathbf{A}_3 &= \mathbf{A}_1, & \mathbf{A}_3 \mathbf{A}_1 &= \mathbf{A}_2, \\ \mathbf{A}_2 \mathbf{A}_1 &= -\mathbf{A}_3, & \mathbf{A}_3 \mathbf{A}_2 &= -\mathbf{A}_1, & \mathbf{A}_1 \mathbf{A}_3 &= -\mathbf{A}_2. \end{aligned} \quad (11)""",
    '(14)': r"""\mathbf{A}_i \mathbf{B}_j = \mathbf{B}_j \mathbf{A}_i. \quad (14)""",
    '(15)': r"""\mathbf{R}_1 \mathbf{R}_2 = (\mathbf{R}_1^L \mathbf{R}_1^R)(\mathbf{R}_2^L \mathbf{R}_2^R) = (\mathbf{R}_1^L \mathbf{R}_2^L)(\mathbf{R}_1^R \mathbf{R}_2^R). \quad (15)""",
    'D matrices': r"""\begin{aligned} \mathbf{D}_1 &= \mathbf{A}_1 \mathbf{B}_1^{-1} = \begin{pmatrix} -1 & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & -1 \end{pmatrix}, \\ \mathbf{D}_2 &= -\mathbf{A}_2 \mathbf{B}_2^{-1} = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & -1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & -1 \end{pmatrix}, \\ \mathbf{D}_3 &= \mathbf{A}_3 \mathbf{B}_3^{-1} = \begin{pmatrix} -1 & 0 & 0 & 0 \\ 0 & -1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}. \end{aligned}""",
    '(16)': r"""\mathbf{D}_1^2 = \mathbf{D}_2^2 = \mathbf{D}_3^2 = \mathbf{D}_1 \mathbf{D}_2 \mathbf{D}_3 = \mathbf{I} \quad (16)""",
    'B from D': r"""\mathbf{B}_1 = \mathbf{D}_1 \mathbf{A}_1, \quad \mathbf{B}_2 = -\mathbf{D}_2 \mathbf{A}_2, \quad \text{and} \quad \mathbf{B}_3 = \mathbf{D}_3 \mathbf{A}_3.""",
    '(18)': r"""\mathbf{R} = \mathbf{I} \mathbf{Q}_0 + \mathbf{D}_1 \mathbf{Q}_1 + \mathbf{D}_2 \mathbf{Q}_2 + \mathbf{D}_3 \mathbf{Q}_3 \quad (18)""",
    'Q of (18)': r"""\begin{aligned} \mathbf{Q}_0 &= r_0 (l_0 \mathbf{I} + l_1 \mathbf{A}_1 + l_2 \mathbf{A}_2 + l_3 \mathbf{A}_3), \\ \mathbf{Q}_1 &= r_1 (l_0 \mathbf{A}_1 - l_1 \mathbf{I} + l_2 \mathbf{A}_3 - l_3 \mathbf{A}_2), \\ \mathbf{Q}_2 &= r_2 (-l_0 \mathbf{A}_2 + l_1 \mathbf{A}_3 + l_2 \mathbf{I} - l_3 \mathbf{A}_1), \\ \mathbf{Q}_3 &= r_3 (l_0 \mathbf{A}_3 + l_1 \mathbf{A}_2 - l_2 \mathbf{A}_1 - l_3 \mathbf{I}). \end{aligned}""",
    '(19)': r"""\mathbf{E}_1 = \frac{1}{4} (\mathbf{I} - \mathbf{D}_1 + \mathbf{D}_2 - \mathbf{D}_3) = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \end{pmatrix}, \quad (19)""",
    '(20)': r"""\mathbf{E}_2 = \frac{1}{4} (\mathbf{I} + \mathbf{D}_1 - \mathbf{D}_2 - \mathbf{D}_3) = \begin{pmatrix} 0 & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \end{pmatrix}, \quad (20)""",
    '(21)': r"""\mathbf{E}_3 = \frac{1}{4} (\mathbf{I} + \mathbf{D}_1 + \mathbf{D}_2 + \mathbf{D}_3) = \begin{pmatrix} 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 0 \end{pmatrix}, \quad (21)""",
    '(22)': r"""\mathbf{E}_4 = \frac{1}{4} (\mathbf{I} - \mathbf{D}_1 - \mathbf{D}_2 + \mathbf{D}_3) = \begin{pmatrix} 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}. \quad (22)""",
    'inversion of (19)-(22)': r"""\begin{aligned} \mathbf{I} &= \mathbf{E}_1 + \mathbf{E}_2 + \mathbf{E}_3 + \mathbf{E}_4 \\ \mathbf{D}_1 &= -\mathbf{E}_1 + \mathbf{E}_2 + \mathbf{E}_3 - \mathbf{E}_4 \\ \mathbf{D}_2 &= \mathbf{E}_1 - \mathbf{E}_2 + \mathbf{E}_3 - \mathbf{E}_4 \\ \mathbf{D}_3 &= -\mathbf{E}_1 - \mathbf{E}_2 + \mathbf{E}_3 + \mathbf{E}_4 \end{aligned}""",
    '(23)': r"""\mathbf{R} = \mathbf{E}_1 \mathbf{K}_1 + \mathbf{E}_2 \mathbf{K}_2 + \mathbf{E}_3 \mathbf{K}_3 + \mathbf{E}_4 \mathbf{K}_4, \quad (23)""",
    'K1': r"""\begin{aligned} \mathbf{K}_1 &= \mathbf{Q}_0 - \mathbf{Q}_1 + \mathbf{Q}_2 - \mathbf{Q}_3 \\ &= (r_0 l_0 + r_1 l_1 + r_2 l_2 + r_3 l_3) \mathbf{I} \\ &\quad + (r_0 l_1 - r_1 l_0 - r_2 l_3 + r_3 l_2) \mathbf{A}_1 \\ &\quad + (r_0 l_2 + r_1 l_3 - r_2 l_0 - r_3 l_1) \mathbf{A}_2 \\ &\quad + (r_0 l_3 - r_1 l_2 + r_2 l_1 - r_3 l_0) \mathbf{A}_3, \end{aligned}""",
    'K2': r"""\begin{aligned}\mathbf{K}_2 &= \mathbf{Q}_0 + \mathbf{Q}_1 - \mathbf{Q}_2 - \mathbf{Q}_3 \\ &= (r_0l_0 - r_1l_1 - r_2l_2 + r_3l_3)\mathbf{I} \\ &\quad + (r_0l_1 + r_1l_0 + r_2l_3 + r_3l_2)\mathbf{A}_1 \\ &\quad + (r_0l_2 - r_1l_3 + r_2l_0 - r_3l_1)\mathbf{A}_2 \\ &\quad + (r_0l_3 + r_1l_2 - r_2l_1 - r_3l_0)\mathbf{A}_3,\end{aligned}""",
    'K3': r"""\begin{aligned}\mathbf{K}_3 &= \mathbf{Q}_0 + \mathbf{Q}_1 + \mathbf{Q}_2 + \mathbf{Q}_3 \\ &= (r_0l_0 - r_1l_1 + r_2l_2 - r_3l_3)\mathbf{I} \\ &\quad + (r_0l_1 + r_1l_0 - r_2l_3 - r_3l_2)\mathbf{A}_1 \\ &\quad + (r_0l_2 - r_1l_3 - r_2l_0 + r_3l_1)\mathbf{A}_2 \\ &\quad + (r_0l_3 + r_1l_2 + r_2l_1 + r_3l_0)\mathbf{A}_3,\end{aligned}""",
    'K4': r"""\begin{aligned}\mathbf{K}_4 &= \mathbf{Q}_0 - \mathbf{Q}_1 - \mathbf{Q}_2 + \mathbf{Q}_3 \\ &= (r_0l_0 + r_1l_1 - r_2l_2 - r_3l_3)\mathbf{I} \\ &\quad + (r_0l_1 - r_1l_0 + r_2l_3 - r_3l_2)\mathbf{A}_1 \\ &\quad + (r_0l_2 + r_1l_3 + r_2l_0 + r_3l_1)\mathbf{A}_2 \\ &\quad + (r_0l_3 - r_1l_2 - r_2l_1 + r_3l_0)\mathbf{A}_3.\end{aligned}""",
    '(24)': r"""\mathbf{R}_x(\phi) = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & \cos(\phi) & -\sin(\phi) & 0 \\ 0 & \sin(\phi) & \cos(\phi) & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}, \quad (24)""",
    '(25)': r"""\mathbf{R}_x^L(\phi) = \frac{1}{\sqrt{t^2 + 1}} \begin{pmatrix} 1 & 0 & 0 & -t \\ 0 & 1 & -t & 0 \\ 0 & t & 1 & 0 \\ t & 0 & 0 & 1 \end{pmatrix} \quad (25)""",
    '(26)': r"""\mathbf{R}_x^R(\phi) = \frac{1}{\sqrt{t^2 + 1}} \begin{pmatrix} 1 & 0 & 0 & t \\ 0 & 1 & -t & 0 \\ 0 & t & 1 & 0 \\ -t & 0 & 0 & 1 \end{pmatrix}, \quad (26)""",
    '(27)': r"""\mathbf{R}_x(\phi) = \left(\frac{1}{\sqrt{t^2 + 1}}(\mathbf{I} + t\mathbf{A}_1) \right) \left(\frac{1}{\sqrt{t^2 + 1}}(\mathbf{I} + t\mathbf{B}_1) \right). \quad (27)""",
    'Cardan product': r"""\begin{aligned}\mathbf{R}_x(\phi_1)\mathbf{R}_y(\phi_2)\mathbf{R}_z(\phi_3) &= \\ &= \left(\frac{1}{\sqrt{t_1^2 + 1}}(\mathbf{I} + t_1\mathbf{A}_1) \right) \left(\frac{1}{\sqrt{t_1^2 + 1}}(\mathbf{I} + t_1\mathbf{B}_1) \right) \\ &= \left(\frac{1}{\sqrt{t_2^2 + 1}}(\mathbf{I} + t_2\mathbf{A}_2) \right) \left(\frac{1}{\sqrt{t_2^2 + 1}}(\mathbf{I} + t_2\mathbf{B}_2) \right) \\ &= \left(\frac{1}{\sqrt{t_3^2 + 1}}(\mathbf{I} + t_3\mathbf{A}_3) \right) \left(\frac{1}{\sqrt{t_3^2 + 1}}(\mathbf{I} + t_3\mathbf{B}_3) \right).\end{aligned}""",
    '(28)': r"""\mathbf{R}_x(\phi_1)\mathbf{R}_y(\phi_2)\mathbf{R}_z(\phi_3) = \mathbf{Q}_1\mathbf{Q}_2 = \mathbf{Q}_2\mathbf{Q}_1, \quad (28)""",
    'Q1 of (28)': r"""\begin{aligned}\mathbf{Q}_1 &= \frac{1}{\sqrt{(t_1^2 + 1)(t_2^2 + 1)(t_3^2 + 1)}} [(1 - t_1t_2t_3)\mathbf{I} \\ &\quad + (t_1 + t_2t_3)\mathbf{A}_1 + (t_2 - t_1t_3)\mathbf{A}_2 + (t_3 + t_1t_2)\mathbf{A}_3]\end{aligned}""",
    'Q2 of (28)': r"""\begin{aligned}\mathbf{Q}_2 &= \frac{1}{\sqrt{(t_1^2 + 1)(t_2^2 + 1)(t_3^2 + 1)}} [(1 - t_1t_2t_3)\mathbf{I} \\ &\quad + (t_1 + t_2t_3)\mathbf{B}_1 + (t_2 - t_1t_3)\mathbf{B}_2 + (t_3 + t_1t_2)\mathbf{B}_3].\end{aligned}""",
    '(29)': r"""\begin{aligned}(p_0\mathbf{I} + p_1\mathbf{A}_1 + p_2\mathbf{A}_2 + p_3\mathbf{A}_3)(p_0\mathbf{I} + p_1\mathbf{B}_1 + p_2\mathbf{B}_2 + p_3\mathbf{B}_3) &= \\ &= \begin{pmatrix} p_0 & -p_3 & p_2 & -p_1 \\ p_3 & p_0 & -p_1 & -p_2 \\ -p_2 & p_1 & p_0 & -p_3 \\ p_1 & p_2 & p_3 & p_0 \end{pmatrix} \begin{pmatrix} p_0 & -p_3 & p_2 & p_1 \\ p_3 & p_0 & -p_1 & p_2 \\ -p_2 & p_1 & p_0 & p_3 \\ -p_1 & -p_2 & -p_3 & p_0 \end{pmatrix} \\ &= \begin{pmatrix} 1 - 2p_2^2 - 2p_3^2 & 2p_1p_2 - 2p_0p_3 & 2p_0p_2 + 2p_1p_3 & 0 \\ 2p_0p_3 + 2p_1p_2 & 1 - 2p_1^2 - 2p_3^2 & 2p_2p_3 - 2p_0p_1 & 0 \\ 2p_1p_3 - 2p_0p_2 & 2p_0p_1 + 2p_2p_3 & 1 - p_1^2 - p_2^2 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}. \quad (29)\end{aligned}""",
    'p of (30)': r"""\begin{aligned}p_0 &= \cos\left(\frac{\theta}{2}\right), & p_1 &= n_x \sin\left(\frac{\theta}{2}\right), \\ p_2 &= n_y \sin\left(\frac{\theta}{2}\right), & p_3 &= n_z \sin\left(\frac{\theta}{2}\right),\end{aligned}""",
    '(30)': r"""\mathbf{R}_n(\theta) = \begin{bmatrix} \cos\left(\frac{\theta}{2}\right) \mathbf{I} + \sin\left(\frac{\theta}{2}\right) (n_x \mathbf{A}_1 + n_y \mathbf{A}_2 + n_z \mathbf{A}_3) \\ \cos\left(\frac{\theta}{2}\right) \mathbf{I} + \sin\left(\frac{\theta}{2}\right) (n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3) \end{bmatrix}. \quad (30)""",
    'SVD of T_x': r"""\begin{pmatrix} 1 & 0 & 0 & d/\delta \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix} \Bigg|_{\delta \rightarrow \infty} \simeq \begin{pmatrix} \frac{+\sqrt{2+d/\delta}}{2} & 0 & 0 & \frac{-\sqrt{2-d/\delta}}{2} \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ \frac{+\sqrt{2-d/\delta}}{2} & 0 & 0 & \frac{+\sqrt{2+d/\delta}}{2} \end{pmatrix} \\ \begin{pmatrix} 1 - \frac{d}{2\delta} & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 + \frac{d}{2\delta} \end{pmatrix} \begin{pmatrix} \frac{+\sqrt{2-d/\delta}}{2} & 0 & 0 & \frac{+\sqrt{2+d/\delta}}{2} \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ \frac{-\sqrt{2+d/\delta}}{2} & 0 & 0 & \frac{+\sqrt{2-d/\delta}}{2} \end{pmatrix}.""",
    'nearest rotation to T_x': r"""\begin{pmatrix} 1 & 0 & 0 & d/\delta \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix} \Bigg|_{\delta \rightarrow \infty} \simeq \begin{pmatrix} 1 & 0 & 0 & d/2\delta \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ -d/2\delta & 0 & 0 & 1 \end{pmatrix},""",
    'infinitesimal translation product': r"""\begin{aligned} \mathbf{T}_x\left(\frac{t_x}{\delta}\right) \mathbf{T}_y\left(\frac{t_y}{\delta}\right) \mathbf{T}_z\left(\frac{t_z}{\delta}\right)\Big|_{\delta\rightarrow\infty} \\ \simeq \left(\mathbf{I} - \frac{t_x}{4\delta}\mathbf{A}_1\right) \left(\mathbf{I} + \frac{t_x}{4\delta}\mathbf{B}_1\right) \left(\mathbf{I} - \frac{t_y}{4\delta}\mathbf{A}_2\right) \\ \left(\mathbf{I} + \frac{t_y}{4\delta}\mathbf{B}_2\right) \left(\mathbf{I} - \frac{t_z}{4\delta}\mathbf{A}_3\right) \left(\mathbf{I} + \frac{t_z}{4\delta}\mathbf{B}_3\right). \end{aligned}""",
    'infinitesimal translation result': r"""\begin{aligned} \mathbf{T}_x\left(\frac{t_x}{\delta}\right) \mathbf{T}_y\left(\frac{t_y}{\delta}\right) \mathbf{T}_z\left(\frac{t_z}{\delta}\right)\Big|_{\delta\rightarrow\infty} \\ \simeq \begin{bmatrix} \mathbf{I} - \frac{1}{4\delta}(t_x\mathbf{A}_1 + t_y\mathbf{A}_2 + t_z\mathbf{A}_3) \\ \mathbf{I} + \frac{1}{4\delta}(t_x\mathbf{B}_1 + t_y\mathbf{B}_2 + t_z\mathbf{B}_3) \end{bmatrix} \\ = \begin{pmatrix} 1 & 0 & 0 & t_x/2\delta \\ 0 & 1 & 0 & t_y/2\delta \\ 0 & 0 & 1 & t_z/2\delta \\ -t_x/2\delta & -t_y/2\delta & -t_z/2\delta & 1 \end{pmatrix}. \end{aligned}""",
    '(31)': r"""\begin{aligned} \mathbf{T}_x(\varepsilon t_x) \mathbf{T}_y(\varepsilon t_y) \mathbf{T}_z(\varepsilon t_z) \\ = \begin{bmatrix} \mathbf{I} - \varepsilon \frac{1}{4}(t_x\mathbf{A}_1 + t_y\mathbf{A}_2 + t_z\mathbf{A}_3) \\ \mathbf{I} + \varepsilon \frac{1}{4}(t_x\mathbf{B}_1 + t_y\mathbf{B}_2 + t_z\mathbf{B}_3) \end{bmatrix} \\ = \begin{pmatrix} 1 & 0 & 0 & \varepsilon t_x/2 \\ 0 & 1 & 0 & \varepsilon t_y/2 \\ 0 & 0 & 1 & \varepsilon t_z/2 \\ -\varepsilon t_x/2 & -\varepsilon t_y/2 & -\varepsilon t_z/2 & 1 \end{pmatrix}. \end{aligned} \quad (31)""",
    '(32)': r"""\begin{pmatrix} \mathbf{I}_{3\times 3} & \mathbf{t} \\ \mathbf{0}^T & 1 \end{pmatrix} \iff \begin{pmatrix} \mathbf{I}_{3\times 3} & \varepsilon \mathbf{t} \\ -\varepsilon \mathbf{t}^T & 1 \end{pmatrix} \quad (32)""",
    '(33)': r"""\begin{aligned} \begin{pmatrix} \mathbf{I}_{3\times 3} & \mathbf{t} \\ \mathbf{0}^T & 1 \end{pmatrix} \begin{pmatrix} \mathbf{R}_{3\times 3} & \mathbf{0} \\ \mathbf{0}^T & 1 \end{pmatrix} & \iff \begin{pmatrix} \mathbf{I}_{3\times 3} & \varepsilon \mathbf{t} \\ -\varepsilon \mathbf{t}^T & 1 \end{pmatrix} \begin{pmatrix} \mathbf{R}_{3\times 3} & \mathbf{0} \\ \mathbf{0}^T & 1 \end{pmatrix} \\ & \parallel \\ & \begin{pmatrix} \mathbf{R}_{3\times 3} & \mathbf{t} \\ \mathbf{0}^T & 1 \end{pmatrix} \xrightarrow[\mathcal{F}^{-1}]{\mathcal{F}} \begin{pmatrix} \mathbf{R}_{3\times 3} & \varepsilon \mathbf{t} \\ -\varepsilon \mathbf{t}^T \mathbf{R}_{3\times 3} & 1 \end{pmatrix} \end{aligned} \quad (33)""",
    '(34)': r"""\tilde{\mathbf{T}}_{\mathbf{n}}(d) = \begin{bmatrix} \mathbf{I} - \varepsilon \frac{d}{2} (n_x \mathbf{A}_1 + n_y \mathbf{A}_2 + n_z \mathbf{A}_3) \\ \mathbf{I} + \varepsilon \frac{d}{2} (n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3) \end{bmatrix}. \quad (34)""",
    '(35)': r"""\mathbf{M}_0 = \mathbf{M}_1 \mathbf{M}_2 \cdots \mathbf{M}_n, \quad (35)""",
    '(36)': r"""\tilde{\mathbf{M}}_0 = \tilde{\mathbf{M}}_1 \tilde{\mathbf{M}}_2 \cdots \tilde{\mathbf{M}}_n. \quad (36)""",
    '(37)': r"""\tilde{\mathbf{M}}_0^L \tilde{\mathbf{M}}_0^R = \tilde{\mathbf{M}}_1^L \tilde{\mathbf{M}}_1^R \tilde{\mathbf{M}}_2^L \tilde{\mathbf{M}}_2^R \cdots \tilde{\mathbf{M}}_n^L \tilde{\mathbf{M}}_n^R. \quad (37)""",
    '(38)': r"""\tilde{\mathbf{M}}_0^L = \tilde{\mathbf{M}}_1^L \tilde{\mathbf{M}}_2^L \cdots \tilde{\mathbf{M}}_n^L, \quad (38)""",
    '(39)': r"""\tilde{\mathbf{M}}_0^R = \tilde{\mathbf{M}}_1^R \tilde{\mathbf{M}}_2^R \cdots \tilde{\mathbf{M}}_n^R. \quad (39)""",
    '(40)': r"""\mathbf{S} = \mathbf{R}_{\mathbf{n}}(\theta) \mathbf{T}_{\mathbf{n}}(d), \quad (40)""",
    '(41)': r"""\begin{aligned} \tilde{\mathbf{S}}^R = & \begin{bmatrix} \cos\left(\frac{\theta}{2}\right) - \varepsilon \frac{d}{2} \sin\left(\frac{\theta}{2}\right) \\ \sin\left(\frac{\theta}{2}\right) + \varepsilon \frac{d}{2} \cos\left(\frac{\theta}{2}\right) \end{bmatrix} \mathbf{I} \\ & + \begin{bmatrix} \sin\left(\frac{\theta}{2}\right) + \varepsilon \frac{d}{2} \cos\left(\frac{\theta}{2}\right) \\ \cos\left(\frac{\theta}{2}\right) - \varepsilon \frac{d}{2} \sin\left(\frac{\theta}{2}\right) \end{bmatrix} (n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3). \end{aligned} \quad (41)""",
    '(42)': r"""\tilde{\mathbf{S}}^R = \cos\left(\frac{\hat{\theta}}{2}\right) \mathbf{I} + \sin\left(\frac{\hat{\theta}}{2}\right) (n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3), \quad (42)""",
    '(43)': r"""\mathbf{R}_{\mathbf{q}}(\theta) = \mathbf{C} \mathbf{R}_{\mathbf{p}}(\theta) \mathbf{C}^T. \quad (43)""",
    '(44)': r"""(q_x \mathbf{A}_1 + q_y \mathbf{A}_2 + q_z \mathbf{A}_3) = \mathbf{C}^L (p_x \mathbf{A}_1 + p_y \mathbf{A}_2 + p_z \mathbf{A}_3) (\mathbf{C}^L)^T \quad (44)""",
    '(45)': r"""(q_x \mathbf{B}_1 + q_y \mathbf{B}_2 + q_z \mathbf{B}_3) = \mathbf{C}^R (p_x \mathbf{B}_1 + p_y \mathbf{B}_2 + p_z \mathbf{B}_3) (\mathbf{C}^R)^T \quad (45)""",
    '(46)': r"""\begin{aligned} \mathbf{M} = & \mathbf{T}_{\mathbf{x}}(4) \mathbf{T}_{\mathbf{y}}(-3) \mathbf{T}_{\mathbf{z}}(7) \mathbf{R}_{\mathbf{y}}\left(\frac{\pi}{2}\right) \mathbf{R}_{\mathbf{z}}\left(\frac{\pi}{2}\right) \\ = & \begin{pmatrix} 0 & 0 & 1 & 4 \\ 1 & 0 & 0 & -3 \\ 0 & 1 & 0 & 7 \\ 0 & 0 & 0 & 1 \end{pmatrix}. \end{aligned} \quad (46)""",
    '(47)': r"""\widetilde{\mathbf{M}} = \begin{pmatrix} 0 & 0 & 1 & 4\varepsilon \\ 1 & 0 & 0 & -3\varepsilon \\ 0 & 1 & 0 & 7\varepsilon \\ 3\varepsilon & -7\varepsilon & -4\varepsilon & 1 \end{pmatrix}. \quad (47)""",
    '(48)': r"""\begin{aligned} \widetilde{\mathbf{M}}^L &= \begin{pmatrix} 0.5 + 2\varepsilon & -0.5 + 3.5\varepsilon & 0.5 & -0.5 - 1.5\varepsilon \\ 0.5 - 3.5\varepsilon & 0.5 + 2\varepsilon & -0.5 - 1.5\varepsilon & -0.5 \\ -0.5 & 0.5 + 1.5\varepsilon & 0.5 + 2\varepsilon & -0.5 + 3.5\varepsilon \\ 0.5 + 1.5\varepsilon & 0.5 & 0.5 - 3.5\varepsilon & 0.5 + 2\varepsilon \end{pmatrix} \\ &= (0.5 + 2\varepsilon)\mathbf{I} + (0.5 + 1.5\varepsilon)\mathbf{A}_1 + 0.5\mathbf{A}_2 + (0.5 - 3.5\varepsilon)\mathbf{A}_3 \end{aligned} \quad (48)""",
    '(49)': r"""\begin{aligned} \widetilde{\mathbf{M}}^R &= \begin{pmatrix} 0.5 - 2\varepsilon & -0.5 - 3.5\varepsilon & 0.5 & 0.5 - 1.5\varepsilon \\ 0.5 + 3.5\varepsilon & 0.5 - 2\varepsilon & -0.5 + 1.5\varepsilon & 0.5 \\ -0.5 & 0.5 - 1.5\varepsilon & 0.5 - 2\varepsilon & 0.5 + 3.5\varepsilon \\ -0.5 + 1.5\varepsilon & -0.5 & -0.5 - 3.5\varepsilon & 0.5 - 2\varepsilon \end{pmatrix} \\ &= (0.5 - 2\varepsilon)\mathbf{I} + (0.5 - 1.5\varepsilon)\mathbf{B}_1 + 0.5\mathbf{B}_2 + (0.5 + 3.5\varepsilon)\mathbf{B}_3, \end{aligned} \quad (49)""",
    'M tilde product': r"""\begin{aligned} \widetilde{\mathbf{M}} &= \widetilde{\mathbf{M}}^L \widetilde{\mathbf{M}}^R = [(0.5 + 2\varepsilon)\mathbf{I} + (0.5 + 1.5\varepsilon)\mathbf{A}_1 \\ &\quad + 0.5\mathbf{A}_2 + (0.5 - 3.5\varepsilon)\mathbf{A}_3] \\ &\quad [(0.5 - 2\varepsilon)\mathbf{I} + (0.5 - 1.5\varepsilon)\mathbf{B}_1 \\ &\quad + 0.5\mathbf{B}_2 + (0.5 + 3.5\varepsilon)\mathbf{B}_3]. \end{aligned}""",
    '(50)': r"""\widetilde{\widetilde{\mathbf{M}}} = \begin{pmatrix} 0 & 0 & 1 & 4/\delta \\ 1 & 0 & 0 & -3/\delta \\ 0 & 1 & 0 & 7/\delta \\ 3/\delta & -7/\delta & -4/\delta & 1 \end{pmatrix}. \quad (50)""",
    '(51)': r"""\begin{aligned} \widetilde{\widetilde{\mathbf{M}}}^L &= \begin{pmatrix} 0.5204 & -0.4632 & 0.4996 & -0.5152 \\ 0.4632 & 0.5204 & -0.5152 & -0.4996 \\ -0.4996 & 0.5152 & 0.5204 & -0.4632 \\ 0.5152 & 0.4996 & 0.4632 & 0.5204 \end{pmatrix} \\ &= 0.5204\mathbf{I} + 0.5152\mathbf{A}_1 + 0.4996\mathbf{A}_2 + 0.4632\mathbf{A}_3 \end{aligned} \quad (51)""",
    '(52)': r"""\begin{aligned} \widetilde{\widetilde{\mathbf{M}}}^R &= \begin{pmatrix} 0.4804 & -0.5332 & 0.4996 & 0.4852 \\ 0.5332 & 0.4804 & -0.4852 & 0.4996 \\ -0.4996 & 0.4852 & 0.4804 & 0.5332 \\ -0.4852 & -0.4996 & -0.5332 & 0.4804 \end{pmatrix} \\ &= 0.4804\mathbf{I} + 0.4852\mathbf{B}_1 + 0.4996\mathbf{B}_2 + 0.5332\mathbf{B}_3. \end{aligned} \quad (52)""",
    '(53)': r"""\mathbf{S} = \mathbf{T}_p(q)\mathbf{R}_n(\theta)\mathbf{T}_n(d)\mathbf{T}_p(-q) \quad (53)""",
    '(54)': r"""\tilde{\mathbf{S}}^R = \begin{bmatrix} \mathbf{I} + \varepsilon \frac{q}{2} (p_x \mathbf{B}_1 + p_y \mathbf{B}_2 + p_z \mathbf{B}_3) \\ \left[\cos\left(\frac{\hat{\theta}}{2}\right) \mathbf{I} + \sin\left(\frac{\hat{\theta}}{2}\right) (n_x \mathbf{B}_1 + n_y \mathbf{B}_2 + n_z \mathbf{B}_3) \right] \\ \mathbf{I} - \varepsilon \frac{q}{2} (p_x \mathbf{B}_1 + p_y \mathbf{B}_2 + p_z \mathbf{B}_3) \end{bmatrix} \quad (54)""",
    '(55)': r"""\tilde{\mathbf{S}}^R = \cos\left(\frac{\hat{\theta}}{2}\right) \mathbf{I} + \sin\left(\frac{\hat{\theta}}{2}\right) (\hat{n}_x \mathbf{B}_1 + \hat{n}_y \mathbf{B}_2 + \hat{n}_z \mathbf{B}_3) \quad (55)""",
    '(56)': r"""\cos\left(\frac{\hat{\theta}}{2}\right) = 0.5 - 2\varepsilon \quad (56)""",
    '(57)': r"""\hat{n}_x \sin\left(\frac{\hat{\theta}}{2}\right) = 0.5 - 1.5\varepsilon \quad (57)""",
    '(58)': r"""\hat{n}_y \sin\left(\frac{\hat{\theta}}{2}\right) = 0.5 \quad (58)""",
    '(59)': r"""\hat{n}_z \sin\left(\frac{\hat{\theta}}{2}\right) = 0.5 + 3.5\varepsilon \quad (59)""",
    '(60)': r"""\mathbf{S} = \begin{pmatrix} s_{11} & s_{12} & s_{13} & s_{14} \\ s_{21} & s_{22} & s_{23} & s_{24} \\ s_{31} & s_{32} & s_{33} & s_{34} \\ s_{41} & s_{42} & s_{43} & s_{44} \end{pmatrix} = \begin{pmatrix} l_0 & -l_3 & l_2 & -l_1 \\ l_3 & l_0 & -l_1 & -l_2 \\ -l_2 & l_1 & l_0 & -l_3 \\ l_1 & l_2 & l_3 & l_0 \end{pmatrix} \begin{pmatrix} r_0 & -r_3 & r_2 & r_1 \\ r_3 & r_0 & -r_1 & r_2 \\ -r_2 & r_1 & r_0 & r_3 \\ -r_1 & -r_2 & -r_3 & r_0 \end{pmatrix}. \quad (60)""",
    '(61)': r"""\begin{pmatrix} l_0 r_0 & l_0 r_1 & l_0 r_2 & l_0 r_3 \\ l_1 r_0 & l_1 r_1 & l_1 r_2 & l_1 r_3 \\ l_2 r_0 & l_2 r_1 & l_2 r_2 & l_2 r_3 \\ l_3 r_0 & l_3 r_1 & l_3 r_2 & l_3 r_3 \end{pmatrix} = \frac{1}{4} \begin{pmatrix} s_{11} + s_{22} + s_{33} + s_{44} & s_{31} + s_{42} - s_{13} - s_{24} \\ s_{41} + s_{32} - s_{23} - s_{14} & -s_{21} - s_{12} - s_{43} - s_{34} \\ -s_{31} + s_{42} + s_{13} + s_{24} & s_{11} - s_{22} + s_{33} - s_{44} \\ s_{21} - s_{12} + s_{43} - s_{34} & s_{41} - s_{32} - s_{23} + s_{14} \\ -s_{41} + s_{32} - s_{23} + s_{14} & s_{21} - s_{12} - s_{43} + s_{34} \\ s_{21} + s_{12} - s_{43} - s_{34} & s_{41} + s_{32} + s_{23} + s_{14} \\ s_{11} - s_{22} - s_{33} + s_{44} & s_{31} - s_{42} + s_{13} - s_{24} \\ s_{31} + s_{42} + s_{13} + s_{24} & -s_{11} - s_{22} + s_{33} + s_{44} \end{pmatrix}. \quad (61)""",
    '(62)': r"""l_{i-1}^2 (r_0^2 + r_1^2 + r_2^2 + r_3^2) = \frac{1}{16} \sum_{j=1}^4 w_{i,j}^2, \quad (62)""",
    '(63)': r"""l_{i-1} = \pm \sqrt{\frac{1}{16} \sum_{j=1}^4 w_{i,j}^2}. \quad (63)""",
    '(64)': r"""r_{j-1} = \frac{w_{i,j}}{l_{i-1}}. \quad (64)""",
    '(65)': r"""l_{k-1} = \frac{w_{k,j}}{r_{j-1}}. \quad (65)""",
}

#: Product tables (12), (13), (17) and the E-basis table, one tuple of cells per extracted row (the extraction separates cells by tabs).
TABLES: dict[str, tuple[tuple[str, ...], ...]] = {
    '(12)': (
        ("", r"""\mathbf{I}""", r"""\mathbf{A}_1""", r"""\mathbf{A}_2""", r"""\mathbf{A}_3"""),
        (r"""\mathbf{I}""", r"""\mathbf{I}""", r"""\mathbf{A}_1""", r"""\mathbf{A}_2""", r"""\mathbf{A}_3"""),
        (r"""\mathbf{A}_1""", r"""\mathbf{A}_1""", r"""$-\mathbf{I}$""", r"""\mathbf{A}_3""", r"""$-\mathbf{A}_2$"""),
        (r"""\mathbf{A}_2""", r"""\mathbf{A}_2""", r"""$-\mathbf{A}_3$""", r"""$-\mathbf{I}$""", r"""\mathbf{A}_1"""),
        (r"""\mathbf{A}_3""", r"""\mathbf{A}_3""", r"""\mathbf{A}_2""", r"""$-\mathbf{A}_1$""", r"""$-\mathbf{I}$"""),
    ),
    '(13)': (
        ("", r"""\mathbf{I}""", r"""\mathbf{B}_1""", r"""\mathbf{B}_2""", r"""\mathbf{B}_3"""),
        (r"""\mathbf{I}""", r"""\mathbf{I}""", r"""\mathbf{B}_1""", r"""\mathbf{B}_2""", r"""\mathbf{B}_3"""),
        (r"""\mathbf{B}_1""", r"""\mathbf{B}_1""", r"""$-\mathbf{I}$""", r"""\mathbf{B}_3""", r"""$-\mathbf{B}_2$"""),
        (r"""\mathbf{B}_2""", r"""\mathbf{B}_2""", r"""$-\mathbf{B}_3$""", r"""$-\mathbf{I}$""", r"""\mathbf{B}_1"""),
        (r"""\mathbf{B}_3""", r"""\mathbf{B}_3""", r"""\mathbf{B}_2""", r"""$-\mathbf{B}_1$""", r"""$-\mathbf{I}$"""),
    ),
    '(17)': (
        ("", r"""\mathbf{I}""", r"""\mathbf{D}_1""", r"""\mathbf{D}_2""", r"""\mathbf{D}_3"""),
        (r"""\mathbf{I}""", r"""\mathbf{I}""", r"""\mathbf{D}_1""", r"""\mathbf{D}_2""", r"""\mathbf{D}_3"""),
        (r"""\mathbf{D}_1""", r"""\mathbf{D}_1""", r"""\mathbf{I}""", r"""\mathbf{D}_3""", r"""\mathbf{D}_2"""),
        (r"""\mathbf{D}_2""", r"""\mathbf{D}_2""", r"""\mathbf{D}_3""", r"""\mathbf{I}""", r"""\mathbf{D}_1"""),
        (r"""\mathbf{D}_3""", r"""\mathbf{D}_3""", r"""\mathbf{D}_2""", r"""\mathbf{D}_1""", r"""\mathbf{I}"""),
    ),
    'E table': (
        ("", r"""\mathbf{E}_1""", r"""\mathbf{E}_2""", r"""\mathbf{E}_3""", r"""\mathbf{E}_4"""),
        (r"""\mathbf{E}_1""", r"""\mathbf{E}_1""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$"""),
        (r"""\mathbf{E}_2""", r"""$\mathbf{0}$""", r"""\mathbf{E}_2""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$"""),
        (r"""\mathbf{E}_3""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$""", r"""\mathbf{E}_3""", r"""$\mathbf{0}$"""),
        (r"""\mathbf{E}_4""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$""", r"""$\mathbf{0}$""", r"""\mathbf{E}_4"""),
    ),
}

#: The rows of Table I and Table II, one extracted line each.
TABLE_ROWS: dict[str, str] = {
    'Table I R_x': r"""$\mathbf{R}_x(\phi) = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & \frac{1-t^2}{t^2+1} & \frac{-2t}{t^2+1} & 0 \\ 0 & \frac{2t}{t^2+1} & \frac{1-t^2}{t^2+1} & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & 0 & 0 & -t \\ 0 & 1 & -t & 0 \\ 0 & t & 1 & 0 \\ t & 0 & 0 & 1 \end{pmatrix} \cdot \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & 0 & 0 & t \\ 0 & 1 & -t & 0 \\ 0 & t & 1 & 0 \\ -t & 0 & 0 & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{A}_1) \cdot \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{B}_1)$""",
    'Table I R_y': r"""$\mathbf{R}_y(\phi) = \begin{pmatrix} \frac{1-t^2}{t^2+1} & 0 & \frac{-2t}{t^2+1} & 0 \\ 0 & 1 & 0 & 0 \\ \frac{-2t}{t^2+1} & 0 & \frac{1-t^2}{t^2+1} & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & 0 & t & 0 \\ 0 & 1 & 0 & -t \\ -t & 0 & 1 & 0 \\ 0 & t & 0 & 1 \end{pmatrix} \cdot \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & 0 & t & 0 \\ 0 & 1 & 0 & t \\ -t & 0 & 1 & 0 \\ 0 & -t & 0 & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{A}_2) \cdot \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{B}_2)$""",
    'Table I R_z': r"""$\mathbf{R}_z(\phi) = \begin{pmatrix} \frac{1-t^2}{t^2+1} & \frac{-2t}{t^2+1} & 0 & 0 \\ \frac{2t}{t^2+1} & \frac{1-t^2}{t^2+1} & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & -t & 0 & 0 \\ t & 1 & 0 & 0 \\ 0 & 0 & 1 & -t \\ 0 & 0 & t & 1 \end{pmatrix} \cdot \frac{1}{\sqrt{t^2+1}} \begin{pmatrix} 1 & -t & 0 & 0 \\ t & 1 & 0 & 0 \\ 0 & 0 & 1 & t \\ 0 & 0 & -t & 1 \end{pmatrix} = \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{A}_3) \cdot \frac{1}{\sqrt{t^2+1}} (\mathbf{I} + t\mathbf{B}_3)$""",
    'Table II T_x': r"""$\mathbf{T}_x\left(\frac{d}{\delta}\right)\Big _{\delta\rightarrow\infty} = \begin{pmatrix} 1 & 0 & 0 & \frac{d}{\delta} \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}\Big _{\delta\rightarrow\infty} \simeq \begin{pmatrix} 1 & 0 & 0 & \frac{d}{2\delta} \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & 0 \\ -\frac{d}{2\delta} & 0 & 0 & 1 \end{pmatrix} = \begin{pmatrix} 1 & 0 & 0 & \frac{d}{4\delta} \\ 0 & 1 & \frac{d}{4\delta} & 0 \\ 0 & -\frac{d}{4\delta} & 1 & 0 \\ -\frac{d}{4\delta} & 0 & 0 & 1 \end{pmatrix} \cdot \begin{pmatrix} 1 & 0 & 0 & \frac{d}{4\delta} \\ 0 & 1 & -\frac{d}{4\delta} & 0 \\ 0 & \frac{d}{4\delta} & 1 & 0 \\ -\frac{d}{4\delta} & 0 & 0 & 1 \end{pmatrix} = \left(\mathbf{I} - \frac{d}{4\delta}\mathbf{A}_1\right) \cdot \left(\mathbf{I} + \frac{d}{4\delta}\mathbf{B}_1\right)$""",
    'Table II T_y': r"""$\mathbf{T}_y\left(\frac{d}{\delta}\right)\Big _{\delta\rightarrow\infty} = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & 1 & 0 & \frac{d}{\delta} \\ 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{pmatrix}\Big _{\delta\rightarrow\infty} \simeq \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & 1 & 0 & \frac{d}{2\delta} \\ 0 & 0 & 1 & 0 \\ 0 & -\frac{d}{2\delta} & 0 & 1 \end{pmatrix} = \begin{pmatrix} 1 & 0 & -\frac{d}{4\delta} & 0 \\ 0 & 1 & 0 & \frac{d}{4\delta} \\ \frac{d}{4\delta} & 0 & 1 & 0 \\ 0 & -\frac{d}{4\delta} & 0 & 1 \end{pmatrix} \cdot \begin{pmatrix} 1 & 0 & \frac{d}{4\delta} & 0 \\ 0 & 1 & 0 & \frac{d}{4\delta} \\ -\frac{d}{4\delta} & 0 & 1 & 0 \\ 0 & -\frac{d}{4\delta} & 0 & 1 \end{pmatrix} = \left(\mathbf{I} - \frac{d}{4\delta}\mathbf{A}_2\right) \cdot \left(\mathbf{I} + \frac{d}{4\delta}\mathbf{B}_2\right)$""",
    'Table II T_z': r"""$\mathbf{T}_z\left(\frac{d}{\delta}\right)\Big _{\delta\rightarrow\infty} = \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & \frac{d}{\delta} \\ 0 & 0 & 0 & 1 \end{pmatrix}\Big _{d\rightarrow 0} \simeq \begin{pmatrix} 1 & 0 & 0 & 0 \\ 0 & 1 & 0 & 0 \\ 0 & 0 & 1 & \frac{d}{2\delta} \\ 0 & 0 & -\frac{d}{2\delta} & 1 \end{pmatrix} = \begin{pmatrix} 1 & \frac{d}{4\delta} & 0 & 0 \\ -\frac{d}{4\delta} & 1 & 0 & 0 \\ 0 & 0 & 1 & \frac{d}{4\delta} \\ 0 & 0 & -\frac{d}{4\delta} & 1 \end{pmatrix} \cdot \begin{pmatrix} 1 & -\frac{d}{4\delta} & 0 & 0 \\ \frac{d}{4\delta} & 1 & 0 & 0 \\ 0 & 0 & 1 & \frac{d}{4\delta} \\ 0 & 0 & -\frac{d}{4\delta} & 1 \end{pmatrix} = \left(\mathbf{I} - \frac{d}{4\delta}\mathbf{A}_3\right) \cdot \left(\mathbf{I} + \frac{d}{4\delta}\mathbf{B}_3\right)$""",
}

#: Inline formulas the text asserts.
INLINE: dict[str, str] = {
    'det (50)': r"""$\det(\widetilde{\widetilde{\mathbf{M}}}) = 1 - 5/\delta^2$""",
    'theta hat (42)': r"""$\hat{\theta} = \theta + \varepsilon d$""",
    'n hat (55)': r"""$\hat{\mathbf{n}} = (\hat{n}_x, \hat{n}_y, \hat{n}_z)^T = \mathbf{n} + \varepsilon q \mathbf{p} \times \mathbf{n}$""",
    'screw theta (56)': r"""$\hat{\theta} = \theta + \varepsilon d = \frac{2}{3}\pi + \varepsilon \frac{8}{\sqrt{3}}$""",
    'screw n (57)-(59)': r"""$\mathbf{n} = \left(\frac{1}{\sqrt{3}}, \frac{1}{\sqrt{3}}, \frac{1}{\sqrt{3}}\right)^T$""",
    'screw moment (57)-(59)': r"""$q\mathbf{p} \times \mathbf{n} = \left(-\frac{6\sqrt{3}-1}{6}, -\frac{1}{6}, \frac{14\sqrt{3}-1}{6}\right)^T$""",
    'D inverse': r"""$\mathbf{D}_i = \mathbf{D}_i^{-1}$""",
    'T_z limit': r"""\end{pmatrix}\Big _{d\rightarrow 0}""",
}
# fmt: on
