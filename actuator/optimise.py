"""The paper's genetic algorithm (Section 3.3) and a differential-evolution cross-check.

Problem
-------
Minimise the cost of eq. (11) over the six design variables of Table 1 (``BOUNDS``),
subject to the seven constraints of Section 3.3 (:func:`actuator.sizing.constraints`),
imposed by penalties.  Every population is sized in one vectorised call of
:func:`actuator.sizing.size`.

Cost, eq. (11)::

    CF = 1/2 [0.05 t_cont,norm + 0.4 I_max,norm^2 + 0.5 P_el,norm^2 + 0.05 T_m,norm^2]

The paper prints ``T_m^2`` without "norm" but says min-max normalisation is used; a raw
torque in N m would make the weight depend on the unit, so ``T_m`` is normalised like the
others.  Normalisation is min-max over **fixed** ranges (``params/normalisation.yaml``,
made by :func:`normalisation_ranges`): normalising by the current population would make
one design's cost change from generation to generation.

Penalty: a design that violates any constraint costs ``PENALTY_BASE + CF + PENALTY_SLOPE *
sum(relative violations)``; a design the framework cannot size (``inf`` outputs) costs
``INFEASIBLE_COST``.  Every feasible design has ``CF`` well under ``PENALTY_BASE`` (the
ranges span the feasible set, so each normalised term is about 0-1 and ``CF <= 0.5``),
so any infeasible design is worse than any feasible one.

GA (paper: 500 individuals, 10 bits per variable, single-point crossover, mutation
probability 63.6 %, roulette-wheel selection):

- Encoding: each variable is an unsigned 10-bit integer ``k`` mapped linearly onto its
  Table 1 range, ``x = lo + k (hi - lo) / 1023``; ``n_coils`` is then rounded to an
  integer.
- Mutation probability is read **per individual**: each child, with probability 0.636,
  has one uniformly chosen bit of its 60 flipped.  Read per bit, 63.6 % would flip more
  than half of every chromosome each generation, which is a random search that never
  converges; 0.636 per individual is about one flip per 94 bits, the usual order of a
  per-bit rate (1/L for L = 60 bits).
- Selection: roulette wheel on fitness ``1 / (1 + cost)`` (positive, larger is better).
- Crossover: parents paired in selection order, one cut uniformly in 1..59, applied to
  every pair (the paper gives no crossover probability).
- Elitism (our choice, not stated in the paper): the ``elite`` best individuals are
  copied unchanged into the next generation, so the best cost never worsens.
- Stop: after ``generations``, or when the best cost has not improved for ``stall``
  generations (our convergence test), or on Ctrl-C (the best design so far is returned).

Examples
--------
>>> from actuator.params import load_corner_params
>>> res = run_ga(load_corner_params(), seed=1, generations=5, pop=50)
>>> res.generations
5
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from actuator.params import BOUNDS, DESIGN_VARIABLES, CornerParams, Design
from actuator.sizing import constraint_margins, size
from actuator.sizing_report import sizing_report
from dehb_io import InputError, check_keys, json_text, read_yaml, require_mapping, require_number
from dehb_io.writing import one_set

NORMALISATION_FILE = Path(__file__).resolve().parent / "params" / "normalisation.yaml"

#: eq. (11): output key -> (weight, exponent)
COST_TERMS: dict[str, tuple[float, int]] = {
    "t_cont_s": (0.05, 1),
    "I_max_A": (0.4, 2),
    "P_el_W": (0.5, 2),
    "T_c_Nm": (0.05, 2),
}
PENALTY_BASE = 10.0
PENALTY_SLOPE = 10.0
INFEASIBLE_COST = 1.0e3

N_BITS = 10
N_LEVELS = 2**N_BITS - 1
LOWER = np.array([BOUNDS[k][0] for k in DESIGN_VARIABLES])
UPPER = np.array([BOUNDS[k][1] for k in DESIGN_VARIABLES])
INTEGER = np.array([k == "n_coils" for k in DESIGN_VARIABLES])

#: the paper's GA settings (Section 3.3)
PAPER_POP = 500
PAPER_P_MUTATION = 0.636

# Bounds of the integer settings (run_ga, run_de and ``dehb optimise`` alike): a 32-bit seed
# is what numpy's SeedSequence takes per word (a negative one is refused by it);
# populations and generations 200 times the paper's (500 and ~200) still run in minutes
# and a few hundred MB, beyond that is a typo.
MAX_SEED = 2**32 - 1
MAX_POP = 100_000
MAX_GENERATIONS = 100_000


def fitness_one_over_one_plus(cost):
    """Roulette fitness ``1 / (1 + cost)``: positive, larger for lower cost."""
    return 1.0 / (1.0 + cost)


# ---- normalisation ---------------------------------------------------------------------


def normalisation_ranges(params: CornerParams, n_log2: int = 16, seed: int = 0):
    """Fixed min-max ranges of the eq. (11) outputs: the minimum and maximum of each output
    over the designs that satisfy every Section 3.3 constraint in a scrambled Sobol sample
    of ``2**n_log2`` points of Table 1 (``n_coils`` rounded).  Returns
    ``{key: (lo, hi)}`` and the number of feasible sample points.

    Spanning the feasible set (rather than the whole box, where ``t_cont`` reaches
    thousands of seconds and ``I_max`` thousands of amperes) keeps each normalised term
    near 0-1 where the optimum lives, so the weights of eq. (11) mean what they say.
    """
    _, out, ok = feasible_sobol_sample(params, n_log2, seed)
    return {k: (float(np.min(out[k][ok])), float(np.max(out[k][ok]))) for k in COST_TERMS}, \
        int(ok.sum())


def feasible_sobol_sample(params: CornerParams, n_log2: int, seed: int):
    """A scrambled Sobol sample of ``2**n_log2`` points of Table 1 (``n_coils`` rounded),
    sized: returns ``(X, outputs, feasible mask)``.  The fixed normalisation ranges of
    eq. (11) and of the Pareto objectives (:mod:`actuator.pareto`) both come from it."""
    from scipy.stats import qmc

    X = qmc.scale(qmc.Sobol(len(DESIGN_VARIABLES), seed=seed).random_base2(n_log2),
                  LOWER, UPPER)
    X[:, INTEGER] = np.round(X[:, INTEGER])
    out = size(as_design_arrays(X), params)
    return X, out, feasible(out, params)


def load_normalisation(path: str | Path = NORMALISATION_FILE) -> dict[str, tuple[float, float]]:
    """Read the fixed normalisation ranges (``{key: {min: .., max: ..}}``)."""
    data = require_mapping(read_yaml(path), path)
    allowed = {*COST_TERMS, "source", "n_sample", "n_feasible", "seed"}
    check_keys(data, allowed, path, required=COST_TERMS)
    ranges = {}
    for k in COST_TERMS:
        entry = require_mapping(data[k], path, k)
        check_keys(entry, {"min", "max"}, path, f"{k}.", required=("min", "max"))
        lo = require_number(entry["min"], path, f"{k}.min")
        hi = require_number(entry["max"], path, f"{k}.max")
        if not hi > lo:
            raise InputError(path, k, f"max {hi!r} must exceed min {lo!r}")
        ranges[k] = (lo, hi)
    return ranges


# ---- cost and penalties ----------------------------------------------------------------


def feasible(out: dict, params: CornerParams) -> np.ndarray:
    """True where every Section 3.3 constraint holds."""
    return np.all([m > 0.0 for m in constraint_margins(out, params).values()], axis=0)


def cost_eq11(out: dict, ranges: dict[str, tuple[float, float]]) -> np.ndarray:
    """Eq. (11): the weighted cost of the normalised outputs (no penalty)."""
    cf = 0.0
    for key, (w, e) in COST_TERMS.items():
        lo, hi = ranges[key]
        cf = cf + w * ((np.asarray(out[key], dtype=float) - lo) / (hi - lo)) ** e
    return 0.5 * cf


def penalised_cost(out: dict, ranges: dict[str, tuple[float, float]],
                   params: CornerParams) -> np.ndarray:
    """Eq. (11) plus the constraint penalty (see module docstring)."""
    margins = constraint_margins(out, params)
    violation = sum(np.maximum(-m, 0.0) for m in margins.values())
    with np.errstate(invalid="ignore"):
        cf = cost_eq11(out, ranges)
        c = np.where(violation > 0.0, PENALTY_BASE + cf + PENALTY_SLOPE * violation, cf)
    return np.where(np.isfinite(c), c, INFEASIBLE_COST)


def as_design_arrays(X) -> dict[str, np.ndarray]:
    """Rows of design variables (SI, columns in ``DESIGN_VARIABLES`` order) as the dict of
    arrays that :func:`~actuator.sizing.size` takes."""
    X = np.atleast_2d(X)
    return {k: X[:, i] for i, k in enumerate(DESIGN_VARIABLES)}


def evaluate(X, params: CornerParams, ranges) -> tuple[np.ndarray, dict]:
    """Penalised cost and sizing outputs of a population ``X`` (n, 6), SI, one call of
    ``size``."""
    out = size(as_design_arrays(X), params)
    return penalised_cost(out, ranges, params), out


# ---- binary coding ---------------------------------------------------------------------


def decode(bits: np.ndarray) -> np.ndarray:
    """Chromosomes ``(n, 60)`` of 0/1 (most significant bit first per variable) to design
    variables ``(n, 6)`` in SI; ``n_coils`` rounded to an integer."""
    b = np.asarray(bits, dtype=np.int64).reshape(-1, len(DESIGN_VARIABLES), N_BITS)
    k = b @ (1 << np.arange(N_BITS - 1, -1, -1))
    # clipped: lo + 1023 (hi - lo) / 1023 can exceed hi by an ulp, which a design file's
    # bounds check would reject
    X = np.clip(LOWER + k * (UPPER - LOWER) / N_LEVELS, LOWER, UPPER)
    X[:, INTEGER] = np.round(X[:, INTEGER])
    return X


def encode(X: np.ndarray) -> np.ndarray:
    """Design variables ``(n, 6)`` (SI, inside Table 1) to the nearest chromosomes
    ``(n, 60)`` of uint8."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if np.any(X < LOWER - 1e-12) or np.any(X > UPPER + 1e-12):
        raise ValueError("design variables outside the Table 1 bounds")
    k = np.round((X - LOWER) / (UPPER - LOWER) * N_LEVELS).astype(np.int64)
    bits = (k[..., None] >> np.arange(N_BITS - 1, -1, -1)) & 1
    return bits.reshape(len(X), -1).astype(np.uint8)


