"""``dehb sensitivity``: one-at-a-time sweeps over Table 1 (Fig. 3-5), PNGs and a CSV."""

from __future__ import annotations

from actuator.params import CORNER_FILE, get_design, load_corner_params
from actuator.sensitivity import POINTS_RANGE, write_sensitivity
from dehb_io import InputError, require_int_arg


def add_arguments(p):
    p.add_argument("--base", default="optimised",
                   help="base design: a name (optimised) or a design FILE.yaml")
    p.add_argument("--out", required=True, help="output folder for the PNGs and the CSV")
    p.add_argument("--params", default=str(CORNER_FILE), help="corner parameter file")
    p.add_argument("--points", type=int, default=101, help="points per sweep (default 101)")


def run(args) -> int:
    require_int_arg(args.points, "--points", *POINTS_RANGE, "points per sweep")
    params = load_corner_params(args.params)
    base = get_design(args.base, None, "--base")   # the error names this command's flag
    if base.catalogue_motor:
        raise InputError(None, "--base", f"design {base.name!r} has a catalogue motor; the "
                         "sweeps need the rotor geometry (D_rot_mm, L_rot_mm, n_coils)")
    for path in write_sensitivity(base, params, args.out, args.points):
        print(path)
    return 0
