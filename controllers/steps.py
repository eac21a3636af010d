"""Pressure steps of one corner under the cascade and their figures of merit
(paper Section 4.3, Fig. 10-13)."""

from __future__ import annotations

import numpy as np

from actuator.corner import CornerResult, simulate_corner
from actuator.params import CornerParams, Design
from controllers.pid import CascadePID, PIDGains
from dehb_io import json_text, one_set

LEVELS_BAR = (20.0, 100.0, 150.0)
HOLD_WINDOW_S = 0.2
#: the designs ``dehb steps`` compares (paper Fig. 10-13: optimised black, Solution A red;
#: and the BLDC corner, actuator/motor.py, blue)
DESIGNS = ("optimised", "solution-a", "optimised-bldc")
COLOURS = {"optimised": "black", "solution-a": "red", "optimised-bldc": "tab:blue"}
STYLES = {20.0: ":", 100.0: "--", 150.0: "-"}


def step_response(design: Design, params: CornerParams, gains: PIDGains, level_bar: float,
                  t_end: float = 1.0, dt: float = 1e-4) -> CornerResult:
    """A pressure step to ``level_bar`` at ``t = 0`` from rest, pads off the disc."""
    level = level_bar * 1e5
    ctrl = CascadePID(design, params, gains, lambda t: level)
    return simulate_corner(design, params, ctrl, t_end, dt)


def _first(t, mask):
    k = np.flatnonzero(mask)
    return float(t[k[0]]) if k.size else float("nan")


def step_metrics(r: CornerResult, level_bar: float) -> dict:
    """Rise time (10-90 %), time to 90 %, contact time, overshoot, peak current and power,
    energy drawn until contact and until 90 %, holding power (mean electric power over the
    last 0.2 s) and the final pressure error."""
    L = level_bar * 1e5
    t10, t90 = _first(r.t, r.p >= 0.1 * L), _first(r.t, r.p >= 0.9 * L)
    t_c = _first(r.t, r.phase > 0.5)
    hold = r.t >= r.t[-1] - HOLD_WINDOW_S

    def e_at(t):
        return float(np.interp(t, r.t, r.E_el)) if np.isfinite(t) else float("nan")

    return {
        "rise_time_10_90_s": t90 - t10,
        "t_90_s": t90,
        "t_contact_s": t_c,
        "overshoot_pct": max(float(r.p.max()) / L - 1.0, 0.0) * 100.0,
        "peak_current_A": float(np.abs(r.I).max()),
        "peak_power_W": float(r.P_el.max()),
        "energy_phase_A_J": e_at(t_c),
        "energy_to_90pct_J": e_at(t90),
        "holding_power_W": float(r.P_el[hold].mean()),
        "final_error_pct": (float(r.p[hold].mean()) / L - 1.0) * 100.0,
    }


#: what pressure_steps and ``dehb steps --t-end / --dt`` accept [s]: a step response's length
#: and the corner's integration step
T_END_RANGE_S = (0.3, 10.0)
DT_RANGE_S = (1e-6, 1e-3)


def pressure_steps(params: CornerParams, gains_file, designs=DESIGNS, levels=LEVELS_BAR,
                   t_end: float = 1.0, dt: float = 1e-4) -> tuple[dict, dict]:
    """Every design's step to every level: ``({(design, level): CornerResult}, report)``,
    the report being the ``steps.json`` object (metrics per design and level, holding
    power at the highest level).  ``levels``: pressure steps [bar]; ``t_end``: the length of
    each step response [s], 0.3 .. 10; ``dt``: the corner's integration step [s], 1e-6 ..
    1e-3 (else :class:`~dehb_io.InputError`, as ``dehb steps --t-end / --dt``)."""
    from actuator.params import get_design
    from controllers.pid import load_pid_gains
    from dehb_io import require_number

    require_number(t_end, None, "t_end", *T_END_RANGE_S)
    require_number(dt, None, "dt", *DT_RANGE_S)

    results, report = {}, {"levels_bar": list(levels), "designs": {}}
    for name in designs:
        design = get_design(name)
        gains = load_pid_gains(design.name, gains_file)
        report["designs"][name] = {}
        for level in levels:
            r = step_response(design, params, gains, level, t_end, dt)
            results[(name, level)] = r
            report["designs"][name][f"{level:g}bar"] = step_metrics(r, level)
    top = f"{max(levels):g}bar"
    report[f"holding_power_{top}_W"] = {n: report["designs"][n][top]["holding_power_W"]
                                        for n in designs}
    return results, report


def step_figures(results: dict) -> dict:
    """Pressure, current, power and energy of every step (cf. Fig. 10-13) as matplotlib
    Figures (no pyplot), by file stem."""
    from matplotlib.figure import Figure

    panels = (("pressure", "pressure [bar]", lambda r: r.p / 1e5),
              ("current", "current [A]", lambda r: r.I),
              ("power", "electric power [W]", lambda r: r.P_el),
              ("energy", "energy drawn [J]", lambda r: r.E_el))
    figs = {}
    for fname, label, f in panels:
        fig = Figure(figsize=(7, 4))
        ax = fig.subplots()
        for (name, level), r in results.items():
            ax.plot(r.t, f(r), color=COLOURS.get(name), ls=STYLES.get(level, "-"), lw=1.2,
                    label=f"{name} {level:g} bar")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        ax.set_title(f"pressure steps: {label.split(' [')[0]} (optimised black, Solution A "
                     "red, optimised-bldc blue)")
        fig.tight_layout()
        figs[fname] = fig
    return figs


@one_set()   # the files of one call land together, or none of them
def write_steps(out_dir, results: dict, report: dict) -> list:
    """The figures of :func:`step_figures` as PNG and the report as ``steps.json``."""
    from pathlib import Path

    from dehb_io import atomic_savefig, atomic_write_text

    out = Path(out_dir)
    paths = [atomic_savefig(fig, out / f"{stem}.png") for stem, fig in
             step_figures(results).items()]
    paths.append(atomic_write_text(out / "steps.json", json_text(report, indent=1) + "\n"))
    return paths
