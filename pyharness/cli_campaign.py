"""Runs a campaign file (docs/WORLD_AND_CAMPAIGN.md): every draw of the world for every
mission x guidance x preset x real type, locally on every core or on a Dask cluster. A mission
is a file, or a generator entry ({"generator": "survey", "params": {...}}) that lays out a new
mission every draw from parameters drawn like the world's.

The campaign and every run's mission (every draw of a generated one) are checked before
anything runs: a breach exits with status 2 and one message "FILE: FIELD: RULE" on stderr.
Outputs in --out (default out/<campaign name>): runs.jsonl (one line per run, appended as runs
finish, each with the mission it flew: campaign-replay writes one as a mission file),
summary.json, report.txt (per group, per mission class, and binned against each drawn
generator parameter) and the plots (lag_max_distribution.png, lag_vs_parameters.png,
lag_by_mission_class.png, lag_vs_generated_parameters.png, worst_trajectories.png; they need
matplotlib, pip install 'pyharness[plots]': without it, or with --no-plots, the results are
written all the same and the last line says what was).
A draw depends on (seed, draw) only, so the results are the same locally and on a cluster,
whatever the number of workers or the order the runs finish in.

FILE is a path or the name of a shipped campaign (data/campaigns/m1_model_mismatch.json and
m1_model_mismatch find it from any directory). Exit status (below): 0 when every run was
flown, also when some did not complete their mission (those are results: the summary counts
them); 1 when a run failed in the library; 2 for a bad campaign or mission.

Examples:
  python -m pyharness campaign data/campaigns/m1_model_mismatch.json --out out/m1
  python -m pyharness campaign data/campaigns/r1_realistic.json --draws 20 --resume
  python -m pyharness campaign data/campaigns/g3_generated_surveys.json --draws 10
  python -m pyharness campaign data/campaigns/n1_state_noise.json --scheduler tcp://10.0.0.5:8786
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from pyharness.mission import MissionError

HELP = "run a Monte-Carlo campaign file (worlds x missions x guidance), locally or on Dask"

EXIT_BAD_CAMPAIGN = 2
EXIT_RUN_FAILED = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the campaign command."""
    parser.add_argument("campaign", metavar="FILE", help="campaign file (JSON), e.g. "
                        "data/campaigns/m1_model_mismatch.json")
    parser.add_argument("--out", metavar="DIR", type=Path, default=None,
                        help="output folder (default: out/<campaign name>)")
    parser.add_argument("--draws", metavar="N", type=int, default=None,
                        help="fly the first N draws instead of the file's number (the draws "
                        "are the same ones: draw i depends on (seed, i) only)")
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="address of an existing Dask distributed scheduler (e.g. "
                        "tcp://host:8786) to run on; default: a local process pool")
    parser.add_argument("--workers", metavar="N", type=int, default=None,
                        help="local worker processes (default: every core; 1: this process)")
    parser.add_argument("--resume", action="store_true",
                        help="keep the runs already in runs.jsonl and run only the others")
    parser.add_argument("--no-plots", action="store_true", help="do not draw the plots")


def run(args: argparse.Namespace) -> int:
    from pyharness import campaign as campaign_module
    from pyharness import campaign_file, campaign_summary
    from pyharness.native import AuvmpcError
    if args.draws is not None and args.draws < 1:
        print("error: --draws must be >= 1", file=sys.stderr)
        return EXIT_BAD_CAMPAIGN
    if args.workers is not None and args.workers < 1:
        print("error: --workers must be >= 1", file=sys.stderr)
        return EXIT_BAD_CAMPAIGN
    try:
        campaign = campaign_file.load_campaign(args.campaign, check_runs=False)
        if args.draws is not None:
            campaign = dataclasses.replace(campaign, draws=args.draws)
        for entry in campaign.missions:
            for draw in range(campaign.draws):
                campaign_file.check_mission(campaign, entry, draw)
    except (campaign_file.CampaignError, MissionError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_CAMPAIGN
    out = args.out if args.out is not None else Path("out") / campaign.name
    figures: list[Path] = []
    try:
        summary = campaign_module.run_campaign(campaign, out, scheduler=args.scheduler,
                                               workers=args.workers, resume=args.resume,
                                               plots=not args.no_plots, figures=figures)
    except AuvmpcError as exc:
        print(f"error: run failed: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    print("\n".join(campaign_summary.summary_table(summary)))
    plots = f", {', '.join(p.name for p in figures)}" if figures else ""
    print(f"wrote {out}/: runs.jsonl, summary.json, report.txt{plots}", file=sys.stderr)
    return 0
