"""Fixtures shared by the controller tests."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def suv_car(tmp_path):
    """The car fitted with the SUV tyre (``vehicle/params/tyres/suv_pac2002.tir``, a file the
    ECUs were not tuned on), as ``bench/slip_abs_catalogue.py`` fits it: ``bev_midsize``
    without its measured rolling radius (0.336 m belongs to the Sedan tyre), so that radius
    and vertical stiffness come from the SUV file.  Returns ``(tyre_file, vehicle_file)``."""
    src = (ROOT / "vehicle" / "params" / "bev_midsize.yaml").read_text()
    car = tmp_path / "bev_on_its_tyre.yaml"
    car.write_text("".join(x for x in src.splitlines(keepends=True)
                           if not x.startswith("rolling_radius_m:")))
    return str(ROOT / "vehicle" / "params" / "tyres" / "suv_pac2002.tir"), str(car)


@pytest.fixture
def undamped_car(tmp_path):
    """``bev_midsize`` with its residual carcass damper taken out (``0``, the bottom of its
    range): the wheel then rings on its carcass at 12-27 Hz, damped only by the slip, as on
    a tyre whose data carry no residual damping.  Several ECU features exist for that
    ringing, and their tests show what each buys on this car as well as on the shipped one.
    ``undamped_car(keep_radius=False)`` also drops the Sedan tyre's rolling radius, as
    :func:`suv_car` does.  Returns the vehicle file's path."""
    def make(keep_radius=True):
        src = (ROOT / "vehicle" / "params" / "bev_midsize.yaml").read_text()
        assert "\ncarcass_damping_residual_long_s: " in src
        lines = []
        for x in src.splitlines(keepends=True):
            if x.startswith("carcass_damping_residual_long_s:"):
                x = "carcass_damping_residual_long_s: 0.0\n"
            if keep_radius or not x.startswith("rolling_radius_m:"):
                lines.append(x)
        car = tmp_path / f"bev_undamped_{int(keep_radius)}.yaml"
        car.write_text("".join(lines))
        return str(car)
    return make
