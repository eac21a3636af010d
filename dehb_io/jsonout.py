"""JSON that is always JSON: no ``NaN`` / ``Infinity`` tokens, a reason beside every null.

:func:`json_safe` turns numpy scalars and arrays, tuples and paths into plain JSON values;
a value that is not a finite number becomes ``null`` and, inside a mapping, gets a sibling
``<key>_null_reason``: the reason the producer gave (a :class:`NullBecause`) or, for a bare
NaN/inf that slipped through, ``"not a finite number (nan)"``.  :func:`json_text` dumps
the result with ``allow_nan=False``, so a NaN token can never reach a file.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import PurePath
from typing import Any

from dehb_io.errors import InputError, shown
from dehb_io.reading import read_text

NULL_REASON_SUFFIX = "_null_reason"


class NullBecause:
    """A value that does not exist, with the reason (``summary["mfdd_mps2"] =
    NullBecause("the car did not slow to 10 % of its initial speed")``)."""

    __slots__ = ("reason",)

    def __init__(self, reason: str):
        self.reason = str(reason)

    def __repr__(self) -> str:
        return f"NullBecause({self.reason!r})"

    def __format__(self, spec: str) -> str:   # a report may format it like the number
        return "n/a"


def _reason_of(v) -> str | None:
    if isinstance(v, NullBecause):
        return v.reason
    if isinstance(v, float) and not math.isfinite(v):
        return f"not a finite number ({v!r})"
    return None


def json_safe(obj: Any) -> Any:
    """A structure of dict / list / str / int / float / bool / None only, with every
    non-finite number replaced by ``null`` (and its reason beside it in a mapping)."""
    # numpy is imported by every caller that has numpy values; not needed here
    if isinstance(obj, NullBecause):
        return None
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            v = _plain(v)
            reason = _reason_of(v)
            out[str(k)] = json_safe(v)
            if reason is not None and str(k) + NULL_REASON_SUFFIX not in obj:
                out[str(k) + NULL_REASON_SUFFIX] = reason
        return out
    obj = _plain(obj)
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, PurePath):
        return os.fspath(obj)
    return obj


def _plain(v):
    """numpy scalar -> Python scalar, numpy array -> list (without importing numpy)."""
    if type(v).__module__ == "numpy":
        if hasattr(v, "tolist"):
            return v.tolist()
    return v


def json_text(obj: Any, indent: int | None = None, sort_keys: bool = False) -> str:
    """``json.dumps`` of :func:`json_safe` ``(obj)``; never a NaN token."""
    return json.dumps(json_safe(obj), indent=indent, sort_keys=sort_keys, allow_nan=False)


def _no_constant(name):
    raise ValueError(f"{name} is not JSON")


def _unique_keys(pairs: list) -> dict:
    """A JSON object whose keys are unique (json keeps the last of a repeated key)."""
    out = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"the key {shown(k)} appears twice in one object")
        out[k] = v
    return out


def read_json(path, limit: int = 1 << 24, key: str | None = None) -> Any:
    """Parse a JSON file (bounded in size, UTF-8, no NaN tokens); any problem is an
    :class:`~dehb_io.InputError` naming the file and the line."""
    text = read_text(path, limit, key)
    try:
        return json.loads(text, parse_constant=_no_constant, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as exc:
        raise InputError(path, f"line {exc.lineno}", f"malformed JSON: {exc.msg}") from None
    except ValueError as exc:
        raise InputError(path, key, f"malformed JSON: {exc}") from None
    except RecursionError:
        raise InputError(path, key, "malformed JSON: nested too deeply") from None
