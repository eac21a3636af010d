"""Friction utilisation of the ABS over a catalogue of stops (speeds, roads, tyres).

For each case: the closed-loop stop (``scenarios.simulate``) with the chosen ABS type and
the tyre-limited ideal of the same car, tyre and road (``vehicle.ideal_stop``, computed
without any controller).  Utilisation = MFDD / ideal MFDD.  The stopping distance is
reported from the driver's demand (R13) and against the ideal distance.

    .venv/bin/python bench/slip_abs_catalogue.py [--abs slip|threshold|both] [--quick]
                                                 [--jobs N] [--json FILE]
    .venv/bin/python bench/slip_abs_catalogue.py --grid [--abs ...] [--speeds KMH ...]
                                                 [--relaxations S ...] [--jobs N]
                                                 [--vehicle FILE.yaml] [--known-peak]
                                                 [--ceiling]

``--grid`` runs the same stops over a grid instead of the case list: two relaxation scales
(the bench's 0.3 and the tyre files' own lengths, 1.0) x four roads (dry 1.0, wet 0.7, snow
0.3, ice 0.1) x three tyres (the Sedan file the ECUs are coded for, the SUV file, and the
Sedan file at LKX 1.8, whose peak lies at slip 0.075 on dry against 0.13) x speeds 16-60
km/h in 4 km/h steps and 80-160 km/h.  It prints, per tyre and road, the
mean and worst utilisation, how many stops fall short of issue 11's targets (0.95 on dry
and wet, 0.90 on snow and ice; a stop that does not reach 10 % of v0 within the run counts
as short) and how many lock a wheel longer than 0.15 s above 15 km/h, then the map of
every stop.  A change is judged on the grid, not on the points it was tuned at.

``--known-peak`` adds the slip ECU told the road (rows ``slip-known-peak``): its centre fixed
at the slip where the true curve's elasticity d ln F / d ln slip has fallen to the ECU's
``elasticity_target`` (per wheel at the loads of the tyre-limited steady stop, the mean of
the four), the peak search, the friction cap and floor off, the dither at its least (1 %);
everything else (speed estimate, first application, climb, regulation, releases) as shipped.
Set against the ECU's own rows it separates what the peak search costs from what the rest
of the loop and the car cost.

``--ceiling`` adds the actuator's ceiling (rows ``actuator-ceiling``): no ECU, the car braked
by each wheel's ``min(T_b / R, F_peak)`` with ``T_b`` the caliper torque of the same corners
under the driver's full demand (the locked-wheel run: the fastest build-up they give, the
pad-gap closure included) and ``F_peak`` the ideal's peak force (:func:`ceiling_stop`).  No
ABS on these corners brakes harder, so a stop short of its target there is short because of
the actuator, and one short only in the ECU's rows because of the ECU.

The base scenario is ``scenarios/emergency_130.yaml`` (relaxation_scale 0.3, 150 bar
demand, rear share 0.45) on the ABS test catalogue's road (``scenarios/catalogue/``): the
tyre's own friction (mu_scale 1.0, where the paper's stop calibrates 0.90) and LMUV 0.15
(the paper's stop calibrates 0.03); each case changes speed, road friction, tyre file or
relaxation scale.  It is the tuning catalogue of ``controllers/params/slip_abs.yaml``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dehb_io import atomic_write_text  # noqa: E402  (the repository root is on the path now)

SUV = str(ROOT / "vehicle" / "params" / "tyres" / "suv_pac2002.tir")

# (name, speed km/h, mu, tyre file, relaxation scale)
CASES = [
    # below the catalogue's 30 km/h the wheel rings on the tyre carcass at ~28 Hz after the
    # pads touch, by +-0.15 of slip at 15 km/h (slip_abs.yaml, climb_end_filter_ms)
    ("dry_10", 10, 1.0, "sedan_pac2002", 0.3),
    ("dry_15", 15, 1.0, "sedan_pac2002", 0.3),
    ("dry_20", 20, 1.0, "sedan_pac2002", 0.3),
    ("wet_15", 15, 0.7, "sedan_pac2002", 0.3),
    ("dry_30", 30, 1.0, "sedan_pac2002", 0.3),
    ("dry_50", 50, 1.0, "sedan_pac2002", 0.3),
    ("dry_80", 80, 1.0, "sedan_pac2002", 0.3),
    ("dry_100", 100, 1.0, "sedan_pac2002", 0.3),
    ("dry_130", 130, 1.0, "sedan_pac2002", 0.3),
    ("dry_160", 160, 1.0, "sedan_pac2002", 0.3),
    ("wet_100", 100, 0.7, "sedan_pac2002", 0.3),
    ("snow_80", 80, 0.3, "sedan_pac2002", 0.3),
    ("ice_50", 50, 0.1, "sedan_pac2002", 0.3),
    ("mu1.2_100", 100, 1.2, "sedan_pac2002", 0.3),
    ("mu0.5_100", 100, 0.5, "sedan_pac2002", 0.3),
    ("mu0.2_80", 80, 0.2, "sedan_pac2002", 0.3),
    ("relax1_dry_100", 100, 1.0, "sedan_pac2002", 1.0),
    ("relax1_wet_100", 100, 0.7, "sedan_pac2002", 1.0),
    ("relax1_snow_80", 80, 0.3, "sedan_pac2002", 1.0),
    ("relax1_ice_50", 50, 0.1, "sedan_pac2002", 1.0),
    ("relax1_dry_30", 30, 1.0, "sedan_pac2002", 1.0),
    ("relax1_dry_160", 160, 1.0, "sedan_pac2002", 1.0),
    ("suv_dry_100", 100, 1.0, SUV, 0.3),
    ("suv_wet_100", 100, 0.7, SUV, 0.3),
    ("suv_snow_80", 80, 0.3, SUV, 0.3),
    ("suv_ice_50", 50, 0.1, SUV, 0.3),
    ("suv_dry_30", 30, 1.0, SUV, 0.3),
    ("suv_dry_160", 160, 1.0, SUV, 0.3),
    ("suv_relax1_dry_100", 100, 1.0, SUV, 1.0),
    ("suv_relax1_snow_80", 80, 0.3, SUV, 1.0),
    # low friction at speeds between the catalogue's (30 / 50 / 80 km/h): on 2026-12-12 the
    # slip ECU, tuned on those, had ice 22 / 25 / 35 km/h at 0.82 / 0.81 / 0.80 and the SUV
    # tyre on ice from 30 km/h at 0.71 (README, "Low friction between the catalogue's speeds")
    ("ice_22", 22, 0.1, "sedan_pac2002", 0.3),
    ("ice_25", 25, 0.1, "sedan_pac2002", 0.3),
    ("ice_35", 35, 0.1, "sedan_pac2002", 0.3),
    ("suv_ice_30", 30, 0.1, SUV, 0.3),
    ("suv_ice_40", 40, 0.1, SUV, 0.3),
    ("suv_snow_40", 40, 0.3, SUV, 0.3),
]
KNOWN = "slip-known-peak"   # --known-peak's rows
CEILING = "actuator-ceiling"   # --ceiling's rows
QUICK = ("dry_100", "wet_100", "snow_80", "ice_50", "relax1_dry_100", "suv_dry_100")

# --grid: road -> (friction, issue 11's utilisation target for the slip ECU)
GRID_ROADS = {"dry": (1.0, 0.95), "wet": (0.7, 0.95), "snow": (0.3, 0.90), "ice": (0.1, 0.90)}
GRID_SPEEDS = (*range(16, 61, 4), 80, 100, 130, 160)
GRID_TYRES = ("sedan", "suv", "lkx1.8")
# the bench's 0.3 (the paper's stop's calibration) and the tyre files' own relaxation lengths
GRID_RELAXATIONS = (0.3, 1.0)


def _sedan_lkx(lkx):
    """The Sedan .tir with its slip-stiffness scaling LKX set: a stiffer tyre, whose peak
    lies at a lower slip than the ECUs' coding says (0.075 on dry at LKX 1.8, against 0.13),
    written to the temporary directory."""
    from vehicle.parameters import TYRE_SETS
    text = Path(TYRE_SETS["sedan_pac2002"][1]).read_text()
    lines = [x for x in text.splitlines() if x.split("=")[0].strip() == "LKX"]
    if len(lines) != 1:
        raise SystemExit("bench: the Sedan .tir must hold exactly one LKX line")
    out = Path(tempfile.gettempdir()) / f"dehb_sedan_lkx_{lkx:g}.tir"
    # the same text from every process: one file, each written to its own temporary name
    atomic_write_text(out, text.replace(lines[0], f"LKX = {lkx:g}"))
    return str(out)


def grid_cases(speeds=GRID_SPEEDS, relaxations=GRID_RELAXATIONS):
    """(name, km/h, mu, tyre file, relaxation scale) over the grid's relaxation scales x
    roads x tyres x speeds."""
    files = {"sedan": "sedan_pac2002", "suv": SUV, "lkx1.8": _sedan_lkx(1.8)}
    return [(f"{_grid_tyre(ty, rx)}_{road}_{k:g}", k, mu, files[ty], rx)
            for rx in relaxations for road, (mu, _) in GRID_ROADS.items()
            for ty in GRID_TYRES for k in speeds]


def _grid_tyre(ty, relaxation):
    """The grid's tyre label: the file, and the relaxation scale where it is not the bench's
    0.3 (``relax1`` for the tyre file's own relaxation lengths)."""
    return ty if relaxation == 0.3 else f"{ty}-relax{relaxation:g}"


def grid_report(rows, speeds):
    """Markdown: per ABS, tyre and road the mean and worst utilisation, the stops short of
    the target and the locks; then the map of every stop."""
    import math
    lines = ["| ABS | tyre | road | mean | worst (km/h) | short of target | "
             "locks > 0.15 s |", "|---|---|---|---|---|---|---|"]
    grid = []
    tyres = dict.fromkeys(r["case"].rsplit("_", 2)[0] for r in rows)
    for abs_type in dict.fromkeys(r["abs"] for r in rows):
        for road, (_, target) in GRID_ROADS.items():
            for ty in tyres:
                rr = [r for r in rows if r["abs"] == abs_type
                      and r["case"].startswith(f"{ty}_{road}_")]
                if not rr:
                    continue
                u = [0.0 if math.isnan(r["utilisation"]) else r["utilisation"] for r in rr]
                worst = min(range(len(u)), key=u.__getitem__)
                short = sum(x < target for x in u)
                locks = sum(r["longest_lock_s"] > 0.15 for r in rr)
                lines.append(f"| {abs_type} | {ty} | {road} | {sum(u) / len(u):.3f} | "
                             f"{u[worst]:.3f} ({rr[worst]['v0_kmh']:g}) | {short}/{len(u)} "
                             f"(< {target:g}) | {locks} |")
                grid.append(f"| {abs_type} | {ty} | {road} | " + " | ".join(
                    "n/a" if math.isnan(r["utilisation"]) else f"{r['utilisation']:.2f}"
                    for r in rr) + " |")
    head = "| ABS | tyre | road | " + " | ".join(f"{k:g}" for k in speeds) + " |"
    sep = "|---|---|---|" + "---|" * len(speeds)
    return "\n".join(lines + ["", "Utilisation by initial speed (km/h):", "", head, sep] + grid)


def _vehicle_for(tyre, vehicle=None):
    """The car on a tyre: bev_midsize (or the ``--vehicle`` file) as it is on its own Sedan
    tyre; on another tyre file without the file's measured rolling radius (bev_midsize's
    0.336 m belongs to the Sedan tyre), so that radius and vertical stiffness come from
    that file, as a car fitted with it."""
    if tyre == "sedan_pac2002":
        return vehicle or "bev_midsize"
    src = Path(vehicle) if vehicle else ROOT / "vehicle" / "params" / "bev_midsize.yaml"
    out = Path(tempfile.gettempdir()) / f"dehb_{src.stem}_own_radius_{os.getpid()}.yaml"
    text = "".join(line for line in src.read_text().splitlines(keepends=True)
                   if not line.startswith("rolling_radius_m:"))
    atomic_write_text(out, text)
    return str(out)


def scenario(name, kmh, mu, tyre, relax, abs_type, vehicle=None):
    from scenarios.schema import RoadSegment, default_scenario_path, load_scenario

    base = load_scenario(default_scenario_path())
    return dataclasses.replace(
        base, name=f"{name}_{abs_type}", v0=kmh / 3.6, tyre_file=tyre, mu_scale=1.0, lmuv=0.15,
        vehicle=_vehicle_for(tyre, vehicle),
        relaxation_scale=relax, segments=(RoadSegment(0.0, mu, mu),), abs_type=abs_type,
        t_end=max(10.0, 1.6 * (kmh / 3.6) / (9.81 * mu) + 2.0))


def aim_slip(pv, mu, v, elasticity):
    """The slip the slip ECU aims at, on the true curve: per wheel at the loads of the car's
    tyre-limited steady stop on friction ``mu`` at ``v`` [m/s], the slip below the peak where
    the force's elasticity ``d ln F / d ln slip`` has fallen to ``elasticity`` (the ECU's
    ``elasticity_target``); the mean over the four wheels."""
    import numpy as np

    from vehicle import chassis as ch
    from vehicle.ideal_stop import _fx_brake, _steady_wheel_load, tyre_limited_deceleration

    tp = pv[ch.P_TYRE:]
    a = tyre_limited_deceleration(pv, [mu] * 4, v)
    h = 1e-3

    def e(k, fz):
        return (np.log(_fx_brake(k * (1 + h), fz, mu, tp, v))
                - np.log(_fx_brake(k * (1 - h), fz, mu, tp, v))) / (2 * h)

    out = []
    for i in range(4):
        fz = _steady_wheel_load(pv, i, a)
        lo, hi = 0.005, 0.005   # above the curve's offsets (the force crosses 0 near 1e-3)
        while e(hi, fz) > elasticity and hi < 1.0:
            lo, hi = hi, hi * 1.05
        for _ in range(40):
            mid = (lo * hi) ** 0.5
            lo, hi = (mid, hi) if e(mid, fz) > elasticity else (lo, mid)
        out.append(hi)
    return float(np.mean(out))


def known_peak_params(sc, name, folder=None):
    """A slip-ECU parameter file for ``sc`` whose centre is fixed at the true curve's aim
    (:func:`aim_slip`): the peak search, its friction cap and floor and the start's cap off,
    the dither at its least (1 %).  What the ECU would do if it knew the road (``--known-peak``)."""
    import yaml

    from controllers.slip_abs import SLIP_ABS_FILE
    from dehb_io import read_yaml
    from scenarios.closed_loop import prepare

    d = read_yaml(SLIP_ABS_FILE)
    lam = aim_slip(prepare(sc)["pv"], sc.segments[0].mu_left * sc.mu_scale, 0.5 * sc.v0,
                   d["elasticity_target"])
    d.update(slip_target_initial=lam, slip_target_min=min(d["slip_target_min"], 0.9 * lam),
             slip_target_max=max(d["slip_target_max"], 1.1 * lam), search_gain=0.0,
             slip_target_initial_peak_fraction=0.0, friction_cap_factor=0.0,
             friction_floor_factor=0.0, dither_relative=0.01)
    out = Path(folder or tempfile.gettempdir()) / f"dehb_known_peak_{name}_{os.getpid()}.yaml"
    atomic_write_text(out, yaml.safe_dump(d))
    return str(out), lam


def ceiling_stop(tr, pv, mu, v0):
    """The stop of an ABS that is perfect but for the actuator (``--ceiling``): each wheel
    brakes with ``min(T_b(t) / R, F_peak)``, where ``T_b(t)`` is the caliper torque of the
    same car's corners under the driver's full demand with no ABS (``tr``, the locked-wheel
    run: the fastest build-up the corners give, the pad-gap closure included) and
    ``F_peak`` the wheel's peak force at the loads of the tyre-limited steady stop
    (``vehicle.ideal_stop``, as the ideal it is set against).  The car's speed and distance
    are integrated from ``v0`` with the ideal's drag and grade, on the trace's own times.
    Every idealisation is generous (the tyre force follows the torque at once, no wheel
    inertia, no relaxation, the peak held exactly), so no ABS on these corners reaches a
    higher MFDD: a stop short of the target here is short because of the actuator."""
    import numpy as np

    from vehicle import chassis as ch
    from vehicle.ideal_stop import peak_braking_force, tyre_limited_deceleration

    tp = pv[ch.P_TYRE:]
    vs = np.linspace(0.0, v0, 81)
    fpk = np.empty((4, vs.size))
    for j, vj in enumerate(vs):
        _, fz, _ = tyre_limited_deceleration(pv, [mu] * 4, float(vj), detail=True)
        for i in range(4):
            fpk[i, j] = peak_braking_force(fz[i], mu, tp, float(vj))[0]
    t = tr["t_s"]
    tb = np.array([tr[f"T_brake_{c}_Nm"] for c in ("FL", "FR", "RL", "RR")])
    m, rw = pv[ch.P_M], pv[ch.P_RW]
    v, x = np.empty(t.size), np.zeros(t.size)
    v[0] = v0
    for k in range(t.size - 1):
        f = sum(min(abs(tb[i, k]) / rw, float(np.interp(v[k], vs, fpk[i]))) for i in range(4))
        a = (f + pv[ch.P_HALF_RHO_CDA] * v[k] ** 2) / m + pv[ch.P_G] * pv[ch.P_SIN_GRADE]
        dt = t[k + 1] - t[k]
        v[k + 1] = max(v[k] - a * dt, 0.0)
        x[k + 1] = x[k] + 0.5 * (v[k] + v[k + 1]) * dt
    return t, x, v


def run_case(args):
    import numpy as np

    from scenarios import metrics
    from scenarios.abs_catalogue import longest_lock
    from scenarios.closed_loop import simulate
    from vehicle.ideal_stop import tyre_limited_stop

    name, kmh, mu, tyre, relax, abs_type, *vehicle = args
    known, ceiling = abs_type == KNOWN, abs_type == CEILING
    sc = scenario(name, kmh, mu, tyre, relax, "slip" if known or ceiling else abs_type,
                  *vehicle)
    if known:
        params, aim = known_peak_params(sc, name)
        sc = dataclasses.replace(sc, abs_params=params)
    # the ceiling reads the corners' build-up under the full demand: the run without ABS
    res = simulate(dataclasses.replace(sc, abs_enabled=False) if ceiling else sc)
    if known:
        Path(params).unlink(missing_ok=True)
    tr = res.trace
    pv = res.prepared["pv"]
    ideal = tyre_limited_stop(pv, [mu * sc.mu_scale] * 4, sc.v0)
    if ceiling:
        t, x, v = ceiling_stop(tr, pv, mu * sc.mu_scale, sc.v0)
        sd_contact, t_contact, lock = float("nan"), float("nan"), 0.0
    else:
        # speed over ground and distance along the path, as the run's summary.json
        t, x, v = (tr["t_s"], metrics.path_length(tr["x_m"], tr["y_m"]),
                   metrics.trace_speed(tr))
        # distance from the first brake torque: the actuator's gap closure is not the ABS's
        tb = sum(np.abs(tr[f"T_brake_{c}_Nm"]) for c in ("FL", "FR", "RL", "RR"))
        i0 = int(np.argmax(tb > 1.0))
        sd_contact = float(metrics.stopping_distance(t, x, v, float(t[i0])))
        t_contact = float(t[i0]) - sc.t_brake_start
        lock = longest_lock(tr)     # R13-H's: above 15 km/h over ground, slip past 0.5
    mfdd = metrics.mfdd_r13(t, x, v, sc.v0)
    sd = metrics.stopping_distance(t, x, v, sc.t_brake_start)
    return {"case": name, "abs": abs_type, "v0_kmh": kmh, "mu": mu,
            "tyre": Path(tyre).stem, "relaxation_scale": relax,
            "mfdd": mfdd, "mfdd_ideal": ideal["mfdd_mps2"],
            "utilisation": mfdd / ideal["mfdd_mps2"],
            "sd_m": sd, "sd_from_contact_m": sd_contact, "sd_ideal_m": ideal["distance_m"],
            "t_contact_s": t_contact, "longest_lock_s": lock,
            **({"aim_slip": aim} if known else {})}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--abs", default="slip", choices=("slip", "threshold", "both"))
    ap.add_argument("--known-peak", action="store_true",
                    help="also the slip ECU told the road: its centre fixed at the true "
                         "curve's aim slip, the peak search off (what the search costs)")
    ap.add_argument("--ceiling", action="store_true",
                    help="also the actuator's ceiling: a perfect ABS on these corners, each "
                         "wheel at min(caliper torque of the full-demand build-up / R, its "
                         "peak force) (ceiling_stop)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json")
    ap.add_argument("--grid", action="store_true",
                    help="roads x tyres x speeds instead of the case list (module docstring)")
    ap.add_argument("--speeds", nargs="*", type=float, help="--grid's speeds, km/h")
    ap.add_argument("--relaxations", nargs="*", type=float,
                    help="--grid's relaxation scales (default 0.3 and 1.0)")
    ap.add_argument("--vehicle", metavar="FILE.yaml",
                    help="the car instead of bev_midsize (on the other tyre files without its "
                         "rolling_radius_m, as bev_midsize)")
    a = ap.parse_args(argv)
    if not 1 <= a.jobs <= 256:
        # as dehb's --workers: 0 or fewer ran serially unasked, a huge count forks until the
        # machine stalls
        ap.error(f"--jobs: {a.jobs} is outside 1 .. 256 (worker processes)")
    vehicle = str(Path(a.vehicle).resolve()) if a.vehicle else None
    types = ("threshold", "slip") if a.abs == "both" else (a.abs,)
    if a.known_peak:
        types = (*types, KNOWN)
    if a.ceiling:
        types = (*types, CEILING)
    if a.grid:
        speeds = tuple(a.speeds) if a.speeds else GRID_SPEEDS
        cases = grid_cases(speeds, tuple(a.relaxations) if a.relaxations else GRID_RELAXATIONS)
    else:
        cases = [c for c in CASES
                 if (not a.quick or c[0] in QUICK) and (not a.only or c[0] in a.only)]
    jobs = [(*c, t, vehicle) for c in cases for t in types]
    if a.jobs > 1:
        with ProcessPoolExecutor(a.jobs) as ex:
            rows = list(ex.map(run_case, jobs))
    else:
        rows = [run_case(j) for j in jobs]
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))
    if a.grid:
        print(grid_report(rows, speeds))
        return
    print("| case | ABS | MFDD m/s^2 | ideal MFDD | utilisation | SD m | SD from contact | "
          "ideal SD | longest lock s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['abs']} | {r['mfdd']:.2f} | {r['mfdd_ideal']:.2f} | "
              f"{r['utilisation']:.3f} | {r['sd_m']:.1f} | {r['sd_from_contact_m']:.1f} | "
              f"{r['sd_ideal_m']:.1f} | {r['longest_lock_s']:.2f} |")


if __name__ == "__main__":
    main()
