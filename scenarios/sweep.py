"""Sweeps: a design of experiments over scenario keys, run on Dask distributed.

A sweep spec (YAML) names a base scenario and the axes to vary::

    base: emergency_130.yaml          # a scenario file, relative to the spec, or the
                                      # name of a shipped one (emergency_130)
    sample: grid                      # grid | lhs | sobol                     [grid]
    n: 1000                           # runs, for lhs / sobol only
    seed: 1                           # for lhs / sobol                         [0]
    axes:                             # any scenario key by its dotted path
      initial_speed_kmh: [50, 80, 100, 130]
      tyre.mu_scale: {range: [0.3, 1.0], n: 8}     # n points, ends included (grid)
      actuator.design: [optimised, solution-a]
      road.segments[0].mu_left: {range: [0.2, 1.0]}  # lhs / sobol: no n per axis
    keep_traces: false                # trace.csv per run only when asked        [false]

``grid`` is the Cartesian product of the axes, the first axis varying slowest.  ``lhs``
(Latin hypercube) and ``sobol`` (scrambled Sobol', a power-of-two ``n`` keeps its balance)
draw ``n`` points of the unit cube with :mod:`scipy.stats.qmc` and ``seed``: a range axis
maps its coordinate onto ``[lo, hi]``, a list axis picks ``values[floor(u * len)]``.
String values that name files (``.yaml``, ``.yml``, ``.tir`` or a ``/``) are relative to the
spec.  Everything is checked before anything runs -- the spec's shape (pydantic), the base
scenario, every axis value (a range by its ends; a name or file value also by reading the
parameter set it names: an unknown design, vehicle or tyre file) and then every generated
scenario through the scenario schema -- and the first problem is one
:class:`~dehb_io.InputError` naming the file and the key
(``sweep.yaml: axes.tyre.mu_scale: 1.7 is above the maximum 1.5``).

The engine (:func:`simulate_many`, :func:`run_sweep`) sends chunks of validated scenarios
to Dask workers (a ``LocalCluster`` of one single-threaded worker process per core by
default, or any running cluster).  A worker prepares each parameter set once per sweep
(:func:`scenarios.closed_loop.prepare`: parsing and packing cost more than the loop), draws
no plots and writes a trace only when asked; it returns one row per run: the metrics of
:data:`METRICS` and a status, ``ok`` or the one-line error of a run the schema let through
but the run rejected.  A bug (any other exception) stops the sweep; the finished rows stay.

:func:`run_sweep` writes into ``DIR``:

- ``parts/part-NNNNNN.parquet``: the rows as their chunks finish (each file atomic), so an
  interrupted sweep keeps them and ``resume=True`` runs only the runs they lack;
- ``sweep.json``: the spec and a fingerprint of every run's scenario and of the parameter files
  the runs read (resume checks it);
- ``results.parquet`` and ``results.csv``: every row sorted by run id (column ``run``, the
  axes by their dotted paths, the metrics, ``status``); the same spec gives the same bytes
  whether it ran in one go, was interrupted and resumed, or ran on another cluster;
- ``report.md`` and its PNGs (:mod:`scenarios.sweep_report`);
- ``traces/run-NNNNNN.csv`` with ``keep_traces`` (written by the workers: on a remote
  cluster, on their file system).
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import functools
import hashlib
import itertools
import json
import logging
import math
import os
import re
import uuid
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    StrictBool,
    StrictInt,
    StrictStr,
    Tag,
    ValidationError,
)

from dehb_io import (
    InputError,
    atomic_write_bytes,
    atomic_write_text,
    json_text,
    read_yaml,
    require_mapping,
    shown,
)

MAX_RUNS = 10**6
FILE_SUFFIXES = (".yaml", ".yml", ".tir")

#: summary metrics, one table column each: (column, arrow type name, description)
METRICS: tuple[tuple[str, str, str], ...] = (
    ("mfdd_mps2", "float64", "MFDD (R13-H) [m/s^2]"),
    ("stopping_distance_m", "float64", "stopping distance [m]"),
    ("stop_time_s", "float64", "standstill at [s]"),
    ("distance_travelled_m", "float64", "distance from the brake demand to the run's end [m]"),
    ("v_end_kmh", "float64", "speed at the run's end [km/h]"),
    ("energy_J", "float64", "electric energy to standstill, four corners [J]"),
    ("peak_current_A", "float64", "peak current, any corner [A]"),
    ("peak_power_W", "float64", "peak electric power, any corner [W]"),
    ("abs_cycles", "int64", "ABS cycles, four corners"),
    ("longest_lock_s", "float64", "longest wheel lock, any corner [s]"),
    ("stopped", "bool", "at rest before the end of the run"),
    ("spun", "bool", "turned more than 90 deg or slid backwards before rest"),
)
METRIC_NAMES = tuple(m[0] for m in METRICS)


# ---------------------------------------------------------------------------- the spec

def _number(v: Any) -> int | float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"expected a number, got {v!r}")
    if not math.isfinite(v):
        raise ValueError(f"expected a finite number, got {v!r}")
    return v


def _scalar(v: Any) -> bool | int | float | str | dict:
    return v if isinstance(v, bool | str | dict) else _number(v)


_Number = Annotated[Any, PlainValidator(_number)]
_Scalar = Annotated[Any, PlainValidator(_scalar)]


class RangeAxis(BaseModel):
    """``{range: [lo, hi], n: N}``: N points from lo to hi (grid), or [lo, hi] for lhs/sobol."""

    model_config = ConfigDict(extra="forbid")
    range: tuple[_Number, _Number]
    n: StrictInt | None = Field(None, ge=2, le=MAX_RUNS)


def _axis_kind(v: Any) -> str | None:
    if isinstance(v, list):
        return "values"
    return "range" if isinstance(v, dict | RangeAxis) else None


Axis = Annotated[
    Annotated[list[_Scalar], Tag("values")] | Annotated[RangeAxis, Tag("range")],
    Discriminator(_axis_kind, custom_error_type="axis",
                  custom_error_message="expected a list of values or {range: [lo, hi], n: N}"),
]
_TAGS = ("values", "range")


class SweepSpec(BaseModel):
    """The sweep spec's shape; :func:`load_spec` adds the checks that need the schema."""

    model_config = ConfigDict(extra="forbid")
    base: StrictStr
    sample: Literal["grid", "lhs", "sobol"] = "grid"
    n: StrictInt | None = Field(None, ge=1, le=MAX_RUNS)
    seed: StrictInt = Field(0, ge=0)
    axes: dict[StrictStr, Axis]
    keep_traces: StrictBool = False


