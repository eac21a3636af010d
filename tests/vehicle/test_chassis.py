"""Physical claims of the 14-DoF car (Sedan PAC2002 tyre, bev_midsize parameter set)."""

import numpy as np
import pytest
from numba import njit

from tests.vehicle.conftest import LOCKING, NON_LOCKING, V130
from vehicle import chassis as ch
from vehicle import simulate
from vehicle.demo import sliding_deceleration


def test_static_loads_sum_to_weight_and_split_by_cog(bev, params):
    out = np.zeros((4, ch.N_OUT))
    x = ch.initial_state(params, 0.0)
    dx = np.zeros(ch.N_STATES)
    ch.chassis_rhs(x, np.zeros(4), np.zeros(4), np.ones(4), np.zeros(4), params, dx, out)
    fz = out[:, ch.OUT_FZ]
    m, g = bev["mass_kg"], bev["gravity_m_s2"]
    assert fz.sum() == pytest.approx(m * g, rel=1e-12)
    assert (fz[0] + fz[1]) / fz.sum() == pytest.approx(bev["front_axle_load_fraction"], rel=1e-12)
    assert fz[0] == fz[1] and fz[2] == fz[3]
    # and it is an equilibrium: no acceleration anywhere
    assert np.abs(dx[:ch.W_TYRE]).max() < 1e-9


def test_car_at_rest_stays_at_rest_to_round_off(bev, sedan_tir):
    res = simulate(bev, sedan_tir, v0=0.0, t_end=1.0)
    assert np.abs(res.x[-1, :ch.W_TYRE]).max() < 1e-12


def test_steady_braking_moves_m_a_h_over_L_to_the_front_axle_within_2_percent(
        bev, params, stop_non_locking):
    res = stop_non_locking
    # 1.5-3.0 s: pitch transient over, speed still > 10 m/s
    sel = (res.t > 1.5) & (res.t < 3.0)
    fz_front = res.Fz[sel][:, :2].sum(axis=1)
    static_front = bev["front_axle_load_fraction"] * bev["mass_kg"] * bev["gravity_m_s2"]
    # deceleration made by the tyres (drag acts at the CoG and moves no load)
    a_tyre = -res.Fx[sel].sum(axis=1) / bev["mass_kg"]
    expected = bev["mass_kg"] * a_tyre * bev["cog_height_m"] / bev["wheelbase_m"]
    np.testing.assert_allclose(fz_front - static_front, expected, rtol=0.02)


def test_symmetric_braking_on_uniform_friction_keeps_yaw_and_side_slip_zero(stop_non_locking):
    res = stop_non_locking
    assert np.abs(res.yaw_rate).max() < 1e-12
    assert np.abs(res.vy).max() < 1e-12
    assert np.abs(res.roll).max() < 1e-12


def test_mu_split_stop_yaws_toward_the_high_friction_side(bev, sedan_tir):
    # left wheels on mu 1, right wheels on 0.3: the left brakes harder -> yaw left (+z)
    res = simulate(bev, sedan_tir, brake_torque=NON_LOCKING, v0=V130, t_end=1.0,
                   road=[(-10.0, [1.0, 0.3, 1.0, 0.3])])
    assert res.yaw_rate[-1] > 0.05 and res.yaw[-1] > 0.0
    mirrored = simulate(bev, sedan_tir, brake_torque=NON_LOCKING, v0=V130, t_end=1.0,
                        road=[(-10.0, [0.3, 1.0, 0.3, 1.0])])
    assert mirrored.yaw[-1] == pytest.approx(-res.yaw[-1], rel=1e-9)


def test_mu_jump_changes_deceleration_where_the_road_changes(bev, sedan_tir):
    res = simulate(bev, sedan_tir, brake_torque=[600.0, 600.0, 300.0, 300.0], v0=25.0,
                   t_end=3.0, road=[(-10.0, [1.0] * 4), (30.0, [0.2] * 4)])
    # 600 N m / 0.336 m = 1.8 kN per front wheel: fine on mu 1, more than 0.2 x ~6 kN
    # can carry, so the front wheels lock once they cross 30 m
    before = res.locked[res.distance < 25.0].any()
    after = res.locked[res.distance > 35.0][:, :2].all(axis=1).any()
    assert not before and after
    dec = -res.ax
    assert dec[res.distance < 25.0][100:].mean() > 2.0 > dec[res.distance > 40.0].mean()


