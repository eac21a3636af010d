"""Reading a run folder back (``dehb compare``), trusting nothing in it.

A run folder may have been edited, truncated by a full disk, or be something else
entirely: ``summary.json`` a list or binary, ``trace.csv`` header-only, short, with a text
cell or a missing column.  :func:`load_run` checks everything the comparison uses and
raises :class:`~dehb_io.InputError` naming the file and the key, column or line.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from dehb_io import InputError, read_json, read_text, require_mapping, shown

CORNERS = ("FL", "FR", "RL", "RR")
#: summary keys the comparison reads: each a finite number or null (with its reason)
SUMMARY_NUMBERS = ("mfdd_mps2", "stopping_distance_m", "stop_time_s", "energy_total_J",
                   "peak_current_A", "peak_power_W")
#: trace columns the comparison plots
TRACE_COLUMNS = ("t_s", "vx_mps", "p_FL_bar", *(f"I_{c}_A" for c in CORNERS),
                 *(f"E_el_{c}_J" for c in CORNERS))
#: a trace of the slowest stop the schema allows (300 s at 1 ms, 57 columns) is ~200 MB
MAX_TRACE_BYTES = 1 << 29
MAX_SUMMARY_BYTES = 1 << 20


def check_summary(summary, src) -> dict:
    """The summary object, if it has what a comparison reads; else :class:`InputError`."""
    summary = require_mapping(summary, src)
    name = summary.get("scenario")
    if not isinstance(name, str) or not name:
        raise InputError(src, "scenario", f"expected the scenario's name, got {shown(name)}")
    if not name.isprintable() or len(name) > 200:
        # the name heads compare.md and labels its plots: a line break would start a
        # Markdown block of its own (dehb run writes safe folder names only)
        raise InputError(src, "scenario", f"expected a printable name of at most 200 "
                         f"characters, got {shown(name)}")
    for k in SUMMARY_NUMBERS:
        v = summary.get(k)
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise InputError(src, k, f"expected a number or null, got {shown(v)}")
    return dict(summary)


def read_trace_csv(path, required=TRACE_COLUMNS) -> dict[str, np.ndarray]:
    """A ``trace.csv`` as columns: a header of unique names that include ``required``, at
    least two rows, each as long as the header, every cell a finite number, time rising."""
    p = Path(path)
    text = read_text(p, MAX_TRACE_BYTES)
    rows = csv.reader(text.splitlines())
    try:
        header = next(rows)
    except StopIteration:
        raise InputError(p, None, "empty file: no header") from None
    except csv.Error as exc:
        raise InputError(p, "line 1", f"malformed CSV: {exc}") from None
    header = [h.strip() for h in header]
    seen = set()
    for h in header:
        if h in seen:
            raise InputError(p, shown(h, quote=False), "column given twice in the header")
        seen.add(h)
    for c in required:
        if c not in seen:
            raise InputError(p, c, "column missing from the header (not a dehb trace?)")
    n = len(header)
    data = []
    try:
        for line, row in enumerate(rows, start=2):
            if not row:
                continue
            if len(row) != n:
                raise InputError(p, f"line {line}", f"{len(row)} cells where the header has "
                                 f"{n} (a truncated or edited trace)")
            vals = []
            for col, cell in zip(header, row, strict=True):
                try:
                    v = float(cell)
                except ValueError:
                    raise InputError(p, f"line {line}, column {shown(col, quote=False)}",
                                     f"not a number: {shown(cell)}") from None
                if not math.isfinite(v):
                    raise InputError(p, f"line {line}, column {shown(col, quote=False)}",
                                     f"not a finite number: {shown(cell)}")
                vals.append(v)
            data.append(vals)
    except csv.Error as exc:
        raise InputError(p, None, f"malformed CSV: {exc}") from None
    if len(data) < 2:
        raise InputError(p, None, f"{len(data)} data rows: a trace needs at least 2")
    arr = np.array(data)
    t = arr[:, header.index("t_s")] if "t_s" in seen else None
    if t is not None and np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0)) + 3
        raise InputError(p, f"line {i}, column t_s", "time does not increase")
    return {h: arr[:, i].copy() for i, h in enumerate(header)}


def load_run(d) -> tuple[dict, dict[str, np.ndarray]]:
    """``(summary, trace)`` of a run folder written by ``dehb run``."""
    d = Path(d)
    if not d.is_dir():
        raise InputError(d, None, "no such run folder" if not d.exists() else
                         "not a folder (a run folder written by dehb run)")
    # a summary or trace that is there but not a regular file (a folder, a pipe) is
    # reported by the reader itself (dehb_io.read_bytes)
    f = d / "summary.json"
    if not f.exists():
        raise InputError(d, "summary.json", "not a run folder (no summary.json)")
    summary = check_summary(read_json(f, MAX_SUMMARY_BYTES), f)
    tr = d / "trace.csv"
    if not tr.exists():
        raise InputError(d, "trace.csv", "not a run folder (no trace.csv; written unless the "
                         "scenario sets outputs.trace: false)")
    return summary, read_trace_csv(tr)