def _loc(loc: tuple) -> str:
    """pydantic's error location as the spec's key path (``axes.tyre.mu_scale.range``); the
    union tags pydantic inserts after an axis name are not keys of the file."""
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif i == 2 and loc[0] == "axes" and part in _TAGS:
            continue
        else:
            out += f".{part}" if out else str(part)
    return out


def _spec_error(src: Path, exc: ValidationError) -> InputError:
    err = exc.errors()[0]
    msg = err["msg"]
    msg = msg[len("Value error, "):] if msg.startswith("Value error, ") else msg
    if err["type"] == "missing":
        msg = "missing required key"
    elif err["type"] == "extra_forbidden":
        model = SweepSpec if len(err["loc"]) == 1 else RangeAxis
        msg = f"unknown key (allowed: {', '.join(sorted(model.model_fields))})"
    elif err["type"] not in ("axis", "value_error") and not isinstance(err.get("input"),
                                                                       dict | list | None):
        msg = f"{msg}, got {err['input']!r}"
    return InputError(src, _loc(err["loc"]) or None, msg[0].lower() + msg[1:])


@dataclasses.dataclass(frozen=True)
class Run:
    """One run of a sweep: its id, the value of every axis, and the validated scenario."""

    run_id: int
    values: dict
    scenario: Any


@dataclasses.dataclass(frozen=True)
class SweepPlan:
    """A validated spec expanded into its runs."""

    source: Path
    spec: SweepSpec
    base_path: Path
    axes: tuple[str, ...]
    runs: tuple[Run, ...]

    @functools.cached_property
    def axis_types(self) -> dict[str, str]:
        """Each axis's column type: bool, int64, float64 or string (mixed values)."""
        return {a: _axis_type([r.values[a] for r in self.runs]) for a in self.axes}

    def fingerprint(self) -> str:
        """A hash of every run's scenario and of the content of every parameter file the
        runs can read: resume refuses a plan that is not the same.  A scenario names its
        vehicle, tyre, designs, gains and ECU sets by path or by shipped name, so the hash
        covers each file a run names by path and every shipped parameter file (the
        defaults are read from there too): a vehicle file edited between an interrupted
        sweep and its resume would otherwise mix rows of two cars."""
        h = hashlib.sha256()
        files: set[Path] = set(_shipped_parameter_files())
        for r in self.runs:
            h.update(repr((r.run_id, r.values, r.scenario)).encode())
            files.update(_named_files(r.scenario))
        for f in sorted(files):
            h.update(str(f).encode())
            h.update(hashlib.sha256(f.read_bytes()).digest())
        return h.hexdigest()


def _shipped_parameter_files() -> list[Path]:
    root = Path(__file__).resolve().parents[1]
    return [f for d in ("actuator/params", "controllers/params", "vehicle/params")
            for f in (root / d).rglob("*") if f.is_file()]


