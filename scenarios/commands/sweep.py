"""``dehb sweep``: a design of experiments over scenario keys on Dask (the spec format is in
:mod:`scenarios.sweep`): ``results.parquet``, ``results.csv`` and ``report.md`` in ``--out``.

Ctrl-C keeps the finished rows (exit status 130); ``--resume`` runs the rest."""

from __future__ import annotations

import sys


def add_arguments(p):
    p.add_argument("spec", metavar="SPEC.yaml", help="the sweep spec")
    p.add_argument("--out", required=True, help="output folder (results, report, parts)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="local worker processes (default: one per core)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://HOST:8786")
    p.add_argument("--resume", action="store_true",
                   help="finish an interrupted sweep in --out: run only the missing runs")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    from scenarios.sweep import (
        SweepInterrupted,
        check_cluster_options,
        load_spec,
        run_sweep,
    )

    check_cluster_options(args.workers, args.scheduler)   # before anything is written
    plan = load_spec(args.spec)          # everything validated before a cluster starts
    try:
        res = run_sweep(plan, args.out, workers=args.workers, scheduler=args.scheduler,
                        resume=args.resume, progress=not args.no_progress)
    except SweepInterrupted as exc:
        print(f"dehb sweep: interrupted: {exc}; `dehb sweep {args.spec} --out {args.out} "
              "--resume` runs the rest", file=sys.stderr)
        return 130
    print(f"{res.total} runs ({res.ran} run now, {res.failed} rejected by the run) -> "
          f"{res.out}/results.parquet, results.csv, report.md")
    return 0
