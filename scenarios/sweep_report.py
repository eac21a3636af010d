"""A sweep's ``report.md``: counts, each metric's spread, each metric against each axis,
and heat maps over pairs of axes.  Every file is written atomically."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from dehb_io import atomic_savefig, atomic_write_text

#: the metrics drawn against every axis (``stopped`` is counted in the summary instead)
PLOTTED = ("mfdd_mps2", "stopping_distance_m", "stop_time_s", "energy_J", "peak_current_A",
           "peak_power_W", "abs_cycles", "longest_lock_s")
#: the metrics of the heat maps
HEAT = ("mfdd_mps2", "stopping_distance_m", "energy_J", "peak_current_A")
MAX_PAIRS = 6          # heat maps for the first pairs of axes only
MAX_LEVELS = 16        # bins of an lhs / sobol axis in a heat map, at most


def _label(metric: str) -> str:
    from scenarios.sweep import METRICS

    return next(d for m, _, d in METRICS if m == metric)


def _levels(values: np.ndarray, distinct: bool):
    """The axis as level indices and level labels: its distinct values (a grid's axis, or
    not numbers), else equal bins, about four runs a cell of a heat map (at most
    MAX_LEVELS)."""
    bins = max(3, min(MAX_LEVELS, int(math.sqrt(len(values)) / 2)))
    if distinct or len(np.unique(values)) <= bins:
        levels = sorted(set(values.tolist()), key=lambda v: (isinstance(v, str), v))
        index = {v: i for i, v in enumerate(levels)}
        return np.array([index[v] for v in values.tolist()]), [f"{v:.4g}" if isinstance(
            v, float) else str(v) for v in levels]
    edges = np.linspace(values.min(), values.max(), bins + 1)
    idx = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, bins - 1)
    return idx, [f"{0.5 * (a + b):.3g}" for a, b in zip(edges[:-1], edges[1:], strict=True)]


def _column(table, name) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in table.column(name).to_pylist()],
                    dtype=float if name != "status" else object)


def write_sweep_report(out: Path, plan, table) -> list[str]:
    """``report.md`` and its PNGs in ``out``; returns the file names."""
    # Figure objects without pyplot: no backend is picked, nothing stays open
    from matplotlib.figure import Figure

    out = Path(out)
    status = table.column("status").to_pylist()
    ok = np.array([s == "ok" for s in status])
    axes = {a: (np.array(table.column(a).to_pylist(), dtype=object),
                plan.axis_types[a] in ("string", "bool")) for a in plan.axes}
    metrics = {m: _column(table, m) for m in PLOTTED}
    files: list[str] = []
    if not ok.any():
        axes = {}            # nothing ran to the end: the report is the table of errors

    for a, (vals, categorical) in axes.items():
        # a fixed layout: constrained_layout would double the cost of each figure
        fig = Figure(figsize=(15, 6.5))
        axs = fig.subplots(2, 4)
        fig.subplots_adjust(left=0.05, right=0.98, bottom=0.1, top=0.9, wspace=0.3,
                            hspace=0.45)
        idx, labels = _levels(vals[ok], categorical) if categorical else (None, None)
        for ax, m in zip(axs.flat, PLOTTED, strict=True):
            y = metrics[m][ok]
            if categorical:
                groups = [y[idx == i] for i in range(len(labels))]
                ax.boxplot([g[np.isfinite(g)] for g in groups], showfliers=True)
                ax.set_xticks(range(1, len(labels) + 1), labels, rotation=20)
            else:
                ax.plot(vals[ok].astype(float), y, ".", ms=3, alpha=0.5, color="tab:blue")
            ax.set_xlabel(a)
            ax.set_title(_label(m), fontsize=9)
            ax.grid(alpha=0.3)
        fig.suptitle(f"metrics against {a} ({int(ok.sum())} runs)")
        name = f"axis_{_safe(a)}.png"
        atomic_savefig(fig, out / name, dpi=90)
        files.append(name)

    names = list(axes)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]][:MAX_PAIRS]
    for a, b in pairs:
        (va, ca), (vb, cb) = axes[a], axes[b]
        grid = plan.spec.sample == "grid"
        ia, la = _levels(va[ok] if ca else va[ok].astype(float), ca or grid)
        ib, lb = _levels(vb[ok] if cb else vb[ok].astype(float), cb or grid)
        fig = Figure(figsize=(4.2 * len(HEAT), 4))
        axs = fig.subplots(1, len(HEAT))
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.22, top=0.85, wspace=0.45)
        for ax, m in zip(axs, HEAT, strict=True):
            y = metrics[m][ok]
            cells = np.full((len(lb), len(la)), np.nan)
            for j in range(len(lb)):
                for i in range(len(la)):
                    sel = (ia == i) & (ib == j) & np.isfinite(y)
                    if sel.any():
                        cells[j, i] = y[sel].mean()
            im = ax.imshow(cells, origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(la)), la, rotation=45, fontsize=7)
            ax.set_yticks(range(len(lb)), lb, fontsize=7)
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            ax.set_title(_label(m), fontsize=9)
            fig.colorbar(im, ax=ax, shrink=0.8)
        fig.suptitle(f"mean over the other axes: {b} against {a}")
        name = f"heat_{_safe(a)}__{_safe(b)}.png"
        atomic_savefig(fig, out / name, dpi=90)
        files.append(name)

    atomic_write_text(out / "report.md", _markdown(plan, table, ok, status, metrics, files))
    return [*files, "report.md"]


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)


def _markdown(plan, table, ok, status, metrics, pngs) -> str:
    spec = plan.spec
    n = len(status)
    stopped = sum(v is True for v in table.column("stopped").to_pylist())
    spun = sum(v is True for v in table.column("spun").to_pylist())
    lines = [f"# Sweep {plan.source.name}", "",
             f"Base scenario `{plan.base_path.name}`, sample {spec.sample}"
             + (f" (n {spec.n}, seed {spec.seed})" if spec.sample != "grid" else "")
             + f": {n} runs, {int(ok.sum())} ok, {n - int(ok.sum())} rejected by the run, "
             f"{stopped} at rest before the end, {spun} spun (more than 90 deg of yaw "
             "or sliding backwards).", "",
             "Axes: " + ", ".join(f"`{a}`" for a in plan.axes)
             + ". The table: `results.parquet`, `results.csv` (one row per run).", "",
             "| metric | min | median | max |", "|---|---|---|---|"]
    for m in PLOTTED:
        y = metrics[m][ok]
        y = y[np.isfinite(y)]
        if y.size:
            lines.append(f"| {_label(m)} | {y.min():.4g} | {np.median(y):.4g} | "
                         f"{y.max():.4g} |")
        else:
            lines.append(f"| {_label(m)} | n/a | n/a | n/a |")
    errors: dict[str, int] = {}
    for s in status:
        if s != "ok":
            errors[s] = errors.get(s, 0) + 1
    if errors:
        lines += ["", "| runs | status |", "|---|---|"]
        lines += [f"| {k} | {s} |" for s, k in sorted(errors.items(), key=lambda e: -e[1])]
    lines.append("")
    lines += [f"![{p}]({p})" for p in pngs]
    return "\n".join(lines) + "\n"
