"""Braking metrics against analytic constant-deceleration stops."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.metrics import mfdd_r13, stopping_distance, wheel_lock_intervals


def _stop(v0=36.0, a=9.0, delay=0.3, dt=1e-3):
    t = np.arange(0.0, delay + v0 / a + 0.5, dt)
    tb = np.clip(t - delay, 0.0, v0 / a)
    v = v0 - a * tb
    x = v0 * np.minimum(t, delay) + v0 * tb - 0.5 * a * tb**2
    return t, x, v


def test_mfdd_of_a_constant_deceleration_is_that_deceleration():
    t, x, v = _stop()
    assert mfdd_r13(t, x, v) == pytest.approx(9.0, rel=1e-4)


def test_mfdd_ignores_the_onset_delay_but_stopping_distance_counts_it():
    t, x, v = _stop(delay=0.3)
    assert mfdd_r13(t, x, v) == pytest.approx(9.0, rel=1e-4)
    sd = stopping_distance(t, x, v, t_start=0.0, v_stop=1e-9)
    assert sd == pytest.approx(36.0 * 0.3 + 36.0**2 / 18.0, rel=1e-5)


def test_mfdd_formula_units_25_92_is_twice_3_6_squared():
    # (vb^2 - ve^2)/(25.92 ds) with km/h equals (vb^2 - ve^2)/(2 ds) with m/s
    assert 25.92 == pytest.approx(2 * 3.6**2)


def test_wheel_lock_interval_finds_the_longest_locked_stretch():
    t = np.arange(0, 1, 0.001)
    slip = np.where((t > 0.2) & (t < 0.26), 0.9, 0.1)
    v = np.full_like(t, 20.0)
    assert wheel_lock_intervals(t, slip, v, v_min=3.0) == pytest.approx(0.06, abs=2e-3)
    assert wheel_lock_intervals(t, slip, np.full_like(t, 2.0), v_min=3.0) == 0.0


def _longest_lock_loop(t, slip, v, v_min, slip_lock=0.5):
    """The definition, sample by sample: from the first locked sample of a stretch to the
    first free one (or the last sample)."""
    longest, start = 0.0, None
    for i in range(len(t)):
        flag = abs(slip[i]) > slip_lock and v[i] > v_min
        if flag and start is None:
            start = t[i]
        elif not flag and start is not None:
            longest, start = max(longest, t[i] - start), None
    return longest if start is None else max(longest, t[-1] - start)


@pytest.mark.parametrize("seed", range(5))
def test_wheel_lock_interval_equals_the_sample_by_sample_definition(seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(5e-4, 2e-3, 3000))
    slip = np.repeat(rng.uniform(-1.0, 1.0, 300), 10)       # stretches of 10 samples
    v = np.linspace(30.0, 0.0, t.size)
    assert wheel_lock_intervals(t, slip, v, 3.0) == _longest_lock_loop(t, slip, v, 3.0)
    slip[-5:] = 0.9                                          # locked to the last sample
    assert wheel_lock_intervals(t, slip, v, -1.0) == _longest_lock_loop(t, slip, v, -1.0)


def test_path_length_is_x_on_a_straight_and_the_arc_on_a_circle():
    from scenarios.metrics import path_length

    x = np.linspace(0.0, 50.0, 501)
    assert np.allclose(path_length(x, np.zeros_like(x)), x, rtol=0, atol=1e-12)
    R, th = 100.0, np.linspace(0.0, 1.5, 3001)          # 150 m of a 100 m circle
    s = path_length(R * np.sin(th), R * (1.0 - np.cos(th)))
    # chords of 0.05 m fall short of the arc by (d theta)^2 / 24 relative
    assert s[-1] == pytest.approx(R * th[-1], rel=1e-6)
    assert R * np.sin(th[-1]) < 0.7 * s[-1]              # where x alone would be far off
