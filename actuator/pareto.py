"""Multi-objective sizing: the Pareto front of Table 1 under the Section 3.3 constraints.

The paper calls its optimiser multi-objective but minimises one weighted sum (eq. 11), so
a designer sees one point.  Here NSGA-II (Deb et al. 2002, pymoo's ``NSGA2``: survival by
non-dominated rank and crowding distance, constraint domination) returns the whole
non-dominated set.

Problem
-------
Variables: the six of Table 1 (``actuator.params.BOUNDS``); ``n_coils`` is rounded to an
integer where a design is sized and where the front is reported, so every reported design
is a design that was sized.  The genome itself keeps a continuous ``n_coils``: rounding it
in place (a repair) makes the differential variation below step ``n_coils`` by whole
turns only, and the five seeds' hypervolumes then scatter by 5.6 % instead of 1.7 %.
Constraints: the seven of Section 3.3 as ``g = -margin <= 0``
(:func:`actuator.sizing.constraint_margins`).  Objective sets (:data:`OBJECTIVE_SETS`),
all minimised:

``paper``
    the outputs eq. (11) weighs: peak electric power ``P_el``, peak current ``I_max`` and
    maximum motor torque ``T_c``;
``informed``
    what a designer trades: time to contact ``t_cont``, holding power at ``p_max``
    (``P_hold = R_m I_max^2``, the hold after a stop), and the actuator mass of the parts
    Table 1 sizes (:func:`actuator_mass`).

Objectives are min-max normalised by **fixed** ranges (``params/pareto.yaml``: min and max
over the feasible designs of a Sobol sample of Table 1, the method of
``params/normalisation.yaml``), and the hypervolume is measured in that normalisation
against the reference point ``hv_reference`` (1.1 in every objective), so hypervolumes of
different runs compare.

Variation: differential-evolution crossover (pymoo ``DEX``, rand/1/bin, F 0.5, CR 0.5)
with polynomial mutation, random mating selection.  With NSGA-II's usual SBX crossover
the five seeds' hypervolumes scatter by 8-13 % (pop 500, 150-400 generations): the best
designs lie on a curved ridge where ``t_cont < 0.15 s`` and ``V_gap < 12 V`` are both
active and ``tau_g`` and ``l_s`` must move together (the lead's reflected screw inertia
against the gear ratio), which variable-wise SBX steps cannot follow; difference vectors
between designs can.

Refinement (:func:`refine_front`): NSGA-II alone converges slowly onto active constraints:
with pop 500 and 150 generations the paper set's hypervolumes of seeds 1-5 are
1.7558-1.8478 (5.1 % spread, max - min over the mean), and the same seeds run to 800
generations climb to 1.9067-1.9070, still moving.  The reason is what the front is: **on
the paper's three objectives it is a single design**.  Power, current and torque do not
conflict within Section 3.3: all three are least at one vertex of the feasible set, where
``t_cont = 0.15 s``, ``V_gap = 12 V`` and ``k_t = 0.01 N m/A`` are active and ``tau_g``
and ``n_coils`` sit on their Table 1 lower bounds (d_mc 20.57 mm, l_s 4.53 mm, D_rot
34.32 mm, L_rot 20.61 mm: 454.5 W, 37.88 A, 0.3788 N m), so the hypervolume measures only
how near each seed comes to that point, and a population kept diverse by crowding
approaches a vertex slowly.  The last generation's front is therefore finished by local
solves: up to ``refine_max_designs`` front designs (spread over the front) are each moved
by SLSQP to a design that dominates it (:func:`refine_design`: least sum of normalised
objectives with no objective worse, every margin kept), then stepped through ``n_coils``
one turn at a time (:func:`_refine_coils`), and the union with the unrefined front is
reduced to its non-dominated designs, near-duplicates merged.  Measured (pop 500, seeds
1-5; ``bench/bench_pareto.py --seeds 5`` at the default 120 generations): paper set, every
seed ends on that design, hypervolume 1.90704, spread 2e-10, at 60, 120 or 150
generations alike; informed set at 100/120/150 generations 1.31/0.93/1.04 % refined
(1.42 % unrefined at 150).  120 generations and the refinement cost 3.2-4.0 s of CPU at
load 5 on two cores (150 generations: 4.4-5.5 s).
Examples
--------
>>> from actuator.params import load_corner_params
>>> res = run_nsga2(load_corner_params(), seed=1, pop=40, generations=3)
>>> res.keys
('P_el_W', 'I_max_A', 'T_c_Nm')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from actuator.optimise import INTEGER, LOWER, UPPER, _progress, as_design_arrays
from actuator.params import DESIGN_VARIABLES, CornerParams, Design
from actuator.sizing import constraint_margins, size
from dehb_io import InputError, check_keys, json_text, read_yaml, require_mapping, require_number
from dehb_io.writing import one_set

PARETO_FILE = Path(__file__).resolve().parent / "params" / "pareto.yaml"

#: objective set -> output keys (units in the key), all minimised
OBJECTIVE_SETS: dict[str, tuple[str, ...]] = {
    "paper": ("P_el_W", "I_max_A", "T_c_Nm"),
    "informed": ("t_cont_s", "P_hold_W", "m_act_kg"),
}
ALL_OBJECTIVES = tuple(dict.fromkeys(k for ks in OBJECTIVE_SETS.values() for k in ks))
#: objective key -> plot label
LABELS = {"P_el_W": "peak electric power P_el [W]", "I_max_A": "peak current I_max [A]",
          "T_c_Nm": "max. motor torque T_c [N m]", "t_cont_s": "time to contact t_cont [s]",
          "P_hold_W": "holding power at p_max [W]", "m_act_kg": "actuator mass [kg]"}
#: defaults: the GA's population (Section 3.3) and the generations at which five seeds'
#: refined hypervolumes agree within 2 % with time to spare in a 5 s run (module docstring)
DEFAULT_POP = 500
DEFAULT_GENERATIONS = 120
#: design-variable columns of pareto.csv: (key in the file, factor SI -> file unit)
FILE_COLUMNS = (("d_mc_mm", 1e3), ("l_s_mm", 1e3), ("tau_g", 1.0), ("D_rot_mm", 1e3),
                ("L_rot_mm", 1e3), ("n_coils", 1.0))


@dataclass(frozen=True)
class ParetoSettings:
    """The fixed data of the multi-objective sizing (``params/pareto.yaml``)."""

    stator_split_ratio: float
    ranges: dict[str, tuple[float, float]]
    hv_reference: float
    de_F: float
    de_CR: float
    refine_max_designs: int
    refine_fd_step: float
    refine_margin: float
    refine_max_iter: int
    merge_tol: float


def load_pareto_settings(path: str | Path = PARETO_FILE) -> ParetoSettings:
    """Read ``pareto.yaml``; every key checked, bad values raise :class:`InputError`."""
    data = require_mapping(read_yaml(path), path)
    scalar = ("stator_split_ratio", "hv_reference", "de_F", "de_CR", "refine_max_designs",
              "refine_fd_step", "refine_margin", "refine_max_iter", "merge_tol")
    check_keys(data, {*scalar, "ranges", "source"}, path, required=(*scalar, "ranges"))
    v = {"stator_split_ratio": require_number(data["stator_split_ratio"], path,
                                              "stator_split_ratio", 0.2, 0.95),
         "hv_reference": require_number(data["hv_reference"], path, "hv_reference", 1.0, 10.0),
         "de_F": require_number(data["de_F"], path, "de_F", 0.05, 2.0),
         "de_CR": require_number(data["de_CR"], path, "de_CR", 0.0, 1.0),
         "refine_fd_step": require_number(data["refine_fd_step"], path, "refine_fd_step",
                                          1e-10, 1e-3),
         "refine_margin": require_number(data["refine_margin"], path, "refine_margin",
                                         0.0, 1e-3),
         "merge_tol": require_number(data["merge_tol"], path, "merge_tol", 0.0, 1e-2)}
    for k in ("refine_max_designs", "refine_max_iter"):
        v[k] = require_number(data[k], path, k, 0, 10_000, integer=True)
    ranges_in = require_mapping(data["ranges"], path, "ranges")
    check_keys(ranges_in, ALL_OBJECTIVES, path, "ranges.", required=ALL_OBJECTIVES)
    ranges = {}
    for k in ALL_OBJECTIVES:
        e = require_mapping(ranges_in[k], path, f"ranges.{k}")
        check_keys(e, {"min", "max"}, path, f"ranges.{k}.", required=("min", "max"))
        lo = require_number(e["min"], path, f"ranges.{k}.min")
        hi = require_number(e["max"], path, f"ranges.{k}.max")
        if not hi > lo:
            raise InputError(path, f"ranges.{k}", f"max {hi!r} must exceed min {lo!r}")
        ranges[k] = (lo, hi)
    return ParetoSettings(ranges=ranges, **v)


# ---- objectives ------------------------------------------------------------------------


def actuator_mass(D_rot, L_rot, m_mc, p: CornerParams, split_ratio: float):
    """Mass of the parts Table 1 sizes [kg]: the rotor (eq. 9's cylinder at its 70/30
    steel-copper density), the stator as a steel annulus of outer diameter
    ``D_rot / split_ratio`` over the rotor's length, and the MC piston (``m_mc``, eq. 3a).

    Housing, gear, screw and caliper are the same for every design and left out, so this
    ranks designs, it does not weigh a corner.  NaN for a catalogue motor (no geometry).
    """
    D, L = np.asarray(D_rot, dtype=float), np.asarray(L_rot, dtype=float)
    rotor = p.rho_rot * np.pi * D**2 / 4.0 * L
    stator = p.rho_steel * np.pi / 4.0 * ((D / split_ratio) ** 2 - D**2) * L
    return rotor + stator + np.asarray(m_mc)


def sized_outputs(design: dict | Design, p: CornerParams, settings: ParetoSettings) -> dict:
    """:func:`~actuator.sizing.size` outputs plus ``m_act_kg`` (:func:`actuator_mass`)."""
    d = design.as_arrays() if isinstance(design, Design) else design
    out = dict(size(d, p))
    out["m_act_kg"] = actuator_mass(d.get("D_rot", np.nan), d.get("L_rot", np.nan),
                                    out["m_mc_kg"], p, settings.stator_split_ratio)
    return out


def normalise(F, keys, settings: ParetoSettings):
    """Objectives ``(n, k)`` min-max normalised by the fixed ranges of ``pareto.yaml``."""
    lo = np.array([settings.ranges[k][0] for k in keys])
    hi = np.array([settings.ranges[k][1] for k in keys])
    return (np.asarray(F, dtype=float) - lo) / (hi - lo)


def hypervolume(F, keys, settings: ParetoSettings) -> float:
    """Hypervolume of objectives ``F`` (raw units, ``(n, k)``) in the fixed normalisation
    against ``hv_reference`` in every objective; points beyond the reference add nothing."""
    from pymoo.indicators.hv import HV

    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.size == 0:
        return 0.0
    ref = np.full(len(keys), settings.hv_reference)
    return float(HV(ref_point=ref)(normalise(F, keys, settings)))


def _objective_ranges(p: CornerParams, settings: ParetoSettings, n_log2: int = 20,
                      seed: int = 0) -> dict[str, tuple[float, float]]:
    """How ``pareto.yaml``'s ranges were made: min and max of every objective over the
    feasible designs of the Sobol sample of :func:`actuator.optimise.feasible_sobol_sample`."""
    from actuator.optimise import feasible_sobol_sample

    X, out, ok = feasible_sobol_sample(p, n_log2, seed)
    d = as_design_arrays(X)
    out["m_act_kg"] = actuator_mass(d["D_rot"], d["L_rot"], out["m_mc_kg"], p,
                                    settings.stator_split_ratio)
    return {k: (float(np.min(out[k][ok])), float(np.max(out[k][ok]))) for k in ALL_OBJECTIVES}


# ---- result ----------------------------------------------------------------------------


@dataclass
class ParetoResult:
    """The non-dominated feasible designs of one NSGA-II run.

    ``X`` (n, 6) design variables (SI, ``DESIGN_VARIABLES`` order), sorted by the first
    objective; ``F`` (n, k) the objectives ``keys`` in their units; ``outputs`` every
    sizing output of the front designs; ``hv_history`` (generation, hypervolume) pairs of
    NSGA-II's own front; ``hypervolume_nsga2`` that of its last generation and
    ``hypervolume`` the reported front's (after the refinement when ``refined``).
    """

    objective_set: str
    keys: tuple[str, ...]
    X: np.ndarray
    F: np.ndarray
    outputs: dict[str, np.ndarray]
    hypervolume: float
    generations: int
    n_evaluations: int
    seed: int
    pop: int
    hv_history: list[tuple[int, float]] = field(default_factory=list)
    interrupted: bool = False
    hypervolume_nsga2: float = float("nan")
    refined: bool = False

    def design(self, i: int, name: str | None = None) -> Design:
        """Front design ``i`` as a :class:`~actuator.params.Design`."""
        v = dict(zip(DESIGN_VARIABLES, (float(a) for a in self.X[i]), strict=True))
        return Design(name=name or f"nsga2-seed{self.seed}-{i}",
                      source=f"dehb optimise --method nsga2 --seed {self.seed}, front row {i}",
                      **v)

    def csv_text(self) -> str:
        """``pareto.csv``: one row per non-dominated design, the variables in the design
        file's units, then every objective of both sets and the peak voltage (units in
        the column names)."""
        # an empty front (no feasible design) has no outputs: its header still names the
        # objectives, so the file reads as the same table with no rows
        extra = tuple(k for k in (*self.keys, *ALL_OBJECTIVES, "V_max_V", "E_el_Wh")
                      if k in self.outputs or (len(self.X) == 0 and k in self.keys))
        cols = [c for c, _ in FILE_COLUMNS] + list(dict.fromkeys(extra))
        lines = [",".join(cols)]
        for i in range(len(self.X)):
            row = [f"{self.X[i, j] * f:.10g}" for j, (_, f) in enumerate(FILE_COLUMNS)]
            row += [f"{float(self.outputs[k][i]):.10g}" for k in cols[len(FILE_COLUMNS):]]
            lines.append(",".join(row))
        return "\n".join(lines) + "\n"


# ---- NSGA-II ---------------------------------------------------------------------------


def scored(X, p: CornerParams, keys, settings: ParetoSettings):
    """Normalised objectives ``keys`` and Section 3.3 margins (positive: met) of designs
    ``X`` (rows of ``DESIGN_VARIABLES``, SI).  A design the framework cannot size (inf
    outputs) is far off (objective 1e6) and infeasible (margin -1e3)."""
    o = sized_outputs(as_design_arrays(X), p, settings)
    F = normalise(np.column_stack([o[k] for k in keys]), keys, settings)
    G = np.column_stack(list(constraint_margins(o, p).values()))
    return np.where(np.isfinite(F), F, 1e6), np.where(np.isfinite(G), G, -1e3)


def _make_problem(p: CornerParams, keys, settings: ParetoSettings):
    from pymoo.core.problem import Problem

    class SizingProblem(Problem):
        """Table 1 box, Section 3.3 constraints, normalised objectives; one ``size()`` call
        per population."""

        def __init__(self):
            super().__init__(n_var=len(DESIGN_VARIABLES), n_obj=len(keys),
                             n_ieq_constr=len(constraint_margins_keys()), xl=LOWER, xu=UPPER)

        def _evaluate(self, X, out, *args, **kwargs):
            F, G = scored(_round_coils(X), p, keys, settings)
            out["F"], out["G"] = F, -G

    return SizingProblem()


def constraint_margins_keys() -> tuple[str, ...]:
    """Names of the Section 3.3 constraints, in the order of the problem's ``G``."""
    from actuator.sizing import CONSTRAINTS

    return tuple(CONSTRAINTS)


