"""One-at-a-time sensitivity of the sizing framework (the paper's Section 3.2, Fig. 3-5).

Each design variable of Table 1 is swept across its whole Table 1 range while the others
stay at a base design (Table 2a by default); every sweep is one vectorised call of
:func:`actuator.sizing.size`.  The outputs are those of Fig. 3-5: time to contact,
maximum motor torque, maximum current and peak electric power.

Examples
--------
>>> from actuator.params import get_design, load_corner_params
>>> sw = sweep(get_design("optimised"), load_corner_params(), "d_mc", n=5)
>>> sw.values.shape, sorted(sw.outputs)[:2]
((5,), ['I_max_A', 'P_el_W'])
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from actuator.params import BOUNDS, DESIGN_VARIABLES, CornerParams, Design
from actuator.sizing import size
from dehb_io import atomic_savefig, atomic_write_text, one_set

#: outputs of Fig. 3-5, panel order (a)-(d): key -> label
OUTPUTS: dict[str, str] = {
    "t_cont_s": "time to contact t_cont [s]",
    "T_c_Nm": "maximum torque T_c [N m]",
    "I_max_A": "maximum current I_max [A]",
    "P_el_W": "electric power P_el,g [W]",
}

#: design variable -> (label, unit in files and plots, factor from SI)
VARIABLE_UNITS: dict[str, tuple[str, str, float]] = {
    "d_mc": ("master-cylinder diameter d_mc", "mm", 1e3),
    "l_s": ("ball-screw lead l_s", "mm", 1e3),
    "tau_g": ("gear ratio tau_g", "-", 1.0),
    "D_rot": ("rotor diameter D_rot", "mm", 1e3),
    "L_rot": ("rotor length L_rot", "mm", 1e3),
    "n_coils": ("number of coils n_coils", "-", 1.0),
}


@dataclass(frozen=True)
class Sweep:
    """One variable swept over its Table 1 range: ``values`` (SI) and the outputs at each
    (arrays, ``inf`` where the framework finds the design infeasible); ``base`` is the base
    design's value of the variable."""

    variable: str
    values: np.ndarray
    base: float
    outputs: dict[str, np.ndarray]


def sweep(base: Design, params: CornerParams, variable: str, n: int = 101) -> Sweep:
    """Sweep ``variable`` over its whole Table 1 range (``n`` points; integers for
    ``n_coils``) with the other variables of ``base`` fixed."""
    if variable not in BOUNDS:
        raise ValueError(f"unknown design variable {variable!r} (known: {DESIGN_VARIABLES})")
    if base.catalogue_motor:
        raise ValueError("the sweep needs a base design with the motor given by rotor geometry")
    lo, hi = BOUNDS[variable]
    values = np.linspace(lo, hi, n)
    if variable == "n_coils":
        values = np.unique(np.round(values))
    d = {k: np.full(values.shape, getattr(base, k)) for k in DESIGN_VARIABLES}
    d[variable] = values
    out = size(d, params)
    return Sweep(variable, values, float(getattr(base, variable)),
                 {k: np.asarray(out[k]) for k in OUTPUTS})


def sweep_all(base: Design, params: CornerParams, n: int = 101) -> dict[str, Sweep]:
    """One sweep per Table 1 variable."""
    return {v: sweep(base, params, v, n) for v in DESIGN_VARIABLES}


def sweeps_csv(sweeps: dict[str, Sweep], base_name: str = "") -> str:
    """The sweeps as CSV text in long form: one row per (variable, value), units in the
    header; ``inf`` marks designs the framework cannot size."""
    buf = io.StringIO()
    buf.write(f"# one-at-a-time sweeps over Table 1 around design {base_name!r}; value in the "
              "variable's unit (mm for lengths)\n")
    buf.write("variable,unit,value," + ",".join(OUTPUTS) + "\n")
    for name, sw in sweeps.items():
        _, unit, factor = VARIABLE_UNITS[name]
        for i, v in enumerate(sw.values):
            row = [name, unit, f"{v * factor:.10g}"]
            row += [f"{float(sw.outputs[k][i]):.10g}" for k in OUTPUTS]
            buf.write(",".join(row) + "\n")
    return buf.getvalue()


def plot_sweep(sw: Sweep, title: str = ""):
    """Four panels as in Fig. 3-5: (a) t_cont, (b) maximum torque, (c) maximum current,
    (d) electric power against the swept variable; the base value is marked.  A
    matplotlib Figure (no pyplot)."""
    from matplotlib.figure import Figure

    label, unit, factor = VARIABLE_UNITS[sw.variable]
    fig = Figure(figsize=(9, 6.5), layout="constrained")
    axes = fig.subplots(2, 2)
    x = sw.values * factor
    for ax, (key, ylabel), tag in zip(axes.flat, OUTPUTS.items(), "abcd", strict=True):
        y = np.where(np.isfinite(sw.outputs[key]), sw.outputs[key], np.nan)
        ax.plot(x, y, "k-")
        ax.axvline(sw.base * factor, color="r", ls="--", lw=0.8, label="base design")
        ax.set_xlabel(f"{label} [{unit}]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"({tag})", loc="left")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


#: points per sweep (write_sensitivity and ``dehb sensitivity --points``): 2 make a line;
#: 10001 resolve any Table 1 range far below its rounding
POINTS_RANGE = (2, 10001)


@one_set()   # the files of one call land together, or none of them
def write_sensitivity(base: Design, params: CornerParams, out_dir: str | Path,
                      n: int = 101) -> list[Path]:
    """Sweep every variable and write ``sensitivity_<var>.png`` and ``sensitivity.csv``
    into ``out_dir`` (atomic writes).  ``n``: points per sweep, 2 .. 10001 (else
    :class:`~dehb_io.InputError`, as ``dehb sensitivity --points``).  Returns the paths
    written."""
    from dehb_io import require_number

    require_number(n, None, "n", *POINTS_RANGE, integer=True)
    out_dir = Path(out_dir)
    sweeps = sweep_all(base, params, n)
    paths = []
    for name, sw in sweeps.items():
        fig = plot_sweep(sw, f"Sensitivity to {VARIABLE_UNITS[name][0]} (base: {base.name})")
        paths.append(atomic_savefig(fig, out_dir / f"sensitivity_{name}.png"))
    paths.append(atomic_write_text(out_dir / "sensitivity.csv", sweeps_csv(sweeps, base.name)))
    return paths
