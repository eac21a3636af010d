"""The fault catalogue: every fault kind at every corner on a full stop from 100 km/h.

Each run is the base scenario (``scenarios/faults/full_stop_100.yaml``: dry asphalt, ABS
on, the lane-keeping driver) with one corner fault from the start of the demand.  A run
passes when

- the supervisor detects the fault (as the right kind) within ``DETECT_MAX_S`` of the
  moment it can show: the onset for motor, mechanism, wheel-speed and sensor-bias faults,
  the first pressure at that corner (pads on, ~0.15 s into the stop) for a leak or a stuck
  pressure sensor, which change nothing a sensor sees while the pads are off the disc;
- the car stays within ``LANE_MAX_M`` of its lane and its heading within
  ``HEADING_MAX_DEG`` of the lane's over the stop;
- its MFDD reaches the UN R13-H residual performance after a transmission failure
  (``R13H_RESIDUAL_MFDD``) and ``SHARE_MIN`` of the intact car's.

It adds faults a real ECU cannot tell from normal braking (a slow leak, a slightly biased
pressure sensor) on the same stop and on the comfort stop, with what they cost in stopping
distance against the intact car.

The criteria are issue 13's.  The R13-H figure is NOT verified in the regulation's text:
the consolidated UN Regulation No 13-H (OJ L 2026/502, 02 series) was found, but only its
table of contents could be read (Annex 3, "Braking tests and performance of braking
systems", holds the residual-performance paragraph); no stored copy of Annex 3 was
reachable.  Two readings, both quoted from memory of the regulations' form:

- UN R13's residual performance after a transmission failure for M1 (Annex 4): laden
  ``0.10 v + (100/30) v^2/150`` (``d_m`` 1.7 m/s^2), unladen ``(100/25)`` (1.5 m/s^2),
  i.e. 30 % / 25 % of the type-0 term -- the 1.7 m/s^2 used before;
- R13-H harmonised with FMVSS 135, whose hydraulic-circuit-failure stop (S7.10) is 168 m
  from 100 km/h, ``0.10 v + 0.0158 v^2``, i.e. ``d_m`` 2.44 m/s^2 (also R13-H's secondary
  braking figure), at a pedal force of at most 500 N (65 daN in R13-H's type-0 test).

The catalogue judges against the higher, ``R13H_RESIDUAL_MFDD`` = 2.44 m/s^2, so that a
pass holds under either reading (every row of the catalogue clears both by far).
"""

from __future__ import annotations

from pathlib import Path

from actuator.faults import KINDS
from dehb_io import atomic_write_text, json_text, read_yaml
from scenarios.schema import CORNERS, SCENARIO_DIR, scenario_from_dict

BASE = SCENARIO_DIR / "faults" / "full_stop_100.yaml"
GENTLE = SCENARIO_DIR / "gentle_stop_100.yaml"
R13H_RESIDUAL_MFDD = 2.44  # m/s^2, the higher of two unverified readings (docstring)
DETECT_MAX_S = 0.05
LANE_MAX_M = 0.5
HEADING_MAX_DEG = 5.0
SHARE_MIN = 0.6
PRESSURE_SIDE = ("hydraulic_leak", "pressure_sensor_stuck")
#: faults below the supervisor's thresholds (controllers/params/supervisor.yaml): a
#: 0.01 mm pinhole loses ~0.007 cm^3/s at 100 bar, a 5 bar offset is 3 % of the span
SLIGHT = ((0, "hydraulic_leak", {"orifice_diameter_mm": 0.01}),
          (0, "pressure_sensor_bias", {"bias_bar": 5.0}),
          (0, "pressure_sensor_bias", {"bias_bar": -5.0}))


def _scenario(base: Path, name: str, fault: dict | None, steering: bool = True):
    data = read_yaml(base)
    data["name"] = name
    if fault is not None:
        data["faults"] = [fault]
    if steering:
        data.setdefault("driver", {})["steering"] = "preview"
    data.setdefault("outputs", {}).update({"plots": False, "trace": False})
    return scenario_from_dict(data, source=base)