def _seeded_dex(F: float, CR: float):
    """pymoo's ``DEX`` with its bound repair drawn from the run's random state.

    pymoo 0.6.2's ``DEX.do`` calls ``repair_random_init`` without the algorithm's
    ``random_state``, so offspring pushed outside Table 1 are re-drawn from a fresh,
    unseeded generator and the same seed gives a different front.  The repair is handed
    the run's generator for the duration of the call.
    """
    import functools

    import pymoo.operators.crossover.dex as dex

    class SeededDEX(dex.DEX):
        def do(self, problem, pop, parents=None, *args, random_state, **kwargs):
            unseeded = dex.repair_random_init
            dex.repair_random_init = functools.partial(unseeded, random_state=random_state)
            try:
                return super().do(problem, pop, parents, *args, random_state=random_state,
                                  **kwargs)
            finally:
                dex.repair_random_init = unseeded

    return SeededDEX(F=F, CR=CR)


def _round_coils(X) -> np.ndarray:
    """Design variables with ``n_coils`` rounded to an integer (a copy)."""
    X = np.array(X, dtype=float)
    X[:, INTEGER] = np.round(X[:, INTEGER])
    return X


def _front_designs(alg) -> np.ndarray:
    """Design variables of the feasible non-dominated set of ``alg``'s population (a copy)."""
    opt = alg.opt
    if opt is None or len(opt) == 0:
        return np.empty((0, len(DESIGN_VARIABLES)))
    feas = np.asarray(opt.get("FEAS")).ravel()
    # two genomes whose n_coils round alike are one design
    return np.unique(_round_coils(np.asarray(opt.get("X"), dtype=float)[feas]), axis=0)


