"""Closed-loop co-design: actuator designs judged by the car's stops, not by eq. (11).

``dehb optimise --objective closed-loop`` (:func:`run_codesign`):

1. **Candidates**: a scrambled Sobol' sample (:mod:`scipy.stats.qmc`, ``seed``) of the
   Table 1 box (``actuator.params.BOUNDS``, ``n_coils`` rounded), sized by the framework
   (:func:`actuator.sizing.size`, Section 3.1) and kept only if it meets the Section 3.3
   constraints (:func:`actuator.sizing.constraint_margins`), until ``n_designs`` feasible
   designs are drawn.  The Table 2a design ``optimised`` is candidate 0, the reference.
2. **Gains**: the full tuning (:func:`controllers.tuning.tune_design`) costs ~3-5 s a
   design, hours for thousands; each candidate is instead tuned by
   :func:`controllers.tuning.tune_at_crossovers` at the crossovers the full tuning chose for
   ``optimised`` (``controllers/params/pid.yaml``, its ``tuning`` block), or 1/sqrt(2) or
   1/2 of them (:data:`CROSSOVER_FRACTIONS`): the gains are fitted to the candidate's own
   linearised plant (eq. 4-5) so that its loops have those bandwidths, and the candidate is
   *rejected* (status ``untunable``) unless every loop meets the rule's margins with reserve
   at one of them.  For
   ``optimised`` this reproduces its shipped gains exactly (tests check it).
3. **Stops**: every tuned candidate drives the 130 km/h emergency stop
   (``scenarios/emergency_130.yaml``) and the packed-snow stop (``scenarios/low_mu_80.yaml``)
   with the design and its gains at all four corners, all runs through the sweep engine
   (:func:`scenarios.sweep.simulate_many`, Dask).  The design and gains files are written
   under ``DIR/candidates/`` (a remote ``--scheduler``'s workers must see that folder).
4. **Cost**: per stop, stopping distance, electric energy to standstill (four corners) and
   peak current (any corner), each over ``optimised``'s value on the same stop, weighted
   by :data:`WEIGHTS` and averaged over the stops; ``optimised`` costs 1 by construction.
   A candidate is ``failed`` (no cost) when the ECU's fault supervisor raises a false
   alarm on one of its healthy corners (it releases that corner; the supervisor's
   thresholds were set on ``optimised``'s stops, and a stiff large-bore MC whose pressure
   loop rings at contact reads to its stall residual as a stuck actuator) or when it does
   not stop; a run that raises is ``error`` (a property of the run, not of the design:
   e.g. a parameter file changed under a running sweep), counted apart.

Outputs in ``DIR``: ``codesign.csv`` (one row per candidate: variables, sizing outputs,
status, per-stop metrics, cost; sorted by candidate id), ``codesign.json`` (the summary:
best design, its stops against ``optimised``'s, counts) and ``best_design.yaml`` (accepted
by ``dehb size --design FILE``).  Same arguments, same bytes.
"""

from __future__ import annotations

import contextlib
import copy
import csv
import io
import json
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from actuator.optimise import INTEGER, LOWER, MAX_SEED, UPPER, as_design_arrays
from actuator.params import DESIGN_VARIABLES, CornerParams, Design, get_design
from actuator.sizing import constraint_margins, size
from controllers.pid import PID_FILE
from controllers.tuning import load_tuning_rule, tune_at_crossovers
from dehb_io import InputError, atomic_write_text, read_yaml, require_number

SCENARIO_DIR = Path(__file__).resolve().parent
#: the two stops every candidate drives (issue 14: the 130 km/h stop and a low-mu stop)
STOPS = ("emergency_130", "low_mu_80")
#: cost weights of the three per-stop objectives, each normalised by the reference design's
#: value on the same stop.  Stopping distance is the safety objective the brake exists for
#: and gets the larger share; energy (battery drain, heat in the motor) and peak current
#: (the size and cost of the drive electronics and the harness) share the rest equally.
WEIGHTS = {"stopping_distance_m": 0.6, "energy_J": 0.2, "peak_current_A": 0.2}
REFERENCE = "optimised"
#: sizing outputs reported beside each candidate
SIZING_KEYS = ("t_cont_s", "I_max_A", "P_el_W", "T_c_Nm")
MAX_DESIGNS = 100_000
#: Sobol' points drawn per block (a power of two keeps the sequence balanced) and at most
#: in all: about 6 in 10,000 points of the Table 1 box meet every Section 3.3 constraint
#: (V_gap < V_supply is the rare one, met by 5 %), and sizing 2^16 points takes ~0.1 s
SOBOL_BLOCK = 2**16
MAX_DRAWS = 2**25