def _row(summary: dict, intact: dict) -> dict:
    row = {
        "mfdd_mps2": summary["mfdd_mps2"],
        "stopping_distance_m": summary["stopping_distance_m"],
        "mfdd_share_of_intact": (summary["mfdd_mps2"] / intact["mfdd_mps2"]
                                 if summary["mfdd_mps2"] is not None else None),
        "sd_increase_m": (summary["stopping_distance_m"] - intact["stopping_distance_m"]
                          if summary["stopping_distance_m"] is not None else None),
        "max_lateral_deviation_m": summary["max_lateral_deviation_m"],
        "max_heading_error_deg": summary["max_heading_error_deg"],
    }
    if summary["faults"]:
        f = summary["faults"][0]
        row.update({k: f[k] for k in ("corner", "kind", "detected", "detected_kind",
                                      "detected_after_s", "pads_on_after_s",
                                      "reconfiguration")})
        # when the fault can first show: a leak or a sensor fault once there is pressure
        shows = (f["pads_on_after_s"] or 0.0) if f["kind"] in PRESSURE_SIDE else 0.0
        row["detection_delay_s"] = (f["detected_after_s"] - shows
                                    if f["detected_after_s"] is not None else None)
    return row


def _judge(row: dict) -> dict:
    m = row["mfdd_mps2"]
    checks = {
        "detected": bool(row["detected"]) and row["detected_kind"] == row["kind"],
        "detected_in_time": row["detection_delay_s"] is not None
        and row["detection_delay_s"] <= DETECT_MAX_S,
        "lane": row["max_lateral_deviation_m"] <= LANE_MAX_M,
        "heading": row["max_heading_error_deg"] < HEADING_MAX_DEG,
        "r13h_residual": m is not None and m >= R13H_RESIDUAL_MFDD,
        "share_of_intact": row["mfdd_share_of_intact"] is not None
        and row["mfdd_share_of_intact"] >= SHARE_MIN,
    }
    return {**row, "checks": checks, "passed": all(checks.values())}


def run_catalogue(progress=None) -> dict:
    """Run every fault kind at every corner on the 100 km/h stop (and the gentle-stop
    cases); returns the table, the ``catalogue.json`` object of ``dehb faults``: per run
    the MFDD [m/s^2], the stopping distance [m], the largest distance from the lane [m],
    the detection and its delay [ms], and each check with its verdict.  ``progress(line)``,
    when given, is called with one line of text per finished run."""
    from scenarios import simulate

    def run(sc):
        s = simulate(sc).summary()
        if progress:
            progress(sc.name, s)
        return s

    intact = run(_scenario(BASE, "intact", None))
    rows = []
    for kind in KINDS:
        for corner in CORNERS:
            s = run(_scenario(BASE, f"{kind}_{corner}", {"corner": corner, "kind": kind}))
            rows.append(_judge(_row(s, intact)))
    # the same front and rear losses with the friction corners alone (no motor backup)
    from controllers import blending as bl
    from scenarios.closed_loop import prepare

    corners_only = []
    for corner in ("FL", "RL"):
        sc = _scenario(BASE, f"motor_open_{corner}_corners_only",
                       {"corner": corner, "kind": "motor_open"})
        pr = prepare(sc)
        pr["bp"] = pr["bp"].copy()
        pr["bp"][bl.BP_BACKUP] = 0.0
        s = simulate(sc, prepared=pr).summary()
        if progress:
            progress(sc.name, s)
        corners_only.append(_judge(_row(s, intact)))
    intact_gentle = run(_scenario(GENTLE, "intact_gentle", None))
    slight = []
    for base, ref, stop in ((BASE, intact, "full_stop_100"),
                            (GENTLE, intact_gentle, "gentle_stop_100")):
        for k, kind, extra in SLIGHT:
            fault = {"corner": CORNERS[k], "kind": kind, **extra}
            s = run(_scenario(base, f"slight_{kind}_{stop}", fault))
            slight.append({**_row(s, ref), "stop": stop, **extra})
    return {
        "criteria": {"detect_max_s": DETECT_MAX_S, "lane_max_m": LANE_MAX_M,
                     "heading_max_deg": HEADING_MAX_DEG,
                     "r13h_residual_mfdd_mps2": R13H_RESIDUAL_MFDD,
                     "share_of_intact_min": SHARE_MIN},
        "intact": {k: intact[k] for k in ("mfdd_mps2", "stopping_distance_m",
                                          "max_lateral_deviation_m",
                                          "max_heading_error_deg")},
        "intact_gentle": {k: intact_gentle[k] for k in ("mfdd_mps2", "stopping_distance_m")},
        "faults": rows,
        "corners_only": corners_only,
        "undetectable": slight,
        "passed": sum(r["passed"] for r in rows),
        "total": len(rows),
    }


def _f(x, fmt):
    return "-" if x is None else format(x, fmt)


