"""``dehb run``: simulate scenario files and write summary, trace, report and plots.

Each scenario's folder ``--out/NAME`` is written whole (:func:`dehb_io.run_folder`): built
under a temporary sibling name, then swapped in for an older run of the same name under a
lock on ``--out``; a second run into the same folder waits for the swap (not for the
simulation) and the one that finishes last stays.  NAME must be one plain folder name;
every name is checked before anything runs.  The folder holds only what the scenario
determines (byte for byte the same on every run); the wall-clock time is on the log line.

A rerun replaces the tool's own files of an older run (:func:`scenarios.report.is_run_output`)
and keeps everything else a user put into the folder; a plain file where a run folder goes
is an error, not replaced.  Every scenario file -- and every parameter set it names (tyre,
vehicle, design, gains, ABS) -- is loaded and checked before the first scenario runs.
"""

from __future__ import annotations

from pathlib import Path

from dehb_io import InputError, check_run_folder, json_text, run_folder
from scenarios.schema import default_scenario_path, load_scenario


def add_arguments(p):
    p.add_argument("scenarios", nargs="*", metavar="SCENARIO.yaml",
                   help="scenario files or shipped names (dehb list; default: emergency_130)")
    p.add_argument("--out", default="out",
                   help="output folder, one subfolder per scenario (default: ./out)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--json", action="store_true", help="print the summaries as JSON lines")


def run(args) -> int:
    from scenarios.report import stop_sentence

    paths = args.scenarios or [str(default_scenario_path())]
    # validate every file before running any, so a typo in the third does not cost a run
    scenarios = [load_scenario(p) for p in paths]
    seen = {}
    for sc in scenarios:
        check_run_folder(args.out, sc.name, sc.source, "name")   # a safe name, no file there
        if sc.name in seen:
            raise InputError(sc.source, "name", f"{sc.name!r} is also the name of "
                             f"{seen[sc.name]}: both would write {Path(args.out) / sc.name}")
        seen[sc.name] = sc.source

    from scenarios import simulate
    from scenarios.closed_loop import prepare
    from scenarios.report import is_run_output

    # the schema checks a file's shape; the parameter sets it names (tyre and vehicle
    # files, designs, gains, ABS sets) are read by prepare(): all of them before the first
    # run, so a bad second file does not leave the first one's folder written
    prepared = [prepare(sc) for sc in scenarios]
    for sc, pr in zip(scenarios, prepared, strict=True):
        res = simulate(sc, prepared=pr)
        bad = res.first_non_finite()
        if bad is not None:
            raise InputError(sc.source, None, f"the simulation diverged ({bad[1]} is not a "
                             f"finite number at t = {bad[0]:g} s): this vehicle, tyre and "
                             "step are numerically unstable together")
        # keep: what is not the tool's output stays in the folder (a user's notes.txt)
        with run_folder(args.out, sc.name, sc.source, "name",
                        keep=lambda n: not is_run_output(n)) as tmp:
            summary = res.write(tmp, plots=sc.plots and not args.no_plots)
        dest = Path(args.out) / sc.name
        if args.json:
            print(json_text(summary))
            continue
        timing = f"{res.meta.simulated_s:.2f} s simulated in {res.meta.wall_s:.2f} s"
        spun = " SPUN (turned more than 90 deg or slid backwards)," if summary["spun"] else ""
        if summary["stopped"]:
            print(f"{sc.name}:{spun} MFDD {_num(summary['mfdd_mps2'], '.3f')} m/s^2, stopping "
                  f"distance {summary['stopping_distance_m']:.2f} m, energy "
                  f"{summary['energy_total_J']:.1f} J ({timing}) -> {dest}/")
        else:
            line = stop_sentence({**summary, "spun": False}).split(";")[0]
            print(f"{sc.name}:{spun} {line} ({timing}) -> {dest}/")
    return 0


def _num(v, fmt: str) -> str:
    return "n/a" if v is None else format(v, fmt)