#: crossovers tried per candidate, as fractions of the reference's (largest first, as the
#: full rule takes the largest that meets the margins): at the reference's own bandwidth
#: only 1 in 8 sampled designs meets the margins, with 1/sqrt(2) and 1/2 of it 9 in 10
#: (a 200-design trial); the derivative share td stays the reference's (0.5, which the full
#: search also picked for 180 of those 188)
CROSSOVER_FRACTIONS = (1.0, 2**-0.5, 0.5)


def reference_crossovers(path: Path = PID_FILE) -> list[tuple[float, float, float]]:
    """``(wc_position, td, wc_pressure)`` to try: the reference's, scaled by
    :data:`CROSSOVER_FRACTIONS`."""
    t = read_yaml(path)["designs"][REFERENCE]["tuning"]
    wx, td, wp = (float(t[k]) for k in ("wc_position_rad_s", "td_position",
                                         "wc_pressure_rad_s"))
    return [(wx * f, td, wp * f) for f in CROSSOVER_FRACTIONS]


def sample_designs(n: int, seed: int, params: CornerParams) -> np.ndarray:
    """``n`` feasible designs (rows of ``DESIGN_VARIABLES``, SI): scrambled Sobol' points of
    the Table 1 box, ``n_coils`` rounded, in draw order, kept if they meet every Section 3.3
    constraint."""
    from scipy.stats import qmc

    sob = qmc.Sobol(d=len(DESIGN_VARIABLES), scramble=True, seed=seed)
    kept: list[np.ndarray] = []
    drawn, block = 0, SOBOL_BLOCK
    while sum(len(k) for k in kept) < n:
        if drawn >= MAX_DRAWS:
            raise InputError(None, "--designs", f"only {sum(len(k) for k in kept)} feasible "
                             f"designs in {drawn} Sobol' points; ask for fewer")
        X = qmc.scale(sob.random(block), LOWER, UPPER)
        X[:, INTEGER] = np.round(X[:, INTEGER])
        drawn += block
        m = constraint_margins(size(as_design_arrays(X), params), params)
        ok = np.all(np.column_stack([np.asarray(v) >= 0.0 for v in m.values()]), axis=1)
        kept.append(X[ok])
    return np.concatenate(kept)[:n]


def _design(name: str, x) -> Design:
    return Design(name=name, **{k: float(v) for k, v in zip(DESIGN_VARIABLES, x, strict=True)},
                  source="closed-loop co-design sample (scenarios/codesign.py)")


def _pid_top(path: Path = PID_FILE) -> dict:
    data = read_yaml(path)
    return {k: data[k] for k in ("cycle_s", "current_limit_over_I_max",
                                 "generator_accel_fraction", "generator_bandwidth_rad_s")}


def _plain(obj):
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def _stop_dicts(n_stops: tuple[str, ...]) -> list[dict]:
    return [read_yaml(SCENARIO_DIR / f"{s}.yaml") for s in n_stops]


def stop_row(res) -> dict:
    """The ``extract`` of the co-design's runs (on the workers): the sweep's table metrics
    and the supervisor's false alarms, ``"FL actuator_stuck at 0.278 s"`` each."""
    from scenarios.sweep import _metrics

    s = res.summary()
    return {**_metrics(s),
            "false_alarms": [f"{f['corner']} {f['detected_kind']} at {f['t_s']:.3f} s"
                             for f in s["faults"] if f.get("false_alarm")]}


def _status(rows: dict) -> tuple[str, str | None]:
    """``(status, cause)`` of a candidate from its stops' rows: ``ok``; ``error`` (a run
    that raised: not a property of the design); ``failed`` with cause
    ``supervisor_false_alarm`` (the ECU's fault supervisor declared a healthy corner lost
    and released it; judged a failure whether or not the car still stopped, since a
    production ECU would flag the car) or ``did_not_stop``."""
    for s in STOPS:
        if rows[s]["status"] != "ok":
            return f"error: {s}: {rows[s]['status']}", "error"
    for s in STOPS:
        if rows[s]["false_alarms"]:
            return (f"failed: {s}: supervisor false alarm ({'; '.join(rows[s]['false_alarms'])})"
                    + ("" if rows[s]["stopped"] else ", did not stop"), "supervisor_false_alarm")
    for s in STOPS:
        if not rows[s]["stopped"]:
            return (f"failed: {s}: did not stop ({rows[s]['v_end_kmh']:.1f} km/h at the end "
                    "of the run)"), "did_not_stop"
    return "ok", None