def _front(X, p, keys, settings):
    """Objectives (raw units) and outputs of front designs ``X``, all sorted by the
    objectives (lexicographic, first objective first)."""
    if len(X) == 0:
        return X, np.empty((0, len(keys))), {}
    out = sized_outputs(as_design_arrays(X), p, settings)
    F = np.column_stack([out[k] for k in keys])
    order = np.lexsort(F.T[::-1])
    return X[order], F[order], {k: np.asarray(v)[order] for k, v in out.items()}


def non_dominated(F) -> np.ndarray:
    """Mask of the rows of ``F`` ``(n, k)`` (minimised) that no other row dominates."""
    F = np.asarray(F, dtype=float)
    dom = np.zeros(len(F), dtype=bool)
    for i in range(len(F)):
        dom[i] = np.any(np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1))
    return ~dom


def _spread_subset(Fn, n: int) -> np.ndarray:
    """Indices of ``n`` rows of normalised objectives ``Fn`` spread over the front: the best
    row of every objective first, then each time the row farthest from those chosen
    (farthest-point sampling; ties to the lowest index, so deterministic)."""
    if len(Fn) <= n:
        return np.arange(len(Fn))
    chosen = list(dict.fromkeys(int(i) for i in np.argmin(Fn, axis=0)))[:n]
    d = np.min(np.linalg.norm(Fn[:, None, :] - Fn[chosen][None, :, :], axis=2), axis=1)
    while len(chosen) < n:
        i = int(np.argmax(d))
        chosen.append(i)
        d = np.minimum(d, np.linalg.norm(Fn - Fn[i], axis=1))
    return np.sort(np.array(chosen))