@pytest.mark.parametrize("case", ["stop_non_locking", "stop_locking"])
def test_energy_lost_in_a_stop_equals_work_of_tyres_brakes_drag_and_rolling_within_1_percent(
        request, case):
    res = request.getfixturevalue(case)
    e = res.energy()
    work = res.work()
    lost = e[0] - e[-1]
    accounted = -sum(w[-1] for w in work.values())
    assert lost > 0.99 * e[0]                      # the car really stopped
    assert accounted == pytest.approx(lost, rel=0.01)
    # the bookkeeping is tighter than the claim: RK4 truncation only
    assert abs(accounted - lost) < 1e-5 * e[0]
    assert work["brake"][-1] < 0 and work["drag"][-1] < 0 and work["rolling"][-1] < 0


@pytest.mark.parametrize("case", ["stop_non_locking", "stop_locking"])
def test_car_stops_and_stays_stopped(request, case):
    res = request.getfixturevalue(case)
    t_stop = res.stop_time()
    assert t_stop < 5.0
    # the body pitch / tyre-carcass rock-back (~1.4 Hz, damping ratio ~0.3) has died
    # out two seconds after the stop
    late = res.t > t_stop + 2.0
    assert late.sum() > 1000
    assert np.abs(res.vx[late]).max() < 1e-3            # m/s
    assert np.ptp(res.distance[late]) < 1e-3            # m: no creep
    assert np.all(res.omega[late] == 0.0)               # wheels held exactly locked
    assert res.omega.min() >= 0.0                       # never spun backwards
    for i in range(4):                                  # locks once, no lock/unlock chatter
        assert np.count_nonzero(np.diff(res.locked[:, i].astype(int))) == 1
    assert res.distance[-1] > res.distance[res.t <= t_stop][-1] - 0.10  # rock-back < 10 cm


def test_non_locking_torque_keeps_wheels_rolling_until_standstill(stop_non_locking):
    res = stop_non_locking
    moving = res.vx > 1.0
    assert not res.locked[moving].any()
    # the braking peak of this tyre is near kappa -0.14 (dehb tyre ... --fz 4850): the
    # torque step overshoots to ~-0.13 before the load transfer builds, then ~-0.04
    assert res.kappa[moving].min() > -0.135
    assert res.kappa[moving & (res.t > 1.0)].min() > -0.06


def test_locked_wheels_decelerate_at_sliding_friction_times_g_within_5_percent(stop_locking):
    res = stop_locking
    v0 = res.vx[0]
    assert res.locked[res.vx < 0.9 * v0].all()
    a = res.mean_deceleration(0.8 * v0, 0.1 * v0)
    assert a == pytest.approx(sliding_deceleration(res), rel=0.05)


def test_drive_torque_accelerates_and_its_work_closes_the_energy_balance(bev, sedan_tir):
    res = simulate(bev, sedan_tir, drive_torque=[0.0, 0.0, 400.0, 400.0], v0=10.0, t_end=2.0,
                   grade_rad=0.03)
    work = res.work()
    e = res.energy()
    assert res.vx[-1] > 11.0 and work["drive"][-1] > 0 and work["grade"][-1] < 0
    assert e[-1] - e[0] == pytest.approx(sum(w[-1] for w in work.values()),
                                         abs=1e-5 * e[0])


def test_braked_car_holds_on_a_10_percent_grade_without_creeping(bev, sedan_tir):
    res = simulate(bev, sedan_tir, brake_torque=1000.0, v0=0.0, t_end=4.0, grade_rad=0.1)
    late = res.t > 2.0
    # it settles back onto the carcass springs by a few mm, then does not move
    assert -0.02 < res.distance[-1] < 0.0
    assert np.ptp(res.distance[late]) < 1e-5 and np.all(res.omega == 0.0)


