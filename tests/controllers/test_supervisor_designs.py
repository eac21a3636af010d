"""The fault supervisor on an actuator other than the one its thresholds were set on.

A design with a heavy rotor reflected to the master cylinder (``heavy_rotor.yaml``, a
co-design candidate: m_b 16.7 t against optimised's 3.8 t) barely moves while its current
rings at contact.  The stall test (motor force beyond the static band while the MC stands
"still") must allow what a healthy MC of that mass carries while it stays inside the
still band, 2 m_b v_stall / T, and still name a real stuck actuator fast.
"""

from pathlib import Path

import pytest

from scenarios import scenario_from_dict, simulate
from scenarios.schema import SCENARIO_DIR

HERE = Path(__file__).parent
FAULT_BASE = str(SCENARIO_DIR / "faults" / "full_stop_100.yaml")   # the fault catalogue's


def _stop(base: str, faults=(), design="heavy_rotor"):
    return simulate(scenario_from_dict({
        "base": base, "faults": list(faults), "outputs": {"plots": False},
        "actuator": {"design": str(HERE / f"{design}.yaml"),
                     "gains": str(HERE / f"{design}.gains.yaml")}})).summary(
        utilisation=False)


@pytest.mark.parametrize("base", ["emergency_130", "low_mu_80", FAULT_BASE])
def test_heavy_rotor_design_raises_no_false_alarm_and_stops(base):
    s = _stop(base)
    assert s["faults"] == [] and s["stopped"]


@pytest.mark.parametrize("corner", ["FL", "RL"])
def test_heavy_rotor_stuck_actuator_is_still_named_within_50_ms(corner):
    # as the fault catalogue injects it: at the start of the demand of its 100 km/h stop
    s = _stop(FAULT_BASE, [{"corner": corner, "kind": "actuator_stuck", "t_s": 0.1}])
    (f,) = s["faults"]
    assert f["detected_kind"] == "actuator_stuck"
    assert f["detected_after_s"] <= 0.050          # issue 13's detection bound


def test_an_mc_ringing_about_standstill_is_not_named_stuck():
    # ringing_rotor.yaml: after an ABS dump on packed snow its position loop swings the
    # motor force +-2.8 kN, beyond the stall margin both ways, while the MC stays "still";
    # counted together, the push and the pull cycles named both front corners stuck
    s = _stop("low_mu_80", design="ringing_rotor")
    assert s["faults"] == [] and s["stopped"]


@pytest.mark.parametrize("corner", ["FL", "RR"])
def test_ringing_rotor_stuck_actuator_is_still_named_within_50_ms(corner):
    s = _stop(FAULT_BASE, [{"corner": corner, "kind": "actuator_stuck", "t_s": 0.1}],
              design="ringing_rotor")
    (f,) = s["faults"]
    assert f["detected_kind"] == "actuator_stuck" and f["detected_after_s"] <= 0.050