def _named_files(sc) -> list[Path]:
    """The files a scenario names by path (its string fields, and the strings in its
    tuples: the four designs)."""
    out = []
    for fld in dataclasses.fields(sc):
        v = getattr(sc, fld.name)
        for x in (v if isinstance(v, tuple) else (v,)):
            if isinstance(x, str) and os.path.isabs(x) and os.path.isfile(x):
                out.append(Path(x))
    return out


# ------------------------------------------------- the adapters to the scenario layer


def _scenario_from_dict(data: Mapping, source: str | Path):
    """The scenario schema's validation of a mapping (``source`` names it in errors and
    anchors its relative paths)."""
    from scenarios import scenario_from_dict

    return scenario_from_dict(data, source=source)


#: the per-process cache of prepared parameter sets: the token of the sweep that filled it
#: (a long-lived worker of a shared cluster starts afresh for every sweep, so an edited
#: parameter file is read again) and {parameter-set key: prepare(scenario)}
_PREPARED: dict[str, Any] = {"token": None, "sets": {}}
#: Scenario fields prepare() does not read (the loop does): scenarios differing only in
#: them share a prepared set (tests/scenarios/test_sweep_spec.py checks each one)
_LOOP_ONLY = frozenset({
    "source", "name", "description", "mu_scale", "segments", "v0", "t_brake_start",
    "p_demand", "decel_demand", "front_share", "rear_share", "ramp", "abs_enabled", "t_end",
    "dt", "vehicle_substeps", "output_dt", "plots", "write_trace", "path_radius",
    "path_offset", "steering", "steering_params"})


def _prepared(sc, token: str | None):
    from scenarios.closed_loop import prepare

    if token is None:
        return prepare(sc)
    if _PREPARED["token"] != token:
        _PREPARED["token"], _PREPARED["sets"] = token, {}
    key = tuple((f.name, getattr(sc, f.name)) for f in dataclasses.fields(sc)
                if f.name not in _LOOP_ONLY)
    sets = _PREPARED["sets"]
    if key not in sets:
        sets[key] = prepare(sc)
    return sets[key]


def _simulate(sc, prepared):
    """One closed-loop run (a :class:`~scenarios.result.Result`); a run that diverged
    raises :class:`~dehb_io.InputError` as ``dehb run`` does."""
    from scenarios import simulate

    res = simulate(sc, prepared=dict(prepared))   # simulate adds entries to its dict
    bad = res.first_non_finite()
    if bad is not None:
        raise InputError(sc.source, None, f"the simulation diverged ({bad[1]} is not a "
                         f"finite number at t = {bad[0]:g} s)")
    return res


def _finite(v) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def _metrics(summary: Mapping) -> dict:
    corners = summary["corners"].values()
    return {
        "mfdd_mps2": _finite(summary["mfdd_mps2"]),
        "stopping_distance_m": _finite(summary["stopping_distance_m"]),
        "stop_time_s": _finite(summary["stop_time_s"]),
        "distance_travelled_m": _finite(summary["distance_travelled_m"]),
        "v_end_kmh": _finite(summary["v_end_kmh"]),
        "energy_J": _finite(summary["energy_total_J"]),
        "peak_current_A": _finite(summary["peak_current_A"]),
        "peak_power_W": _finite(summary["peak_power_W"]),
        "abs_cycles": int(sum(c["abs_cycles"] for c in corners)),
        "longest_lock_s": _finite(max(c["longest_lock_s"] for c in corners)),
        "stopped": bool(summary["stopped"]),
        "spun": bool(summary["spun"]),
    }


def summary_of(res) -> dict:
    """An ``extract`` for :func:`simulate_many`: the run's whole ``summary.json`` dict."""
    return {"summary": res.summary()}


def run_row(sc, token: str | None = None, trace_path: str | Path | None = None,
            extract: Callable | None = None) -> dict:
    """One run as a table row: the :data:`METRICS` and ``status`` (``ok``, or the run's
    one-line error with metrics left empty).  ``token``: share prepared parameter sets
    with the other runs of the same sweep in this process.  ``extract(result) -> dict``
    replaces the metrics with what it returns (then an error row is only ``status``)."""
    try:
        res = _simulate(sc, _prepared(sc, token))
    except InputError as exc:
        msg = f"{exc.key}: {exc.message}" if exc.key else exc.message
        return {"status": msg} if extract else {**dict.fromkeys(METRIC_NAMES), "status": msg}
    if trace_path is not None:
        from scenarios.report import write_trace_csv

        write_trace_csv(Path(trace_path), res.trace)
    return {**(extract(res) if extract else _metrics(res.summary(utilisation=False))),
            "status": "ok"}