def test_dugoff_tyre_is_selectable_and_stops_the_car(bev):
    res = simulate(bev, "dugoff", brake_torque=NON_LOCKING, v0=V130, t_end=7.0,
                   record_every=10)
    assert res.info["tyre_model"] == "dugoff"
    assert res.stop_time() < 6.0 and abs(res.vx[-1]) < 1e-3


@njit(cache=True)
def _closed_loop(x, p, dt, n, out_hist):
    # the pattern the closed-loop issue uses: its own njit loop around vehicle_step
    work = np.zeros((ch.N_WORK_ROWS, ch.N_STATES))
    out = np.zeros((4, ch.N_OUT))
    tb = np.zeros(4)
    td = np.zeros(4)
    mu = np.ones(4)
    for k in range(n):
        for i in range(4):
            # crude slip controller: release when slip beyond -0.1
            tb[i] = 3000.0 if out[i, ch.OUT_KAPPA] > -0.1 else 0.0
        ch.vehicle_step(x, tb, td, mu, p, dt, work, out)
        out_hist[k] = out[0, ch.OUT_FX]


def test_vehicle_step_runs_inside_another_njit_loop(params):
    x = ch.initial_state(params, 20.0)
    hist = np.zeros(2000)
    _closed_loop(x, params, 5e-4, 2000, hist)
    assert x[ch.VX] < 20.0 and np.all(np.isfinite(x))
    assert hist.min() < -3000.0


def _rk4_amplification(z):
    return abs(1.0 + z + z**2 / 2.0 + z**3 / 6.0 + z**4 / 24.0)


def _jacobian_eigenvalues(x, tb, fric, p):
    # central differences on the dynamic states (the W_* work integrals feed nothing back)
    n = ch.W_TYRE
    out = np.zeros((4, ch.N_OUT))
    one, zero = np.ones(4), np.zeros(4)
    jac = np.zeros((n, n))
    fp, fm = np.zeros(ch.N_STATES), np.zeros(ch.N_STATES)
    for j in range(n):
        h = 1e-7 * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        ch.chassis_rhs(xp, tb, zero, one, fric, p, fp, out)
        ch.chassis_rhs(xm, tb, zero, one, fric, p, fm, out)
        jac[:, j] = (fp[:n] - fm[:n]) / (2.0 * h)
    return np.linalg.eigvals(jac)


@pytest.mark.parametrize("case", ["stop_non_locking", "stop_locking"])
def test_every_decaying_mode_of_the_stop_is_rk4_stable_at_1_ms(request, params, case):
    # the module docstring's stability argument, checked on the Jacobian of chassis_rhs
    # every 50 ms along the stop (growing modes, a wheel past the tyre peak, are physics)
    res = request.getfixturevalue(case)
    tb = np.array(res.brake_torque[0], float)
    fastest = 0.0
    for k in range(0, res.t.size, 100):
        x = res.x[k]
        om = x[ch.OMEGA:ch.OMEGA + 4]
        fric = np.where(res.locked[k], -1.0, np.where(np.abs(om) > 1.0, 1.0, 0.0))
        ev = _jacobian_eigenvalues(x, tb, fric, params)
        decaying = ev[ev.real < -1e-6]
        fastest = max(fastest, np.abs(decaying).max())
        assert max(_rk4_amplification(e * 1e-3) for e in decaying) < 1.0
    assert fastest * 1e-3 < 1.0          # far inside RK4's limit of ~2.8


@pytest.mark.parametrize("torque", [NON_LOCKING, [4000.0, 4000.0, 2500.0, 2500.0]])
def test_halving_the_1_ms_step_changes_the_130_kmh_stop_distance_by_under_half_a_percent(
        bev, sedan_tir, torque):
    dist = {}
    for dt in (1e-3, 5e-4):
        res = simulate(bev, sedan_tir, brake_torque=torque, v0=V130, t_end=6.0, dt=dt)
        t_stop = res.stop_time()
        assert t_stop < 5.0
        dist[dt] = res.distance[res.t <= t_stop][-1]
    assert dist[1e-3] == pytest.approx(dist[5e-4], rel=0.005)


