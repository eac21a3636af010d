"""The two open-loop 130 km/h stops of ``dehb vehicle-demo``: runs, summary, plots."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dehb_io import InputError, check_keys, json_text, read_yaml, require_mapping, require_number
from dehb_io.writing import one_set
from vehicle import chassis as ch
from vehicle.sim import VehicleResult, simulate
from vehicle.tyre import tyre_forces

DEMO_FILE = Path(__file__).resolve().parent / "params" / "demo_130kmh_stops.yaml"


def load_demo(path=DEMO_FILE) -> dict:
    """Read the stop definitions (speed, duration, step, brake torques per case)."""
    data = require_mapping(read_yaml(path), path)
    check_keys(data, ("v0_km_h", "t_end_s", "dt_s", "cases"), path,
               required=("v0_km_h", "t_end_s", "dt_s", "cases"))
    cases = {}
    for name, case in require_mapping(data["cases"], path, "cases").items():
        check_keys(case, ("brake_torque_N_m",), path, prefix=f"cases.{name}.",
                   required=("brake_torque_N_m",))
        tb = case["brake_torque_N_m"]
        if not isinstance(tb, list) or len(tb) != 4:
            raise InputError(path, f"cases.{name}.brake_torque_N_m", "expected 4 numbers")
        cases[name] = [require_number(v, path, f"cases.{name}.brake_torque_N_m", lo=0.0)
                       for v in tb]
    return {"v0": require_number(data["v0_km_h"], path, "v0_km_h", lo=0.0) / 3.6,
            "t_end": require_number(data["t_end_s"], path, "t_end_s", lo=0.0),
            "dt": require_number(data["dt_s"], path, "dt_s", lo=1e-6, hi=0.01),
            "cases": cases}


def sliding_deceleration(res: VehicleResult) -> float:
    """Deceleration (m/s^2) the tyres give fully locked (kappa = -1) at the static loads."""
    p = res.p
    tp = p[ch.P_TYRE:ch.P_TYRE + ch.N_TYRE]
    total = 0.0
    for i in range(4):
        fz = p[ch.P_KT] * p[ch.P_DT0 + i]
        fx, _ = tyre_forces(-1.0, 0.0, fz, 1.0, tp, p[ch.P_YW + i] < 0.0)
        total += fx
    return -total / p[ch.P_M]


def summarise(res: VehicleResult) -> dict:
    """Stop time, distance, decelerations, peaks and the energy-balance residual."""
    v0 = float(res.vx[0])
    t_stop = res.stop_time()
    i_stop = int(np.searchsorted(res.t, t_stop)) if np.isfinite(t_stop) else len(res.t) - 1
    dist = float(res.path[i_stop])    # along the path, as the scenario runs' metrics
    energy = res.energy()
    work = res.work()
    resid = float(energy[-1] - energy[0] - sum(w[-1] for w in work.values()))
    after = res.t >= t_stop + 2.0 if np.isfinite(t_stop) else np.zeros(len(res.t), bool)
    return {
        "v0_m_s": v0,
        "brake_torque_N_m": [float(v) for v in res.brake_torque[0]],
        "stop_time_s": t_stop,
        "stopping_distance_m": dist,
        "mean_decel_0p8_to_0p1_v0_m_s2": res.mean_deceleration(0.8 * v0, 0.1 * v0),
        "mean_decel_whole_stop_m_s2": v0**2 / (2.0 * dist) if dist > 0 else float("nan"),
        "sliding_friction_decel_m_s2": sliding_deceleration(res),
        "wheels_locked_at_half_v0": [bool(b) for b in res.locked[np.argmax(res.vx <= 0.5 * v0)]],
        "peak_pitch_deg": float(np.degrees(res.pitch.max())),
        "peak_front_load_N": float(res.Fz[:, :2].max()),
        "max_speed_after_stop_plus_2s_m_s": float(np.abs(res.vx[after]).max()) if after.any()
        else float("nan"),
        "energy_initial_J": float(energy[0]),
        "energy_balance_residual_J": resid,
        "work_J": {k: float(v[-1]) for k, v in work.items()},
    }


def plot_stop(res: VehicleResult, title: str):
    """Figure of speeds, slips, vertical loads and pitch for one stop (a matplotlib Figure,
    no pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 10))
    axs = fig.subplots(4, 1, sharex=True)
    t = res.t
    axs[0].plot(t, res.vx * 3.6, "k", label="vehicle")
    for i, w in enumerate(ch.WHEELS):
        axs[0].plot(t, res.wheel_speed[:, i] * 3.6, lw=0.9, label=f"wheel {w}")
        axs[1].plot(t, res.kappa[:, i], lw=0.9, label=w)
        axs[2].plot(t, res.Fz[:, i] / 1e3, lw=0.9, label=w)
    axs[0].set_ylabel("speed [km/h]")
    axs[1].set_ylabel("slip kappa [-]")
    axs[2].set_ylabel("vertical load [kN]")
    axs[3].plot(t, np.degrees(res.pitch), "k")
    axs[3].set_ylabel("pitch [deg], + nose down")
    axs[3].set_xlabel("time [s]")
    for ax in axs:
        ax.grid(True, alpha=0.3)
    axs[0].legend(fontsize=8, ncol=3)
    axs[1].legend(fontsize=8, ncol=4)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def run_demo(vehicle="bev_midsize", tyre="mf", demo_file=DEMO_FILE) -> dict:
    """Run every open-loop case of the demo file (``vehicle/params/demo_130kmh_stops.yaml``:
    brake torques per wheel [N m] from its initial speed ``v0_km_h``) on the named vehicle set
    and tyre model (``mf`` or ``dugoff``); returns ``{case: VehicleResult}``, the raw traces
    in SI units.  :func:`write_demo` gives the summaries ``dehb vehicle-demo`` prints."""
    d = load_demo(demo_file)
    return {name: simulate(vehicle, tyre, brake_torque=tb, v0=d["v0"], t_end=d["t_end"],
                           dt=d["dt"])
            for name, tb in d["cases"].items()}


@one_set()   # the files of one call land together, or none of them
def write_demo(out_dir, vehicle="bev_midsize", tyre="mf", demo_file=DEMO_FILE) -> dict:
    """What ``dehb vehicle-demo`` writes: ``stop_<case>.png`` per case and
    ``vehicle_demo_summary.json`` in ``out_dir``; returns ``{case: summary}``."""

    from dehb_io import atomic_savefig, atomic_write_text

    out = Path(out_dir)
    summary = {}
    for name, res in run_demo(vehicle, tyre, demo_file).items():
        s = summarise(res)
        summary[name] = s
        fig = plot_stop(res, f"{name.replace('_', ' ')}: 130 km/h, brake torque "
                             f"{s['brake_torque_N_m']} N m")
        atomic_savefig(fig, out / f"stop_{name}.png")
    atomic_write_text(out / "vehicle_demo_summary.json", json_text(summary, indent=2) + "\n")
    return summary