def _run_chunk(items: Sequence[tuple[int, Any]], token: str, trace_dir: str | None,
               extract: Callable | None = None):
    """A worker's task: ``[(run_id, scenario), ...]`` -> ``[(run_id, row), ...]``."""
    return [(rid, run_row(sc, token, None if trace_dir is None
                          else Path(trace_dir) / f"run-{rid:06d}.csv", extract))
            for rid, sc in items]


# ---------------------------------------------------------------------- the engine


#: local worker processes a command starts at most (``--workers``): one per core, and 256
#: is far beyond any one machine this runs on; a larger count is a typo that would start
#: processes until the machine stalls
MAX_LOCAL_WORKERS = 256


def check_scheduler_address(address: str, key: str = "--scheduler") -> str:
    """``address`` if it is a ``tcp://HOST:PORT`` Dask address, else one
    :class:`InputError` naming ``key``.  Only the form is checked (no connection: an
    unreachable scheduler is reported when :func:`dask_client` dials it), so a command
    calls this before it writes anything.  distributed's other schemes are refused:
    ``tls://`` needs a security context and ``ucx://`` its package, which the commands do not
    pass, and ``inproc://`` is a scheduler inside another process's memory (each failed
    with a traceback deep in distributed)."""
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import get_backend

    expected = "expected tcp://HOST:PORT"
    try:
        scheme, loc = parse_address(address)
        get_backend(scheme)           # an unknown scheme (http://) raises ValueError
        if scheme != "tcp":
            raise ValueError(f"the {scheme}:// scheme is not supported")
        host, port = parse_host_port(loc)
        if not host:
            raise ValueError("no host")
        if not 1 <= int(port) <= 65535:
            raise ValueError(f"port {port} is outside 1 .. 65535")
    except (ValueError, TypeError) as exc:
        raise InputError(None, key, f"{shown(address)} is not a scheduler address "
                         f"({' '.join(str(exc).split())}); {expected}") from None
    return address


def check_cluster_options(workers: int | None, scheduler: str | None) -> None:
    """The cluster options of ``dehb sweep``, ``dehb catalogue`` and ``dehb optimise
    --objective closed-loop``, checked before anything is written: ``--workers`` an integer
    in 1 .. :data:`MAX_LOCAL_WORKERS` (0 or a negative count ran as the default, 100000
    started processes until the machine hung), ``--scheduler`` a Dask address
    (:func:`check_scheduler_address`).  ``None``: not given."""
    from dehb_io import require_int_arg

    if workers is not None:
        require_int_arg(workers, "--workers", 1, MAX_LOCAL_WORKERS, "worker processes")
    if scheduler is not None:
        check_scheduler_address(scheduler)


@contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None):
    """A ``distributed.Client``: on the cluster at ``scheduler`` (``tcp://HOST:PORT``), or
    on a fresh ``LocalCluster`` of ``workers`` single-threaded worker processes (default:
    one per core), closed on exit."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        check_scheduler_address(scheduler)
        try:
            client = Client(scheduler, timeout=15)
        except (OSError, TimeoutError) as exc:
            raise InputError(None, "--scheduler", f"cannot reach {scheduler}: {exc}") from None
        try:
            client.wait_for_workers(1, timeout=30)
        except TimeoutError:
            client.close()
            raise InputError(None, "--scheduler", f"no worker joined {scheduler} in 30 s"
                             ) from None
        try:
            yield client
        finally:
            client.close()
        return
    n = (os.cpu_count() or 1) if workers is None else workers
    if n < 1:
        raise InputError(None, "--workers", f"need at least 1 worker, got {n}")
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.CRITICAL)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def _chunks(items: list, n_workers: int, chunk_size: int | None) -> list[list]:
    # ~8 chunks a worker balances the load; at most 50 runs (about a second) a chunk keeps
    # an interruption's loss and the driver's bookkeeping small
    size = chunk_size or max(1, min(50, math.ceil(len(items) / (8 * max(n_workers, 1)))))
    return [items[i:i + size] for i in range(0, len(items), size)]


def execute(items: Sequence[tuple[int, Any]], client, on_rows: Callable[[list], None],
            trace_dir: str | Path | None = None, chunk_size: int | None = None,
            extract: Callable | None = None) -> None:
    """Run ``[(run_id, scenario), ...]`` on the client's workers, calling
    ``on_rows([(run_id, row), ...])`` in the caller's thread as each chunk finishes
    (rows of :func:`run_row`, with ``extract`` if given)."""
    from distributed import as_completed

    if not items:
        return
    token = uuid.uuid4().hex
    n_workers = len(client.scheduler_info().get("workers", {}))
    futures = client.map(_run_chunk, _chunks(list(items), n_workers, chunk_size),
                         token=token, trace_dir=None if trace_dir is None else str(trace_dir),
                         extract=extract, pure=False)
    try:
        for _fut, rows in as_completed(futures, with_results=True):
            on_rows(rows)
    finally:
        client.cancel(futures)


def simulate_many(scenarios: Iterable, client=None, *, source: str | Path = "<dict>",
                  workers: int | None = None, progress: bool = False,
                  extract: Callable | None = None) -> list[dict]:
    """Run many scenarios on Dask; one row per scenario, in their order.

    ``scenarios``: validated scenarios or scenario mappings (validated first, every one
    before any runs, as if read from the file ``source``).  ``client``: a
    ``distributed.Client`` to run on; None starts a ``LocalCluster`` of ``workers`` processes
    (default one per core) for the call.  A row holds the :data:`METRICS` and ``status``;
    with ``extract`` (a module-level function of a :class:`~scenarios.result.Result`,
    run on the workers), what it returns and ``status`` instead -- for callers that need
    more of each run than the table's metrics (a catalogue's judges).

    Starts a local cluster, so the example is not run by the test suite:

    >>> from scenarios import load_scenario                 # doctest: +SKIP
    >>> sc = load_scenario("emergency_130")                  # doctest: +SKIP
    >>> rows = simulate_many([sc, {"initial_speed_kmh": 80}])  # doctest: +SKIP
    >>> [(r["status"], r["stopped"]) for r in rows]          # doctest: +SKIP
    [('ok', True), ('ok', True)]
    """
    items = [(i, _scenario_from_dict(s, source) if isinstance(s, Mapping) else s)
             for i, s in enumerate(scenarios)]
    rows: dict[int, dict] = {}
    bar = _progress_bar(len(items), 0) if progress else None

    def collect(done):
        rows.update(done)
        if bar is not None:
            bar.update(len(done))

    try:
        if client is not None:
            execute(items, client, collect, extract=extract)
        elif items:
            _import_loop()
            with dask_client(workers) as c:
                execute(items, c, collect, extract=extract)
    finally:
        if bar is not None:
            bar.close()
    return [rows[i] for i in range(len(items))]


def _progress_bar(total: int, initial: int):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", desc="sweep", smoothing=0.1,
                mininterval=0.5, dynamic_ncols=True)


def _import_loop() -> None:
    """Import the closed loop in the driver before any worker does (numba's cache folder,
    keyed on the kernel sources by :mod:`dehb_io.numba_cache`, is shared by all workers and
    nothing is deleted at import, so this only saves the workers a first compile race)."""
    import scenarios.closed_loop  # noqa: F401


# ------------------------------------------------------------------ spec -> runs


_TOKEN = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


def _set_path(data: dict, path: str, value, src: Path) -> None:
    """Set ``data[a][b][i]...`` for the dotted path ``a.b[i]`` (mappings made as needed)."""
    key = f"axes.{path}"
    parts = path.split(".")
    node: Any = data
    for depth, part in enumerate(parts):
        m = _TOKEN.match(part)
        if m is None:
            raise InputError(src, key, f"not a key path ({part!r}: keys joined by dots, "
                             "list items as name[i])")
        name, idx = m.group(1), [int(i) for i in re.findall(r"\d+", m.group(2))]
        last = depth == len(parts) - 1
        if not isinstance(node, dict):
            raise InputError(src, key, f"{'.'.join(parts[:depth])} is not a mapping in the base")
        if last and not idx:
            node[name] = value
            return
        if name not in node or node[name] is None:
            if idx:
                raise InputError(src, key, f"the base has no list {name} to index")
            node[name] = {}
        node = node[name]
        for j, i in enumerate(idx):
            if not isinstance(node, list) or i >= len(node):
                raise InputError(src, key, f"the base has no item [{i}] in {name}")
            if last and j == len(idx) - 1:
                node[i] = value
                return
            node = node[i]


def _resolve_value(value, spec_dir: Path):
    if isinstance(value, str) and (value.endswith(FILE_SUFFIXES) or "/" in value):
        p = Path(value)
        return str(p if p.is_absolute() else (spec_dir / p).resolve())
    return value


def _axis_error(axis: str, err: InputError, src: Path, base: Path) -> InputError:
    """The schema's error on the base with one axis value set, in the spec's terms.  An
    error in a file the value names (a vehicle, tyre or design file) names that file; the
    "referenced by" of the base it was set into is dropped, as the base never names it."""
    if err.source is not None and err.source not in (str(base), "<dict>"):
        message = re.sub(r" \(referenced by [^()]*\)$", "", err.message)
        inner = f"{err.key}: {message}" if err.key else message
        return InputError(src, f"axes.{axis}", f"{err.source}: {inner}")
    msg = f"{err.key}: {err.message}" if err.key and err.key != axis else err.message
    return InputError(src, f"axes.{axis}", msg)


def load_spec(path: str | Path) -> SweepPlan:
    """Read and validate a sweep spec and every scenario it makes (see the module
    docstring); nothing runs."""
    src = Path(path)
    raw = require_mapping(read_yaml(src), src)
    try:
        spec = SweepSpec.model_validate(raw)
    except ValidationError as exc:
        raise _spec_error(src, exc) from None
    if not spec.axes:
        raise InputError(src, "axes", "no axes: give at least one")
    names = list(spec.axes)
    for a in names:
        for b in names:
            if a != b and (b.startswith(a + ".") or b.startswith(a + "[")):
                raise InputError(src, f"axes.{b}", f"lies inside axis {a}")
    if spec.sample == "grid":
        for k in ("n", "seed"):
            if k in raw:
                raise InputError(src, k, "only for sample lhs or sobol (a grid's size is the "
                                 "product of its axes)")
    elif spec.n is None:
        raise InputError(src, "n", f"missing required key (sample {spec.sample})")
    for name, ax in spec.axes.items():
        key = f"axes.{name}"
        if isinstance(ax, list):
            if not ax:
                raise InputError(src, key, "empty axis: give at least one value")
            continue
        lo, hi = ax.range
        if not lo < hi:
            raise InputError(src, f"{key}.range", f"expected lo < hi, got [{lo}, {hi}]")
        if spec.sample == "grid" and ax.n is None:
            raise InputError(src, f"{key}.n", "missing required key (points of a grid range)")
        if spec.sample != "grid" and ax.n is not None:
            raise InputError(src, f"{key}.n", f"only for sample grid (sample {spec.sample} "
                             "draws its n points over [lo, hi])")

    from scenarios.schema import shipped_scenario

    base_path = (src.parent / spec.base).resolve()
    if not base_path.is_file() and not Path(spec.base).suffix:
        base_path = shipped_scenario(spec.base) or base_path     # a shipped scenario's name
    if not base_path.is_file():
        raise InputError(src, "base", f"no such file: {spec.base}")
    base = require_mapping(read_yaml(base_path), base_path)
    _scenario_from_dict(base, base_path)          # the base alone is valid (errors name it)
    base = dict(base)

    def make(values: Mapping) -> dict:
        # a copy of the sections the axes set; the rest is shared with the base (nothing
        # downstream mutates a scenario mapping: the bases merge into new dicts)
        d = dict(base)
        for a in values:
            top = a.split(".", 1)[0].split("[", 1)[0]
            if top in base and d[top] is base[top]:
                d[top] = copy.deepcopy(base[top])
        for a, v in values.items():
            _set_path(d, a, _resolve_value(v, src.parent), src)
        return d

    # every axis value alone on the base (a range by its two ends): the error names the axis.
    # The schema checks a value's shape; a name or file (a design, vehicle, tyre file) is
    # only resolved when the run reads its parameter sets, so a string value is resolved
    # here too (closed_loop.named_sets, once per value, not per run): an unknown design is
    # the spec's error, not a row "rejected by the run".  What only the run can tell (a
    # valid design with no PID gains, a run that diverges) stays a row's status.
    for name, ax in spec.axes.items():
        for v in (ax if isinstance(ax, list) else ax.range):
            try:
                sc = _scenario_from_dict(make({name: v}), base_path)
                if isinstance(v, str):
                    from scenarios.closed_loop import named_sets

                    named_sets(sc)
            except InputError as exc:
                raise _axis_error(name, exc, src, base_path) from None

    value_rows = _sample(spec, src)
    if len(value_rows) > MAX_RUNS:
        raise InputError(src, "axes", f"{len(value_rows)} runs; at most {MAX_RUNS}")
    runs = []
    for rid, values in enumerate(value_rows):
        try:
            sc = _scenario_from_dict(make(values), base_path)
        except InputError as exc:     # each value passed alone: their combination fails
            where = ", ".join(f"{a}={v!r}" for a, v in values.items())
            msg = f"{exc.key}: {exc.message}" if exc.key else exc.message
            raise InputError(src, f"run {rid} ({where})", msg) from None
        runs.append(Run(rid, values, sc))
    return SweepPlan(source=src, spec=spec, base_path=base_path, axes=tuple(names),
                     runs=tuple(runs))


def _sample(spec: SweepSpec, src: Path) -> list[dict]:
    """The axis values of every run, in run-id order."""
    names = list(spec.axes)
    if spec.sample == "grid":
        import numpy as np

        cols = [ax if isinstance(ax, list)
                else [float(v) for v in np.linspace(ax.range[0], ax.range[1], ax.n)]
                for ax in spec.axes.values()]
        n = math.prod(len(c) for c in cols)
        if n > MAX_RUNS:
            raise InputError(src, "axes", f"the grid has {n} runs; at most {MAX_RUNS}")
        return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*cols)]
    from scipy.stats import qmc

    d = len(names)
    if spec.sample == "lhs":
        u = qmc.LatinHypercube(d=d, seed=spec.seed).random(spec.n)
    else:
        with warnings.catch_warnings():   # n not a power of two: still a valid sample
            warnings.simplefilter("ignore", UserWarning)
            u = qmc.Sobol(d=d, scramble=True, seed=spec.seed).random(spec.n)
    rows = []
    for point in u:
        row = {}
        for name, ax, x in zip(names, spec.axes.values(), point, strict=True):
            if isinstance(ax, list):
                row[name] = ax[min(int(x * len(ax)), len(ax) - 1)]
            else:
                lo, hi = ax.range
                row[name] = float(lo + x * (hi - lo))
        rows.append(row)
    return rows


# ------------------------------------------------------------------------ the table


def _axis_type(values: Sequence) -> str:
    if all(isinstance(v, bool) for v in values):
        return "bool"
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return "int64"
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return "float64"
    return "string"


def table_schema(plan: SweepPlan):
    """The Arrow schema of the results: run, the axes, the metrics, status."""
    import pyarrow as pa

    types = {"float64": pa.float64(), "int64": pa.int64(), "bool": pa.bool_(),
             "string": pa.string()}
    fields = [pa.field("run", pa.int64(), nullable=False)]
    fields += [pa.field(a, types[plan.axis_types[a]]) for a in plan.axes]
    fields += [pa.field(m, types[t]) for m, t, _ in METRICS]
    fields.append(pa.field("status", pa.string(), nullable=False))
    return pa.schema(fields)


def _cell(v, typ: str):
    if v is None:
        return None
    if typ == "string":
        return v if isinstance(v, str) else json.dumps(v, sort_keys=True)
    if typ == "float64":
        return float(v)
    return v


def rows_table(plan: SweepPlan, rows: Iterable[tuple[int, dict]], schema=None):
    """``[(run_id, row), ...]`` as an Arrow table (axis values taken from the plan)."""
    import pyarrow as pa

    schema = schema or table_schema(plan)
    rows = list(rows)
    cols: dict[str, list] = {f.name: [] for f in schema}
    for rid, row in rows:
        cols["run"].append(rid)
        values = plan.runs[rid].values
        for a, typ in plan.axis_types.items():
            cols[a].append(_cell(values[a], typ))
        for m in (*METRIC_NAMES, "status"):
            cols[m].append(row[m])
    return pa.table(cols, schema=schema)


def _parquet_bytes(table) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    sink = pa.BufferOutputStream()
    pq.write_table(table, sink, compression="zstd")
    return sink.getvalue().to_pybytes()


def _csv_text(table) -> str:
    """CSV with Python's shortest round-trip floats, empty cells for nulls, true/false."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.column_names)
    cols = [c.to_pylist() for c in table.columns]

    def fmt(v):
        if v is None:
            return ""
        if isinstance(v, bool):
            return "true" if v else "false"
        return repr(v) if isinstance(v, float) else str(v)

    for row in zip(*cols, strict=True):
        w.writerow([fmt(v) for v in row])
    return buf.getvalue()


