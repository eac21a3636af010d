"""``dehb optimise``: the paper's GA (Section 3.3), on request the DE cross-check, or the
Pareto front of NSGA-II (``--method nsga2``, :mod:`actuator.pareto`), or the closed-loop
co-design (``--objective closed-loop``, :mod:`scenarios.codesign`: Sobol' candidates judged
by the 130 km/h and low-mu stops on the sweep engine; ``--designs N``, ``--workers``,
``--scheduler``; ``--out DIR`` writes ``codesign.csv``, ``codesign.json``,
``best_design.yaml`` and the candidates' design and gains files).

Prints (or with ``--json`` emits one JSON object with) the best design variables, its
sizing outputs (the keys of ``dehb size --json``), the constraint values, the cost and the
generations run.  ``--out DIR`` adds ``convergence.png``, ``best_design.yaml`` (accepted
by ``dehb size --design FILE``) and ``result.json``.  Ctrl-C during the GA stops it, and
the best design so far is printed and written (exit status 130).

``--method nsga2 [--objectives paper|informed]`` prints the front's summary (or with
``--json`` its JSON object); ``--out DIR`` writes ``pareto.csv`` (one row per non-dominated
design), ``pareto.png`` (with Table 2a, the GA optimum and Solution A placed on it),
``hypervolume.png`` and ``pareto.json``.  Ctrl-C keeps the front of the last finished
generation.
"""

from __future__ import annotations

import sys
from pathlib import Path

from actuator.optimise import (
    MAX_GENERATIONS,
    MAX_POP,
    MAX_SEED,
    NORMALISATION_FILE,
    PAPER_P_MUTATION,
    PAPER_POP,
    load_normalisation,
    optimiser_report,
    run_de,
    run_ga,
    write_optimiser_outputs,
)
from actuator.params import CORNER_FILE, load_corner_params
from dehb_io import InputError, json_text, require_int_arg


