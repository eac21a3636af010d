"""The Python API refuses what its commands refuse: one InputError naming the argument,
before any work (an audit found IndexError, ZeroDivisionError, numpy's errors from deep
inside, and runs that went ahead on a generation count of 0)."""

from __future__ import annotations

import pytest

from actuator.params import get_design, load_corner_params
from dehb_io import InputError

PARAMS = load_corner_params()


def _fade(**kw):
    from scenarios.fade import fade_series
    from scenarios.schema import load_scenario

    return fade_series(load_scenario("fade_ams_100"), **kw)


def _tune(**kw):
    from controllers.tuning import tune_report

    return tune_report(("optimised",), PARAMS, **kw)


def _crosscheck(**kw):
    from actuator.crosscheck import crosscheck_report

    return crosscheck_report(get_design("optimised"), PARAMS, **kw)


def _steps(**kw):
    from controllers.pid import PID_FILE
    from controllers.steps import pressure_steps

    return pressure_steps(PARAMS, PID_FILE, **kw)


def _sensitivity(tmp, **kw):
    from actuator.sensitivity import write_sensitivity

    return write_sensitivity(get_design("optimised"), PARAMS, tmp, **kw)


def _ga(**kw):
    from actuator.optimise import run_ga

    return run_ga(PARAMS, kw.pop("seed", 1), **kw)


def _de(**kw):
    from actuator.optimise import run_de

    return run_de(PARAMS, kw.pop("seed", 1), **kw)


def _codesign(**kw):
    from scenarios.codesign import run_codesign

    return run_codesign(PARAMS, 1, kw.pop("seed"))


def _catalogue(tmp, **kw):
    from scenarios.abs_catalogue import run_catalogue

    return run_catalogue(tmp / "cat", **kw)


@pytest.mark.parametrize("call, kwargs, key", [
    (_fade, {"n_stops": 0}, "n_stops"),
    (_fade, {"n_stops": 2.5}, "n_stops"),
    (_fade, {"n_stops": 1, "reaccel_mps2": -1.0}, "reaccel_mps2"),
    (_fade, {"n_stops": 1, "reaccel_mps2": 0.0}, "reaccel_mps2"),
    (_tune, {"cycle": 0.0}, "cycle"),
    (_crosscheck, {"hold_s": -1.0}, "hold_s"),
    (_crosscheck, {"hold_s": float("nan")}, "hold_s"),
    (_steps, {"dt": 0.0}, "dt"),
    (_steps, {"t_end": 100.0}, "t_end"),
    (_ga, {"generations": 0}, "generations"),
    (_ga, {"p_mutation": 2.0}, "p_mutation"),
    (_ga, {"seed": -1}, "seed"),
    (_de, {"maxiter": 0}, "maxiter"),
    (_codesign, {"seed": -1}, "seed"),
])
def test_an_argument_out_of_its_range_is_one_input_error_naming_it(call, kwargs, key):
    with pytest.raises(InputError) as exc:
        call(**kwargs)
    assert exc.value.key == key and exc.value.source is None


@pytest.mark.parametrize("call, kwargs, key", [
    (_sensitivity, {"n": 1}, "n"),
    (_catalogue, {"subset": "bogus"}, "subset"),
    (_catalogue, {"abs_type": "fuzzy"}, "abs_type"),
    (_catalogue, {"workers": 0}, "--workers"),
])
def test_an_out_of_range_argument_writes_nothing(tmp_path, call, kwargs, key):
    out = tmp_path / "o"
    with pytest.raises(InputError) as exc:
        call(out, **kwargs)
    assert exc.value.key == key
    assert not out.exists()


def test_sizing_report_takes_a_name_and_holds_a_python_design_to_the_files_ranges():
    # a Design built in Python skipped the ranges a design file is held to: a negative
    # bore gave a report of numbers; a name raised TypeError deep inside
    import dataclasses

    from actuator.sizing_report import sizing_report

    assert sizing_report("optimised", PARAMS) == sizing_report(get_design("optimised"), PARAMS)
    bad = dataclasses.replace(get_design("optimised"), d_mc=-0.01)
    with pytest.raises(InputError) as exc:
        sizing_report(bad, PARAMS)
    assert exc.value.key == "d_mc_mm" and "below the minimum" in exc.value.message
    with pytest.raises(InputError, match="expected a Design"):
        sizing_report(None, PARAMS)
