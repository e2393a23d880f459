"""Command line of the harness: ``pyharness <command> [options]`` (the console script) or
``python -m pyharness <command> [options]``, the same program.

Each command is a module with ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int``, whose docstring (with its examples) is the command's ``--help``; adding a
command means adding its module to COMMANDS, nothing else.

Exit status, every command (EXIT_CODES, the epilog of every --help): 0 done (a campaign whose
runs were all flown, also when some did not complete their mission: those are results its
summary counts); 1 not done (the mission command's mission flown but not completed, a run that
failed in the library, the C libraries missing or failing to build); 2 bad input (command
line, mission, campaign or parameter file), with one message "FILE: FIELD: RULE" on stderr.
Missing figures (no matplotlib, a figure that cannot be drawn) never change it.
"""

from __future__ import annotations

import argparse
import importlib
import os
import subprocess
import sys
from collections.abc import Sequence

from pyharness.native import AuvmpcError
from pyharness.params import ParameterError

COMMANDS: dict[str, str] = {
    "model-demo": "pyharness.cli_model_demo",
    "mission": "pyharness.cli_mission",
    "campaign": "pyharness.cli_campaign",
    "campaign-replay": "pyharness.cli_campaign_replay",
    "vehicle-header": "pyharness.cli_vehicle_header",
}
"""Command name -> module implementing it (imported when the parser is built)."""

EXIT_DONE = 0
EXIT_NOT_DONE = 1
EXIT_BAD_INPUT = 2

EXIT_CODES = """exit status:
  0  done (campaign: every run flown; runs that did not complete their mission are
     results, counted in the summary, not a failure)
  1  not done: the mission command's mission not completed, a run failed in the
     library, or the C libraries are missing or failed to build
  2  bad input: command line, mission, campaign or parameter file ("FILE: FIELD: RULE")
  missing figures (no matplotlib, a figure that cannot be drawn) never change the status"""


def _prog() -> str:
    return "python -m pyharness" if os.path.basename(sys.argv[0]) == "__main__.py" \
        else "pyharness"


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one sub-parser per command."""
    from pyharness import __version__
    parser = argparse.ArgumentParser(
        prog=_prog(),
        description="Harness of the auvmpc C library (NMPC autopilot for an AUV): fly "
        "missions and campaigns, inspect a vehicle model.",
        epilog="examples:\n"
        "  pyharness mission data/c_auv4_table2.json --guidance both --preset both "
        "--out out/table2\n"
        "  pyharness campaign data/campaigns/m1_model_mismatch.json --draws 20\n"
        "  pyharness campaign-replay out/m1_model_mismatch/runs.jsonl --run KEY --out m.json\n"
        "  pyharness model-demo --params my_vehicle.json\n"
        "  pyharness vehicle-header my_vehicle.json --out my_vehicle.h\n"
        "(`python -m pyharness` is the same program; COMMAND --help for each command)\n\n"
        + EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version",
                        version=f"%(prog)s {__version__} (auvmpc harness)")
    commands = parser.add_subparsers(dest="command", metavar="command", required=True)
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        sub = commands.add_parser(name, help=module.HELP, description=module.__doc__,
                                  epilog=EXIT_CODES,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parses @p argv and runs the chosen command; returns the exit status (EXIT_CODES). A
    malformed parameter file (2), a missing library or a failed first build (1) end in a
    one-line message."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except ParameterError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (FileNotFoundError, subprocess.CalledProcessError, AuvmpcError) as error:
        # AuvmpcError: a library call a command did not expect to fail (one line, not done)
        print(f"error: {error}", file=sys.stderr)
        return EXIT_NOT_DONE


if __name__ == "__main__":
    sys.exit(main())
