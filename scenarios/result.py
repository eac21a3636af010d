"""The result of a closed-loop run: named signals with units, metadata, the summary.

:func:`scenarios.simulate` returns a :class:`Result`.  Its signals are the trace columns
(one sample per ``sim.output_dt_s``); every column name ends in its unit (``vx_mps``,
``p_FL_bar``, ``E_el_RR_J``), and :meth:`Result.unit` spells it out.  SI everywhere
except pressures in bar.

>>> res["vx_mps"]                     # doctest: +SKIP
array([36.11, 36.11, ...])
>>> res.unit("p_FL_bar")              # doctest: +SKIP
'bar'

The trace layout (:data:`VEHICLE_COLUMNS`, :data:`CORNER_COLUMNS`) is defined here, beside
the result that carries it; the closed loop fills it and the report writer reads it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from dehb_io import NullBecause, json_safe
from scenarios.metrics import (
    heading_error,
    mfdd_r13,
    path_length,
    spin_check,
    stop_time,
    stopping_distance,
    trace_speed,
    wheel_lock_intervals,
)

CORNERS = ("FL", "FR", "RL", "RR")
#: vehicle-level trace columns, in the order the closed loop writes them
VEHICLE_COLUMNS = ("t_s", "x_m", "vx_mps", "ax_mps2", "vy_mps", "yaw_rate_radps", "yaw_rad",
                   "pitch_rad", "v_ref_est_mps", "y_m", "steer_sw_rad", "path_error_m",
                   "T_regen_Nm", "P_regen_W", "E_regen_J")
#: per-corner trace columns, ``{c}`` is the corner name (FL, FR, RL, RR)
CORNER_COLUMNS = ("omega_{c}_radps", "v_wheel_{c}_mps", "slip_{c}", "Fx_{c}_N", "Fz_{c}_N",
                  "p_ref_{c}_bar", "p_{c}_bar", "I_{c}_A", "V_{c}_V", "P_el_{c}_W",
                  "T_brake_{c}_Nm", "E_el_{c}_J", "abs_phase_{c}", "slip_target_{c}")

# column-name suffix -> unit
_UNITS = {"s": "s", "m": "m", "mps": "m/s", "mps2": "m/s^2", "radps": "rad/s", "rad": "rad",
          "N": "N", "Nm": "N m", "bar": "bar", "A": "A", "V": "V", "W": "W", "J": "J"}


def trace_columns() -> list[str]:
    """All trace columns: the vehicle's, then each corner's (FL, FR, RL, RR)."""
    return [*VEHICLE_COLUMNS, *(c.format(c=k) for k in CORNERS for c in CORNER_COLUMNS)]


def column_unit(name: str) -> str:
    """The unit a trace column's name carries (``"-"`` for the dimensionless slip)."""
    if name.startswith(("slip_", "abs_phase_")):
        return "-"
    suffix = name.rsplit("_", 1)[-1]
    if suffix not in _UNITS:
        raise KeyError(f"{name!r} is not a trace column")
    return _UNITS[suffix]


@dataclass(frozen=True)
class RunMeta:
    """What the loop knows beyond the trace: the scenario it ran and accurate totals."""

    scenario: str
    description: str
    source: str                       #: the scenario file (or the ``source`` given)
    t_brake_start_s: float            #: start of the driver's demand
    v_stop_mps: float                 #: speed below which the car counts as stopped
    abs_v_off_mps: float              #: ABS switch-off speed (0 with ABS off)
    abs_enabled: bool
    designs: tuple[str, str, str, str]
    vehicle_mass_kg: float
    p_demand_front_bar: float
    energy_J: dict[str, float]        #: per corner, the whole run (loop integral, dt)
    abs_cycles: dict[str, int]        #: per corner
    simulated_s: float                #: simulated time until the loop stopped
    wall_s: float                     #: wall-clock time of the loop (not reproducible)
    abs_type: str = "threshold"       #: threshold | slip (the ECU that ran)
    faults: tuple = ()                #: per injected fault, then per false alarm
    regen_enabled: bool = False       #: the traction motors brake first (series blending)
    path_radius_m: float = 0.0        #: the lane's centre line (0: straight along x)
    path_offset_m: float = 0.0