# ---- results ---------------------------------------------------------------------------


@dataclass
class OptimiseResult:
    """Best design of a run: variables ``x`` (SI, ``DESIGN_VARIABLES`` order), its
    penalised ``cost``, generations run, best cost per generation, evaluations, and
    whether the run was interrupted."""

    method: str
    x: np.ndarray
    cost: float
    generations: int
    history: list[float] = field(default_factory=list)
    n_evaluations: int = 0
    interrupted: bool = False
    seed: int | None = None

    def design(self, name: str | None = None) -> Design:
        """The best design as a :class:`~actuator.params.Design`."""
        v = dict(zip(DESIGN_VARIABLES, (float(a) for a in self.x), strict=True))
        v["n_coils"] = float(round(v["n_coils"]))
        return Design(name=name or f"{self.method}-seed{self.seed}",
                      source=f"dehb optimise --method {self.method} --seed {self.seed}", **v)


def _progress(total: int, enabled: bool | None, desc: str = "GA"):
    from tqdm import tqdm

    disable = (not sys.stderr.isatty()) if enabled is None else (not enabled)
    return tqdm(total=total, desc=desc, unit="gen", file=sys.stderr, disable=disable,
                leave=False)


# ---- the genetic algorithm -------------------------------------------------------------


def run_ga(params: CornerParams, seed: int, *, pop: int = PAPER_POP, generations: int = 300,
           p_mutation: float = PAPER_P_MUTATION, elite: int = 2, stall: int = 30,
           ranges: dict | None = None, progress: bool | None = False,
           fitness: Callable[[np.ndarray], np.ndarray] = fitness_one_over_one_plus,
           callback: Callable[[int, float, np.ndarray], None] | None = None) -> OptimiseResult:
    """The paper's binary GA (module docstring).  Same ``seed`` -> same result, bit for bit.

    ``callback(generation, best_cost, best_x)`` is called after every generation; a
    ``KeyboardInterrupt`` raised there (or by Ctrl-C) ends the run and returns the best
    design so far with ``interrupted=True``.  ``progress=None`` shows a tqdm bar on stderr
    only when it is a terminal.
    """
    from dehb_io import require_number

    require_number(seed, None, "seed", 0, MAX_SEED, integer=True)
    require_number(generations, None, "generations", 1, MAX_GENERATIONS, integer=True)
    require_number(stall, None, "stall", 1, MAX_GENERATIONS, integer=True)
    require_number(p_mutation, None, "p_mutation", 0.0, 1.0)
    if pop < 2 or pop % 2:
        raise ValueError("pop must be an even number >= 2")
    if not 0 <= elite < pop:
        raise ValueError("elite must be in [0, pop)")
    ranges = load_normalisation() if ranges is None else ranges
    rng = np.random.default_rng(seed)
    n_bits = N_BITS * len(DESIGN_VARIABLES)
    bits = rng.integers(0, 2, size=(pop, n_bits), dtype=np.uint8)
    X = decode(bits)
    cost, _ = evaluate(X, params, ranges)
    i = int(np.argmin(cost))
    best_x, best_c = X[i].copy(), float(cost[i])
    history, n_eval, since, gen = [best_c], pop, 0, 0
    interrupted = False
    bar = _progress(generations, progress)
    try:
        for gen in range(1, generations + 1):
            # roulette wheel
            fit = fitness(cost)
            parents = bits[rng.choice(pop, size=pop, p=fit / fit.sum())]
            # single-point crossover of consecutive pairs
            a, b = parents[0::2], parents[1::2]
            cut = rng.integers(1, n_bits, size=(pop // 2, 1))
            left = np.arange(n_bits) < cut
            children = np.concatenate([np.where(left, a, b), np.where(left, b, a)])
            # mutation: one bit flipped in a child with probability p_mutation
            hit = np.flatnonzero(rng.random(pop) < p_mutation)
            children[hit, rng.integers(0, n_bits, size=hit.size)] ^= 1
            # elitism
            if elite:
                order = np.argsort(cost, kind="stable")[:elite]
                children[:elite] = bits[order]
            bits = children
            X = decode(bits)
            cost, _ = evaluate(X, params, ranges)
            n_eval += pop
            i = int(np.argmin(cost))
            if cost[i] < best_c:
                since = 0 if best_c - cost[i] > 1e-12 * max(abs(best_c), 1.0) else since + 1
                best_x, best_c = X[i].copy(), float(cost[i])
            else:
                since += 1
            history.append(best_c)
            bar.update(1)
            bar.set_postfix(cost=f"{best_c:.6g}", refresh=False)
            if callback is not None:
                callback(gen, best_c, best_x)
            if since >= stall:
                break
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    return OptimiseResult("ga", best_x, best_c, len(history) - 1, history, n_eval,
                          interrupted, seed)


# ---- differential evolution cross-check ------------------------------------------------


def run_de(params: CornerParams, seed: int, *, ranges: dict | None = None,
           popsize: int = 30, maxiter: int = 400, tol: float = 1e-10,
           bldc_pole_pairs: int | None = None) -> OptimiseResult:
    """The same penalised cost minimised with ``scipy.optimize.differential_evolution``
    (vectorised, seeded, ``n_coils`` integer through ``integrality``, no gradient polish:
    the penalty makes the cost discontinuous).  Ctrl-C after the first iteration returns
    the best design so far with ``interrupted=True``.

    ``bldc_pole_pairs``: size a BLDC corner instead (:mod:`actuator.motor`) with that many
    pole pairs, ``n_coils`` (turns per phase) over
    :data:`~actuator.motor.BLDC_TURNS_BOUNDS`; same cost, ranges and constraints."""
    from scipy.optimize import differential_evolution

    from dehb_io import require_number

    require_number(seed, None, "seed", 0, MAX_SEED, integer=True)
    require_number(maxiter, None, "maxiter", 1, MAX_GENERATIONS, integer=True)
    require_number(popsize, None, "popsize", 1, MAX_POP, integer=True)
    ranges = load_normalisation() if ranges is None else ranges
    history: list[float] = []
    best: list[np.ndarray] = []
    lower, upper = LOWER.copy(), UPPER.copy()
    if bldc_pole_pairs is not None:
        from actuator.motor import BLDC_TURNS_BOUNDS

        k = DESIGN_VARIABLES.index("n_coils")
        lower[k], upper[k] = BLDC_TURNS_BOUNDS

    def f(xt):
        if bldc_pole_pairs is None:
            return evaluate(np.asarray(xt).T, params, ranges)[0]
        d = as_design_arrays(np.asarray(xt).T)
        d.update(motor="bldc", pole_pairs=np.full(d["d_mc"].shape, float(bldc_pole_pairs)))
        return penalised_cost(size(d, params), ranges, params)

    def cb(intermediate_result):
        history.append(float(intermediate_result.fun))
        best[:] = [np.array(intermediate_result.x, dtype=float)]

    try:
        res = differential_evolution(
            f, list(zip(lower, upper, strict=True)), vectorized=True, updating="deferred",
            seed=seed, integrality=INTEGER, popsize=popsize, maxiter=maxiter, tol=tol,
            polish=False, callback=cb)
    except KeyboardInterrupt:
        if not best:
            raise
        n = len(history)
        return OptimiseResult("de", best[0], history[-1], n, history,
                              (n + 1) * popsize * len(DESIGN_VARIABLES), True, seed)
    # with vectorized=True scipy counts calls, not designs: count designs ourselves
    n_eval = (int(res.nit) + 1) * popsize * len(DESIGN_VARIABLES)
    return OptimiseResult("de", np.asarray(res.x, dtype=float), float(res.fun), int(res.nit),
                          history, n_eval, False, seed)


# ---- reports ---------------------------------------------------------------------------


def optimiser_report(res: OptimiseResult, params: CornerParams, ranges) -> dict:
    """The JSON object of one optimiser run (what ``dehb optimise --json`` prints): run
    facts, cost, the best design's variables, its sizing outputs and constraints."""
    design = res.design()
    rep = sizing_report(design, params)
    constraints = rep.pop("constraints")
    cf = float(cost_eq11(size(design, params), ranges))
    return {
        "method": res.method,
        "seed": res.seed,
        "generations": res.generations,
        "n_evaluations": res.n_evaluations,
        "interrupted": res.interrupted,
        "cost": res.cost,
        "cost_eq11": cf,
        "feasible": all(c["satisfied"] for c in constraints.values()),
        "design_variables": design.to_file_dict(),
        "outputs": rep,
        "constraints": constraints,
    }


def convergence_figure(results: list[OptimiseResult]):
    """Best penalised cost per generation (GA) / iteration (DE), a matplotlib Figure."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4), layout="constrained")
    ax = fig.subplots()
    for res in results:
        ax.semilogy(range(len(res.history)), res.history,
                    label=f"{res.method.upper()} seed {res.seed}")
    ax.set_xlabel("generation (GA) / iteration (DE)")
    ax.set_ylabel("best penalised cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fig


@one_set()   # the files of one call land together, or none of them
def write_optimiser_outputs(out: Path, results: list[OptimiseResult], reports: list[dict]):
    """``convergence.png``, ``best_design.yaml`` (accepted by ``dehb size --design FILE``)
    and ``result.json`` of optimiser runs (the first result is the one written as YAML)."""

    import yaml

    from dehb_io import atomic_savefig, atomic_write_text

    out = Path(out)
    atomic_savefig(convergence_figure(results), out / "convergence.png")
    d = results[0].design()
    entry = {"source": d.source, **d.to_file_dict()}
    atomic_write_text(out / "best_design.yaml", yaml.safe_dump(entry, sort_keys=False))
    atomic_write_text(out / "result.json", json_text(reports, indent=1) + "\n")