def refine_design(x0, params: CornerParams, keys, settings: ParetoSettings,
                  f_bound=None) -> np.ndarray:
    """A design that dominates (or equals) front design ``x0``, by a local solve along the
    active constraints.

    SLSQP over the five continuous variables of Table 1 (scaled to the unit box, ``n_coils``
    held at ``x0``'s integer): minimise the sum of the normalised objectives subject to every
    Section 3.3 margin ``>= refine_margin`` and every objective no worse than at ``x0``, so
    the result can only move towards the ideal.  The gradients are forward differences
    (step ``refine_fd_step``) from one vectorised :func:`size` call per point.  Returns
    ``x0`` itself when the solve ends anywhere the sizing does not confirm as feasible and
    dominating.  ``f_bound`` (normalised objectives) replaces ``x0``'s objectives as the
    bound, so that a start that is not itself feasible (another ``n_coils``) can be solved
    for a design dominating a given one.  Deterministic (SLSQP draws no random numbers).
    """
    from scipy.optimize import minimize

    lo, hi = LOWER[~INTEGER], UPPER[~INTEGER]
    span, nv, h = hi - lo, int(np.sum(~INTEGER)), settings.refine_fd_step

    def evaluate(X):
        return scored(X, params, keys, settings)

    def design(Z):
        X = np.empty((len(Z), len(DESIGN_VARIABLES)))
        X[:, ~INTEGER], X[:, INTEGER] = lo + Z * span, x0[INTEGER]
        return X

    f0 = evaluate(x0[None, :])[0][0] if f_bound is None else np.asarray(f_bound, dtype=float)
    memo: dict[bytes, tuple] = {}

    def at(z):
        # value and forward-difference gradient of cost and constraints from one call
        key = z.tobytes()
        if key not in memo:
            F, G = evaluate(design(np.vstack([z, z + h * np.eye(nv)])))
            cost, C = F.sum(axis=1), np.concatenate([G - settings.refine_margin, f0 - F], 1)
            memo.clear()
            memo[key] = (cost[0], (cost[1:] - cost[0]) / h, C[0], (C[1:] - C[0]).T / h)
        return memo[key]

    z0 = (x0[~INTEGER] - lo) / span
    r = minimize(lambda z: at(z)[0], z0, jac=lambda z: at(z)[1], method="SLSQP",
                 bounds=[(0.0, 1.0)] * nv,
                 constraints=[{"type": "ineq", "fun": lambda z: at(z)[2],
                               "jac": lambda z: at(z)[3]}],
                 options={"maxiter": settings.refine_max_iter, "ftol": 1e-12})
    x = design(np.clip(r.x, 0.0, 1.0)[None, :])
    F, G = evaluate(x)
    return x[0] if np.all(G >= 0.0) and np.all(F[0] <= f0) else np.array(x0, dtype=float)


