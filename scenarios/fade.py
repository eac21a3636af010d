"""The repeated-stop fade test: ``n`` full stops from the scenario's speed, the discs'
temperature carried from stop to stop (:mod:`actuator.thermal`).

Procedure (auto motor und sport's brake test, as firmenauto.de describes it: ten full stops
from 100 km/h "directly one after another"): after each stop the car re-accelerates to the
initial speed at ``reaccel_mps2`` and brakes again at once.  The discs cool during the
re-acceleration at the wheel speed of the moment (:func:`actuator.thermal.cool`).  The AMS
text gives no interval; 3.5 m/s^2 (0-100 km/h in 7.9 s) is what a mid-size BEV does at
full power, so each cycle lasts ~12 s.

Per stop: the front-left disc temperature at the start and at the end, the lowest pad
friction scale reached, stopping distance and MFDD; first and last compared; and the
heat balance of the discs over the whole series.
"""

from __future__ import annotations

import numpy as np

from actuator import thermal as thm
from dehb_io import json_text, one_set, referenced
from scenarios.schema import Scenario

REACCEL_MPS2 = 3.5
#: bounds of a series (fade_series and ``dehb fade``): AMS is ten stops, a hundred is a
#: mountain pass, beyond is a typo; a car re-accelerates at a few m/s^2
MAX_STOPS = 100
MAX_REACCEL_MPS2 = 20.0


def fade_series(sc: Scenario, n_stops: int = 10, reaccel_mps2: float = REACCEL_MPS2,
                progress=None) -> dict:
    """Run the series (module docstring); returns a dict with ``stops`` (one row per stop),
    ``first_vs_last`` and ``heat_balance``.  ``sc`` runs with ``thermal`` enabled whether
    its file enables it or not.  ``n_stops``: 1 .. 100; ``reaccel_mps2`` [m/s^2]: (0, 20],
    else :class:`~dehb_io.InputError` (the bounds of ``dehb fade --stops / --reaccel``)."""
    from dataclasses import replace

    from dehb_io import InputError, NullBecause, require_number

    require_number(n_stops, None, "n_stops", 1, MAX_STOPS, integer=True)
    if not require_number(reaccel_mps2, None, "reaccel_mps2", 0.0, MAX_REACCEL_MPS2) > 0.0:
        raise InputError(None, "reaccel_mps2", "must be above 0 m/s^2")
    from scenarios import simulate
    from scenarios.result import summarise

    if not sc.thermal:
        sc = replace(sc, thermal=True)
    state = None
    xs0 = None
    rows = []
    r_w = None
    for k in range(n_stops):
        res = simulate(sc, thermal_state=state)
        pr = res.prepared
        start, end = pr["thermal_state_start"], pr["thermal_state"]
        xs0 = start.copy() if xs0 is None else xs0
        with referenced(sc.source, "thermal.params"):
            thp = thm.pack_thermal(thm.load_thermal_params(
                thm.THERMAL_FILE if sc.thermal_params == "default" else sc.thermal_params))
        s = summarise(res.trace, res.meta)
        if not s["stopped"] or s["mfdd_mps2"] is None or isinstance(s["mfdd_mps2"], NullBecause):
            from dehb_io import InputError

            # the run's end (sim.t_end_s) or too little brake demand: the scenario's, no key
            what = (f"did not come to rest ({s['stopping_distance_m'].reason})"
                    if not s["stopped"] else f"gives no MFDD ({s['mfdd_mps2'].reason})")
            raise InputError(sc.source, None, f"stop {k + 1} of the fade series {what}; every "
                             "stop of a fade series must reach standstill within sim.t_end_s")
        rows.append({
            "stop": k + 1,
            "T_disc_front_start_C": float(start[0, thm.T_D] - thm.KELVIN),
            "T_disc_front_end_C": float(end[0, thm.T_D] - thm.KELVIN),
            "T_disc_rear_end_C": float(end[2, thm.T_D] - thm.KELVIN),
            "T_pad_front_end_C": float(end[0, thm.T_P] - thm.KELVIN),
            "friction_scale_front_end": float(thm.friction_scale(
                end[0, thm.T_D], thp[0, thm.TP_T_FADE], thp[0, thm.TP_W_FADE],
                thp[0, thm.TP_R_FADE])),
            "stopping_distance_m": s["stopping_distance_m"],
            "mfdd_mps2": s["mfdd_mps2"],
            "brake_heat_J": float(np.sum((end - start)[:, [thm.E_IN_D, thm.E_IN_P]])),
            "kinetic_energy_J": 0.5 * res.meta.vehicle_mass_kg * sc.v0**2,
        })
        state = end.copy()
        if k < n_stops - 1:
            if r_w is None:
                from vehicle import chassis as ch

                r_w = float(pr["pv"][ch.P_RW])
            duration = sc.v0 / reaccel_mps2
            scale = np.ones(4)
            thm.cool(state, thp, 0.0, sc.v0 / r_w, duration, 1e-2, scale)
        if progress is not None:
            progress(k + 1, rows[-1])
    first, last = rows[0], rows[-1]
    hb = thm.heat_balance(xs0, state, thp)
    return {
        "scenario": sc.name, "n_stops": n_stops, "reaccel_mps2": reaccel_mps2,
        "stops": rows,
        "first_vs_last": {
            "stopping_distance_m": [first["stopping_distance_m"], last["stopping_distance_m"]],
            "stopping_distance_change_pct":
                100.0 * (last["stopping_distance_m"] / first["stopping_distance_m"] - 1.0),
            "mfdd_mps2": [first["mfdd_mps2"], last["mfdd_mps2"]],
            "T_disc_front_end_C": [first["T_disc_front_end_C"], last["T_disc_front_end_C"]],
        },
        "heat_balance": {k: [float(x) for x in v] for k, v in hb.items()},
    }