def _axle_cornering_stiffness(p, fz):
    """N/rad of one axle at the wheel load ``fz`` (central difference of the MF at zero
    slip; the linear tyre of the bicycle model)."""
    from vehicle.tyre import tyre_forces

    a = 1e-4
    up = tyre_forces(0.0, a, fz, 1.0, p[ch.P_TYRE:], False, 1.0)[1]
    dn = tyre_forces(0.0, -a, fz, 1.0, p[ch.P_TYRE:], False, 1.0)[1]
    return -2.0 * (up - dn) / (2.0 * a)


def _steady_turn(bev, tyre, params, v, radius, sign=1.0):
    """Steer at the linear bicycle model's angle for (v, radius) and hold it; a rear drive
    torque balances rolling resistance and drag."""
    from vehicle import simulate

    g, L = bev["gravity_m_s2"], bev["wheelbase_m"]
    fz = params[ch.P_KT] * params[ch.P_DT0:ch.P_DT0 + 4]
    k_us = 2 * fz[0] / _axle_cornering_stiffness(params, fz[0]) \
        - 2 * fz[2] / _axle_cornering_stiffness(params, fz[2])       # rad per g
    delta = L / radius + k_us * v * v / radius / g      # Gillespie (1992) eq. 6-15
    td = (bev["rolling_resistance_coefficient"] * bev["mass_kg"] * g
          + params[ch.P_HALF_RHO_CDA] * v * v) * params[ch.P_RW] / 2
    return simulate(bev, tyre, v0=v, t_end=8.0, dt=1e-3, drive_torque=[0, 0, td, td],
                    steer_sw=sign * delta * bev["steering_ratio"])


@pytest.mark.parametrize("v, radius", [(10.0, 40.0), (15.0, 100.0)])
def test_steady_turn_at_the_bicycle_model_steer_angle_follows_the_radius_within_3_percent(
        bev, sedan_tir, params, v, radius):
    # lateral acceleration 0.23-0.25 g: the linear range of the tyre; the rest is load
    # transfer, Ackermann and the drive force's share of the friction
    res = _steady_turn(bev, sedan_tir, params, v, radius)
    late = res.t > 5.0
    speed = np.hypot(res.vx, res.vy)[late]
    r = res.yaw_rate[late]
    np.testing.assert_allclose(speed / r, radius, rtol=0.03)
    np.testing.assert_allclose(speed * r, speed**2 / radius, rtol=0.03)   # a_y = v^2 / R