def _refine_coils(x, params: CornerParams, keys, settings: ParetoSettings) -> np.ndarray:
    """Refined design ``x`` stepped through ``n_coils`` one turn at a time: from ``x`` at
    ``n_coils -+ 1`` a :func:`refine_design` solve bounded by ``x``'s objectives; the step
    that dominates ``x`` with the lower objective sum is taken, and steps go on in its
    direction until none dominates (``n_coils`` is the one integer of Table 1, and the
    continuous solve cannot cross it)."""
    j = int(np.flatnonzero(INTEGER)[0])
    lo, hi = LOWER[j], UPPER[j]

    def objectives(x):
        """Normalised objectives of design ``x``; inf when it violates Section 3.3."""
        F, G = scored(np.atleast_2d(x), params, keys, settings)
        return F[0] if np.all(G >= 0.0) else np.full(len(keys), np.inf)

    def step(x, d):
        if not lo <= x[j] + d <= hi:
            return None
        start = x.copy()
        start[j] += d
        f = objectives(x)
        y = refine_design(start, params, keys, settings, f_bound=f)
        fy = objectives(y)
        return y if y[j] == start[j] and np.all(fy <= f) and np.any(fy < f) else None

    tries = [(d, y) for d in (-1.0, 1.0) if (y := step(x, d)) is not None]
    if not tries:
        return x
    d, x = min(tries, key=lambda t: float(np.sum(objectives(t[1]))))
    while (y := step(x, d)) is not None:
        x = y
    return x


