"""The ``dehb`` command's entry point: Ctrl-C while the packages load (numpy, numba, the
kernels: about a second) is the same one line and exit status 130 as during a command,
not a traceback from inside an import.

The one module of ``dehb_io`` that imports upward (the CLI, inside its handler): the entry
point sits in the lightest package so that loading it is quick
(``tests/test_import_layers.py`` names it as the exception)."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Import the CLI, then run it (:func:`scenarios.cli.main`, which loads the command's
    modules before its own handler is in place)."""
    try:
        from scenarios.cli import main as cli_main

        return cli_main(argv)
    except KeyboardInterrupt:
        print("dehb: interrupted", file=sys.stderr)
        return 130