def test_steering_right_mirrors_steering_left_and_the_turn_keeps_its_energy_balance(
        bev, sedan_tir, params):
    left = _steady_turn(bev, sedan_tir, params, 15.0, 100.0)
    right = _steady_turn(bev, sedan_tir, params, 15.0, 100.0, sign=-1.0)
    np.testing.assert_allclose(right.yaw_rate, -left.yaw_rate, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(right.vx, left.vx, rtol=1e-9)
    e = left.energy()
    work = left.work()
    assert e[-1] - e[0] == pytest.approx(sum(w[-1] for w in work.values()), abs=1e-5 * e[0])


def test_radius_and_vertical_stiffness_come_from_the_tyre_unless_the_vehicle_file_gives_them(
        bev, sedan_tir):
    own = {k: v for k, v in bev.items() if k not in ch.VEHICLE_OPTIONAL_KEYS}
    p = ch.pack_params(own, sedan_tir)
    c = sedan_tir.coeffs
    assert p[ch.P_KT] == c["VERTICAL_STIFFNESS"]
    # the effective rolling radius of a radial tyre lies between the loaded radius and
    # a third of the deflection below the free radius (Pacejka 2012, sec. 7.2.2)
    defl = bev["mass_kg"] * bev["gravity_m_s2"] / 4 / c["VERTICAL_STIFFNESS"]
    assert c["UNLOADED_RADIUS"] - defl < p[ch.P_RW] < c["UNLOADED_RADIUS"] - defl / 3
    # the vehicle file's value, where it gives one, wins
    assert ch.pack_params(bev, sedan_tir)[ch.P_RW] == bev["rolling_radius_m"]


def test_lmuv_lowers_locked_wheel_friction_more_at_high_speed_in_the_open_loop(bev, sedan_tir):
    # the open-loop car applies LMUV inside its tyre kernel, as the closed loop does: the
    # locked-wheel force at a given speed is the MF's at kappa = -1 with the friction
    # divided by 1 + LMUV V / V0 (V0 = LONGVL 16.6 m/s)
    from vehicle.tir import with_scaling
    from vehicle.tyre import pack_tyre, tyre_forces

    locking = [4000.0, 4000.0, 2500.0, 2500.0]
    res = simulate(bev, with_scaling(sedan_tir, LMUV=0.15), brake_torque=locking, v0=V130,
                   t_end=6.0)
    tp = pack_tyre(sedan_tir)
    for v in (100 / 3.6, 30 / 3.6):
        i = int(np.argmin(np.abs(res.vx - v)))
        assert res.locked[i].all()
        mu = 1.0 / (1.0 + 0.15 * res.vx[i] / 16.6)
        expect = sum(tyre_forces(-1.0, 0.0, res.Fz[i, j], mu, tp, j % 2 == 1)[0]
                     for j in range(4))
        # forces are recorded at the start of the step that ends at sample i
        assert res.Fx[i].sum() == pytest.approx(expect, rel=5e-3)


def test_understeer_gradient_is_the_bicycle_models_from_the_tir_cornering_stiffness(bev, params):
    # K = (m / L) (b / C_f - a / C_r), the axle stiffnesses from MF 5.2's
    # Ky = PKY1 Fz0 sin(2 atan(Fz / (PKY2 Fz0))) LKY at the static wheel loads, by hand
    from vehicle import tyre as ty

    tp = params[ch.P_TYRE:ch.P_TYRE + ty.N_TYRE]
    m, g, L = bev["mass_kg"], bev["gravity_m_s2"], bev["wheelbase_m"]
    f = bev["front_axle_load_fraction"]
    a, b = (1.0 - f) * L, f * L
    fz0 = tp[ty.T_FNOMIN] * tp[ty.T_LFZO]

    def ky(fz):
        return abs(tp[ty.T_PKY1] * fz0 * np.sin(2.0 * np.arctan(fz / (tp[ty.T_PKY2] * fz0)))
                   * tp[ty.T_LKY])

    fz_f = params[ch.P_F0S] + params[ch.P_MU] * g
    fz_r = params[ch.P_F0S + 2] + params[ch.P_MU + 2] * g
    k_hand = m / L * (b / (2 * ky(fz_f)) - a / (2 * ky(fz_r)))
    # the kernel's slope at zero slip differs from Ky by the file's small horizontal shift
    assert ch.understeer_gradient(params) == pytest.approx(k_hand, rel=0.01)
    assert abs(k_hand) > 1e-5            # not a neutral-steer 0 that any code would match


def _ringing(bev, sedan_tir, damping_s, v0=10.0):
    """The front-left wheel's free spin on its carcass at ``v0`` after a 0.005 slip
    deflection of every carcass: (decay rate 1/s, period s, hand decay rate, hand period)."""
    import math

    from vehicle import tyre as ty

    v = dict(bev, carcass_damping_residual_long_s=damping_s)
    p = ch.pack_params(v, sedan_tir)
    x0 = ch.initial_state(p, v0)
    x0[ch.KAPPA:ch.KAPPA + 4] = -0.005
    res = simulate(v, sedan_tir, v0=v0, t_end=0.8, x0=x0)
    sel = (res.t > 0.05) & (res.t < 0.7)
    s = res.omega[:, 0] * p[ch.P_RW] - res.vx          # wheel against car, m/s
    s = (s - np.convolve(s, np.ones(201) / 201, mode="same"))[sel]
    t = res.t[sel]
    crest = np.flatnonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]) & (s[1:-1] > 0.0)) + 1
    crest = crest[s[crest] > 0.02 * s[crest].max()]
    assert crest.size >= 4
    decay = -np.polyfit(t[crest], np.log(s[crest]), 1)[0]
    period = float(np.diff(t[crest]).mean())
    # the linear wheel on its carcass (chassis docstring): tau s^2 + (1 + b d) s + b = 0,
    # tau = sigma / V, b = R^2 Kx / (I_w V); decay V / (2 sigma) + d R^2 Kx / (2 I_w sigma)
    fz = float(res.Fz[sel][:, 0].mean())
    sigma, _ = ty.relaxation_lengths(fz, ty.pack_tyre(sedan_tir), p[ch.P_SIGMA_MIN])
    c = sedan_tir.coeffs                      # Kx by hand (PAC2002, vehicle/tyre.py)
    dfz = (fz - c["FNOMIN"] * c["LFZO"]) / (c["FNOMIN"] * c["LFZO"])
    kx = fz * (c["PKX1"] + c["PKX2"] * dfz) * math.exp(c["PKX3"] * dfz) * c["LKX"]
    r, iw, vm = p[ch.P_RW], p[ch.P_IW], float(res.vx[sel].mean())
    hand = vm / (2 * sigma) + damping_s * r * r * kx / (2 * iw * sigma)
    wn = math.sqrt(r * r * kx / (iw * sigma))
    return decay, period, hand, 2 * math.pi / math.sqrt(wn * wn - hand * hand)


