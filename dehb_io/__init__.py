"""Input validation and atomic output shared by every layer (below all four packages).

Every bad input a user can give (a malformed YAML, an unknown or duplicated key, an
out-of-range value, a NaN, an unknown design name, an unreadable file) raises
:class:`InputError`, which names the file and the key.  The CLI turns it into one line on
stderr and exit status 2.  This package imports nothing of the project and nothing heavy,
so ``actuator``, ``vehicle``, ``controllers`` and ``scenarios`` all stand on it and never on
each other's plumbing.

Reading (:mod:`dehb_io.reading`)
    :func:`read_yaml` and :func:`read_text` read at most :data:`MAX_INPUT_BYTES`
    (1 MiB) from a regular file; YAML documents may nest at most :data:`MAX_YAML_DEPTH`
    (20) levels, must not grow through aliases (counted as often as they are used) by
    more than :data:`MAX_YAML_NODES` (100 000) values, must not contain a recursive alias
    and must not repeat a key in a mapping.  Values quoted in an error are cut to
    :data:`MAX_SHOWN` (60) characters (:func:`shown`), and a line that does not parse is
    reported by its number, never by its content (the file may be a symlink to anything).
Writing (this module)
    Outputs are written to a temporary name in the destination folder and renamed into
    place (:func:`atomic_write_text`, :func:`atomic_write_bytes`, :func:`atomic_savefig`),
    so an interrupted run never leaves a half-written file and never destroys a previous
    good one.  They are created with the permissions the user's umask gives a new file
    (``0666 & ~umask``), not the 0600 of a bare ``mkstemp``.
JSON (:mod:`dehb_io.jsonout`)
    :func:`json_text` never emits a ``NaN`` or ``Infinity`` token: a non-finite number is
    ``null`` with a ``<key>_null_reason`` beside it.
Run folders (:mod:`dehb_io.runfolder`)
    :func:`safe_folder_name` and :func:`run_folder`: a run folder is built under a
    temporary sibling name and swapped into place whole.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

from dehb_io.errors import MAX_SHOWN, InputError, note, referenced, referenced_by, shown
from dehb_io.jsonout import NullBecause, json_safe, json_text, read_json
from dehb_io.reading import (
    MAX_INPUT_BYTES,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
    not_a_file,
    read_text,
    read_yaml,
)
from dehb_io.runfolder import check_run_folder, run_folder, safe_folder_name
from dehb_io.writing import (
    atomic_savefig,
    atomic_write_bytes,
    atomic_write_text,
    check_out_dir,
    check_out_file,
    ensure_out_dir,
    new_file_mode,
    one_set,
)

__all__ = [
    "MAX_INPUT_BYTES", "MAX_SHOWN", "MAX_YAML_DEPTH", "MAX_YAML_NODES", "InputError",
    "NullBecause", "one_set", "atomic_savefig", "atomic_write_bytes", "atomic_write_text",
    "check_keys", "check_out_dir", "check_out_file", "check_run_folder", "ensure_out_dir",
    "json_safe", "json_text", "new_file_mode", "not_a_file", "note", "read_json",
    "read_text", "read_yaml", "referenced", "referenced_by", "require_int_arg",
    "require_mapping", "require_number", "run_folder", "safe_folder_name", "shown",
]


def require_mapping(obj: Any, source, key: str | None = None) -> Mapping:
    if not isinstance(obj, Mapping):
        got = "nothing (empty)" if obj is None else type(obj).__name__
        raise InputError(source, key, f"expected a mapping, got {got}")
    return obj


def check_keys(obj: Mapping, allowed, source, prefix: str = "", required=()) -> None:
    """Unknown keys raise (nothing is silently ignored); missing required keys raise."""
    for k in obj:
        if k not in allowed:
            names = sorted(str(a) for a in allowed)
            close = difflib.get_close_matches(str(k), names, n=1, cutoff=0.75)
            if close:
                hint = f"did you mean {close[0]!r}?"
            elif len(names) <= 12:
                hint = f"allowed: {', '.join(names)}"
            else:
                hint = f"allowed: {', '.join(names[:8])} ... ({len(names)} keys)"
            raise InputError(source, f"{prefix}{shown(k, quote=False)}", f"unknown key ({hint})")
    for k in required:
        if k not in obj:
            raise InputError(source, f"{prefix}{k}", "missing required key")


def require_number(value: Any, source, key: str, lo: float | None = None,
                   hi: float | None = None, integer: bool = False) -> float:
    """Return ``value`` as a finite float (or int) inside ``[lo, hi]``, else raise."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(source, key, f"expected a number, got {shown(value)}")
    if not math.isfinite(value):
        raise InputError(source, key, f"expected a finite number, got {shown(value)}")
    if integer and float(value) != int(value):
        raise InputError(source, key, f"expected an integer, got {shown(value)}")
    if lo is not None and value < lo:
        raise InputError(source, key, f"{shown(value)} is below the minimum {lo!r}")
    if hi is not None and value > hi:
        raise InputError(source, key, f"{shown(value)} is above the maximum {hi!r}")
    return int(value) if integer else float(value)


def require_int_arg(value: int, key: str, lo: int, hi: int, why: str = "") -> int:
    """A command-line integer inside ``[lo, hi]`` (``why`` says where the bounds come from)."""
    if not lo <= value <= hi:
        raise InputError(None, key, f"{shown(value)} is outside {lo} .. {hi}"
                         + (f" ({why})" if why else ""))
    return value