def refine_front(X, params: CornerParams, keys, settings: ParetoSettings) -> np.ndarray:
    """The front after local refinement (:func:`refine_design`) of at most
    ``refine_max_designs`` of its designs (:func:`_spread_subset` when there are more),
    merged with the unrefined ones: the feasible non-dominated set of both, designs whose
    normalised objectives all agree within ``merge_tol`` of a kept one counted once."""
    X = np.asarray(X, dtype=float)
    if len(X) == 0 or settings.refine_max_designs == 0:
        return X
    X, F = _front(X, params, keys, settings)[:2]
    pick = _spread_subset(normalise(F, keys, settings), settings.refine_max_designs)
    R = _merged_front(np.array([refine_design(X[i], params, keys, settings) for i in pick]),
                      params, keys, settings)
    # the integer steps only from the distinct refined designs: on the paper's objectives
    # the refined designs meet in one or two points
    R = np.array([_refine_coils(x, params, keys, settings) for x in R])
    return _merged_front(np.vstack([X, R]), params, keys, settings)


def _merged_front(X, params: CornerParams, keys, settings: ParetoSettings) -> np.ndarray:
    """The non-dominated designs of ``X`` (sorted as :func:`_front`), designs whose
    normalised objectives all agree within ``merge_tol`` of a kept one counted once."""
    X, F = _front(np.unique(X, axis=0), params, keys, settings)[:2]
    keep = non_dominated(F)
    X, Fn = X[keep], normalise(F[keep], keys, settings)
    kept: list[int] = []
    for i in range(len(X)):
        if not kept or np.min(np.max(np.abs(Fn[kept] - Fn[i]), axis=1)) > settings.merge_tol:
            kept.append(i)
    return X[kept]


