"""Tuning the corner cascade with python-control on the linearised corner.

The plant is the kernel's own linearised corner (:func:`actuator.corner.phase_b_linear`,
eq. 5a-d, and :func:`actuator.corner.phase_a_linear`, eq. 4a-b), the system
:func:`actuator.corner.corner_step` integrates, input the armature voltage. Inside a phase
the model is *linear* (linear pad and fluid stiffness), so its linearisation around 20, 80
or 150 bar is the same system: what changes with the operating point is only which
transmission efficiency applies -- *apply* (the motor drives the load, ``eta_g eta_sd``)
or *release* (the load back-drives the motor, ``1/(eta_g_rev eta_sr)``). Margins are
reported for both at each operating point, and for the position loop in phase A too.

Rule (:func:`tune_design`), reproducible and automatic:

1. the plant is discretised with a zero-order hold at the controller cycle (1 kHz) and
   the PIDs are the exact discrete laws of :mod:`controllers.pid`;
2. position loop: PID ``Kp (1 + 1/(Ti s) + Td s)`` with ``Ti = 4/wc``, ``Td = td/wc``
   (``td`` in {0, 0.25, 0.5}), filter ``Tf = max(Td/8, dt)``, ``Kp`` putting the phase-B
   apply crossover at ``wc``; the largest ``wc`` (log grid) whose worst margins over all
   phase A / B, apply / release plants meet GM >= 6 dB and PM >= 45 deg plus a 2 dB /
   5 deg reserve, with a stable closed loop;
3. pressure loop on the closed position loop: PI ``Kp (1 + 1/(Ti s))``, ``Ti = 4/wc``,
   ``wc`` at most a third of the position loop's, the same margin rule;
4. anti-windup tracking time ``Tt = Ti/2`` for both loops; the pressure loop's output
   limit ``dp_max`` and enable threshold ``p_on`` are engineering choices, not tuned.

The margin floors and reserves, ``dp_max``, ``p_on`` and the drive settings that
``dehb tune --write`` puts beside the gains (current limit, reference generator) are the
documented parameters of ``controllers/params/tuning.yaml`` (:func:`load_tuning_rule`).
:func:`tune_report` is what ``dehb tune`` prints, :func:`gains_file_text` what it writes.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import control
import numpy as np
import yaml

from actuator.corner import LINEAR_MODES, pack_corner, phase_a_linear, phase_b_linear
from actuator.params import CornerParams, Design, get_design
from controllers.pid import feedforward_terms, load_pid_gains
from dehb_io import (
    atomic_write_text,
    check_keys,
    json_safe,
    read_yaml,
    require_mapping,
    require_number,
)

OPERATING_POINTS_BAR = (20.0, 80.0, 150.0)
MODES = LINEAR_MODES
TUNING_FILE = Path(__file__).resolve().parent / "params" / "tuning.yaml"
#: the designs ``dehb tune`` tunes by default
DEFAULT_DESIGNS = ("optimised", "solution-a", "optimised-bldc")

# file key -> (lowest, highest)
_RULE_KEYS = {
    "gain_margin_min_dB": (0.0, 40.0),
    "phase_margin_min_deg": (0.0, 90.0),
    "gain_margin_reserve_dB": (0.0, 20.0),
    "phase_margin_reserve_deg": (0.0, 45.0),
    "pressure_step_limit_bar": (0.1, 400.0),
    "pressure_enable_bar": (0.0, 50.0),
    "current_limit_over_I_max": (0.5, 20.0),
    "generator_accel_fraction": (0.05, 1.0),
    "generator_bandwidth_rad_s": (0.1, 1e4),
}


@dataclass(frozen=True)
class TuningRule:
    """The parameters of ``controllers/params/tuning.yaml`` (file units, as written
    into ``pid.yaml``)."""

    gain_margin_min_dB: float
    phase_margin_min_deg: float
    gain_margin_reserve_dB: float
    phase_margin_reserve_deg: float
    pressure_step_limit_bar: float
    pressure_enable_bar: float
    current_limit_over_I_max: float
    generator_accel_fraction: float
    generator_bandwidth_rad_s: float

    def search_ok(self, gm_db: float, pm_deg: float) -> bool:
        """Margins good enough for the crossover search (floor plus reserve)."""
        return (gm_db >= self.gain_margin_min_dB + self.gain_margin_reserve_dB
                and pm_deg >= self.phase_margin_min_deg + self.phase_margin_reserve_deg)

    def targets_met(self, gm_db: float, pm_deg: float) -> bool:
        """Margins at or above the floor."""
        return gm_db >= self.gain_margin_min_dB and pm_deg >= self.phase_margin_min_deg


@functools.lru_cache(maxsize=8)
def _load_rule(path: str) -> TuningRule:
    data = require_mapping(read_yaml(path), path)
    check_keys(data, _RULE_KEYS, path, required=_RULE_KEYS)
    return TuningRule(**{k: require_number(data[k], path, k, lo, hi)
                         for k, (lo, hi) in _RULE_KEYS.items()})


def load_tuning_rule(path: str | Path = TUNING_FILE) -> TuningRule:
    """The tuning rule and drive settings (read once per process per file)."""
    return _load_rule(str(path))


def phase_b_model(cp: np.ndarray, mode: str = "apply") -> control.StateSpace:
    """Eq. (5a-d) linearised (:func:`actuator.corner.phase_b_linear`), input ``V``,
    outputs ``[x_mc, p]``."""
    A, B, C, _ = phase_b_linear(cp, mode)
    return control.ss(A, B, C, np.zeros((2, 1)))


def phase_a_model(cp: np.ndarray, mode: str = "apply") -> control.StateSpace:
    """Eq. (4a-b) with eq. (3a-c) (:func:`actuator.corner.phase_a_linear`), input ``V``,
    output ``x_mc``."""
    A, B, C = phase_a_linear(cp, mode)
    return control.ss(A, B, C, np.zeros((1, 1)))


def discrete_pid(kp, ki, kd, tf, dt) -> control.StateSpace:
    """The discrete PID of :func:`controllers.pid.controller_step` as a transfer function:
    ``Kp + Ki dt z/(z-1) + Kd/(Tf+dt) (1 - z^-1)/(1 - a z^-1)``, ``a = Tf/(Tf+dt)``."""
    z = control.tf([1.0, 0.0], [1.0], dt)
    a = tf / (tf + dt)
    return control.ss(kp + ki * dt * z / (z - 1) + kd / (tf + dt) * (z - 1) / (z - a))


_OMEGA_FRACTIONS = np.geomspace(1e-4, 0.999, 1500)   # of the Nyquist frequency


def _response(sys, z) -> np.ndarray:
    """Frequency response of a SISO state space at the points ``z`` (batched solve)."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    M = z[:, None, None] * np.eye(n)[None] - A[None]
    X = np.linalg.solve(M, np.broadcast_to(B, (z.size, n, 1)))
    return (C[None] @ X)[:, 0, 0] + D[0, 0]


