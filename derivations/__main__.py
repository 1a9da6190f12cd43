"""``python -m derivations``: the build, as ``python build_paper_tables.py`` (see :mod:`derivations.cli`)."""

import sys

from derivations.cli import main

if __name__ == "__main__":
    sys.exit(main())
