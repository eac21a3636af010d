"""The framework against the multiphysics reference for the Fig. 6 voltage (paper Sec. 4.1).

The paper feeds the framework's gap-closure voltage (Fig. 6) to its Simscape model and
compares current and power (Fig. 7): peak current 38 A against 40.9 A (7.6 %), peak power
454 W against 489 W (7.7 %), steady current 40.9 A in both.  Its percentages are
``(framework - reference) / reference``; :func:`cross_check` reports the same quotient.

Peaks are taken over the gap-closure window ``[0, t_cont]`` of the framework (the window
Fig. 7 shows); the steady current is the reference's current at the end of a long hold
(``hold_s`` after ``t_cont``), against the framework's ``I_max = V_hold / R_m``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from actuator.motor import motor_kind
from actuator.params import CornerParams, Design
from actuator.reference import (
    PiecewiseLinearVoltage,
    ReferenceResult,
    fig6_voltage,
    fig6_voltage_dq,
    simulate_reference,
)
from actuator.sizing import closure_history, closure_profile, size
from dehb_io import one_set

DEVIATION_DEFINITION = "(framework - reference) / reference, as the paper's 7.6 % and 7.7 %"


@dataclass(frozen=True)
class CrossCheck:
    """Numbers (``summary``, the JSON of ``dehb crosscheck``) and the signals behind them."""

    summary: dict
    framework: dict
    reference: ReferenceResult
    voltage: PiecewiseLinearVoltage


def _deviation(framework: float, reference: float) -> float:
    return (framework - reference) / reference


def cross_check(design: Design, params: CornerParams, *, hold_s: float = 2.0,
                rtol: float = 1e-8, n_closure: int = 6001, n_hold: int = 2001,
                **model_options) -> CrossCheck:
    """Run the reference under the Fig. 6 voltage and compare it with the framework.

    Parameters
    ----------
    hold_s
        How long the holding voltage is applied after ``t_cont`` [s]; the pressure build-up
        under ``V_hold`` has a time constant of ~0.3 s (back-EMF damping over the stiffness
        after contact), so 2 s settles the current to well under 1 %.
    rtol
        Relative tolerance of the reference integration.
    n_closure, n_hold
        Output samples over the closure and over the hold (peaks are sampled, not solved
        for: 6001 samples over 0.15 s resolve them to far below the deviations compared).
    model_options
        Options of :func:`actuator.reference.reference_model` (effects switched on/off).
    """
    out = size(design, params, "supply-limited")
    prof = closure_profile(design, params, "supply-limited")  # what the supply can drive
    fw = closure_history(prof)
    bldc = motor_kind(design) == "bldc"
    if bldc:   # the inverter's v_q(t), v_d(t) from the framework's closure (Fig. 6)
        volt, volt_d, t_b = fig6_voltage_dq(design, params)
        model_options = {**model_options, "voltage_d_fn": volt_d}
    else:
        volt, t_b, _ = fig6_voltage(design, params)
    t_cont = float(prof.t_cont)
    t_acc = float(prof.t_acc)
    if not np.isfinite(t_cont):
        raise ValueError(f"design {design.name!r} cannot close the gap (t_cont = inf)")
    t_end = t_cont + hold_s
    t_eval = np.unique(np.concatenate([np.linspace(0.0, t_cont, n_closure),
                                       np.linspace(t_cont, t_end, n_hold), t_b]))
    ref = simulate_reference(design, params, volt, t_end, breaks=[t_cont], t_eval=t_eval,
                             rtol=rtol, **model_options)
    win = ref.t <= t_cont
    # at t_cont itself the output carries the holding voltage: peaks of phase A exclude it
    win[np.searchsorted(ref.t, t_cont)] = False
    I_ref, P_ref = ref.I[win], ref.P_el[win]
    k_pk = int(np.argmax(I_ref))
    # the current just before the voltage drops at the end of the acceleration
    I_fw_acc = float(np.interp(np.nextafter(t_acc, 0.0), fw["t"], fw["I"]))
    k_acc = int(np.searchsorted(ref.t, t_acc)) - 1
    s = {
        "design_name": design.name,
        "t_contact_framework_s": t_cont,
        "t_contact_reference_s": ref.contact_time(),
        "peak_current_framework_A": float(np.max(fw["I"])),
        "peak_current_reference_A": float(I_ref[k_pk]),
        "t_peak_current_reference_s": float(ref.t[win][k_pk]),
        "current_end_of_acceleration_framework_A": I_fw_acc,
        "current_end_of_acceleration_reference_A": float(ref.I[k_acc]),
        "min_current_framework_A": float(np.min(fw["I"])),
        "min_current_reference_A": float(np.min(I_ref)),
        "peak_power_framework_W": float(np.max(fw["P"])),
        "peak_power_reference_W": float(np.max(P_ref)),
        "steady_current_framework_A": float(out["I_max_A"]),
        "steady_current_reference_A": float(ref.I[-1]),
        "steady_pressure_reference_bar": float(ref.p_cal[-1] / 1e5),
        "p_max_bar": params.p_max / 1e5,
        "V_hold_V": float(out["V_hold_V"]),
        "hold_s": hold_s,
        "rtol": rtol,
        "nfev": ref.nfev,
    }
    if bldc:
        s["motor"] = "bldc"
        s["current_definition"] = ("i_q, the phase-current amplitude (framework: its DC "
                                   "equivalent; reference: the dq model)")
        s["power_definition"] = "from the 12 V net, inverter losses included"
    s["peak_current_deviation"] = _deviation(s["peak_current_framework_A"],
                                             s["peak_current_reference_A"])
    s["end_of_acceleration_current_deviation"] = _deviation(
        s["current_end_of_acceleration_framework_A"],
        s["current_end_of_acceleration_reference_A"])
    s["peak_power_deviation"] = _deviation(s["peak_power_framework_W"],
                                           s["peak_power_reference_W"])
    s["steady_current_deviation"] = _deviation(s["steady_current_framework_A"],
                                               s["steady_current_reference_A"])
    s["deviation_definition"] = DEVIATION_DEFINITION
    return CrossCheck(summary=s, framework={**fw, "t_cont": t_cont, "t_acc": t_acc},
                      reference=ref, voltage=volt)


#: variants for :func:`attribute_deviations`: name -> (parameter changes applied to the
#: framework *and* the reference, reference model options)
VARIANTS: dict[str, tuple[dict, dict]] = {
    "as modelled": ({}, {}),
    "no armature inductance": ({}, {"inductance": False}),
    "no fluid inertance": ({}, {"inertance": False}),
    "turbulent pipe loss K = 1.5": ({}, {"turbulent_loss_coefficient": 1.5}),
    "lossless transmission (both models)": ({"eta_g": 1.0, "eta_g_rev": 1.0,
                                             "mu_screw": 0.0}, {}),
    "lossless, no inductance": ({"eta_g": 1.0, "eta_g_rev": 1.0, "mu_screw": 0.0},
                                {"inductance": False}),
}


def attribute_deviations(design: Design, params: CornerParams, *, rtol: float = 1e-7,
                         variants=None) -> list[dict]:
    """The peak deviations with one effect switched off at a time (phase A only).

    Each variant changes parameters of both models (so that the framework's voltage is
    recomputed for them) or switches an effect of the reference only.
    """
    rows = []
    for name, (changes, options) in (variants or VARIANTS).items():
        p = params.replace(**changes) if changes else params
        s = cross_check(design, p, hold_s=0.01, rtol=rtol, n_hold=11, **options).summary
        rows.append({"variant": name,
                     "peak_current_framework_A": s["peak_current_framework_A"],
                     "peak_current_reference_A": s["peak_current_reference_A"],
                     "peak_current_deviation": s["peak_current_deviation"],
                     "end_of_acceleration_current_deviation":
                         s["end_of_acceleration_current_deviation"],
                     "peak_power_deviation": s["peak_power_deviation"]})
    return rows


def crosscheck_figures(cc: CrossCheck) -> dict:
    """Fig. 6 (voltage), Fig. 7 (a current, b power; reference solid, framework dashed) and
    the pressure / position histories, as matplotlib Figures (no pyplot) by file stem."""
    from matplotlib.figure import Figure

    fw, ref = cc.framework, cc.reference
    t_c = fw["t_cont"]
    name = cc.summary["design_name"]
    win = ref.t <= 1.15 * t_c
    figs = {}

    fig = Figure(figsize=(6.4, 3.6))
    ax = fig.subplots()
    ax.plot(ref.t[win] * 1e3, ref.V[win], "k-")
    ax.set(xlabel="time [ms]", ylabel="motor voltage [V]",
           title=f"Fig. 6: framework voltage fed to the reference ({name})")
    ax.grid(True, alpha=0.3)
    figs["fig6_voltage"] = fig

    fig = Figure(figsize=(6.4, 6.0))
    a, b = fig.subplots(2, 1, sharex=True)
    for ax, key_ref, key_fw, label in ((a, ref.I[win], fw["I"], "current [A]"),
                                       (b, ref.P_el[win], fw["P"], "electric power [W]")):
        ax.plot(ref.t[win] * 1e3, key_ref, "b-", label="multiphysics reference")
        ax.plot(fw["t"] * 1e3, key_fw, "r--", label="framework")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    a.set_title(f"Fig. 7: (a) current, (b) power ({name})")
    a.legend(loc="best")
    b.set_xlabel("time [ms]")
    figs["fig7_current_power"] = fig

    fig = Figure(figsize=(6.4, 6.0))
    a, b = fig.subplots(2, 1, sharex=True)
    a.plot(ref.t * 1e3, ref.p_mc / 1e5, "b-", label="MC chamber")
    a.plot(ref.t * 1e3, ref.p_cal / 1e5, "g-", label="caliper")
    a.axhline(cc.summary["p_max_bar"], color="k", ls=":", label="p_max")
    a.set_ylabel("pressure [bar]")
    a.legend(loc="best")
    b.plot(ref.t * 1e3, ref.x_mc * 1e3, "b-", label="MC piston (reference)")
    b.plot(fw["t"] * 1e3, fw["x"] * 1e3, "r--", label="MC piston (framework)")
    b.plot(ref.t * 1e3, ref.x_c * 1e3, "g-", label="caliper piston (reference)")
    b.axhline(ref.model.x_c0 * 1e3, color="g", ls=":", label="pad-disc contact")
    b.set(xlabel="time [ms]", ylabel="position [mm]")
    b.legend(loc="best", fontsize="small")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
    a.set_title(f"Pressure and positions under the Fig. 6 voltage ({name})")
    figs["pressure_position"] = fig
    return figs


@one_set()   # the files of one call land together, or none of them
def write_crosscheck_figures(cc: CrossCheck, out_dir) -> list[Path]:
    """:func:`crosscheck_figures` as PNG files in ``out_dir``."""
    from dehb_io import atomic_savefig

    return [atomic_savefig(fig, Path(out_dir) / f"{stem}.png", bbox_inches="tight")
            for stem, fig in crosscheck_figures(cc).items()]


#: the longest hold after each step crosscheck_report and ``dehb crosscheck --hold`` take [s]
MAX_HOLD_S = 20.0


def crosscheck_report(design: Design, params: CornerParams, *, hold_s: float = 2.0,
                      attribute: bool = False) -> tuple[CrossCheck, dict]:
    """:func:`cross_check` and the JSON object of ``dehb crosscheck`` (its summary, plus
    :func:`attribute_deviations` when ``attribute``).  ``hold_s`` [s]: how long each
    pressure level is held after its step, (0, 20] (else :class:`~dehb_io.InputError`, as
    ``dehb crosscheck --hold``)."""
    from dehb_io import InputError, require_number

    if not require_number(hold_s, None, "hold_s", 0.0, MAX_HOLD_S) > 0.0:
        raise InputError(None, "hold_s", "must be above 0 s")
    cc = cross_check(design, params, hold_s=hold_s)
    report = dict(cc.summary)
    if attribute:
        report["attribution"] = attribute_deviations(design, params)
    return cc, report