def test_residual_carcass_damping_adds_d_kx_r2_over_2_iw_sigma_to_the_spin_mode_decay(
        bev, sedan_tir):
    # without it the slip alone damps the wheel on its carcass, V / (2 sigma): ~4 1/s at
    # 10 m/s on the Sedan file's own relaxation length (~1.2 m), damping ratio ~0.04
    decay0, period0, hand0, hperiod0 = _ringing(bev, sedan_tir, 0.0)
    assert decay0 == pytest.approx(hand0, rel=0.10)
    assert period0 == pytest.approx(hperiod0, rel=0.03)
    # MF-Swift's DAMP_RESIDUAL of the public MF 6.x sets, 0.002 s: about 4 times faster
    decay, period, hand, hperiod = _ringing(bev, sedan_tir, 0.002)
    assert decay == pytest.approx(hand, rel=0.05)
    assert period == pytest.approx(hperiod, rel=0.03)
    assert decay > 3.0 * decay0


def test_residual_carcass_damping_keeps_the_energy_balance_and_is_off_when_left_out(
        bev, sedan_tir, stop_locking):
    v = dict(bev, carcass_damping_residual_long_s=0.002)
    res = simulate(v, sedan_tir, brake_torque=LOCKING, v0=V130, t_end=7.5)
    e = res.energy()
    lost = e[0] - e[-1]
    accounted = -sum(w[-1] for w in res.work().values())
    assert lost > 0.99 * e[0]
    assert abs(accounted - lost) < 1e-5 * e[0]
    # a sliding patch carries friction, not a growing carcass deflection: the damper must
    # not hold a locking wheel at its peak force (a damper on the relaxed slip's rate
    # did: the locked stop from 30 km/h 4.5 % shorter)
    slow = [simulate(dict(bev, carcass_damping_residual_long_s=d), sedan_tir,
                     brake_torque=LOCKING, v0=30 / 3.6, t_end=3.0) for d in (0.0, 0.002)]
    assert slow[0].locked[slow[0].vx < 7.0].all() and slow[1].locked[slow[1].vx < 7.0].all()
    assert slow[1].distance[-1] == pytest.approx(slow[0].distance[-1], rel=0.01)
    # the shipped car carries MF-Swift's public 0.002 s; a vehicle file that leaves the key
    # out gets 0, bit for bit as one that writes 0.0
    assert bev["carcass_damping_residual_long_s"] == 0.002
    np.testing.assert_array_equal(res.vx, stop_locking.vx)
    left_out = {k: x for k, x in bev.items() if k != "carcass_damping_residual_long_s"}
    runs = [simulate(car, sedan_tir, brake_torque=LOCKING, v0=30 / 3.6, t_end=3.0)
            for car in (left_out, dict(bev, carcass_damping_residual_long_s=0.0))]
    np.testing.assert_array_equal(runs[0].vx, runs[1].vx)
    np.testing.assert_array_equal(runs[0].vx, slow[0].vx)


