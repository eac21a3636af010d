"""``dehb tune``: tune the corner cascade per design on the linearised corner and report
gain and phase margins at 20, 80 and 150 bar (apply and release) and in phase A
(:func:`controllers.tuning.tune_report`; ``--write`` writes
:func:`controllers.tuning.gains_file_text`)."""

from __future__ import annotations

from pathlib import Path

from actuator.params import CORNER_FILE, load_corner_params
from controllers.pid import PID_FILE
from controllers.tuning import (
    CYCLE_RANGE_S,
    DEFAULT_DESIGNS,
    TUNING_FILE,
    load_tuning_rule,
    tune_report,
    write_gains_file,
)
from dehb_io import InputError, json_text


def add_arguments(p):
    p.add_argument("--design", action="append", default=None,
                   help="design name or FILE.yaml (repeatable; default: optimised, solution-a, "
                        "optimised-bldc)")
    p.add_argument("--params", default=str(CORNER_FILE), help="corner parameter file")
    p.add_argument("--rule", default=str(TUNING_FILE),
                   help="tuning rule and drive settings (controllers/params/tuning.yaml)")
    p.add_argument("--cycle", type=float, default=1e-3, help="controller cycle [s] (1e-3)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--write", metavar="FILE", default=None,
                   help=f"write the tuned gains as a gains file (e.g. {PID_FILE})")
    p.add_argument("--check", metavar="FILE", default=None,
                   help="report the margins of the gains stored in FILE instead of re-tuning")


def run(args) -> int:
    if not (CYCLE_RANGE_S[0] <= args.cycle <= CYCLE_RANGE_S[1]):
        raise InputError(None, "--cycle", f"{args.cycle!r} s is outside 1e-5 .. 0.1 s")
    if args.write and args.check:
        raise InputError(None, "--write", "cannot be combined with --check")
    if args.write:
        # the gains file must not replace one of the files it is computed from (a rule,
        # corner or design file given as --write was overwritten, and read no more)
        target = Path(args.write).resolve()
        inputs = [("--rule", args.rule), ("--params", args.params)] \
            + [("--design", d) for d in args.design or ()]
        for key, ref in inputs:
            if Path(ref).resolve() == target:
                raise InputError(None, "--write", f"{args.write} is also the {key} input; "
                                 "write the gains to another file")
    rule = load_tuning_rule(args.rule)
    report = tune_report(args.design or DEFAULT_DESIGNS, load_corner_params(args.params),
                         args.cycle, check=args.check, rule=rule)
    if args.write:
        write_gains_file(args.write, report, args.cycle, rule)
    if args.json:
        print(json_text(report))
        return 0
    for name, rep in report["designs"].items():
        print(f"design {name}: targets GM >= {rule.gain_margin_min_dB:g} dB, PM >= "
              f"{rule.phase_margin_min_deg:g} deg "
              f"{'met' if rep['all_targets_met'] else 'NOT met'} at every operating point")
        for k in ("position", "pressure"):
            if k in rep:
                print(f"  {k}: " + ", ".join(f"{a}={b:.4g}" for a, b in rep[k].items()))
        for op, loops in rep["margins"].items():
            for loop, m in loops.items():
                print(f"  {op:18s} {loop:17s} GM {m['gain_margin_dB']:6.1f} dB  "
                      f"PM {m['phase_margin_deg']:6.1f} deg  wc {m['crossover_rad_s']:7.1f} rad/s")
    return 0
