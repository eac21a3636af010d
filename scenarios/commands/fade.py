"""``dehb fade``: the repeated-stop fade test (:func:`scenarios.fade.fade_series`).

Ten full stops from 100 km/h (``scenarios/fade_ams_100.yaml`` by default), the discs'
temperature carried over, re-accelerating between stops.  Prints one line per stop (or with
``--json`` one JSON object); ``--out DIR`` writes ``fade.json``, ``fade.csv`` and
``fade.png``.
"""

from __future__ import annotations

from pathlib import Path

from dehb_io import InputError, json_text, require_int_arg, shown

DEFAULT = Path(__file__).resolve().parents[1] / "fade_ams_100.yaml"


def add_arguments(p):
    p.add_argument("scenario", nargs="?", default=str(DEFAULT), metavar="SCENARIO.yaml",
                   help="one stop of the series (default: scenarios/fade_ams_100.yaml)")
    p.add_argument("--stops", type=int, default=10, help="number of stops (default 10)")
    p.add_argument("--reaccel", type=float, default=None,
                   help="re-acceleration between stops [m/s^2] (default 3.5)")
    p.add_argument("--out", help="folder for fade.json, fade.csv, fade.png")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    from scenarios.fade import (
        MAX_REACCEL_MPS2,
        MAX_STOPS,
        REACCEL_MPS2,
        fade_series,
        write_fade_outputs,
    )
    from scenarios.schema import load_scenario

    require_int_arg(args.stops, "--stops", 1, MAX_STOPS, "number of stops")
    reaccel = REACCEL_MPS2 if args.reaccel is None else args.reaccel
    if not 0.0 < reaccel <= MAX_REACCEL_MPS2:
        raise InputError(None, "--reaccel", f"{shown(reaccel)} m/s^2 is outside (0, "
                         f"{MAX_REACCEL_MPS2:g}]: a car accelerates at a few m/s^2")
    sc = load_scenario(args.scenario)

    def show(k, row):
        if not args.json:
            print(f"stop {k:2d}: disc front {row['T_disc_front_start_C']:6.1f} -> "
                  f"{row['T_disc_front_end_C']:6.1f} C, pad friction x"
                  f"{row['friction_scale_front_end']:.3f}, stopping distance "
                  f"{row['stopping_distance_m']:.2f} m, MFDD {row['mfdd_mps2']:.3f} m/s^2",
                  flush=True)

    rep = fade_series(sc, args.stops, reaccel, progress=show)
    if args.out:
        write_fade_outputs(args.out, rep)
    if args.json:
        print(json_text(rep))
    else:
        fl = rep["first_vs_last"]
        print(f"first vs last: stopping distance {fl['stopping_distance_m'][0]:.2f} -> "
              f"{fl['stopping_distance_m'][1]:.2f} m ({fl['stopping_distance_change_pct']:+.1f} %)"
              f", front disc {fl['T_disc_front_end_C'][0]:.0f} -> "
              f"{fl['T_disc_front_end_C'][1]:.0f} C")
    return 0