def _margins(L) -> tuple[float, float, float, float]:
    """Gain margin [dB], phase margin [deg] and their frequencies of a discrete loop,
    from python-control on its exact frequency response up to Nyquist (the FRD path
    is robust for these stiff, high-order loops where the polynomial path is not)."""
    w = _OMEGA_FRACTIONS * np.pi / L.dt
    frd = control.frd(_response(L, np.exp(1j * w * L.dt)), w)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(frd)
    gm_db = float(20 * np.log10(gm)) if np.isfinite(gm) and gm > 0 else float("inf")
    return gm_db, float(pm), float(wgc), float(wpc)


def _stable(L) -> bool:
    """Closed-loop stability of unity feedback around the SISO loop ``L``."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (L.A, L.B, L.C, L.D))
    Acl = A - B @ C / (1.0 + D[0, 0])
    return bool(np.all(np.abs(np.linalg.eigvals(Acl)) < 1.0 - 1e-12))


def _fast_margins(L) -> tuple[float, float]:
    """Worst gain margin [dB] and phase margin [deg] from the grid response (linear
    interpolation between grid points): the tuning search's quick screen; the reported
    margins come from :func:`_margins`."""
    w = _OMEGA_FRACTIONS * np.pi / L.dt
    r = _response(L, np.exp(1j * w * L.dt))
    mag, ph = np.abs(r), np.unwrap(np.angle(r))
    lm = np.log(mag)
    pm = np.inf
    for k in np.nonzero(np.sign(lm[:-1]) != np.sign(lm[1:]))[0]:
        f = lm[k] / (lm[k] - lm[k + 1])
        phc = ph[k] + f * (ph[k + 1] - ph[k])
        pm = min(pm, np.degrees((phc + np.pi) % (2 * np.pi)))
    gm = np.inf
    q = (ph + np.pi) / (2 * np.pi)
    fl = np.floor(q)
    for k in np.nonzero(fl[:-1] != fl[1:])[0]:
        f = (max(fl[k], fl[k + 1]) - q[k]) / (q[k + 1] - q[k])
        mc = np.exp(lm[k] + f * (lm[k + 1] - lm[k]))
        gm = min(gm, -20 * np.log10(mc))
    return float(gm), float(pm)


def _loop_ok_fast(L, rule: TuningRule) -> bool:
    gm, pm = _fast_margins(L)
    return rule.search_ok(gm, pm) and _stable(L)


def _loop_ok(L, rule: TuningRule) -> tuple[bool, dict]:
    gm, pm, wgc, wpc = _margins(L)
    st = _stable(L)
    ok = st and rule.search_ok(gm, pm)
    return ok, {"gain_margin_dB": gm, "phase_margin_deg": pm, "crossover_rad_s": wgc,
                "phase_crossover_rad_s": wpc, "closed_loop_stable": st}


def _position_pid(wc, td, G_nom, dt):
    Td = td / wc
    Tf = max(Td / 8.0, dt)
    C1 = discrete_pid(1.0, wc / 4.0, Td, Tf, dt)
    zc = np.exp(1j * wc * dt)
    zc = np.array([zc])
    kp = 1.0 / abs(_response(C1, zc)[0] * _response(G_nom, zc)[0])
    return {"Kp": kp, "Ki": kp * wc / 4.0, "Kd": kp * Td, "Tf": Tf}


def _plants(cp, dt):
    out = {}
    for mode in MODES:
        Gb = control.c2d(phase_b_model(cp, mode), dt, "zoh")
        out[("B", mode)] = Gb
        out[("A", mode)] = control.c2d(phase_a_model(cp, mode), dt, "zoh")
    return out


def _inner_loops(plants, g, dt):
    C = discrete_pid(g["Kp"], g["Ki"], g["Kd"], g["Tf"], dt)
    loops = {}
    for (phase, mode), G in plants.items():
        Gx = G[0, 0] if phase == "B" else G
        loops[(phase, mode)] = C * Gx
    return C, loops


def _outer_loops(plants, C_x, Cpos, gp, dt):
    Cp = discrete_pid(gp["Kp"], gp["Ki"], gp["Kd"], gp["Tf"], dt)
    loops = {}
    for mode in MODES:
        G = plants[("B", mode)]
        # x_ref -> p through the closed position loop: G_p C_x / (1 + C_x G_x)
        Tp = G[1, 0] * control.feedback(Cpos, G[0, 0])
        loops[mode] = Cp * C_x * Tp
    return loops


def tune_design(design: Design, params: CornerParams, dt: float = 1e-3,
                rule: TuningRule | None = None) -> dict:
    """Gains and margins of the cascade for one design (the rule of the module docstring).

    Returns a dict with ``position`` and ``pressure`` gains (the keys of
    ``controllers/params/pid.yaml``), ``tuning`` (crossovers chosen) and ``margins``: per
    operating point and mode, the position loop's (phase A and B) and pressure loop's
    gain margin [dB], phase margin [deg] and crossover [rad/s], and whether the targets
    (``rule``: the floors of ``controllers/params/tuning.yaml``) are met.
    """
    rule = rule or load_tuning_rule()
    cp = pack_corner(design, params)
    plants = _plants(cp, dt)
    G_nom = plants[("B", "apply")][0, 0]
    best = None
    for wc in np.geomspace(5.0, 0.3 * np.pi / dt, 40):
        for td in (0.0, 0.25, 0.5):
            g = _position_pid(wc, td, G_nom, dt)
            _, loops = _inner_loops(plants, g, dt)
            oks = [_loop_ok_fast(L, rule) for L in loops.values()]
            if all(oks) and (best is None or wc > best[0]):
                best = (wc, td, g)
    met_x = best is not None
    if best is None:       # nothing meets the reserve: take the slowest, report honestly
        best = (5.0, 0.0, _position_pid(5.0, 0.0, G_nom, dt))
    wc_x, td_x, gx = best
    Cpos, _ = _inner_loops(plants, gx, dt)
    C_x = feedforward_terms(design, params)["C_x"]
    bestp = None
    for wc in np.geomspace(0.5, wc_x / 3.0, 30):
        g1 = {"Kp": 1.0, "Ki": wc / 4.0, "Kd": 0.0, "Tf": dt}
        L1 = _outer_loops(plants, C_x, Cpos, g1, dt)["apply"]
        kp = 1.0 / abs(_response(L1, np.array([np.exp(1j * wc * dt)]))[0])
        gp = {"Kp": kp, "Ki": kp * wc / 4.0, "Kd": 0.0, "Tf": dt}
        loops = _outer_loops(plants, C_x, Cpos, gp, dt)
        if all(_loop_ok_fast(L, rule) for L in loops.values()):
            bestp = (wc, gp)
    met_p = bestp is not None
    if bestp is None:
        wc = 0.5
        g1 = {"Kp": 1.0, "Ki": wc / 4.0, "Kd": 0.0, "Tf": dt}
        L1 = _outer_loops(plants, C_x, Cpos, g1, dt)["apply"]
        kp = 1.0 / abs(_response(L1, np.array([np.exp(1j * wc * dt)]))[0])
        bestp = (wc, {"Kp": kp, "Ki": kp * wc / 4.0, "Kd": 0.0, "Tf": dt})
    wc_p, gp = bestp
    return {
        "position": {"Kp_V_per_m": gx["Kp"], "Ki_V_per_m_s": gx["Ki"],
                     "Kd_V_s_per_m": gx["Kd"], "Tf_s": gx["Tf"],
                     "Tt_s": 2.0 / wc_x},
        "pressure": {"Kp": gp["Kp"], "Ki_per_s": gp["Ki"], "Kd_s": gp["Kd"], "Tf_s": gp["Tf"],
                     "Tt_s": 2.0 / wc_p, "dp_max_bar": rule.pressure_step_limit_bar,
                     "p_on_bar": rule.pressure_enable_bar},
        "tuning": {"wc_position_rad_s": float(wc_x), "td_position": float(td_x),
                   "wc_pressure_rad_s": float(wc_p), "cycle_s": dt,
                   "rule_met_with_reserve": bool(met_x and met_p)},
        "margins": margins_report(design, params, gx, gp, dt, rule),
    }


def tune_at_crossovers(design: Design, params: CornerParams, crossovers, dt: float = 1e-3,
                       rule: TuningRule | None = None) -> dict | None:
    """The rule of :func:`tune_design` on a short list of crossovers, for many designs.

    The full search (:func:`tune_design`: 120 position and 30 pressure candidates, seconds
    per design) is replaced by ``crossovers``, a sequence of ``(wc_position, td_position,
    wc_pressure)`` tried in order (in practice the crossovers the full tuning chose for a
    reference design, then fractions of them); the first whose loops all meet the rule wins.
    At each, only the gain is fitted to the design's own plant: ``Kp`` puts the phase-B apply
    crossover of the position loop at ``wc_position`` (``Ti = 4/wc``, ``Td = td/wc``, as in
    the rule), then the pressure PI's ``Kp`` puts its crossover at ``wc_pressure`` -- the
    loop-shaping form of gain scaling (a plant twice as sensitive gets half the gain).
    Accepted only if every loop (phase A and B, apply and release, and the pressure loop)
    meets the rule's margins with the reserve and is closed-loop stable; None if no entry
    does (the design cannot be tuned to those bandwidths).  Returns the ``position``,
    ``pressure`` and ``tuning`` blocks of ``controllers/params/pid.yaml`` (no margins
    report).
    """
    rule = rule or load_tuning_rule()
    cp = pack_corner(design, params)
    if not np.all(np.isfinite(cp)):
        return None
    plants = _plants(cp, dt)
    G_nom = plants[("B", "apply")][0, 0]
    C_x = feedforward_terms(design, params)["C_x"]
    for wc_x, td_x, wc_p in crossovers:
        if not 0.0 < wc_p <= wc_x / 3.0 * (1 + 1e-9):
            raise ValueError("wc_pressure must be in (0, wc_position / 3] (the rule's ratio)")
        gx = _position_pid(wc_x, td_x, G_nom, dt)
        if not np.isfinite(gx["Kp"]):
            continue
        Cpos, loops = _inner_loops(plants, gx, dt)
        if not all(_loop_ok_fast(L, rule) for L in loops.values()):
            continue
        g1 = {"Kp": 1.0, "Ki": wc_p / 4.0, "Kd": 0.0, "Tf": dt}
        L1 = _outer_loops(plants, C_x, Cpos, g1, dt)["apply"]
        kp = 1.0 / abs(_response(L1, np.array([np.exp(1j * wc_p * dt)]))[0])
        gp = {"Kp": kp, "Ki": kp * wc_p / 4.0, "Kd": 0.0, "Tf": dt}
        if not (np.isfinite(kp) and all(_loop_ok_fast(L, rule) for L in
                                        _outer_loops(plants, C_x, Cpos, gp, dt).values())):
            continue
        return {
            "position": {"Kp_V_per_m": gx["Kp"], "Ki_V_per_m_s": gx["Ki"],
                         "Kd_V_s_per_m": gx["Kd"], "Tf_s": gx["Tf"], "Tt_s": 2.0 / wc_x},
            "pressure": {"Kp": gp["Kp"], "Ki_per_s": gp["Ki"], "Kd_s": gp["Kd"],
                         "Tf_s": gp["Tf"], "Tt_s": 2.0 / wc_p,
                         "dp_max_bar": rule.pressure_step_limit_bar,
                         "p_on_bar": rule.pressure_enable_bar},
            "tuning": {"wc_position_rad_s": float(wc_x), "td_position": float(td_x),
                       "wc_pressure_rad_s": float(wc_p), "cycle_s": dt,
                       "rule_met_with_reserve": True},
        }
    return None


def margins_report(design, params, gx, gp, dt, rule: TuningRule | None = None) -> dict:
    """Margins of given gains (dicts with ``Kp, Ki, Kd, Tf``) at every operating point."""
    rule = rule or load_tuning_rule()
    cp = pack_corner(design, params)
    plants = _plants(cp, dt)
    Cpos, inner = _inner_loops(plants, gx, dt)
    outer = _outer_loops(plants, feedforward_terms(design, params)["C_x"], Cpos, gp, dt)
    rep = {}
    for pbar in OPERATING_POINTS_BAR:
        for mode in MODES:
            r = {}
            for name, L in (("position_phase_B", inner[("B", mode)]),
                            ("pressure", outer[mode])):
                _, m = _loop_ok(L, rule)
                m["targets_met"] = bool(m["closed_loop_stable"] and rule.targets_met(
                    m["gain_margin_dB"], m["phase_margin_deg"]))
                r[name] = m
            rep[f"{pbar:g}bar_{mode}"] = r
    for mode in MODES:
        _, m = _loop_ok(inner[("A", mode)], rule)
        m["targets_met"] = bool(m["closed_loop_stable"] and rule.targets_met(
            m["gain_margin_dB"], m["phase_margin_deg"]))
        rep[f"phase_A_{mode}"] = {"position_phase_A": m}
    return rep


# ---- what dehb tune reports and writes ----------------------------------------------------


#: the controllers' sampling period tune_report and ``dehb tune --cycle`` accept [s]
CYCLE_RANGE_S = (1e-5, 0.1)


def tune_report(designs=DEFAULT_DESIGNS, params: CornerParams | None = None,
                cycle: float = 1e-3, check: str | Path | None = None,
                rule: TuningRule | None = None) -> dict:
    """Tune each design (names or design files), or with ``check`` (a gains file) report
    the margins of the gains stored there instead; the JSON object of ``dehb tune``.
    ``cycle``: the controllers' sampling period [s], 1e-5 .. 0.1 (else
    :class:`~dehb_io.InputError`, as ``dehb tune --cycle``)."""
    from actuator.params import load_corner_params
    from dehb_io import require_number

    require_number(cycle, None, "cycle", *CYCLE_RANGE_S)

    params = params or load_corner_params()
    rule = rule or load_tuning_rule()
    report = {"targets": {"gain_margin_dB": rule.gain_margin_min_dB,
                          "phase_margin_deg": rule.phase_margin_min_deg}, "designs": {}}
    for name in designs:
        design = get_design(name)
        if check:
            g = load_pid_gains(design.name, check)
            gx = {"Kp": g.position["Kp_V_per_m"], "Ki": g.position["Ki_V_per_m_s"],
                  "Kd": g.position["Kd_V_s_per_m"], "Tf": g.position["Tf_s"]}
            gp = {"Kp": g.pressure["Kp"], "Ki": g.pressure["Ki_per_s"],
                  "Kd": g.pressure["Kd_s"], "Tf": g.pressure["Tf_s"]}
            rep = {"margins": margins_report(design, params, gx, gp, g.cycle, rule)}
        else:
            rep = tune_design(design, params, cycle, rule)
        rep["all_targets_met"] = all(m["targets_met"] for op in rep["margins"].values()
                                     for m in op.values())
        report["designs"][design.name] = rep
    return report


def _header(rule: TuningRule) -> str:
    gm = rule.gain_margin_min_dB + rule.gain_margin_reserve_dB
    pm = rule.phase_margin_min_deg + rule.phase_margin_reserve_deg
    meeting = f"GM >= {gm:g} dB and PM >= {pm:g} deg"
    return f"""\