def _cost(metrics: dict, ref: dict) -> float:
    """Weighted, reference-normalised cost averaged over the stops (:data:`WEIGHTS`)."""
    return float(np.mean([sum(w * metrics[s][k] / ref[s][k] for k, w in WEIGHTS.items())
                          for s in metrics]))


def run_codesign(params: CornerParams, n_designs: int, seed: int, out: str | Path | None = None,
                 *, client=None, workers: int | None = None, scheduler: str | None = None,
                 progress: bool = False) -> dict:
    """Sample, tune, drive and rank ``n_designs`` candidates (module docstring); returns the
    summary written to ``codesign.json`` (with ``out``)."""
    from scenarios.sweep import dask_client, simulate_many

    if not 1 <= n_designs <= MAX_DESIGNS:
        raise InputError(None, "--designs", f"need 1 .. {MAX_DESIGNS}, got {n_designs}")
    require_number(seed, None, "seed", 0, MAX_SEED, integer=True)
    X = sample_designs(n_designs, seed, params)
    ref = get_design(REFERENCE)
    designs = [replace(ref, name="c000000")] + [_design(f"c{i + 1:06d}", x)
                                                for i, x in enumerate(X)]
    sized = size(as_design_arrays(np.array([[getattr(d, k) for k in DESIGN_VARIABLES]
                                            for d in designs])), params)
    crossovers = reference_crossovers()
    rule = load_tuning_rule()
    top = _pid_top()
    stack = contextlib.ExitStack()
    if client is None:
        # the cluster first: a scheduler that cannot be reached leaves nothing behind in
        # the out folder
        client = stack.enter_context(dask_client(workers, scheduler))
    tmp = None
    scen, owners, status = [], [], {}
    try:
        if out is None:
            tmp = tempfile.TemporaryDirectory(prefix="dehb-codesign-")
            work = Path(tmp.name)
        else:
            # absolute: the candidates' scenarios resolve relative paths against the folder
            # of codesign.yaml, not the caller's working directory
            work = Path(out).resolve()
        cand_dir = work / "candidates"
        cand_dir.mkdir(parents=True, exist_ok=True)
        stops = _stop_dicts(STOPS)
        for d in designs:
            g = tune_at_crossovers(d, params, crossovers, dt=float(top["cycle_s"]),
                                   rule=rule)
            if g is None:
                status[d.name] = "untunable"
                continue
            dpath = cand_dir / f"{d.name}.yaml"
            gpath = cand_dir / f"{d.name}.gains.yaml"
            atomic_write_text(dpath, yaml.safe_dump(d.to_file_dict(), sort_keys=False))
            atomic_write_text(gpath, yaml.safe_dump(
                {**top, "designs": {d.name: _plain(g)}}, sort_keys=False))
            for stop, base in zip(STOPS, stops, strict=True):
                s = copy.deepcopy(base)
                s["actuator"] = {**s.get("actuator", {}), "design": str(dpath),
                                 "gains": str(gpath)}
                scen.append(s)
                owners.append((d.name, stop))
        rows = []
        if scen:
            rows = simulate_many(scen, client, source=SCENARIO_DIR / "codesign.yaml",
                                 progress=progress, extract=stop_row)
    finally:
        stack.close()
        if tmp is not None:
            tmp.cleanup()
    per: dict[str, dict] = {}
    for (name, stop), row in zip(owners, rows, strict=True):
        per.setdefault(name, {})[stop] = row
    metrics: dict[str, dict] = {}
    causes: dict[str, int] = dict.fromkeys(("supervisor_false_alarm", "did_not_stop",
                                            "error"), 0)
    alarm_stops: dict[str, int] = {}
    for d in designs:
        if d.name in status:
            continue
        r = per[d.name]
        status[d.name], cause = _status(r)
        if cause is None:
            metrics[d.name] = {s: {k: r[s][k] for k in (*WEIGHTS, "mfdd_mps2")} for s in STOPS}
            continue
        causes[cause] += 1
        if cause == "supervisor_false_alarm":
            for s in STOPS:
                if r[s]["false_alarms"]:
                    key = f"{s}: {'stopped' if r[s]['stopped'] else 'did not stop'}"
                    alarm_stops[key] = alarm_stops.get(key, 0) + 1
    if "c000000" not in metrics:
        raise InputError(None, "--objective", f"the reference design {REFERENCE} "
                         f"failed its stops ({status['c000000']})")
    refm = metrics["c000000"]
    costs = {n: _cost(m, refm) for n, m in metrics.items()}
    best = min(costs, key=lambda n: (costs[n], n))
    bi = int(best[1:])
    report = {
        "objective": "closed-loop",
        "seed": seed,
        "stops": list(STOPS),
        "weights": WEIGHTS,
        "cost": "mean over stops of sum_k w_k * metric_k / metric_k(optimised)",
        "gains": "controllers.tuning.tune_at_crossovers: optimised's crossovers "
                 f"(wc_position {crossovers[0][0]:.4g} rad/s, td {crossovers[0][1]:g}, "
                 f"wc_pressure {crossovers[0][2]:.4g} rad/s) times {CROSSOVER_FRACTIONS}, "
                 "the first meeting the margins",
        "n_designs": len(designs),
        "n_untunable": sum(v == "untunable" for v in status.values()),
        "n_failed": sum(v.startswith("failed") for v in status.values()),
        "n_error": causes["error"],
        "failed_by_cause": {k: v for k, v in causes.items() if k != "error"},
        "false_alarm_stops": dict(sorted(alarm_stops.items())),
        "n_ok": len(metrics),
        "n_evaluations": len(rows),
        "best": {"candidate": best, "cost": costs[best],
                 "design_variables": designs[bi].to_file_dict(),
                 "sizing": {k: float(sized[k][bi]) for k in SIZING_KEYS},
                 "stops": metrics[best]},
        "reference": {"design": REFERENCE, "cost": costs["c000000"],
                      "design_variables": ref.to_file_dict(),
                      "sizing": {k: float(sized[k][0]) for k in SIZING_KEYS},
                      "stops": refm},
    }
    if out is not None:
        _write_outputs(Path(out), designs, sized, status, metrics, costs, report)
    return report