def test_the_distance_run_is_the_path_not_earth_x(stop_locking):
    from vehicle.demo import summarise
    from vehicle.sim import VehicleResult

    res = stop_locking
    run = res.t <= res.stop_time()
    # a straight stop: the chords add up to earth x, to rounding
    assert np.allclose(res.path[run], res.distance[run] - res.distance[0], rtol=0, atol=1e-9)
    assert summarise(res)["stopping_distance_m"] == pytest.approx(
        res.distance[run][-1] - res.distance[0], abs=1e-3)
    # a quarter circle of radius 20 m: the arc (31.42 m), where earth x reads 20 m
    th = np.linspace(0.0, np.pi / 2, 2001)
    x = np.zeros((th.size, ch.N_STATES))
    x[:, ch.POS_X], x[:, ch.POS_Y] = 20.0 * np.sin(th), 20.0 * (1.0 - np.cos(th))
    arc = VehicleResult(th, x, np.zeros((th.size, 4, ch.N_OUT)), res.p, res.brake_torque)
    assert arc.path[-1] == pytest.approx(10.0 * np.pi, rel=1e-6)
    assert arc.distance[-1] == pytest.approx(20.0)


def test_a_slowly_turning_braked_wheel_is_stepped_with_its_brake_torque(params):
    # 2 m/s, the front-left wheel braked at 2300 N m (1931 rad/s^2 with the rolling
    # resistance), turning at 1.6 m/s (kinematic slip 0.2) with its tyre at slip 0.045,
    # whose force spins it up at 1323 rad/s^2: ~8 ms from standing still.  One 1 ms step
    # (the closed loop's) must give the wheel and its relaxed slip what ten 0.1 ms steps
    # give.  The far-from-lock test used to add the tyre's spin-up to the brake's instead
    # of setting them against each other (2 dt (1323 + 1931) = 6.5 rad/s > 4.76), so this
    # wheel took the stages without its brake torque and the projection after them: the
    # stages spun it up by ~1.3 rad/s, and its relaxed slip grew by a fifth of what it
    # should (the slip ECU's stops below ~2 m/s)
    def state():
        x = ch.initial_state(params, 2.0)
        x[ch.OMEGA] = 1.6 / params[ch.P_RW]
        x[ch.KAPPA] = -0.045
        return x

    tb = np.array([2300.0, 0.0, 0.0, 0.0])
    zero, one = np.zeros(4), np.ones(4)
    work = np.zeros((ch.N_WORK_ROWS, ch.N_STATES))
    out = np.zeros((4, ch.N_OUT))
    coarse = state()
    ch.vehicle_step(coarse, tb, zero, one, params, 1e-3, work, out)
    assert out[0, ch.OUT_LOCKED] == 0.0
    fine = state()
    for _ in range(10):
        ch.vehicle_step(fine, tb, zero, one, params, 1e-4, work, out)
    d_kappa = fine[ch.KAPPA] - state()[ch.KAPPA]
    assert d_kappa < -1e-4                                    # the slip grows
    assert coarse[ch.KAPPA] - fine[ch.KAPPA] == pytest.approx(0.0, abs=0.02 * abs(d_kappa))
    assert coarse[ch.OMEGA] == pytest.approx(fine[ch.OMEGA], abs=0.01)
