"""``dehb vehicle-demo --out DIR``: open-loop 130 km/h stops, not locking and locking."""

from __future__ import annotations


def add_arguments(parser):
    parser.add_argument("--out", metavar="DIR", required=True, help="folder for PNG + JSON")
    parser.add_argument("--vehicle", default="bev_midsize", help="parameter set name or YAML")
    parser.add_argument("--tyre", default="mf",
                        help="'mf' (Sedan PAC2002 .tir), 'dugoff', a shipped tyre set "
                        "(dehb list) or a tyre file")


def run(args) -> int:
    from vehicle.demo import write_demo

    for name, s in write_demo(args.out, args.vehicle, args.tyre).items():
        print(f"{name:12s} stop {s['stop_time_s']:.2f} s, {s['stopping_distance_m']:.1f} m, "
              f"decel (0.8-0.1 v0) {s['mean_decel_0p8_to_0p1_v0_m_s2']:.2f} m/s^2, "
              f"sliding-friction decel {s['sliding_friction_decel_m_s2']:.2f} m/s^2")
    print(f"wrote {args.out}/stop_*.png and vehicle_demo_summary.json")
    return 0
