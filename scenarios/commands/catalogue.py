"""``dehb catalogue``: the ABS test catalogue (UN R13-H Annex 6 and the catalogue stops)."""

from __future__ import annotations

from pathlib import Path

from dehb_io import InputError


def add_arguments(p):
    p.add_argument("--abs", dest="abs_type", default=None, choices=("threshold", "slip"),
                   metavar="TYPE",
                   help="ABS type for every run with ABS on (abs.type: threshold | slip); "
                        "default: each scenario's own")
    p.add_argument("--out", required=True, help="folder for report.md, catalogue.json, PNGs")
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes of the local Dask cluster (default: one per core; "
                        "1: in this process)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on this Dask cluster (tcp://HOST:PORT) instead")
    p.add_argument("--subset", choices=("all", "fast"), default="all",
                   help="fast: two stops and one sudden application (a smoke run)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--vehicle", default=None, metavar="NAME|FILE.yaml",
                   help="run every test on this vehicle set (a name of vehicle/params/ or a "
                        "YAML file) instead of each file's own (bev_midsize)")


def run(args) -> int:
    from scenarios.abs_catalogue import run_catalogue, write_report
    from scenarios.sweep import check_cluster_options

    check_cluster_options(args.workers, args.scheduler)   # before anything is written
    out = Path(args.out)
    vehicle = None
    if args.vehicle is not None:
        from vehicle.parameters import load_vehicle, vehicle_path

        try:   # a bad set is one line and exit 2, before any run
            load_vehicle(args.vehicle)
        except InputError as exc:
            if exc.key != "vehicle":
                raise
            raise InputError(exc.source, "--vehicle", exc.message) from None
        path = vehicle_path(args.vehicle)
        # a file by its absolute path: the run files are written into OUT/scenarios
        vehicle = (str(path.resolve()) if Path(args.vehicle).suffix in (".yaml", ".yml")
                   else args.vehicle)
    rows, res = run_catalogue(
        out, args.abs_type, args.workers, args.subset, args.scheduler, vehicle=vehicle,
        report=lambda rows, res: write_report(out, rows, res, args.abs_type,
                                              plots=not args.no_plots, vehicle=vehicle))
    judged = [r for r in rows if r["pass"] is not None]
    for r in judged:
        if not r["pass"]:
            print(fail_line(r))
    reg = [r for r in judged if r["kind"] == "R13-H"]
    print(f"R13-H: {sum(r['pass'] for r in reg)}/{len(reg)} pass; all judged: "
          f"{sum(r['pass'] for r in judged)}/{len(judged)} -> {out}/report.md")
    return 0


def fail_line(row: dict) -> str:
    """The console line of a failed criterion; a value the run could not measure (a stop
    that did not end within its run has no stopping distance) reads "not measured"."""
    v = row["value"]
    shown = f"{v:.4g}" if isinstance(v, (int, float)) else "not measured"
    return f"FAIL {row['test']}: {row['criterion']} = {shown} (limit {row['limit']})"