class _Parts:
    """The sweep's finished rows on disk: ``parts/part-NNNNNN.parquet``, one a chunk."""

    def __init__(self, out: Path, plan: SweepPlan):
        self.dir = out / "parts"
        self.plan = plan
        self.schema = table_schema(plan)
        self.seq = 1 + max((int(p.stem[5:]) for p in self._files()), default=-1)

    def _files(self) -> list[Path]:
        """The part files, in order: ``part-`` and six or more digits (the names
        :meth:`write` gives; anything else in the folder is not a part)."""
        return sorted(p for p in self.dir.glob("part-*.parquet")
                      if re.fullmatch(r"part-\d{6,}", p.stem))

    def existing(self):
        import pyarrow as pa
        import pyarrow.parquet as pq

        files = self._files()
        if not files:
            return rows_table(self.plan, [], self.schema)
        tables = []
        for f in files:
            try:
                tables.append(pq.read_table(f, schema=self.schema))
            except (OSError, ValueError, pa.ArrowException) as exc:
                # parts are written whole (a temporary renamed), so this one was damaged
                # or put there from elsewhere: name it, and how to go on
                raise InputError(f, None, "not a part of this sweep ("
                                 f"{' '.join(str(exc).split())[:120]}); delete it and "
                                 "--resume runs its runs again") from None
        return pa.concat_tables(tables)

    def write(self, rows: list[tuple[int, dict]]) -> None:
        atomic_write_bytes(self.dir / f"part-{self.seq:06d}.parquet",
                           _parquet_bytes(rows_table(self.plan, rows, self.schema)))
        self.seq += 1


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: ``done`` of ``total`` runs are kept in ``out``/parts."""

    def __init__(self, out: Path, done: int, total: int):
        super().__init__(f"{done} of {total} runs kept in {out}/parts")
        self.out, self.done, self.total = out, done, total


@dataclasses.dataclass(frozen=True)
class SweepResult:
    out: Path
    total: int
    ran: int
    failed: int
    files: tuple[str, ...]


def _sweep_record(plan: SweepPlan) -> dict:
    return {"spec": str(plan.source), "base": str(plan.base_path),
            "sample": plan.spec.model_dump(), "runs": len(plan.runs),
            "fingerprint": plan.fingerprint()}


def run_sweep(spec: str | Path | SweepPlan, out: str | Path, *, workers: int | None = None,
              scheduler: str | None = None, resume: bool = False, progress: bool = True,
              client=None, chunk_size: int | None = None, report: bool = True) -> SweepResult:
    """Run a sweep spec into ``out`` (see the module docstring for what lands there).

    ``resume``: ``out`` holds part of this sweep; run only the runs it lacks.  Without it,
    ``out`` must not hold a sweep already.  ``client`` (a ``distributed.Client``) takes
    precedence over ``scheduler`` and ``workers``.  Ctrl-C raises :class:`SweepInterrupted`
    after the finished rows are on disk.
    """
    plan = spec if isinstance(spec, SweepPlan) else load_spec(spec)
    out = Path(out)
    record = _sweep_record(plan)
    rec_path = out / "sweep.json"
    if rec_path.is_file() and resume:
        try:
            old = json.loads(rec_path.read_text())
        except json.JSONDecodeError:
            raise InputError(rec_path, None, "malformed JSON") from None
        if old.get("fingerprint") != record["fingerprint"]:
            raise InputError(out, "--resume", "the sweep there was started from another spec, "
                             "base scenario or parameter file (its runs differ); use another "
                             "--out")
    elif (rec_path.is_file() or (out / "parts").is_dir()) and not resume:
        raise InputError(out, "--out", "holds a sweep already: --resume finishes it, or "
                         "choose another folder")
    elif resume and out.is_dir() and any(out.iterdir()):
        # nothing of a sweep there (sweep.json is written before any part), but other files:
        # a run folder, a typo; a resume does not start a new sweep among them
        raise InputError(out, "--resume", "holds no sweep to resume (no sweep.json); drop "
                         "--resume to start one in an empty folder")

    parts = _Parts(out, plan)
    done = set(parts.existing().column("run").to_pylist())
    todo = [(r.run_id, r.scenario) for r in plan.runs if r.run_id not in done]
    trace_dir = out / "traces" if plan.spec.keep_traces else None
    n_done = len(done)
    bar = None

    def on_rows(rows):
        nonlocal n_done
        parts.write(rows)
        n_done += len(rows)
        if bar is not None:
            bar.update(len(rows))

    try:
        with contextlib.ExitStack() as stack:
            if todo:
                _import_loop()
                if client is None:
                    # the cluster first: a scheduler that cannot be reached leaves nothing
                    # behind, so the corrected command is not refused as a second sweep
                    client = stack.enter_context(dask_client(workers, scheduler))
            (out / "parts").mkdir(parents=True, exist_ok=True)
            atomic_write_text(rec_path, json_text(record, indent=2) + "\n")
            if trace_dir is not None:
                trace_dir.mkdir(exist_ok=True)
            if todo:
                bar = _progress_bar(len(plan.runs), n_done) if progress else None
                execute(todo, client, on_rows, trace_dir, chunk_size)
    except KeyboardInterrupt:
        raise SweepInterrupted(out, n_done, len(plan.runs)) from None
    finally:
        if bar is not None:
            bar.close()

    table = _final_table(parts)
    if table.num_rows != len(plan.runs):   # pragma: no cover - a bug, not a user error
        raise RuntimeError(f"{out}: {table.num_rows} rows for {len(plan.runs)} runs")
    files = [atomic_write_bytes(out / "results.parquet", _parquet_bytes(table)).name,
             atomic_write_text(out / "results.csv", _csv_text(table)).name]
    if report:
        from scenarios.sweep_report import write_sweep_report

        files += write_sweep_report(out, plan, table)
    failed = sum(s != "ok" for s in table.column("status").to_pylist())
    return SweepResult(out=out, total=len(plan.runs), ran=len(todo), failed=failed,
                       files=tuple(files))


def _final_table(parts: _Parts):
    """Every finished row once, sorted by run id."""
    import pyarrow.compute as pc

    table = parts.existing()
    table = table.take(pc.sort_indices(table, [("run", "ascending")]))
    runs = table.column("run").to_pylist()
    keep = [i for i, r in enumerate(runs) if i == 0 or runs[i - 1] != r]
    return (table.take(keep) if len(keep) != len(runs) else table).combine_chunks()
