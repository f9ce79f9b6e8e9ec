"""``railval nightly``, ``railval compare``, ``railval history``."""

from __future__ import annotations

import argparse

from railval import argtypes


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "nightly", help="run a validation campaign (all designs, all analyses, one report)",
        description="Run a validation campaign: every case as an independent task (local "
                    "processes, or Dask), results in one run folder with manifest.json, "
                    "cases/, tables/, plots/ and an offline report.html; each case result "
                    "is appended to the SQLite history. Exit 1 if a case failed or timed "
                    "out, an acceptance check failed or (with --baseline) a metric "
                    "regressed.")
    p.add_argument("campaign", nargs="?", metavar="CAMPAIGN",
                   help="campaign TOML file or built-in name (default, quick); "
                        "default: default")
    p.add_argument("--quick", action="store_true",
                   help="the quick campaign (short tracks, few speeds; about 1.5 min on 2 idle "
                        "cores)")
    p.add_argument("--out", type=argtypes.output_dir, metavar="DIR",
                   help="new run folder (default runs/<run-id>)")
    p.add_argument("--resume", metavar="DIR",
                   help="continue the run in DIR: finished cases are skipped")
    p.add_argument("--retry-failed", action="store_true",
                   help="with --resume: run failed and timed-out cases again")
    p.add_argument("--baseline", metavar="DIR",
                   help="compare with this earlier run folder at the end")
    p.add_argument("--workers", type=argtypes.integer(ge=1), metavar="N",
                   help="local worker processes (default: number of cores)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the cases on this Dask scheduler (e.g. tcp://host:8786)")
    g.add_argument("--dask", action="store_true",
                   help="run the cases on a local Dask cluster of --workers processes")
    p.add_argument("--start-method", choices=("spawn", "forkserver"), default="spawn",
                   help="how local worker processes start (default spawn)")
    p.add_argument("--time-limit", type=argtypes.positive("s"), metavar="S",
                   help="per-case time limit [s] (overrides the campaign's)")
    p.add_argument("--history", type=argtypes.output_file, metavar="FILE",
                   help="SQLite history (default: history.sqlite beside the run folder)")
    p.add_argument("--no-progress", action="store_true", help="no progress on stderr")
    p.add_argument("--progress-interval", type=argtypes.non_negative("s"), metavar="S",
                   help="plain progress lines on stderr at most every S seconds (default: "
                        "a progress bar on a terminal, a line every 15 s otherwise, e.g. "
                        "in a log file)")
    p.add_argument("--list", action="store_true",
                   help="print the case matrix and exit (nothing is run)")
    p.set_defaults(func=_nightly)

    c = subparsers.add_parser(
        "compare", help="compare a run with a baseline run (exit 1 on regression)",
        description="Compare every metric of RUN with BASELINE using the campaign's "
                    "per-metric tolerances (direction-aware) and evaluate the campaign's "
                    "acceptance checks on RUN. Exit 1 with a list when anything regressed "
                    "or a check failed, 0 otherwise.")
    c.add_argument("run", metavar="RUN", help="run folder")
    c.add_argument("baseline", metavar="BASELINE", help="baseline run folder")
    c.add_argument("--json", type=argtypes.output_file, metavar="FILE",
                   help="also write the findings as JSON")
    c.set_defaults(func=_compare)

    h = subparsers.add_parser(
        "history", help="trend of a metric across runs (SQLite history)",
        description="Print (or plot) the history of METRIC: a full name such as "
                    "'critical_speed_kmh[method=ramp,wheel=worn]', a base name "
                    "('critical_speed_kmh': all its variants) or a glob ('iso2631_*').")
    h.add_argument("metric", metavar="METRIC")
    h.add_argument("--design", metavar="D")
    h.add_argument("--analysis", metavar="A")
    h.add_argument("--campaign", metavar="C")
    h.add_argument("--db", metavar="FILE", default="runs/history.sqlite",
                   help="history database (default runs/history.sqlite)")
    h.add_argument("--plot", type=argtypes.output_file, metavar="FILE",
                   help="write a PNG trend plot")
    h.set_defaults(func=_history)


def _nightly(args: argparse.Namespace) -> int:
    if args.list:
        return _list(args)
    if args.retry_failed and not args.resume:
        from railval.errors import InputError
        raise InputError("command line", "--retry-failed", True, "--resume DIR with it")
    from validation.campaign.nightly import run_nightly
    return run_nightly(args.campaign, quick=args.quick, out=args.out, resume=args.resume,
                       retry_failed=args.retry_failed, baseline=args.baseline,
                       workers=args.workers, scheduler=args.scheduler, dask=args.dask,
                       time_limit_s=args.time_limit, history_db=args.history,
                       progress=not args.no_progress, start_method=args.start_method,
                       progress_interval_s=args.progress_interval)


def _list(args) -> int:
    from validation.campaign import spec as campaign_mod
    camp = campaign_mod.load(campaign_mod.resolve(args.campaign, args.quick))
    cases = camp.cases()
    print(f"{camp.path}: {len(cases)} case(s)")
    for case in cases:
        print(f"  {case['case_id']}")
    return 0


def _compare(args) -> int:
    from validation.campaign.nightly import compare_dirs
    return compare_dirs(args.run, args.baseline, args.json)


def _history(args) -> int:
    from validation.campaign import history
    from validation.report.tables import to_markdown
    frame = history.query(args.db, args.metric, design=args.design, analysis=args.analysis,
                          campaign=args.campaign)
    show = frame.assign(revision=frame["revision"].str[:10])
    print(to_markdown(show), end="")
    if args.plot:
        from railval.io import write_outputs
        write_outputs("history", [(args.plot, lambda p: history.plot(frame, p))])
        print(f"plot: {args.plot}")
    return 0