# Corner cascade gains per design (controllers/pid.py), written by `dehb tune --write`.
# How they were obtained: controllers/tuning.py -- the phase A (eq. 4) and phase B (eq. 5)
# corner linearised (linear inside a phase; apply and release efficiencies), ZOH-discretised
# at cycle_s, the exact discrete PIDs of controllers/pid.py; position-loop crossover the
# highest meeting {meeting} on every plant, pressure loop (PI on the closed
# position loop) the same, at most a third of the position crossover.  `dehb tune --json`
# reports the margins.  current_limit_over_I_max: the drive limits the current to this
# multiple of the framework's I_max = T_c / k_t (eq. 7-8, 10b), the current the motor was
# sized for; the 10 % leaves the pressure loop headroom to hold p_max.
# generator_accel_fraction: the position reference generator accelerates at this share of
# the framework's closure acceleration (torque T_c on m*_A), so the drive keeps 20 % of its
# torque for the position loop; generator_bandwidth_rad_s: its linear zone near the target,
# well below the position loop's crossover (110-190 rad/s) so that the loop can follow.
"""


def gains_file_text(report: dict, cycle: float, rule: TuningRule | None = None) -> str:
    """The gains file (``controllers/params/pid.yaml``) of a :func:`tune_report`: the drive
    settings of the tuning rule, then per design the tuned gains."""
    rule = rule or load_tuning_rule()
    out = {"cycle_s": cycle, "current_limit_over_I_max": rule.current_limit_over_I_max,
           "generator_accel_fraction": rule.generator_accel_fraction,
           "generator_bandwidth_rad_s": rule.generator_bandwidth_rad_s, "designs": {}}
    for name, rep in report["designs"].items():
        out["designs"][name] = {"position": rep["position"], "pressure": rep["pressure"],
                                "tuning": rep["tuning"]}
    return _header(rule) + yaml.safe_dump(json_safe(out), sort_keys=False)


def write_gains_file(path, report: dict, cycle: float, rule: TuningRule | None = None) -> Path:
    """Write :func:`gains_file_text` to ``path`` (atomically)."""
    return atomic_write_text(path, gains_file_text(report, cycle, rule))