def fade_figure(rep: dict):
    """Disc temperatures and stopping distance / pad friction per stop of a
    :func:`fade_series` report (a matplotlib Figure, no pyplot)."""
    from matplotlib.figure import Figure

    st = rep["stops"]
    n = [r["stop"] for r in st]
    fig = Figure(figsize=(10, 4), layout="constrained")
    a, b = fig.subplots(1, 2)
    a.plot(n, [r["T_disc_front_end_C"] for r in st], "o-", label="front disc, end of stop")
    a.plot(n, [r["T_disc_rear_end_C"] for r in st], "s-", label="rear disc, end of stop")
    a.set_xlabel("stop")
    a.set_ylabel("temperature [C]")
    a.grid(alpha=0.3)
    a.legend()
    b.plot(n, [r["stopping_distance_m"] for r in st], "ko-")
    b2 = b.twinx()
    b2.plot(n, [r["friction_scale_front_end"] for r in st], "r^--")
    b2.set_ylabel("front pad friction / cold", color="r")
    b.set_xlabel("stop")
    b.set_ylabel("stopping distance [m]")
    b.grid(alpha=0.3)
    fig.suptitle(f"{rep['scenario']}: {rep['n_stops']} stops, re-acceleration "
                 f"{rep['reaccel_mps2']:g} m/s^2 between them")
    return fig


@one_set()   # the files of one call land together, or none of them
def write_fade_outputs(out_dir, rep: dict) -> list:
    """``fade.json``, ``fade.csv`` (one row a stop) and ``fade.png`` of a fade series."""
    from pathlib import Path

    from dehb_io import atomic_savefig, atomic_write_text

    out = Path(out_dir)
    cols = list(rep["stops"][0])
    lines = [",".join(cols)] + [",".join(f"{r[c]:.10g}" for c in cols) for r in rep["stops"]]
    return [atomic_write_text(out / "fade.json", json_text(rep, indent=1) + "\n"),
            atomic_write_text(out / "fade.csv", "\n".join(lines) + "\n"),
            atomic_savefig(fade_figure(rep), out / "fade.png")]
