"""Command line of the harness: ``python -m pyharness <command> [options]``.

Each command is a module with ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int``; adding a command means adding its module to COMMANDS, nothing else.
"""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys
from collections.abc import Sequence

from pyharness.params import ParameterError

COMMANDS: dict[str, str] = {
    "model-demo": "pyharness.cli_model_demo",
    "mission": "pyharness.cli_mission",
    "campaign": "pyharness.cli_campaign",
}
"""Command name -> module implementing it (imported when the parser is built)."""


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one sub-parser per command."""
    parser = argparse.ArgumentParser(
        prog="python -m pyharness",
        description="Harness of the auvmpc C library (NMPC autopilot for an AUV).")
    commands = parser.add_subparsers(dest="command", metavar="command", required=True)
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        sub = commands.add_parser(name, help=module.HELP, description=module.__doc__,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parses @p argv and runs the chosen command; returns the exit status. A missing build or
    data file, a failed first build and a malformed parameter file end in a one-line message."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except (FileNotFoundError, ParameterError, subprocess.CalledProcessError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
