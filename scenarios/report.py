"""Writing a run: ``summary.json``, ``trace.csv``, ``report.md`` and PNG plots, and the
side-by-side comparison of two runs.  Every file is written atomically.

Figures are :class:`matplotlib.figure.Figure` objects made without pyplot, so this module
never picks a matplotlib backend (the ``dehb`` command line does) and leaves no figure
open in a notebook's pyplot state."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from dehb_io import atomic_savefig, atomic_write_text, json_text
from scenarios.metrics import trace_speed
from scenarios.result import CORNERS, Result, trace_columns


def write_trace_csv(path: Path, trace: dict[str, np.ndarray]) -> None:
    cols = trace_columns()
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    data = np.column_stack([np.asarray(trace[c], float) for c in cols])
    # one %-format per row (the same text as f"{v:.10g}" per value, twice as fast)
    fmt = ",".join(["%.10g"] * len(cols))
    for line in data.tolist():
        buf.write(fmt % tuple(line))
        buf.write("\n")
    atomic_write_text(path, buf.getvalue())


def read_trace_csv(path: Path) -> dict[str, np.ndarray]:
    """A ``trace.csv`` back as columns (checked: :func:`scenarios.runs.read_trace_csv`)."""
    from scenarios.runs import read_trace_csv as _read

    return _read(path)


def braking_split_figure(res: Result):
    """Braking torque of the traction motors against the four DEHB corners' over time
    (series blending), with the power recovered at the battery."""
    from matplotlib.figure import Figure

    tr = res.trace
    t = tr["t_s"]
    friction = sum(tr[f"T_brake_{c}_Nm"] for c in CORNERS)
    fig = Figure(figsize=(8, 5))
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    ax.stackplot(t, tr["T_regen_Nm"], friction, labels=("motors (regenerative)",
                                                       "DEHB corners (friction)"),
                 colors=("tab:green", "tab:grey"), alpha=0.8)
    ax.set(ylabel="braking torque, all wheels [N m]",
           title=f"{res.meta.scenario}: motors first, corners the rest")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    ax2.plot(t, tr["P_regen_W"] * 1e-3, "tab:green")
    ax2.set(xlabel="time [s]", ylabel="to the battery [kW]")
    ax2.grid(alpha=0.3)
    return fig


def run_figures(res: Result) -> dict:
    """The run's figures by file stem: vehicle and wheel speeds (cf. paper Fig. 8),
    pressure per corner against the ECU reference (Fig. 9), current / power / energy, and
    slip / vertical load."""
    from matplotlib.figure import Figure

    trace = res.trace
    t = trace["t_s"]
    styles = {"FL": ("tab:red", "--"), "FR": ("tab:red", "-"), "RL": ("tab:blue", "--"),
              "RR": ("tab:blue", "-")}
    figs = {}

    fig = Figure(figsize=(8, 4.5))
    ax = fig.subplots()
    ax.plot(t, trace_speed(trace) * 3.6, "k", lw=2, label="vehicle (over ground)")
    for c in CORNERS:
        col, ls = styles[c]
        ax.plot(t, trace[f"v_wheel_{c}_mps"] * 3.6, color=col, ls=ls, lw=1, label=c)
    ax.set(xlabel="time [s]", ylabel="speed [km/h]",
           title=f"{res.meta.scenario}: vehicle and wheel speeds (cf. paper Fig. 8)")
    ax.grid(alpha=0.3)
    ax.legend()
    figs["speeds"] = fig

    if res.meta.regen_enabled:
        figs["braking_split"] = braking_split_figure(res)

    fig = Figure(figsize=(10, 6))
    axs = fig.subplots(2, 2, sharex=True, sharey=True)
    for a, c in zip(axs.flat, CORNERS, strict=True):
        a.plot(t, trace[f"p_ref_{c}_bar"], "k--", lw=1, label="ECU reference")
        a.plot(t, trace[f"p_{c}_bar"], "tab:red", lw=1.2, label="actual")
        a.set_title(c)
        a.grid(alpha=0.3)
    for a in axs[1]:
        a.set_xlabel("time [s]")
    for a in axs[:, 0]:
        a.set_ylabel("pressure [bar]")
    axs[0, 0].legend()
    fig.suptitle("Brake pressure per corner (cf. paper Fig. 9)")
    figs["pressures"] = fig

    fig = Figure(figsize=(8, 8))
    axs = fig.subplots(3, 1, sharex=True)
    for c in CORNERS:
        col, ls = styles[c]
        axs[0].plot(t, trace[f"I_{c}_A"], color=col, ls=ls, lw=1, label=c)
        axs[1].plot(t, trace[f"P_el_{c}_W"], color=col, ls=ls, lw=1, label=c)
        axs[2].plot(t, trace[f"E_el_{c}_J"], color=col, ls=ls, lw=1, label=c)
    axs[0].set_ylabel("current [A]")
    axs[1].set_ylabel("electric power [W]")
    axs[2].set_ylabel("energy drawn [J]")
    axs[2].set_xlabel("time [s]")
    for a in axs:
        a.grid(alpha=0.3)
    axs[0].legend(ncol=4)
    fig.suptitle("DEHB corners: current, power, energy")
    figs["electrical"] = fig

    fig = Figure(figsize=(8, 6))
    axs = fig.subplots(2, 1, sharex=True)
    for c in CORNERS:
        col, ls = styles[c]
        axs[0].plot(t, trace[f"slip_{c}"], color=col, ls=ls, lw=1, label=c)
        axs[1].plot(t, trace[f"Fz_{c}_N"], color=col, ls=ls, lw=1, label=c)
    axs[0].set_ylabel("longitudinal slip [-]")
    axs[1].set_ylabel("vertical load [N]")
    axs[1].set_xlabel("time [s]")
    for a in axs:
        a.grid(alpha=0.3)
    axs[0].legend(ncol=4)
    figs["slip_loads"] = fig
    return figs


def stop_sentence(summary: dict) -> str:
    """Whether and where the car stopped, in words (the report's and the CLI's line); a
    car that spun says so first (its figures are those of a slide, not of a stop)."""
    spun = (f"The car SPUN: it turned {summary['max_yaw_change_deg']:.0f} deg from its "
            f"heading at the brake demand (side-slip up to "
            f"{summary['max_sideslip_deg']:.0f} deg) before it came to rest (speeds over "
            "ground, distances along its path). " if summary.get("spun") else "")
    if summary.get("stopped", True):
        return (f"{spun}The car stopped in {summary['stopping_distance_m']:.2f} m, "
                f"{summary['stop_time_s'] - summary['t_brake_start_s']:.2f} s after the "
                "brake demand began.")
    return (f"{spun}The car did not stop: {abs(summary['v_end_kmh']):.1f} km/h after "
            f"{summary['distance_travelled_m']:.1f} m when the run ended; stopping distance "
            "and standstill time are n/a (a longer sim.t_end_s, a higher demand or more "
            "friction would stop it).")


def _md_table(summary) -> str:
    lines = ["| quantity | value |", "|---|---|"]
    for k, label, fmt in (("mfdd_mps2", "MFDD (R13-H) [m/s^2]", "{:.3f}"),
                          ("stopping_distance_m", "stopping distance [m]", "{:.2f}"),
                          ("stop_time_s", "standstill at [s]", "{:.3f}"),
                          ("t_brake_start_s", "brake demand starts at [s]", "{:.3f}"),
                          ("v0_kmh", "initial speed [km/h]", "{:.1f}"),
                          ("distance_travelled_m", "distance from brake demand to the end "
                           "of the run [m]", "{:.2f}"),
                          ("v_end_kmh", "speed at the end of the run [km/h]", "{:.2f}"),
                          ("vehicle_mass_kg", "vehicle mass [kg]", "{:.0f}"),
                          ("energy_total_J", "electric energy to standstill, four corners [J]",
                           "{:.1f}"),
                          ("peak_current_A", "peak current, any corner [A]", "{:.1f}"),
                          ("peak_power_W", "peak electric power, any corner [W]", "{:.0f}")):
        v = summary.get(k)
        lines.append(f"| {label} | {'n/a' if v is None else fmt.format(v)} |")
    lines += ["", "| corner | peak I [A] | peak P [W] | energy [J] | ABS cycles | "
              "RMS p error [bar] | longest lock [s] |", "|---|---|---|---|---|---|---|"]
    for c, d in summary["corners"].items():
        lines.append(f"| {c} | {d['peak_current_A']:.1f} | {d['peak_power_W']:.0f} | "
                     f"{d['energy_J']:.1f} | {d['abs_cycles']} | "
                     f"{d['rms_tracking_error_bar']:.2f} | {d['longest_lock_s']:.3f} |")
    return "\n".join(lines)


def _fault_lines(summary) -> list[str]:
    """The report's fault section: what was injected, when the supervisor saw it and
    what it changed."""
    if not summary.get("faults"):
        return []
    md = ["## Faults", "", "| corner | fault | onset [s] | detected as | after [ms] |"
          " reconfiguration |", "|---|---|---|---|---|---|"]
    for f in summary["faults"]:
        after = (f"{f['detected_after_s'] * 1e3:.0f}" if f["detected_after_s"] is not None
                 else "not detected")
        md.append(f"| {f['corner']} | {f['kind']} | {f['t_s']:.3f} | "
                  f"{f['detected_kind'] or '-'} | {after} | {f['reconfiguration']} |")
    return [*md, ""]


#: the files :func:`write_run` writes into a run folder besides the plots; with any
#: ``*.png`` (the plots' stems depend on the scenario: braking_split only with regen) these
#: are the tool's own outputs, which a rerun replaces or, when it no longer writes them
#: (``--no-plots``), removes; every other entry of the folder is the user's and is kept
RUN_FILES = ("summary.json", "trace.csv", "report.md")


def is_run_output(name: str) -> bool:
    """True for a name :func:`write_run` writes (:data:`RUN_FILES` and ``*.png``)."""
    return name in RUN_FILES or name.endswith(".png")


def write_run(out: Path, res: Result, plots: bool = True, write_trace: bool = True) -> dict:
    """Write ``summary.json``, ``trace.csv``, ``report.md`` and the plots of ``res`` into
    ``out``; returns the summary (the object in ``summary.json``)."""
    out = Path(out)
    summary = res.summary()
    if write_trace:
        write_trace_csv(out / "trace.csv", res.trace)
    pngs = []
    if plots:
        for stem, fig in run_figures(res).items():
            pngs.append(atomic_savefig(fig, out / f"{stem}.png").name)
    md = [f"# {summary['scenario']}", "", res.meta.description, "",
          f"ABS {'on' if summary['abs_enabled'] else 'off'}; designs "
          f"{', '.join(f'{c}={d}' for c, d in zip(CORNERS, summary['designs'], strict=True))}",
          "", stop_sentence(summary), "", _md_table(summary), "",
          f"Lane keeping over the stop: max lateral deviation "
          f"{summary['max_lateral_deviation_m']:.3f} m, max heading error "
          f"{summary['max_heading_error_deg']:.2f} deg, max yaw change "
          f"{summary['max_yaw_change_deg']:.2f} deg", ""]
    if summary.get("regen_enabled"):
        md += [f"Regeneration (motors first, series blending): "
               f"{summary['energy_recovered_J'] / 1e3:.1f} kJ recovered at the battery, "
               f"{summary['energy_recovered_share']:.1%} of the kinetic energy at the start "
               f"of the demand (braking_split.png)", ""]
    md += _fault_lines(summary)
    md += [f"![{p}]({p})" for p in pngs]
    atomic_write_text(out / "report.md", "\n".join(md) + "\n")
    atomic_write_text(out / "summary.json", json_text(summary, indent=2) + "\n")
    return summary


def load_run(d: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """``(summary, trace)`` of a run folder, every part checked
    (:func:`scenarios.runs.load_run`)."""
    from scenarios.runs import load_run as _load

    return _load(d)


def _rel(a, b):
    if a is None or b is None or b == 0:
        return None
    return (a - b) / abs(b)


def write_comparison(a_dir: Path, b_dir: Path, out: Path) -> dict:
    """Side-by-side report of two runs: MFDD, SD, energy, peaks, and overlaid plots."""
    (sa, ta), (sb, tb) = load_run(a_dir), load_run(b_dir)
    keys = ("mfdd_mps2", "stopping_distance_m", "stop_time_s", "energy_total_J",
            "peak_current_A", "peak_power_W")
    comp = {"a": {"dir": str(a_dir), "scenario": sa["scenario"]},
            "b": {"dir": str(b_dir), "scenario": sb["scenario"]}, "rows": {}}
    for k in keys:
        comp["rows"][k] = {"a": sa.get(k), "b": sb.get(k), "a_vs_b": _rel(sa.get(k), sb.get(k))}
    lines = [f"# Comparison: {sa['scenario']} (A) vs {sb['scenario']} (B)", "",
             "| quantity | A | B | (A - B) / B |", "|---|---|---|---|"]
    for k, row in comp["rows"].items():
        fa = "n/a" if row["a"] is None else f"{row['a']:.4g}"
        fb = "n/a" if row["b"] is None else f"{row['b']:.4g}"
        fr = "n/a" if row["a_vs_b"] is None else f"{100 * row['a_vs_b']:+.1f} %"
        lines.append(f"| {k} | {fa} | {fb} | {fr} |")
    for tag, s in (("A", sa), ("B", sb)):
        if s.get("spun"):
            lines += ["", f"{tag} ({s['scenario']}) spun: its figures are those of a slide "
                      "to rest, not of a straight stop."]

    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 7))
    axs = fig.subplots(2, 2, sharex=True)
    for tr, s, col in ((ta, sa, "k"), (tb, sb, "tab:red")):
        t = tr["t_s"]
        # speed over ground (a hand-made trace without vy_mps: its vx)
        v = trace_speed(tr) if "vy_mps" in tr else tr["vx_mps"]
        axs[0, 0].plot(t, v * 3.6, color=col, label=s["scenario"])
        axs[0, 1].plot(t, tr["p_FL_bar"], color=col, lw=1)
        axs[1, 0].plot(t, sum(tr[f"I_{c}_A"] for c in CORNERS), color=col, lw=1)
        axs[1, 1].plot(t, sum(tr[f"E_el_{c}_J"] for c in CORNERS), color=col)
    axs[0, 0].set_ylabel("vehicle speed [km/h]")
    axs[0, 1].set_ylabel("FL pressure [bar]")
    axs[1, 0].set_ylabel("sum of corner currents [A]")
    axs[1, 1].set_ylabel("energy drawn, four corners [J]")
    for a in axs.flat:
        a.grid(alpha=0.3)
    for a in axs[1]:
        a.set_xlabel("time [s]")
    axs[0, 0].legend()
    atomic_savefig(fig, Path(out) / "compare.png")
    lines += ["", "![compare](compare.png)", ""]
    atomic_write_text(Path(out) / "compare.md", "\n".join(lines))
    atomic_write_text(Path(out) / "compare.json", json_text(comp, indent=2) + "\n")
    return comp