def run_nsga2(params: CornerParams, seed: int, *, objectives: str = "paper",
              pop: int = DEFAULT_POP, generations: int = DEFAULT_GENERATIONS,
              settings: ParetoSettings | None = None, hv_every: int = 0,
              refine: bool = True, progress: bool | None = False,
              callback: Callable[[int, np.ndarray], None] | None = None) -> ParetoResult:
    """NSGA-II over Table 1 (module docstring).  Same inputs and ``seed`` -> the same front,
    bit for bit.

    ``refine`` (default) ends the run with :func:`refine_front`: the last generation's
    front moved onto the active constraints by local solves (module docstring);
    ``hypervolume_nsga2`` keeps the hypervolume before it.  ``hv_every > 0`` records the
    hypervolume every that many generations (and at the last, before the refinement).
    ``callback(generation, front_X)`` runs after each generation; a ``KeyboardInterrupt``
    there or from Ctrl-C ends the run and returns the front of the last finished
    generation, unrefined, with ``interrupted=True``.  ``progress=None`` shows a tqdm bar
    on stderr when it is a terminal.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.sampling.lhs import LHS
    from pymoo.operators.selection.rnd import RandomSelection

    if objectives not in OBJECTIVE_SETS:
        raise ValueError(f"objectives must be one of {tuple(OBJECTIVE_SETS)}, "
                         f"got {objectives!r}")
    if pop < 4:
        raise ValueError("pop must be >= 4")
    if generations < 1:
        raise ValueError("generations must be >= 1")
    settings = load_pareto_settings() if settings is None else settings
    keys = OBJECTIVE_SETS[objectives]
    alg = NSGA2(pop_size=pop, sampling=LHS(), selection=RandomSelection(),
                crossover=_seeded_dex(settings.de_F, settings.de_CR), mutation=PM(eta=20),
                eliminate_duplicates=True)
    alg.setup(_make_problem(params, keys, settings), termination=("n_gen", generations),
              seed=seed, verbose=False)

    X_done, gen_done, n_eval = np.empty((0, len(DESIGN_VARIABLES))), 0, 0
    history: list[tuple[int, float]] = []
    interrupted = False
    bar = _progress(generations, progress, desc="NSGA-II")
    try:
        while alg.has_next():
            alg.next()
            # the generation is finished only once next() returns: copy its front now, so
            # an interrupt inside the following next() cannot leave a half-made one
            X_done, gen_done = _front_designs(alg), gen_done + 1
            n_eval = int(alg.evaluator.n_eval)
            if hv_every and (gen_done % hv_every == 0 or not alg.has_next()):
                F = _front(X_done, params, keys, settings)[1]
                history.append((gen_done, hypervolume(F, keys, settings)))
            bar.update(1)
            if callback is not None:
                callback(gen_done, X_done)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    hv_nsga2 = hypervolume(_front(X_done, params, keys, settings)[1], keys, settings)
    if refine and not interrupted:
        X_done = refine_front(X_done, params, keys, settings)
    X, F, out = _front(X_done, params, keys, settings)
    return ParetoResult(objectives, keys, X, F, out, hypervolume(F, keys, settings), gen_done,
                        n_eval, seed, pop, history, interrupted, hv_nsga2,
                        bool(refine and not interrupted))


# ---- reference designs and plots -------------------------------------------------------


def reference_points(params: CornerParams, settings: ParetoSettings, ga_seed: int = 1,
                     ga_ranges: dict | None = None) -> dict[str, dict]:
    """The designs placed on the front's plots: Table 2a (``optimised``), the project's GA
    optimum (:func:`actuator.optimise.run_ga` at the paper's settings, ``ga_seed``) and
    Solution A.  ``{label: {"outputs": {key: float}, "feasible": bool}}``."""
    from actuator.optimise import feasible, run_ga
    from actuator.params import get_design

    ga = run_ga(params, ga_seed, ranges=ga_ranges)
    designs = {"Table 2a": get_design("optimised"),
               f"GA optimum (seed {ga_seed})": ga.design(),
               "Solution A": get_design("solution-a")}
    points = {}
    for label, d in designs.items():
        out = sized_outputs(d, params, settings)
        points[label] = {"outputs": {k: float(out[k]) for k in ALL_OBJECTIVES},
                         "feasible": bool(feasible(out, params))}
    return points


_MARKERS = {"Table 2a": ("*", "tab:red"), "Solution A": ("s", "tab:green")}


def plot_front(result: ParetoResult, points: dict[str, dict] | None = None):
    """Pairwise projections of the front (colour: the third objective), with the
    reference designs of :func:`reference_points` (hollow when they violate Section 3.3).
    Returns the figure (a matplotlib Figure, no pyplot)."""
    from matplotlib.figure import Figure

    k = result.keys
    pairs = [(0, 1), (0, 2), (1, 2)] if len(k) == 3 else [(0, 1)]
    fig = Figure(figsize=(5.2 * len(pairs), 4.3), layout="constrained")
    axs = fig.subplots(1, len(pairs), squeeze=False)
    for ax, (i, j) in zip(axs[0], pairs, strict=True):
        c = 3 - i - j if len(k) == 3 else None
        sc = ax.scatter(result.F[:, i], result.F[:, j], s=12,
                        c=None if c is None else result.F[:, c], cmap="viridis",
                        label=f"NSGA-II front ({len(result.F)})")
        if c is not None:
            fig.colorbar(sc, ax=ax, label=LABELS[k[c]])
        for label, pt in (points or {}).items():
            x, y = pt["outputs"][k[i]], pt["outputs"][k[j]]
            if not (np.isfinite(x) and np.isfinite(y)):
                continue
            m, col = _MARKERS.get(label, ("D", "tab:orange"))
            ax.scatter([x], [y], marker=m, s=110, edgecolors=col, linewidths=1.6,
                       facecolors=col if pt["feasible"] else "none",
                       label=label + ("" if pt["feasible"] else " (violates Sec. 3.3)"))
        ax.set_xlabel(LABELS[k[i]])
        ax.set_ylabel(LABELS[k[j]])
        ax.grid(alpha=0.3)
    axs[0][0].legend(fontsize=8)
    fig.suptitle(f"Pareto front, {result.objective_set} objectives, NSGA-II seed {result.seed}: "
                 f"pop {result.pop}, {result.generations} generations, "
                 f"hypervolume {result.hypervolume:.4f}")
    return fig


def plot_hypervolume(result: ParetoResult):
    """Hypervolume per recorded generation (the run's convergence).  Returns the figure
    (a matplotlib Figure, no pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4), layout="constrained")
    ax = fig.subplots()
    if result.hv_history:
        g, hv = zip(*result.hv_history, strict=True)
        ax.plot(g, hv, "k.-", label="NSGA-II front")
        if result.refined:
            ax.plot([g[-1]], [result.hypervolume], "r*", ms=12,
                    label="after the local refinement")
            ax.legend(fontsize=8)
    ax.set_xlabel("generation")
    ax.set_ylabel("hypervolume (normalised objectives, ref. 1.1)")
    ax.set_title(f"NSGA-II seed {result.seed}, {result.objective_set} objectives")
    ax.grid(alpha=0.3)
    return fig


def summary(result: ParetoResult, points: dict[str, dict] | None = None) -> dict:
    """The JSON object of ``dehb optimise --method nsga2``: run, hypervolume, the front's
    extremes per objective, and the reference designs with whether a front design
    dominates each."""
    rep = {"method": "nsga2", "objective_set": result.objective_set,
           "objectives": list(result.keys), "seed": result.seed, "pop": result.pop,
           "generations": result.generations, "n_evaluations": result.n_evaluations,
           "interrupted": result.interrupted, "n_front": int(len(result.F)),
           "hypervolume": result.hypervolume, "refined": result.refined,
           "hypervolume_nsga2": result.hypervolume_nsga2,
           "hv_history": [[g, h] for g, h in result.hv_history],
           "front_min": {k: float(np.min(result.F[:, i])) if len(result.F) else None
                         for i, k in enumerate(result.keys)},
           "front_max": {k: float(np.max(result.F[:, i])) if len(result.F) else None
                         for i, k in enumerate(result.keys)}}
    if points:
        rep["reference_designs"] = {}
        for label, pt in points.items():
            f = np.array([pt["outputs"][k] for k in result.keys])
            dom = bool(np.any(np.all(result.F <= f, axis=1) & np.any(result.F < f, axis=1))) \
                if np.all(np.isfinite(f)) and len(result.F) else None
            rep["reference_designs"][label] = {**pt, "dominated_by_front": dom}
    return rep


@one_set()   # the files of one call land together, or none of them
def write_pareto_outputs(out_dir, result: ParetoResult, points: dict, report: dict) -> list:
    """``pareto.csv``, ``pareto.png``, ``hypervolume.png`` and ``pareto.json`` (the
    :func:`summary`) of one NSGA-II run in ``out_dir``."""
    from pathlib import Path

    from dehb_io import atomic_savefig, atomic_write_text

    out = Path(out_dir)
    return [atomic_write_text(out / "pareto.csv", result.csv_text()),
            atomic_savefig(plot_front(result, points), out / "pareto.png"),
            atomic_savefig(plot_hypervolume(result), out / "hypervolume.png"),
            atomic_write_text(out / "pareto.json", json_text(report, indent=1) + "\n")]