def summarise(trace: dict[str, np.ndarray], meta: RunMeta,
              utilisation: dict | None = None) -> dict:
    """The ``summary.json`` object, computed from the trace itself (so that the MFDD in
    the summary is the R13-H formula applied to ``trace.csv``) plus the loop's accurate
    per-corner energies and ABS cycle counts in ``meta``.

    Speeds are over ground and distances along the path (:mod:`scenarios.metrics`): the
    car is ``stopped`` when it has stopped sliding, whatever its heading; ``spun`` says it
    turned more than 90 degrees or travelled backwards on the way
    (:func:`~scenarios.metrics.spin_check`, ``max_yaw_change_deg``, ``max_sideslip_deg``).
    A car that does not stop is a result: ``stopped`` is false, ``distance_travelled_m``
    (from the start of the brake demand to the end of the run) and ``v_end_kmh`` say how
    far and how fast, and the figures that need a stop (stopping distance, standstill
    time, an MFDD whose 10 % speed was never reached) are :class:`~dehb_io.NullBecause`
    with the reason (``null`` and ``<key>_null_reason`` in the JSON file).  Nothing here
    depends on the machine or the clock: the same scenario gives the same bytes.
    ``utilisation``: per corner friction utilisation (:meth:`Result.friction_utilisation`),
    ``None`` in the summary when not given."""
    # the vehicle's speed over ground, |(vx, vy)|, and distances along its trajectory
    # (R13-H: the speed and the distance the vehicle travels): on a straight stop vx and x
    # to the bit, in a turn the arc, and a car that yaws or spins is at rest only when it
    # stops sliding, not when its body-frame vx first reaches 0
    t, v = trace["t_s"], trace_speed(trace)
    x = path_length(trace["x_m"], trace["y_m"])
    t0 = meta.t_brake_start_s
    v0 = float(np.interp(t0, t, v))
    mfdd = mfdd_r13(t, x, v, v0=v0)
    sd = stopping_distance(t, x, v, t0, meta.v_stop_mps)
    ts = stop_time(t, v, meta.v_stop_mps)
    stopped = bool(np.isfinite(ts))
    travelled = float(x[-1] - np.interp(t0, t, x))
    v_end = float(v[-1])
    if not stopped:
        why = (f"the car did not stop: {abs(v_end) * 3.6:.1f} km/h after {travelled:.1f} m "
               f"when the run ended at {float(t[-1]):.2f} s (sim.t_end_s)")
        sd, ts = NullBecause(why), NullBecause(why)
    if not np.isfinite(mfdd):
        mfdd = NullBecause("R13-H needs the speed to fall from 80 % to 10 % of v0 "
                           f"({0.8 * v0 * 3.6:.1f} to {0.1 * v0 * 3.6:.1f} km/h); the lowest "
                           f"reached was {float(np.min(v)) * 3.6:.1f} km/h")
    # energy drawn up to standstill: what the stop costs (after it the corners hold the
    # driver's pressure, which would make the figure depend on how long the run goes on)
    t_e = float(ts) if stopped else float(t[-1])
    # lane keeping over the stop: from the demand to standstill
    braking = (t >= t0) & (t <= t_e)
    spin = spin_check(t, trace["vx_mps"], trace["vy_mps"], trace["yaw_rad"], t0, t_e)
    heading_err = heading_error(trace["x_m"], trace["y_m"], trace["yaw_rad"],
                                meta.path_radius_m, meta.path_offset_m)
    corners = {}
    for c in CORNERS:
        p, pref = trace[f"p_{c}_bar"], trace[f"p_ref_{c}_bar"]
        after = t >= t0 + 0.3          # tracking after the first application has settled
        # ... until standstill, while faster over ground than the ABS switch-off speed
        # (with ABS off, 0: without the end at t_e the body's rock at rest would count)
        moving = after & braking & (v > meta.abs_v_off_mps)
        rms = float(np.sqrt(np.mean((p[moving] - pref[moving]) ** 2))) if moving.any() else 0.0
        corners[c] = {
            "peak_current_A": float(np.max(np.abs(trace[f"I_{c}_A"]))),
            "peak_power_W": float(np.max(trace[f"P_el_{c}_W"])),
            "energy_J": float(np.interp(t_e, t, trace[f"E_el_{c}_J"])),
            "energy_run_J": float(meta.energy_J[c]),
            "abs_cycles": int(meta.abs_cycles[c]),
            "peak_pressure_bar": float(np.max(p)),
            "rms_tracking_error_bar": rms,
            "longest_lock_s": wheel_lock_intervals(t, trace[f"slip_{c}"], v,
                                                   meta.abs_v_off_mps),
            "friction_utilisation": (utilisation or {}).get(c),
        }
    return {
        "scenario": meta.scenario,
        "stopped": stopped,
        # the car turned more than 90 deg or slid backwards before it came to rest
        "spun": spin["spun"],
        "mfdd_mps2": mfdd,
        "stopping_distance_m": sd,
        "t_brake_start_s": t0,
        "stop_time_s": ts,
        "v0_kmh": v0 * 3.6,
        "distance_travelled_m": travelled,
        "v_end_kmh": v_end * 3.6,
        "vehicle_mass_kg": meta.vehicle_mass_kg,
        "energy_total_J": float(sum(corners[c]["energy_J"] for c in CORNERS)),
        "energy_total_run_J": float(sum(meta.energy_J[c] for c in CORNERS)),
        "abs_enabled": meta.abs_enabled,
        "abs_type": meta.abs_type,
        "designs": list(meta.designs),
        "p_demand_front_bar": meta.p_demand_front_bar,
        "peak_current_A": max(corners[c]["peak_current_A"] for c in CORNERS),
        "peak_power_W": max(corners[c]["peak_power_W"] for c in CORNERS),
        "corners": corners,
        "regen_enabled": meta.regen_enabled,
        # recovered at the battery up to standstill, and its share of the kinetic energy
        # of translation at the start of the demand
        "energy_recovered_J": float(np.interp(t_e, t, trace["E_regen_J"])),
        "energy_recovered_share": float(np.interp(t_e, t, trace["E_regen_J"])
                                        / (0.5 * meta.vehicle_mass_kg * v0 * v0)),
        "max_lateral_deviation_m": float(np.max(np.abs(trace["path_error_m"][braking]))),
        "max_heading_error_deg": float(np.degrees(np.max(np.abs(heading_err[braking])))),
        "max_yaw_change_deg": spin["max_yaw_change_deg"],
        "max_sideslip_deg": spin["max_sideslip_deg"],
        "faults": [dict(f) for f in meta.faults],
        "info_simulated_s": meta.simulated_s,
    }


