"""``python -m derivations``: the ``derivations`` command (the build, ``check PAPER``, ``--list``; see
:mod:`derivations.cli`)."""

import sys

from derivations.cli import main

if __name__ == "__main__":
    sys.exit(main(prog="python -m derivations"))