def report_markdown(cat: dict) -> str:
    c, i = cat["criteria"], cat["intact"]
    md = ["# Fault catalogue: one corner fault at the start of a full stop from 100 km/h", "",
          f"Intact car: MFDD {i['mfdd_mps2']:.2f} m/s^2, stopping distance "
          f"{i['stopping_distance_m']:.1f} m. A row passes when the supervisor names the fault "
          f"within {c['detect_max_s'] * 1e3:.0f} ms, the car stays within {c['lane_max_m']} m "
          f"of its lane with a heading error under {c['heading_max_deg']:.0f} deg, and the "
          f"MFDD reaches both the UN R13-H residual figure after a transmission failure "
          f"({c['r13h_residual_mfdd_mps2']} m/s^2) and {c['share_of_intact_min']:.0%} of the "
          f"intact car's.", "",
          f"**{cat['passed']} of {cat['total']} rows pass.**", "",
          "Detection times count from the onset (the start of the demand); for a leak or a "
          "stuck pressure sensor the second figure counts from the first pressure at that "
          "corner (the pads touch ~0.15 s into the stop), before which neither changes "
          "anything a sensor sees.", "",
          "| fault | corner | detected as | after [ms] | MFDD [m/s^2] | of intact | SD [m] |"
          " lane [m] | heading [deg] | fails | reconfiguration |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in cat["faults"]:
        fails = ", ".join(k for k, ok in r["checks"].items() if not ok) or "-"
        after = _f(r["detected_after_s"] * 1e3 if r["detected_after_s"] is not None else None,
                   ".0f")
        if r["kind"] in PRESSURE_SIDE and r["detection_delay_s"] is not None:
            after += f" ({r['detection_delay_s'] * 1e3:.0f} after pads on)"
        md.append(f"| {r['kind']} | {r['corner']} | {r['detected_kind'] or 'not detected'} | "
                  f"{after} | {_f(r['mfdd_mps2'], '.2f')} | "
                  f"{_f(r['mfdd_share_of_intact'], '.0%')} | "
                  f"{_f(r['stopping_distance_m'], '.1f')} | "
                  f"{r['max_lateral_deviation_m']:.2f} | {r['max_heading_error_deg']:.1f} | "
                  f"{fails} | {r['reconfiguration']} |")
    if cat.get("corners_only"):
        md += ["", "## Without the motor backup (the friction corners alone)", "",
               "The same motor-open faults with `lost_corner_motor_backup: 0` "
               "(controllers/params/blending.yaml): a lost front corner is then bounded by "
               "the lane the driver keeps against the yaw moment (README, 'Fail-operational "
               "braking').", "",
               "| corner | MFDD [m/s^2] | of intact | SD [m] | lane [m] | heading [deg] | fails |",
               "|---|---|---|---|---|---|---|"]
        for r in cat["corners_only"]:
            fails = ", ".join(k for k, ok in r["checks"].items() if not ok) or "-"
            md.append(f"| {r['corner']} | {_f(r['mfdd_mps2'], '.2f')} | "
                      f"{_f(r['mfdd_share_of_intact'], '.0%')} | "
                      f"{_f(r['stopping_distance_m'], '.1f')} | "
                      f"{r['max_lateral_deviation_m']:.2f} | {r['max_heading_error_deg']:.1f} | "
                      f"{fails} |")
    md += ["", "## Faults the ECU cannot tell from normal braking", "",
           "Below the supervisor's thresholds (controllers/params/supervisor.yaml) these "
           "stay undetected; the cost is the stopping distance against the intact car on "
           "the same stop.", "",
           "| stop | fault | size | detected | SD [m] | SD cost [m] | lane [m] |",
           "|---|---|---|---|---|---|---|"]
    for r in cat["undetectable"]:
        size = (f"{r['orifice_diameter_mm']} mm orifice" if "orifice_diameter_mm" in r
                else f"{r['bias_bar']:+.0f} bar")
        md.append(f"| {r['stop']} | {r['kind']} at {r['corner']} | {size} | "
                  f"{'yes' if r['detected'] else 'no'} | "
                  f"{_f(r['stopping_distance_m'], '.2f')} | {_f(r['sd_increase_m'], '+.2f')} |"
                  f" {r['max_lateral_deviation_m']:.2f} |")
    return "\n".join(md) + "\n"


def write_catalogue(out: Path, cat: dict) -> None:
    """Write :func:`run_catalogue`'s table into the folder ``out``: ``catalogue.json`` and
    ``report.md`` (one row per run, each check passed or failed)."""
    out = Path(out)
    atomic_write_text(out / "catalogue.json", json_text(cat, indent=2) + "\n")
    atomic_write_text(out / "report.md", report_markdown(cat))