@dataclass
class Result:
    """One closed-loop run.

    ``res[name]`` is a trace column (a 1-D array over ``res["t_s"]``; names carry their
    unit, :meth:`unit`); :attr:`meta` is a :class:`RunMeta`; :meth:`summary` is the
    ``summary.json`` object, :meth:`write` writes the files ``dehb run`` writes and
    :meth:`plot` returns the report's figures.  ``scenario`` is the scenario that ran and
    ``prepared`` the packed parameter sets it used.
    """

    trace: dict[str, np.ndarray]
    meta: RunMeta
    scenario: object = None
    prepared: dict = field(default_factory=dict, repr=False)
    _utilisation: dict | None = field(default=None, init=False, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.trace[name]
        except KeyError:
            raise KeyError(f"{name!r} is not a trace column (see Result.columns)") from None

    def __contains__(self, name: str) -> bool:
        return name in self.trace

    @property
    def columns(self) -> list[str]:
        """The trace columns, in ``trace.csv`` order."""
        return list(self.trace)

    @staticmethod
    def unit(name: str) -> str:
        """The unit of trace column ``name`` (:func:`column_unit`)."""
        return column_unit(name)

    def friction_utilisation(self) -> dict:
        """Per corner, the mean of ``|Fx|`` over the peak of the wheel's own force curve in
        the R13-H band (:func:`scenarios.closed_loop.friction_utilisation`); computed on
        first use (a few ms: a sweep's table does not need it)."""
        if self._utilisation is None:
            from scenarios.closed_loop import _road, friction_utilisation

            sc = self.scenario
            self._utilisation = friction_utilisation(self.trace, self.prepared["pv"],
                                                     _road(sc), sc.t_brake_start)
        return self._utilisation

    def summary(self, utilisation: bool = True) -> dict:
        """The ``summary.json`` object of this run, as ``dehb run`` writes it: plain JSON
        values, a missing figure as ``None`` with ``<key>_null_reason`` beside it (the
        wall-clock time is not in it: :attr:`meta` ``.wall_s``).  ``utilisation=False``
        leaves the corners' ``friction_utilisation`` ``None`` (what a sweep row skips)."""
        return json_safe(summarise(self.trace, self.meta,
                                   self.friction_utilisation() if utilisation else None))

    def first_non_finite(self) -> tuple[float, str] | None:
        """``(t, column)`` of the first trace sample that is not a finite number (a
        simulation that diverged), or None."""
        cols = list(self.trace.values())
        base = cols[0].base if cols else None
        if (base is not None and base.ndim == 2 and len(cols) == base.shape[0]
                and all(c.base is base for c in cols) and np.isfinite(base).all()):
            return None         # the loop's columns, all finite: one check of their block
        for name, col in self.trace.items():
            bad = ~np.isfinite(col)
            if bad.any():
                i = int(np.argmax(bad))
                return float(self.trace["t_s"][i]) if name != "t_s" else float("nan"), name
        return None

    def write(self, out_dir, plots: bool | None = None, trace: bool | None = None) -> dict:
        """Write ``summary.json``, ``trace.csv``, ``report.md`` and the PNG plots into
        ``out_dir`` (the files ``dehb run`` writes for this scenario); ``plots`` and
        ``trace`` default to the scenario's ``outputs`` section.  Returns the summary."""
        from scenarios.report import write_run

        sc = self.scenario
        if plots is None:
            plots = getattr(sc, "plots", True)
        if trace is None:
            trace = getattr(sc, "write_trace", True)
        return write_run(Path(out_dir), self, plots=plots, write_trace=trace)

    def plot(self) -> dict:
        """The report's figures (matplotlib :class:`~matplotlib.figure.Figure` objects,
        not attached to pyplot), by file stem: ``speeds``, ``pressures``, ``electrical``,
        ``slip_loads``."""
        from scenarios.report import run_figures

        return run_figures(self)

    def meta_dict(self) -> dict:
        """The metadata as a plain dict."""
        return asdict(self.meta)
