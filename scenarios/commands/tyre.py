"""``dehb tyre FILE --fz N``: pure-slip curves of a tyre model at zero camber.  FILE is a
shipped tyre set's name (``dehb list``) or a path, resolved as a scenario's ``tyre.file``
is (:func:`vehicle.parameters.resolve_tyre`)."""

from __future__ import annotations

import math

from dehb_io import InputError, json_text, shown


def add_arguments(parser):
    parser.add_argument("file", help="a shipped tyre set (sedan_pac2002, dugoff_dry_asphalt; "
                        "dehb list) or a .tir (Magic Formula) / Dugoff .yaml tyre file")
    # parsed in run() so that a bad value is one InputError line, not argparse usage text
    parser.add_argument("--fz", required=True,
                        help="vertical load, N, inside the tyre's FZMIN .. FZMAX")
    parser.add_argument("--json", action="store_true", help="print the curves as JSON")
    parser.add_argument("--out", metavar="DIR", help="also write PNG plots into DIR")


def run(args) -> int:
    from vehicle.parameters import resolve_tyre, tyre_file
    from vehicle.tyre_curves import curves_report, tyre_curves, write_tyre_curves

    # a missing file, a folder, an unknown name: one line naming FILE, before the load
    path = tyre_file(resolve_tyre(args.file)[1])
    try:
        fz = float(args.fz)
    except ValueError:
        raise InputError(args.file, "--fz", f"not a number: {args.fz!r}") from None
    if not math.isfinite(fz) or fz < 0:
        raise InputError(args.file, "--fz", f"expected a finite load >= 0 N, got {shown(args.fz)}")
    args.fz = fz
    tyre, c, summary = tyre_curves(path, fz, key="--fz")
    if args.out:
        write_tyre_curves(args.out, c, tyre, fz)
    if args.json:
        print(json_text(curves_report(args.file, fz, tyre, c, summary)))
        return 0
    s = summary
    print(f"{args.file}: {tyre.model} tyre at Fz = {args.fz:g} N, zero camber, road mu 1")
    print(f"  braking peak Fx {s['peak_braking_Fx_N']:9.1f} N at kappa "
          f"{s['kappa_at_peak_braking']:+.3f}; locked (kappa -1) {s['Fx_locked_N']:9.1f} N")
    print(f"  driving peak Fx {s['peak_driving_Fx_N']:9.1f} N at kappa "
          f"{s['kappa_at_peak_driving']:+.3f}")
    print(f"  lateral  Fy {s['min_Fy_N']:9.1f} N at alpha {s['alpha_at_min_Fy_rad']:+.3f} rad, "
          f"{s['max_Fy_N']:9.1f} N at alpha {s['alpha_at_max_Fy_rad']:+.3f} rad")
    if tyre.ignored_keys:
        print(f"  ignored {len(tyre.ignored_keys)} keys the model does not use "
              f"(--json lists them)")
    if tyre.defaulted_keys:
        print(f"  defaulted: {', '.join(tyre.defaulted_keys)}")
    return 0
