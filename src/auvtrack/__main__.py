"""``python -m auvtrack`` and the ``auvtrack`` command: the command line's entry point.

Ctrl-C and SIGTERM are recorded from the first line on, before the imports,
so that a signal at any moment ends the command cleanly (exit 130 or 143),
never in a traceback printed from inside an import.
"""

import sys

from auvtrack.simulation import interrupts

interrupts.install_early()

from auvtrack.cli.main import main as _main  # noqa: E402


def main() -> int:
    """Run the command line; return its exit status."""
    return _main()


if __name__ == "__main__":
    sys.exit(main())
