"""Python wrapper around the 14-DoF kernel: :func:`simulate` and its result object."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from dehb_io.jit import borrow
from vehicle import chassis as ch
from vehicle.parameters import (
    check_vehicle_tyre,
    default_tyre,
    load_vehicle,
    resolve_tyre,
    tyre_file,
    vehicle_path,
)
from vehicle.tir import TyreParams, load_tyre


@njit(cache=True)
def _run(x, p, dt, n_steps, tb, td, road, rec_every, xs, outs):
    # scratch lives here; the loop works on borrowed views (dehb_io.jit.borrow)
    return _run_loop(x, p, dt, n_steps, tb, td, road, rec_every, xs, outs,
                     np.zeros((ch.N_WORK_ROWS, ch.N_STATES)), np.zeros((4, ch.N_OUT)),
                     np.ones(4))


@njit(cache=True)
def _run_loop(x, p, dt, n_steps, tb, td, road, rec_every, xs, outs, work, out, mu):
    x = borrow(x)
    p = borrow(p)
    tb = borrow(tb)
    td = borrow(td)
    road = borrow(road)
    xs = borrow(xs)
    outs = borrow(outs)
    work = borrow(work)
    out = borrow(out)
    mu = borrow(mu)
    k_rec = 0
    xs[0, :] = x
    for k in range(n_steps):
        ch.road_mu(road, x, p, mu)
        row = min(k, tb.shape[0] - 1)
        rowd = min(k, td.shape[0] - 1)
        ch.vehicle_step(x, tb[row], td[rowd], mu, p, dt, work, out)
        if k == 0:
            outs[0, :, :] = out  # forces at t = 0 are the start-of-step ones
        if (k + 1) % rec_every == 0:
            k_rec += 1
            xs[k_rec, :] = x
            outs[k_rec, :, :] = out
    return k_rec + 1


@dataclass
class VehicleResult:
    """Named signals of a run; arrays over time ``t`` (s), per wheel in FL, FR, RL, RR order.

    ``x`` is the full state history ``(n, N_STATES)``; ``wheel`` the per-wheel outputs
    ``(n, 4, N_OUT)`` (columns ``vehicle.chassis.OUT_*``; forces lag the state by
    at most one step).
    """

    t: np.ndarray
    x: np.ndarray
    wheel: np.ndarray
    p: np.ndarray
    brake_torque: np.ndarray
    info: dict = field(default_factory=dict)

    vx = property(lambda s: s.x[:, ch.VX])
    vy = property(lambda s: s.x[:, ch.VY])
    #: CoG speed over ground (m/s), ``hypot(vx, vy)``: ``|vx|`` to the bit while ``vy`` is 0
    speed = property(lambda s: np.hypot(s.vx, s.vy))
    yaw = property(lambda s: s.x[:, ch.YAW])
    yaw_rate = property(lambda s: s.x[:, ch.YAW_RATE])
    pitch = property(lambda s: s.x[:, ch.PITCH])
    roll = property(lambda s: s.x[:, ch.ROLL])
    #: earth-frame CoG position x (m); the distance run is :attr:`path`
    distance = property(lambda s: s.x[:, ch.POS_X])
    omega = property(lambda s: s.x[:, ch.OMEGA:ch.OMEGA + 4])
    kappa = property(lambda s: s.wheel[:, :, ch.OUT_KAPPA])
    alpha = property(lambda s: s.wheel[:, :, ch.OUT_ALPHA])
    Fx = property(lambda s: s.wheel[:, :, ch.OUT_FX])
    Fy = property(lambda s: s.wheel[:, :, ch.OUT_FY])
    Fz = property(lambda s: s.wheel[:, :, ch.OUT_FZ])
    locked = property(lambda s: s.wheel[:, :, ch.OUT_LOCKED] > 0.5)

    @property
    def path(self) -> np.ndarray:
        """Distance run along the trajectory (m) at each sample, from 0: the sum of the
        chords between successive earth-frame CoG positions, as
        ``scenarios.metrics.path_length`` measures a trace (``x - x[0]`` to rounding on a
        straight stop; the arc in a turn or a spin, where earth x alone falls short)."""
        steps = np.hypot(np.diff(self.x[:, ch.POS_X]), np.diff(self.x[:, ch.POS_Y]))
        return np.concatenate(([0.0], np.cumsum(steps)))

    @property
    def ax(self) -> np.ndarray:
        """Longitudinal acceleration of the CoG in the body frame (m/s^2, < 0 braking)."""
        return np.gradient(self.vx, self.t)

    @property
    def wheel_speed(self) -> np.ndarray:
        """Circumferential wheel speed ``R omega`` (m/s), shape ``(n, 4)``."""
        return self.omega * self.p[ch.P_RW]

    def energy(self) -> np.ndarray:
        """Mechanical energy (J) at every sample (:func:`vehicle.chassis.mechanical_energy`)."""
        return np.array([ch.mechanical_energy(xi, self.p) for xi in self.x])

    def work(self) -> dict[str, np.ndarray]:
        """Accumulated work of each external / dissipative agent (J)."""
        names = ("tyre", "brake", "rolling", "drag", "damping", "drive", "grade")
        return {n: self.x[:, i] - self.x[0, i] for n, i in zip(names, ch.WORK_STATES,
                                                              strict=True)}

    def stop_time(self, v_stop: float = 0.01) -> float:
        """First time the CoG speed over ground (:attr:`speed`, not the body-frame ``vx``,
        which is 0 with the car sliding sideways) falls to ``v_stop`` (m/s); NaN if it
        never does."""
        idx = np.nonzero(self.speed <= v_stop)[0]
        return float(self.t[idx[0]]) if idx.size else float("nan")

    def mean_deceleration(self, v_hi: float, v_lo: float) -> float:
        """Mean deceleration (m/s^2, > 0) between passing speeds ``v_hi`` and ``v_lo`` (over
        ground, :attr:`speed`)."""
        v = self.speed
        i = int(np.argmax(v <= v_hi))
        j = int(np.argmax(v <= v_lo))
        if j <= i:
            return float("nan")
        return float((v[i] - v[j]) / (self.t[j] - self.t[i]))


def _torque_table(spec, n_steps: int, dt: float, name: str) -> np.ndarray:
    if spec is None:
        return np.zeros((1, 4))
    if callable(spec):
        t = np.arange(n_steps) * dt
        tab = np.array([np.broadcast_to(np.asarray(spec(ti), float), (4,)) for ti in t])
    else:
        tab = np.broadcast_to(np.asarray(spec, float), (4,)).reshape(1, 4).copy()
    if not np.all(np.isfinite(tab)):
        raise ValueError(f"{name}: non-finite torque")
    return np.ascontiguousarray(tab)


def simulate(vehicle="bev_midsize", tyre: str | TyreParams = "mf", *,
             brake_torque: Sequence[float] | Callable | float = 0.0,
             drive_torque: Sequence[float] | Callable | float | None = None,
             v0: float = 36.11, t_end: float = 6.0, dt: float = 5e-4,
             mu: float | Sequence[float] = 1.0,
             road: Sequence[tuple[float, Sequence[float]]] | None = None,
             grade_rad: float = 0.0, record_every: int = 1, x0=None,
             steer_sw: float = 0.0) -> VehicleResult:
    """Run the 14-DoF car open loop with given wheel torques.

    Parameters
    ----------
    vehicle : str or dict
        Parameter-set name / YAML path (:func:`vehicle.parameters.load_vehicle`)
        or an already loaded dict.
    tyre : str or TyreParams
        ``"mf"`` / ``"dugoff"`` (the default dry-asphalt sets), a shipped set's name
        (``suv_pac2002``), a ``.tir`` / Dugoff ``.yaml`` path, or a loaded
        :class:`~vehicle.tir.TyreParams`.
    brake_torque, drive_torque : float, (4,) or callable ``t -> (4,)``
        N m per wheel (FL, FR, RL, RR). A callable is sampled on the time grid.
    v0 : float
        Initial speed (m/s); the car starts in :func:`vehicle.chassis.initial_state`.
    t_end, dt : float
        Duration and fixed step (s).
    mu : float or (4,)
        Road friction scale per wheel, if ``road`` is not given.
    road : list of ``(s_start_m, [mu_FL, mu_FR, mu_RL, mu_RR])``, optional
        Piecewise-constant friction along the road (mu-split, mu-jump).
    grade_rad : float
        Road grade, positive uphill.
    record_every : int
        Keep every n-th step.
    x0 : array, optional
        Start state instead of the equilibrium one.
    steer_sw : float
        Steering-wheel angle (rad, positive left), held through the run.

    Returns
    -------
    VehicleResult

    Examples
    --------
    >>> from vehicle import simulate
    >>> res = simulate(brake_torque=[2000, 2000, 900, 900], v0=130 / 3.6)  # doctest: +SKIP
    >>> res.stop_time()                                                     # doctest: +SKIP
    """
    vp = vehicle if isinstance(vehicle, dict) else load_vehicle(vehicle)
    if isinstance(tyre, TyreParams):
        tp = tyre
    elif tyre in ("mf", "dugoff"):
        tp = default_tyre(tyre)
    else:       # a shipped set's name or a path, as a scenario's tyre.file
        tp = load_tyre(tyre_file(resolve_tyre(str(tyre))[1]))
    if not isinstance(vehicle, dict):
        check_vehicle_tyre(vp, tp, vehicle_path(vehicle))
    p = ch.pack_params(vp, tp, grade_rad=grade_rad)
    n_steps = int(round(t_end / dt))
    record_every = max(int(record_every), 1)
    tb = _torque_table(brake_torque, n_steps, dt, "brake_torque")
    if np.any(tb < 0):
        raise ValueError("brake_torque must be >= 0 (it always opposes rotation)")
    td = _torque_table(drive_torque, n_steps, dt, "drive_torque")
    if road is None:
        road_arr = np.zeros((1, 5))
        road_arr[0, 1:] = np.broadcast_to(np.asarray(mu, float), (4,))
    else:
        road_arr = np.array([[s, *np.broadcast_to(np.asarray(m, float), (4,))]
                             for s, m in sorted(road, key=lambda r: r[0])], float)
    x = ch.initial_state(p, float(v0)) if x0 is None else np.array(x0, float)
    if steer_sw:
        x[ch.STEER_SW] = steer_sw
    n_rec = n_steps // record_every + 1
    xs = np.zeros((n_rec, ch.N_STATES))
    outs = np.zeros((n_rec, 4, ch.N_OUT))
    n = _run(x, p, dt, n_steps, tb, td, road_arr, record_every, xs, outs)
    t = np.arange(n) * dt * record_every
    tb_hist = tb[np.minimum(np.arange(n) * record_every, tb.shape[0] - 1)]
    return VehicleResult(t, xs[:n], outs[:n], p, tb_hist,
                         {"vehicle": vp.get("name"), "tyre": tp.source, "tyre_model": tp.model,
                          "dt": dt, "v0": v0})
