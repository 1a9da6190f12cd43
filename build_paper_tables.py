#!/usr/bin/env python3
"""Regenerate the tables and identities of F. Thomas, "Approaching Dual Quaternions From Matrix Algebra".

A thin wrapper over :mod:`derivations.cli` (the installed ``derivations`` command); see
``python build_paper_tables.py --help``.
"""

import sys

from derivations.cli import main

if __name__ == "__main__":
    sys.exit(main(prog="build_paper_tables.py"))
