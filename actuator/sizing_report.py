"""The sizing framework's outputs for one design as a report (what ``dehb size`` prints
and ``dehb optimise`` reuses): the Table 2b quantities, the Section 3.3 constraints and
the gap-closure history of the paper's Fig. 6."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from actuator.params import CornerParams, Design
from actuator.sizing import closure_history, closure_profile, constraint_margins, constraints, size
from dehb_io import atomic_savefig, atomic_write_text, one_set


def _num(v):
    f = float(v)
    return f if math.isfinite(f) else None


def sizing_report(design: Design, params: CornerParams, closure: str = "paper") -> dict:
    """The JSON object of ``dehb size --json``: every output of :func:`~actuator.sizing.size`
    (non-finite as ``None``), the supply-limited time to contact, the design in SI and in
    file units, and each Section 3.3 constraint with its value, limit and verdict.

    ``design``: a :class:`~actuator.params.Design`, or a design's name or file as ``dehb
    size --design`` takes it.  A design built in Python is held to a design file's ranges
    (it goes through the file's reader), so a negative bore is one
    :class:`~dehb_io.InputError` naming ``d_mc_mm``, not a report of numbers."""
    from actuator.params import design_from_mapping, get_design
    from dehb_io import InputError

    if isinstance(design, (str, Path)):
        design = get_design(design)
    elif not isinstance(design, Design):
        raise InputError(None, "design", "expected a Design, or a design's name or file, got "
                         f"{type(design).__name__}")
    design_from_mapping(design.to_file_dict(), "<design>", design.name)
    out = size(design, params, closure)
    margins = constraint_margins(out, params)
    report = {"design_name": design.name, "closure": closure}
    report.update({k: _num(v) for k, v in out.items()})
    # what the motor can do on the supply, whichever closure the outputs use
    report["t_cont_supply_limited_s"] = _num(size(design, params, "supply-limited")["t_cont_s"])
    report["design"] = {k: _num(v) for k, v in design.as_arrays().items() if math.isfinite(v)}
    report["design_file_units"] = design.to_file_dict()
    report["constraints"] = {
        name: {"value": _num(out[key]), "limit": limit, "sense": sense,
               "satisfied": bool(margins[name] > 0.0)}
        for name, (key, sense, limit) in constraints(params).items()
    }
    return report


#: closure.csv columns: (history key, column name, factor from SI)
CLOSURE_COLUMNS = (("t", "t_s", 1.0), ("x", "x_mc_mm", 1e3), ("v", "v_mc_mps", 1.0),
                   ("T", "T_m_Nm", 1.0), ("I", "I_A", 1.0), ("V", "V_V", 1.0),
                   ("P", "P_el_W", 1.0))


def closure_figure(design: Design, history: dict):
    """Voltage, current, power and stroke of the shortest gap closure (cf. Fig. 6), a
    matplotlib Figure (no pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 6))
    axs = fig.subplots(2, 2, sharex=True)
    t_ms = history["t"] * 1e3
    for a, (k, label, f) in zip(axs.flat, [("V", "voltage [V]", 1.0), ("I", "current [A]", 1.0),
                                           ("P", "electric power [W]", 1.0),
                                           ("x", "MC stroke [mm]", 1e3)], strict=True):
        a.plot(t_ms, history[k] * f, "k")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    for a in axs[1]:
        a.set_xlabel("time [ms]")
    fig.suptitle(f"{design.name}: shortest gap closure (framework step 3-4, cf. paper Fig. 6)")
    return fig


@one_set()   # the files of one call land together, or none of them
def write_closure(out_dir, design: Design, params: CornerParams,
                  closure: str = "paper") -> list[Path]:
    """The framework's gap-closure history as ``closure.csv`` and ``closure.png`` in
    ``out_dir``; nothing when the design never closes the gap."""
    h = closure_history(closure_profile(design, params, closure))
    if not np.all(np.isfinite(h["t"])):
        return []
    lines = [",".join(c[1] for c in CLOSURE_COLUMNS)]
    lines += [",".join(f"{h[k][i] * f:.9g}" for k, _, f in CLOSURE_COLUMNS)
              for i in range(len(h["t"]))]
    out = Path(out_dir)
    return [atomic_write_text(out / "closure.csv", "\n".join(lines) + "\n"),
            atomic_savefig(closure_figure(design, h), out / "closure.png")]