def _write_outputs(out: Path, designs, sized, status, metrics, costs, report) -> None:
    units = designs[0].to_file_dict().keys()
    cols = ["candidate", *units, *SIZING_KEYS, "status",
            *(f"{s}.{k}" for s in STOPS for k in (*WEIGHTS, "mfdd_mps2")), "cost"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for i, d in enumerate(designs):
        m = metrics.get(d.name)
        row = [d.name, *d.to_file_dict().values(), *(repr(float(sized[k][i]))
                                                     for k in SIZING_KEYS), status[d.name]]
        row += [("" if m is None else repr(float(m[s][k])))
                for s in STOPS for k in (*WEIGHTS, "mfdd_mps2")]
        row.append("" if d.name not in costs else repr(costs[d.name]))
        w.writerow(row)
    atomic_write_text(out / "codesign.csv", buf.getvalue())
    atomic_write_text(out / "codesign.json", json.dumps(report, indent=2) + "\n")
    best = report["best"]
    atomic_write_text(out / "best_design.yaml",
                      f"# closed-loop co-design best ({best['candidate']}, cost "
                      f"{best['cost']:.6g}; scenarios/codesign.py)\n"
                      + yaml.safe_dump(best["design_variables"], sort_keys=False))


def format_report(rep: dict) -> str:
    """The text ``dehb optimise --objective closed-loop`` prints."""
    fc = rep["failed_by_cause"]
    lines = [f"closed-loop co-design seed {rep['seed']}: {rep['n_designs']} designs "
             f"({rep['n_untunable']} untunable, {rep['n_failed']} failed, {rep['n_error']} "
             f"runs in error, {rep['n_ok']} ok), {rep['n_evaluations']} stops on the sweep "
             "engine",
             f"  failed: {fc['supervisor_false_alarm']} by a supervisor false alarm on a "
             f"healthy corner ({rep['false_alarm_stops']}), {fc['did_not_stop']} did not stop "
             "without one",
             f"  cost = {rep['cost']}, weights {rep['weights']}"]
    for label, r in (("best", rep["best"]), (rep["reference"]["design"], rep["reference"])):
        lines.append(f"  {label}: cost {r['cost']:.4f}; " + ", ".join(
            f"{k} {v:.4g}" for k, v in r["design_variables"].items()))
        for s, m in r["stops"].items():
            lines.append(f"    {s}: distance {m['stopping_distance_m']:.2f} m, energy "
                         f"{m['energy_J']:.1f} J, peak current {m['peak_current_A']:.1f} A")
    return "\n".join(lines)


__all__ = ["STOPS", "WEIGHTS", "format_report", "run_codesign", "sample_designs"]
