"""The ABS test catalogue: UN R13-H Annex 6 and the catalogue's own stops, run and judged.

Every test is a scenario file in ``scenarios/catalogue/`` (runnable alone with ``dehb run``);
:func:`run_catalogue` runs them (and the sweeps and twins derived from them by key
overrides) in parallel over local processes, then judges each criterion.

The regulation's text: UN Regulation No 13-H (passenger cars, braking), Annex 6 "Test
requirements for vehicles fitted with anti-lock systems", its Appendix 2 "Utilisation of
adhesion" and Appendix 3 "Performance on differing adhesion surfaces" (consolidated text:
Official Journal of the EU, L series 2026/502; the same Appendix 2 method is in
Regulation (EU) 2015/68, Annex XI, Appendix 2).  Paragraphs are cited beside each
criterion.  Where the regulation leaves a number open ("brief periods" of wheel lock,
"a reasonable time") the catalogue states the number it judges by.

========================================  ==========================================
criterion                                 method (paragraph)
========================================  ==========================================
coefficient of adhesion ``k`` per axle    App. 2 1.1: one axle braked, ABS off, 50 km/h,
                                          a sweep of constant input pressures; the
                                          braking rate ``z = 0.566 / t`` (40 -> 20 km/h);
                                          ``z_m`` from the three shortest times within
                                          ``1.05 t_min`` (1.1.3.2); braking force from
                                          ``z_m`` less the unbraked axle's rolling
                                          resistance (0.015 of its static load, a driven
                                          axle: the car is four-wheel driven, 1.1.4);
                                          ``k`` = force / dynamic axle load (1.1.5)
``z_AL``                                  App. 2 1.2: ABS fully cycling from 55 km/h,
                                          ``z_AL = 0.849 / t`` (45 -> 15 km/h)
``k_M``, ``epsilon = z_AL / k_M``         App. 2 1.3-1.4; Annex 6 5.2: epsilon >= 0.75
                                          (and <= 1.10: above 1 the regulation repeats
                                          the k test, 10 % tolerance)
no lock on sudden full application        5.3.1 at 40 and 120 km/h, high and low
                                          adhesion; 5.3: brief locking allowed, and
                                          below 15 km/h; judged: no wheel locked
                                          (``|slip| > 0.5``) longer than 0.15 s above
                                          15 km/h
high -> low adhesion                      5.3.2, no lock as above
low -> high adhesion                      5.3.3: the deceleration rises to 0.8 of the
                                          car's high-adhesion ``z_AL g`` within 1 s of
                                          the front axle's passage (our reading of "a
                                          reasonable time"); the car keeps its course
                                          (lateral offset under 0.5 m)
split adhesion                            5.3.4 no lock; App. 3 ``z_MALS >= 0.75
                                          (4 k_L + k_H) / 5`` and ``>= k_L``
                                          (``z_MALS = 0.849 / t``, 45 -> 15 km/h);
                                          5.3.6 steering within 120 deg in the first 2 s
                                          and 240 deg in all, no tyre across the boundary
========================================  ==========================================

Catalogue stops (not in the regulation; the targets of issue 11): dry, wet, snow and ice
stops against the same car with all wheels locked and against the tyre-limited ideal
(:func:`vehicle.ideal_stop.tyre_limited_stop`), and an ISO 7975 braking-in-a-turn run.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from dehb_io import InputError, atomic_write_text, read_yaml, shown
from scenarios.metrics import trace_speed
from scenarios.schema import SCENARIO_DIR
from vehicle.ideal_stop import tyre_limited_stop

CATALOGUE_DIR = SCENARIO_DIR / "catalogue"
G_REG = 9.81                      # the regulation's g: 0.566 and 0.849 are 20, 30 km/h over it
KMH = 1.0 / 3.6
LOCK_SLIP = 0.5                   # |slip| beyond which a wheel counts as locked
LOCK_V_MIN = 15.0 * KMH           # Annex 6 5.3: locking below 15 km/h is permitted
LOCK_BRIEF_S = 0.15               # "brief periods of wheel-locking": the catalogue's number
RR_DRIVEN = 0.015                 # App. 2 1.1.4: rolling resistance of a driven unbraked axle
STOP_SURFACES = {"dry": 1.0, "wet": 0.7, "snow": 0.3, "ice": 0.1}
STOP_SPEEDS = {"dry": (30, 50, 80, 100, 130, 160), "wet": (30, 50, 80, 100, 130, 160),
               "snow": (30, 50, 80, 100, 130, 160), "ice": (30, 50, 80)}
K_GRID = 24                       # first sweep of the k tests, then REFINE between
K_REFINE = 12
# trace columns the judges need (the rest stays in the worker); every speed a criterion
# reads is the speed over ground of vx_mps and vy_mps (metrics.trace_speed), the one the
# summary's standstill, MFDD and stopping distance use, never vx alone
_KEEP = ("t_s", "x_m", "vx_mps", "vy_mps", "ax_mps2", "y_m", "yaw_rad", "steer_sw_rad",
         "path_error_m",
         *(f"slip_{c}" for c in ("FL", "FR", "RL", "RR")),
         *(f"{q}_{c}_N" for c in ("FL", "FR", "RL", "RR") for q in ("Fx", "Fz")),
         *(f"p_{c}_bar" for c in ("FL", "FR", "RL", "RR")),
         *(f"p_ref_{c}_bar" for c in ("FL", "FR")))


# ---------------------------------------------------------------- the regulation's arithmetic

def braking_rate_40_20(t):
    """App. 2 1.1.3: ``z = 0.566 / t``, ``t`` the time (s) from 40 to 20 km/h."""
    return 0.566 / t


def braking_rate_45_15(t):
    """App. 2 1.2 (and App. 3): ``z = 0.849 / t``, ``t`` the time (s) from 45 to 15 km/h."""
    return 0.849 / t


def mean_of_shortest_times(times) -> float:
    """App. 2 1.1.3.2: from ``t_min``, the mean of three times within ``[t_min, 1.05 t_min]``;
    ``t_min`` itself when fewer than three exist."""
    ts = np.sort(np.asarray([t for t in times if np.isfinite(t)], float))
    if ts.size == 0:
        return float("nan")
    near = ts[ts <= 1.05 * ts[0]]
    return float(near[:3].mean()) if near.size >= 3 else float(ts[0])


def axle_adhesion(z_m, axle, mass, f_front, f_rear, h, wheelbase, g=G_REG, rr=RR_DRIVEN):
    """App. 2 1.1.4-1.1.5: coefficient of adhesion ``k`` of the braked ``axle``.

    ``k_f = (z_m P g - rr F_r) / (F_f + h / E z_m P g)``,
    ``k_r = (z_m P g - rr F_f) / (F_r - h / E z_m P g)``, with ``P`` the mass (kg),
    ``F_f, F_r`` the static axle loads (N), ``h`` the CoG height, ``E`` the wheelbase.
    """
    force = z_m * mass * g
    transfer = h / wheelbase * z_m * mass * g
    if axle == "front":
        return (force - rr * f_rear) / (f_front + transfer)
    return (force - rr * f_front) / (f_rear - transfer)


def vehicle_adhesion(k_f, k_r, z_al, mass, f_front, f_rear, h, wheelbase, g=G_REG):
    """App. 2 1.3: ``k_M = (k_f F_fdyn + k_r F_rdyn) / (P g)`` at the dynamic loads of
    ``z_AL``: ``F_fdyn = F_f + h / E z_AL P g``, ``F_rdyn = F_r - h / E z_AL P g``."""
    transfer = h / wheelbase * z_al * mass * g
    return (k_f * (f_front + transfer) + k_r * (f_rear - transfer)) / (mass * g)


def z_mals_limit(k_h, k_l):
    """App. 3: the split-adhesion braking rate asked, ``max(0.75 (4 k_L + k_H) / 5, k_L)``."""
    return max(0.75 * (4.0 * k_l + k_h) / 5.0, k_l)


def steering_correction(t, steer_sw, t0):
    """Largest steering-wheel rotation (deg) from its angle at ``t0``: within the first 2 s
    after ``t0`` and over the whole run after ``t0`` (5.3.6)."""
    t, s = np.asarray(t, float), np.degrees(np.asarray(steer_sw, float))
    after = t >= t0
    s0 = float(np.interp(t0, t, s))
    rot = np.abs(s[after] - s0)
    first = rot[t[after] <= t0 + 2.0]
    return (float(first.max()) if first.size else 0.0), (float(rot.max()) if rot.size else 0.0)


def boundary_margin(y, yaw, xw, yw, half_width):
    """Least distance (m) between a tyre's inner edge and the split boundary ``y = 0`` over a
    run, negative if a tyre crossed it (5.3.6).  Left wheels (``yw > 0``) must stay at
    ``y > 0``, right ones at ``y < 0``; ``xw, yw`` wheel positions in the body frame."""
    y, yaw = np.asarray(y, float)[:, None], np.asarray(yaw, float)[:, None]
    xw, yw = np.asarray(xw, float)[None, :], np.asarray(yw, float)[None, :]
    wy = y + xw * np.sin(yaw) + yw * np.cos(yaw)
    side = np.sign(yw)
    return float(np.min(side * wy - half_width))


def crossing_time(t, v, v_hi, v_lo):
    """Time (s) the speed takes from ``v_hi`` down to ``v_lo`` (first crossings,
    interpolated); NaN if not both are crossed."""
    from scenarios.metrics import _first_crossing

    a, b = _first_crossing(t, v, v_hi), _first_crossing(t, v, v_lo)
    return b - a if np.isfinite(a) and np.isfinite(b) else float("nan")


def longest_lock(tr, v_min=LOCK_V_MIN, wheels=("FL", "FR", "RL", "RR")):
    """Longest time (s) any of ``wheels`` stays locked while the car is faster than
    ``v_min``."""
    from scenarios.metrics import wheel_lock_intervals

    v = trace_speed(tr)
    return max(wheel_lock_intervals(tr["t_s"], tr[f"slip_{c}"], v, v_min, LOCK_SLIP)
               for c in wheels)


# ---------------------------------------------------------------------------- running

@dataclass
class Run:
    """One simulation: a catalogue file and the key overrides applied to it."""

    key: str
    file: str
    overrides: dict = field(default_factory=dict)


def deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _scenario_file(run: Run, scen_dir) -> tuple:
    """The run's validated scenario (the catalogue file with its overrides) as if read from
    ``scen_dir/KEY.yaml`` (errors name that file, relative paths are resolved from there),
    and the text of that file (the file a user can rerun alone with ``dehb run``)."""
    from scenarios.schema import scenario_from_dict

    data = read_yaml(CATALOGUE_DIR / run.file)
    data = deep_merge(data, {"name": run.key, "outputs": {"plots": False}, **run.overrides})
    sc = scenario_from_dict(data, source=Path(scen_dir) / f"{run.key}.yaml")
    return sc, f"# {run.file} with {run.overrides}\n" + yaml.safe_dump(data, sort_keys=False)


def scenario_of(run: Run, scen_dir: str):
    """The run's validated scenario, its file written into ``scen_dir`` after the
    validation (a bad override writes nothing)."""
    sc, text = _scenario_file(run, scen_dir)
    atomic_write_text(Path(scen_dir) / f"{run.key}.yaml", text)
    return sc


def judged(res) -> dict:
    """What the judges need of a run (an ``extract`` of the sweep engine, run on the
    worker): the summary and the trace columns of :data:`_KEEP`, the car, the roads."""
    sc, pr = res.scenario, res.prepared
    return {"key": sc.name, "summary": res.summary(), "trace": {k: res[k] for k in _KEEP},
            "pv": pr["pv"], "vehicle": pr["vehicle"], "t0": sc.t_brake_start,
            "mu": [s.mu_left * sc.mu_scale for s in sc.segments]
            + [s.mu_right * sc.mu_scale for s in sc.segments],
            "p_demand_bar": sc.p_demand * 1e-5, "width": pr["tyre"].coeffs.get("WIDTH", 0.2)}


def run_one(run: Run, scen_dir: str) -> dict:
    """One run of the catalogue in this process: :func:`judged` of its simulation."""
    from scenarios.closed_loop import simulate

    return judged(simulate(scenario_of(run, scen_dir)))


def _validated(runs, scen_dir) -> list:
    """Every run's ``(run, scenario, file text)``, validated as ``scen_dir/KEY.yaml``, none
    written: the first bad one is the error before any file is."""
    return [(r, *_scenario_file(r, scen_dir)) for r in runs]


def _write_scenarios(validated, build_dir: Path) -> None:
    for r, _sc, text in validated:
        atomic_write_text(build_dir / f"{r.key}.yaml", text)


def _run_all(validated, client):
    """The :func:`_validated` runs on the sweep engine (``client``: a
    ``distributed.Client``), or one by one in this process when ``client`` is None."""
    from dehb_io import InputError
    from scenarios.closed_loop import simulate
    from scenarios.sweep import simulate_many

    if client is None:
        return {r.key: judged(simulate(sc)) for r, sc, _text in validated}
    runs = [r for r, _sc, _text in validated]
    scs = [sc for _r, sc, _text in validated]
    rows = simulate_many(scs, client, extract=judged)
    for sc, row in zip(scs, rows, strict=True):
        if row["status"] != "ok":
            raise InputError(sc.source, None, row["status"])
    return {r.key: row for r, row in zip(runs, rows, strict=True)}


def _k_sweep_runs(axle, surf, pressures):
    return [Run(f"k_{axle}_{surf}__{p:06.2f}bar", f"k_{axle}_{surf}.yaml",
                {"driver": {"p_demand_bar": float(p)}}) for p in pressures]


def _k_locked(res, axle):
    """A k-test run is invalid if a braked wheel locks above 20 km/h (App. 2 1.1.3.1)."""
    wheels = ("FL", "FR") if axle == "front" else ("RL", "RR")
    return longest_lock(res["trace"], v_min=20.0 * KMH, wheels=wheels) > 0.0


def _k_time(res):
    tr = res["trace"]
    return crossing_time(tr["t_s"], trace_speed(tr), 40.0 * KMH, 20.0 * KMH)


def plan(abs_type: str | None = None, subset: str = "all") -> list[Run]:
    """The catalogue's runs (the k-test first sweep included; the refinement is planned
    from its results).  ``abs_type`` overrides ``abs.type`` of every run with ABS on;
    ``subset="fast"`` keeps a few runs for the test suite."""
    ab = {"abs": {"type": abs_type}} if abs_type else {}
    runs = []
    if subset == "all":
        for axle in ("front", "rear"):
            for surf in ("high", "low"):
                top = 150.0 if surf == "high" else 60.0
                runs += _k_sweep_runs(axle, surf, np.geomspace(2.0, top, K_GRID))
        for f in ("zal_high", "zal_low", "sudden_high_40", "sudden_high_120", "sudden_low_40",
                  "sudden_low_120", "high_to_low_40", "high_to_low_120", "low_to_high_50",
                  "split_50", "turn_iso7975"):
            runs.append(Run(f, f"{f}.yaml", dict(ab)))
        stops = [(s, v) for s in STOP_SURFACES for v in STOP_SPEEDS[s]]
    else:
        runs.append(Run("sudden_low_40", "sudden_low_40.yaml", dict(ab)))
        stops = [("dry", 50)]
    for s, v in stops:
        f = f"stop_{s}_{v}"
        runs.append(Run(f, f"{f}.yaml", dict(ab)))
        runs.append(Run(f + "__locked", f"{f}.yaml",
                        {"abs": {"enabled": False}, "driver": {"rear_share": 1.0}}))
    return runs


def on_vehicle(runs: list[Run], vehicle: str | None) -> list[Run]:
    """The runs on another vehicle set (a name of ``vehicle/params/`` or a YAML path): the
    ``vehicle`` key of every run, the locked-wheel twins and the k tests with it."""
    if vehicle is None:
        return runs
    return [Run(r.key, r.file, {**r.overrides, "vehicle": vehicle}) for r in runs]


def run_catalogue(out: Path, abs_type: str | None = None, workers: int | None = None,
                  subset: str = "all", scheduler: str | None = None,
                  vehicle: str | None = None,
                  report: Callable[[list[dict], dict], None] | None = None,
                  ) -> tuple[list[dict], dict]:
    """Run the catalogue into ``out`` (scenario files of every run in ``out/scenarios``);
    returns the criteria rows and the raw results.  ``vehicle`` (a set's name or an
    absolute YAML path) replaces every catalogue file's own car (bev_midsize).
    ``report(rows, res)`` (for example :func:`write_report` bound to ``out``) runs before
    the new ``scenarios/`` is swapped in: if it fails, the folder keeps the earlier run's
    scenario files beside the earlier report."""
    from contextlib import nullcontext

    from dehb_io import check_run_folder, run_folder
    from scenarios.sweep import check_cluster_options, dask_client

    if subset not in ("all", "fast"):
        raise InputError(None, "subset", f"expected all or fast, got {shown(subset)}")
    if abs_type not in (None, "threshold", "slip"):
        raise InputError(None, "abs_type", f"expected threshold or slip, got {shown(abs_type)}")
    check_cluster_options(workers, scheduler)
    out = Path(out)
    scen_dir = check_run_folder(out, "scenarios")   # not a user's plain file: before any run
    workers = workers or max(os.cpu_count() or 1, 1)
    # every scenario checked before a file is written or a cluster started
    first = _validated(on_vehicle(plan(abs_type, subset), vehicle), scen_dir)
    # the sweep engine for both rounds: the Dask cluster at ``scheduler``, or a
    # LocalCluster of ``workers`` processes; one local worker runs in this process
    local = scheduler is None and workers <= 1
    # out/scenarios is built aside and swapped in whole when every run has finished
    # (dehb_io.run_folder): a failed or interrupted run leaves an earlier one's folder as
    # it was, and a finished one holds exactly the runs of its report -- the *.yaml files
    # of an earlier run (another subset, the k-test refinement of another car) are not
    # the report's and go; any other file a user put there is carried over
    with (nullcontext() if local else dask_client(workers, scheduler) as client,
          run_folder(out, "scenarios", keep=lambda n: not n.endswith(".yaml")) as build):
        _write_scenarios(first, build)
        res = _run_all(first, client)
        if subset == "all":
            # k tests: refine between the last pressure that kept the wheels rolling and
            # the first that locked them
            more = []
            for axle in ("front", "rear"):
                for surf in ("high", "low"):
                    sweep = sorted((r["p_demand_bar"], _k_locked(r, axle))
                                   for k, r in res.items() if k.startswith(f"k_{axle}_{surf}__"))
                    ok = [p for p, lk in sweep if not lk]
                    bad = [p for p, lk in sweep if lk and (not ok or p > max(ok))]
                    if ok and bad:
                        more += _k_sweep_runs(axle, surf, np.linspace(max(ok), min(bad),
                                                                      K_REFINE + 2)[1:-1])
            more = _validated(on_vehicle(more, vehicle), scen_dir)
            _write_scenarios(more, build)
            res.update(_run_all(more, client))
        rows = judge(res, subset)
        if report is not None:
            report(rows, res)
    return rows, res


# ---------------------------------------------------------------------------- judging

def _row(test, criterion, value, limit, unit, ok, source, kind="R13-H"):
    return {"test": test, "criterion": criterion, "value": value, "limit": limit,
            "unit": unit, "pass": None if ok is None else bool(ok), "source": source,
            "kind": kind}


def _lock_row(test, res, source, kind="R13-H"):
    lk = longest_lock(res["trace"])
    return _row(test, "longest wheel lock above 15 km/h", lk, f"<= {LOCK_BRIEF_S}", "s",
                lk <= LOCK_BRIEF_S, source, kind)


def _static_loads(veh):
    m, g = veh["mass_kg"], G_REG
    f = veh["front_axle_load_fraction"]
    return m, f * m * g, (1 - f) * m * g, veh["cog_height_m"], veh["wheelbase_m"]


def _z45_15(res):
    tr = res["trace"]
    return braking_rate_45_15(crossing_time(tr["t_s"], trace_speed(tr), 45 * KMH, 15 * KMH))


def judge(res: dict, subset: str = "all") -> list[dict]:
    """Criteria rows from the raw results (module docstring)."""
    rows: list[dict] = []
    any_res = next(iter(res.values()))
    m, ff, fr, h, E = _static_loads(any_res["vehicle"])
    k_m = {}
    if subset == "all":
        for surf in ("high", "low"):
            ks = {}
            for axle in ("front", "rear"):
                cand = [r for k, r in res.items() if k.startswith(f"k_{axle}_{surf}__")
                        and not _k_locked(r, axle)]
                t_m = mean_of_shortest_times([_k_time(r) for r in cand])
                z_m = braking_rate_40_20(t_m)
                ks[axle] = axle_adhesion(z_m, axle, m, ff, fr, h, E)
                rows.append(_row(f"k_{axle}_{surf}", f"k ({axle} axle, {surf} adhesion)",
                                 ks[axle], None, "1", None, "App. 2 1.1", "measured"))
            z_al = _z45_15(res[f"zal_{surf}"])
            k_m[surf] = vehicle_adhesion(ks["front"], ks["rear"], z_al, m, ff, fr, h, E)
            eps = z_al / k_m[surf]
            rows.append(_row(f"zal_{surf}", f"z_AL ({surf} adhesion)", z_al, None, "1", None,
                             "App. 2 1.2", "measured"))
            rows.append(_row(f"zal_{surf}", f"k_M ({surf} adhesion)", k_m[surf], None, "1",
                             None, "App. 2 1.3", "measured"))
            rows.append(_row(f"zal_{surf}", f"epsilon = z_AL / k_M ({surf} adhesion)", eps,
                             ">= 0.75", "1", eps >= 0.75, "Annex 6 5.2"))
            rows.append(_row(f"zal_{surf}", f"epsilon ({surf}), issue-11 target", eps,
                             ">= 0.85", "1", eps >= 0.85, "issue 11", "target"))
            rows.append(_row(f"zal_{surf}", f"epsilon ({surf}) not above 1 + 10 %", eps,
                             "<= 1.10", "1", eps <= 1.10, "App. 2 1.4"))
        rows.append(_row("surfaces", "k_L of the low surface", k_m["low"], "<= 0.3", "1",
                         k_m["low"] <= 0.3, "Annex 6 5.2.2"))
        rows.append(_row("surfaces", "k_H of the high surface", k_m["high"], ">= 0.5", "1",
                         k_m["high"] >= 0.5, "Annex 6 5.3.2"))
        rows.append(_row("surfaces", "k_H / k_L", k_m["high"] / k_m["low"], ">= 2", "1",
                         k_m["high"] / k_m["low"] >= 2, "Annex 6 5.3.2"))
        for t in ("high_to_low_40", "high_to_low_120"):
            r = res[t]
            rows.append(_lock_row(t, r, "Annex 6 5.3.2"))
            rows.append(_row(t, "speed at the front axle's passage", _passage_speed(r) * 3.6,
                             None, "km/h", None, "Annex 6 5.3.2", "measured"))
            rows.append(_cycling_row(t, r, "Annex 6 5.3.2"))
        r = res["low_to_high_50"]
        rows.append(_cycling_row("low_to_high_50", r, "Annex 6 5.3.3"))
        t_rise, v_pass = _rise_time(r, 0.8 * _z45_15(res["zal_high"]) * G_REG)
        rows.append(_row("low_to_high_50", "deceleration reaches 0.8 z_AL,H g after passage",
                         t_rise, "<= 1.0", "s", t_rise <= 1.0, "Annex 6 5.3.3"))
        rows.append(_row("low_to_high_50", "speed at the front axle's passage", v_pass * 3.6,
                         None, "km/h", None, "Annex 6 5.3.3", "measured"))
        dev = float(np.abs(r["trace"]["y_m"]).max())
        rows.append(_row("low_to_high_50", "lateral deviation from the initial course", dev,
                         "<= 0.5", "m", dev <= 0.5, "Annex 6 5.3.3"))
        r = res["split_50"]
        rows.append(_lock_row("split_50", r, "Annex 6 5.3.4"))
        z_mals = _z45_15(r)
        lim = z_mals_limit(k_m["high"], k_m["low"])
        rows.append(_row("split_50", "z_MALS", z_mals, f">= {lim:.3f}", "1", z_mals >= lim,
                         "Annex 6 5.3.5, App. 3"))
        first, total = steering_correction(r["trace"]["t_s"], r["trace"]["steer_sw_rad"],
                                           r["t0"])
        rows.append(_row("split_50", "steering correction, first 2 s", first, "<= 120", "deg",
                         first <= 120.0, "Annex 6 5.3.6"))
        rows.append(_row("split_50", "steering correction, in all", total, "<= 240", "deg",
                         total <= 240.0, "Annex 6 5.3.6"))
        from vehicle import chassis as ch
        pv = r["pv"]
        margin = boundary_margin(r["trace"]["y_m"], r["trace"]["yaw_rad"],
                                 pv[ch.P_XW:ch.P_XW + 4], pv[ch.P_YW:ch.P_YW + 4],
                                 0.5 * r["width"])
        rows.append(_row("split_50", "least tyre distance to the split boundary", margin,
                         ">= 0", "m", margin >= 0.0, "Annex 6 5.3.6"))
        r = res["turn_iso7975"]
        rows.append(_lock_row("turn_iso7975", r, "ISO 7975 (catalogue)", "target"))
        e = r["trace"]["path_error_m"]
        after = r["trace"]["t_s"] >= r["t0"]
        dev = float(np.abs(e[after]).max())
        rows.append(_row("turn_iso7975", "largest distance from the lane while braking", dev,
                         "<= 0.5", "m", dev <= 0.5, "ISO 7975 (catalogue)", "target"))
        # the driver's own steady-state offset in the turn, before any braking: what of the
        # distance above the brakes did not cause
        e0 = float(np.abs(np.interp(r["t0"], r["trace"]["t_s"], e)))
        rows.append(_row("turn_iso7975", "distance from the lane at the brake start", e0,
                         None, "m", None, "ISO 7975 (catalogue)", "measured"))
        rows.append(_row("turn_iso7975", "stopping distance",
                         r["summary"]["stopping_distance_m"], None, "m", None,
                         "ISO 7975 (catalogue)", "measured"))
    for t in ("sudden_high_40", "sudden_high_120", "sudden_low_40", "sudden_low_120"):
        if t in res:
            rows.append(_lock_row(t, res[t], "Annex 6 5.3.1, 5.3"))
    for key, r in sorted(res.items()):
        if not key.startswith("stop_") or key.endswith("__locked"):
            continue
        rows += _stop_rows(key, r, res[key + "__locked"])
    return rows + _spin_rows(res)


def _spin_rows(res: dict) -> list[dict]:
    """A failing row for each ABS run whose car spun (``summary.json``'s ``spun``: a
    heading change over 90 deg, or travel backwards, :func:`scenarios.metrics.spin_check`),
    so that no stopping distance or lock row of a spun car passes unremarked.  None for a
    car that kept its heading, so the catalogue's row counts stay those of its criteria.
    The locked-wheel twins and the k tests (no ABS, the regulation's own method) are not
    judged."""
    rows = []
    for key, r in sorted(res.items()):
        if key.endswith("__locked") or key.startswith("k_") or not r["summary"].get("spun"):
            continue
        rows.append(_row(key, "the car did not spin (heading change, backwards travel)",
                         r["summary"].get("max_yaw_change_deg"), "<= 90, not backwards",
                         "deg", False, "issue 11 (catalogue)", "target"))
    return rows


def _stop_rows(key, r, locked):
    surf = key.split("_")[1]
    s = r["summary"]
    sd, sd_l = s["stopping_distance_m"], locked["summary"]["stopping_distance_m"]
    ideal = tyre_limited_stop(r["pv"], [r["mu"][0]] * 4, s["v0_kmh"] * KMH)
    sd_i, mfdd_i = ideal["distance_m"], ideal["mfdd_mps2"]
    # a car that did not stop within the run has no distance or MFDD: the row fails
    stopped = s["mfdd_mps2"] is not None and sd is not None
    util = s["mfdd_mps2"] / mfdd_i if stopped else None
    target = 0.95 if surf in ("dry", "wet") else 0.90
    sd_ok = None if surf == "ice" else (stopped and sd_l is not None and sd <= sd_l)
    rows = [
        _row(key, "stopping distance ABS / locked wheels", sd,
             "<= -" if sd_l is None else f"<= {sd_l:.2f}", "m", sd_ok, "issue 11", "target"),
        _row(key, "stopping distance, tyre-limited ideal", sd_i, None, "m", None, "issue 11",
             "measured"),
        _row(key, "friction utilisation MFDD / ideal MFDD", util, f">= {target}", "1",
             stopped and util >= target, "issue 11 (slip-control target)", "target"),
        _lock_row(key, r, "issue 11", "target"),
    ]
    return rows


def _passage_speed(r):
    """Speed (m/s) when the front axle reaches the first road change (from the run's file)."""
    tr = r["trace"]
    data = read_yaml(CATALOGUE_DIR / (r["key"].split("__")[0] + ".yaml"))
    x_jump = data["road"]["segments"][1]["x_from_m"]
    from vehicle import chassis as ch
    x_front = tr["x_m"] + r["pv"][ch.P_XW]
    return float(np.interp(x_jump, x_front, trace_speed(tr)))


def _passage_time(r):
    """Time (s) the front axle reaches the first road change (from the run's file)."""
    tr = r["trace"]
    data = read_yaml(CATALOGUE_DIR / (r["key"].split("__")[0] + ".yaml"))
    x_jump = data["road"]["segments"][1]["x_from_m"]
    from vehicle import chassis as ch
    return float(np.interp(x_jump, tr["x_m"] + r["pv"][ch.P_XW], tr["t_s"]))


CYCLING_WINDOW_S = 0.1            # the ABS counts as cycling if it modulated in the last 0.1 s


def _cycling_row(test, r, source):
    """5.3.2-5.3.3 ask the passage "with the anti-lock system fully cycling" on the first
    surface: judged as both front references below the driver's demand (by more than 5 %) at
    some instant of the last ``CYCLING_WINDOW_S`` before the passage (either ABS type)."""
    tr = r["trace"]
    t_pass = _passage_time(r)
    win = (tr["t_s"] >= t_pass - CYCLING_WINDOW_S) & (tr["t_s"] <= t_pass)
    n = sum(bool(np.any(tr[f"p_ref_{c}_bar"][win] < 0.95 * r["p_demand_bar"]))
            for c in ("FL", "FR"))
    return _row(test, "front wheels under ABS control at the passage", float(n), ">= 2",
                "wheels", n >= 2, source)


def _rise_time(r, a_target):
    """Time (s) from the front axle's passage until the deceleration first reaches
    ``a_target``, and the passage speed."""
    tr = r["trace"]
    data = read_yaml(CATALOGUE_DIR / (r["key"].split("__")[0] + ".yaml"))
    x_jump = data["road"]["segments"][1]["x_from_m"]
    from vehicle import chassis as ch
    x_front = tr["x_m"] + r["pv"][ch.P_XW]
    t_pass = float(np.interp(x_jump, x_front, tr["t_s"]))
    # the ECU's accelerometer signal is per-step noisy: judge a 50 ms moving mean
    ax = np.convolve(tr["ax_mps2"], np.ones(50) / 50, mode="same")
    hit = np.nonzero((tr["t_s"] >= t_pass) & (-ax >= a_target))[0]
    t_rise = float(tr["t_s"][hit[0]] - t_pass) if hit.size else float("inf")
    return t_rise, float(np.interp(t_pass, tr["t_s"], trace_speed(tr)))


# ---------------------------------------------------------------------------- reporting

def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return "inf" if math.isinf(v) else f"{v:.4g}"
    return str(v)


def write_report(out: Path, rows: list[dict], res: dict, abs_type: str | None,
                 plots: bool = True, vehicle: str | None = None) -> None:
    """``catalogue.json`` (the rows) and ``report.md`` (a table and the plots) in ``out``."""
    import json

    out = Path(out)
    judged = [r for r in rows if r["pass"] is not None]
    reg = [r for r in judged if r["kind"] == "R13-H"]
    lines = [f"# ABS test catalogue ({abs_type or 'scenario default'} ABS)", "",
             f"R13-H criteria passed: {sum(r['pass'] for r in reg)} of {len(reg)}; "
             f"all judged rows: {sum(r['pass'] for r in judged)} of {len(judged)}.", "",
             *([f"Vehicle: `{vehicle}` (every file's own replaced).", ""] if vehicle else []),
             "Every run's scenario file is in `scenarios/` beside this report "
             "(`dehb run` reproduces it).", "",
             "| test | criterion | value | limit | unit | pass | source |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        ok = "" if r["pass"] is None else ("pass" if r["pass"] else "**FAIL**")
        lines.append(f"| {r['test']} | {r['criterion']} | {_fmt(r['value'])} | "
                     f"{_fmt(r['limit'])} | {r['unit']} | {ok} | {r['source']} |")
    if plots:
        lines += ["", *_plots(out, rows, res)]
    atomic_write_text(out / "report.md", "\n".join(lines) + "\n")
    # the table a program reads last: a failure above leaves the earlier one in place
    atomic_write_text(out / "catalogue.json",
                      json.dumps([{k: (None if isinstance(v, float) and not math.isfinite(v)
                                       else v) for k, v in r.items()} for r in rows],
                                 indent=1))


def _plots(out, rows, res):
    from matplotlib.figure import Figure

    from dehb_io import atomic_savefig

    md = []
    stops = [k for k in res if k.startswith("stop_") and not k.endswith("__locked")]
    if stops:
        surfs = [s for s in STOP_SURFACES if any(k.startswith(f"stop_{s}_") for k in stops)]
        fig = Figure(figsize=(4 * len(surfs), 3.5))
        axs = fig.subplots(1, len(surfs), squeeze=False)
        ideal = {r["test"]: r["value"] for r in rows
                 if r["criterion"] == "stopping distance, tyre-limited ideal"}
        for ax, s in zip(axs[0], surfs, strict=True):
            ks = sorted((k for k in stops if k.startswith(f"stop_{s}_")),
                        key=lambda k: int(k.split("_")[2]))
            v = [int(k.split("_")[2]) for k in ks]
            ax.plot(v, [res[k]["summary"]["stopping_distance_m"] for k in ks], "o-", label="ABS")
            ax.plot(v, [res[k + "__locked"]["summary"]["stopping_distance_m"] for k in ks],
                    "s--", label="locked wheels")
            ax.plot(v, [ideal[k] for k in ks], "^:", label="tyre-limited ideal")
            ax.set_title(s)
            ax.set_xlabel("initial speed [km/h]")
            ax.set_ylabel("stopping distance [m]")
            ax.grid(alpha=0.3)
        axs[0][0].legend()
        fig.tight_layout()
        atomic_savefig(fig, out / "stops.png", dpi=110)
        md.append("![stopping distances](stops.png)")
    if "split_50" in res:
        tr = res["split_50"]["trace"]
        fig = Figure(figsize=(7, 7))
        axs = fig.subplots(3, 1, sharex=True)
        axs[0].plot(tr["t_s"], np.degrees(tr["steer_sw_rad"]))
        axs[0].set_ylabel("steering wheel [deg]")
        axs[1].plot(tr["t_s"], np.degrees(tr["yaw_rad"]))
        axs[1].set_ylabel("yaw [deg]")
        for c in ("FL", "FR", "RL", "RR"):
            axs[2].plot(tr["t_s"], tr[f"p_{c}_bar"], label=c)
        axs[2].set_ylabel("pressure [bar]")
        axs[2].set_xlabel("t [s]")
        axs[2].legend(ncol=4)
        for a in axs:
            a.grid(alpha=0.3)
        fig.suptitle("split adhesion, 50 km/h (R13-H Annex 6 5.3.4-5.3.6)")
        fig.tight_layout()
        atomic_savefig(fig, out / "split_50.png", dpi=110)
        md.append("![split adhesion](split_50.png)")
    return md