def add_arguments(p):
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--generations", type=int, default=None,
                   help="maximum generations (default 300 for the GA, 120 for NSGA-II); "
                        "for DE its maximum iterations (default 400)")
    p.add_argument("--pop", type=int, default=PAPER_POP,
                   help=f"GA population, even (default {PAPER_POP}, the paper's)")
    p.add_argument("--stall", type=int, default=30,
                   help="stop when the best cost has not improved for this many generations")
    p.add_argument("--p-mutation", type=float, default=PAPER_P_MUTATION,
                   help="probability that a child has one bit flipped (default 0.636)")
    p.add_argument("--elite", type=int, default=2, help="elite individuals kept (default 2)")
    p.add_argument("--method", choices=("ga", "de", "both", "nsga2"), default="ga",
                   help="ga (the paper's), de (scipy differential evolution), both, or "
                        "nsga2 (the Pareto front)")
    p.add_argument("--objectives", choices=("paper", "informed"), default="paper",
                   help="NSGA-II objectives: paper (P_el, I_max, T_c) or informed "
                        "(t_cont, holding power, actuator mass)")
    p.add_argument("--objective", choices=("analytic", "closed-loop"), default="analytic",
                   help="analytic (the sizing framework's objectives, default) or closed-loop "
                        "(candidates judged by the 130 km/h and low-mu stops on the sweep "
                        "engine, scenarios/codesign.py)")
    p.add_argument("--designs", type=int, default=64,
                   help="closed-loop: feasible Sobol' candidates besides optimised (default 64)")
    p.add_argument("--workers", type=int, default=None,
                   help="closed-loop: local Dask worker processes (default one per core)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="closed-loop: a running Dask scheduler (tcp://HOST:PORT) instead")
    p.add_argument("--de", action="store_true", help="same as --method both")
    p.add_argument("--out", help="folder for convergence.png, best_design.yaml, result.json")
    p.add_argument("--params", default=str(CORNER_FILE), help="corner parameter file")
    p.add_argument("--normalisation", default=str(NORMALISATION_FILE),
                   help="fixed min-max ranges of eq. (11)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _print(rep: dict) -> None:
    print(f"{rep['method'].upper()} seed {rep['seed']}: {rep['generations']} generations, "
          f"{rep['n_evaluations']} evaluations{' (interrupted)' if rep['interrupted'] else ''}")
    print(f"  cost {rep['cost']:.6g} (eq. 11 without penalty {rep['cost_eq11']:.6g}), "
          f"{'feasible' if rep['feasible'] else 'INFEASIBLE'}")
    for k, v in rep["design_variables"].items():
        print(f"  {k:10s} {v:.6g}")
    for name, c in rep["constraints"].items():
        v = "n/a" if c["value"] is None else f"{c['value']:.4g}"
        print(f"  {name:7s} {v:>10s} {c['sense']} {c['limit']:<6g} "
              f"{'ok' if c['satisfied'] else 'VIOLATED'}")


def run(args) -> int:
    # options that the chosen mode would ignore: refused, not silently dropped
    if args.objective == "analytic":
        for opt, value in (("--workers", args.workers), ("--scheduler", args.scheduler)):
            if value is not None:
                raise InputError(None, opt, "applies to --objective closed-loop only (the "
                                 "analytic objectives run in this process)")
    if args.de and args.method != "ga":
        raise InputError(None, "--de", f"is --method both; it cannot be combined with "
                         f"--method {args.method}")
    if args.objective == "closed-loop":
        return _run_closed_loop(args)
    if args.method == "nsga2":
        return _run_nsga2(args)
    # DE's maximum iterations are its generations: --generations caps both methods, and
    # each keeps its own default (300 for the GA, 400 for DE) when it is not given
    de_iterations = 400 if args.generations is None else args.generations
    if args.generations is None:
        args.generations = 300
    require_int_arg(args.seed, "--seed", 0, MAX_SEED, "a 32-bit random seed")
    require_int_arg(args.pop, "--pop", 2, MAX_POP, "200 times the paper's 500")
    if args.pop % 2:
        raise InputError(None, "--pop", f"{args.pop} is odd; the GA pairs its parents, so the "
                         "population must be even")
    require_int_arg(args.generations, "--generations", 1, MAX_GENERATIONS)
    require_int_arg(args.stall, "--stall", 1, MAX_GENERATIONS,
                    "generations without improvement before the GA stops")
    if not 0.0 <= args.p_mutation <= 1.0:
        raise InputError(None, "--p-mutation", "must be in [0, 1]")
    if not 0 <= args.elite < args.pop:
        raise InputError(None, "--elite", f"{args.elite} must be in [0, --pop) = [0, {args.pop})")
    method = "both" if args.de else args.method
    params = load_corner_params(args.params)
    ranges = load_normalisation(args.normalisation)
    results = []
    if method in ("ga", "both"):
        results.append(run_ga(params, args.seed, pop=args.pop, generations=args.generations,
                              p_mutation=args.p_mutation, elite=args.elite,
                              stall=args.stall, ranges=ranges,
                              progress=None if not args.quiet else False))
    if method in ("de", "both") and not (results and results[0].interrupted):
        results.append(run_de(params, args.seed, ranges=ranges, maxiter=de_iterations))
    reports = [optimiser_report(r, params, ranges) for r in results]
    if args.out:
        write_optimiser_outputs(Path(args.out), results, reports)
    if args.json:
        obj = dict(reports[0])
        if len(reports) > 1:
            obj["de"] = reports[1]
        print(json_text(obj))
    else:
        for rep in reports:
            _print(rep)
    if any(r.interrupted for r in results):
        print("dehb optimise: interrupted; best design so far reported"
              + (f" and written to {args.out}" if args.out else ""), file=sys.stderr)
        return 130
    return 0


def _run_nsga2(args) -> int:
    from actuator import pareto

    require_int_arg(args.seed, "--seed", 0, MAX_SEED, "a 32-bit random seed")
    require_int_arg(args.pop, "--pop", 4, MAX_POP, "200 times the paper's 500")
    if args.generations is not None:
        require_int_arg(args.generations, "--generations", 1, MAX_GENERATIONS)
    params = load_corner_params(args.params)
    ranges = load_normalisation(args.normalisation)
    settings = pareto.load_pareto_settings()
    gens = pareto.DEFAULT_GENERATIONS if args.generations is None else args.generations
    res = pareto.run_nsga2(params, args.seed, objectives=args.objectives, pop=args.pop,
                           generations=gens, settings=settings, hv_every=5,
                           progress=None if not args.quiet else False)
    points = pareto.reference_points(params, settings, ga_seed=args.seed, ga_ranges=ranges)
    rep = pareto.summary(res, points)
    if args.out:
        pareto.write_pareto_outputs(args.out, res, points, rep)
    if args.json:
        print(json_text(rep))
    else:
        print(f"NSGA-II seed {res.seed} ({res.objective_set} objectives): {res.generations} "
              f"generations, {res.n_evaluations} evaluations, {len(res.F)} non-dominated "
              f"designs, hypervolume {res.hypervolume:.5g}"
              + (f" (NSGA-II's own front {res.hypervolume_nsga2:.5g}, then refined)"
                 if res.refined else "")
              + (" (interrupted)" if res.interrupted else ""))
        if len(res.F) == 0:
            # no design met the Section 3.3 constraints: not bad input but a result, reported
            # as the GA reports an INFEASIBLE optimum (exit status 0); the files hold the
            # empty front (pareto.csv: its header only, pareto.json: n_front 0)
            print("  no feasible design found: the front is empty (more --generations or a "
                  "larger --pop may find one)")
        for k in res.keys if len(res.F) else ():
            print(f"  {k:10s} {rep['front_min'][k]:.5g} .. {rep['front_max'][k]:.5g}")
        for label, pt in rep["reference_designs"].items():
            vals = ", ".join(f"{k} {pt['outputs'][k]:.4g}" for k in res.keys)
            dom = pt["dominated_by_front"]
            print(f"  {label}: {vals}; {'feasible' if pt['feasible'] else 'infeasible'}, "
                  f"dominated by the front: {'n/a (empty front)' if dom is None else dom}")
    if res.interrupted:
        print("dehb optimise: interrupted; front of the last finished generation reported"
              + (f" and written to {args.out}" if args.out else ""), file=sys.stderr)
        return 130
    return 0


def _run_closed_loop(args) -> int:
    from scenarios.codesign import MAX_DESIGNS, format_report, run_codesign

    require_int_arg(args.seed, "--seed", 0, MAX_SEED, "a 32-bit random seed")
    require_int_arg(args.designs, "--designs", 1, MAX_DESIGNS)
    from scenarios.sweep import check_cluster_options

    check_cluster_options(args.workers, args.scheduler)   # before anything is written
    rep = run_codesign(load_corner_params(args.params), args.designs, args.seed, args.out,
                       workers=args.workers, scheduler=args.scheduler,
                       progress=not (args.quiet or args.json))
    print(json_text(rep) if args.json else format_report(rep))
    return 0
