"""The one error class for bad user input, and how a value is shown in it."""

from __future__ import annotations

import contextlib
import os
import reprlib
import sys

#: longest text an error line quotes of a user's value (longer ones end in "...")
MAX_SHOWN = 60

_repr = reprlib.Repr()
# reprlib never walks more than a few levels or items, so showing an alias bomb (10^9
# leaves behind a handful of shared nodes) or a recursive structure costs microseconds
_repr.maxlevel = 2
_repr.maxlist = _repr.maxtuple = _repr.maxdict = _repr.maxset = 4
_repr.maxstring = _repr.maxother = _repr.maxlong = MAX_SHOWN


def shown(value, quote: bool = True) -> str:
    """``repr(value)`` (``str`` when ``quote`` is false) cut to :data:`MAX_SHOWN`
    characters, control characters escaped: what an error line may quote of a value."""
    if isinstance(value, str) and not quote:
        text = value.encode("unicode_escape").decode("ascii")
        if len(text) > MAX_SHOWN:
            text = text[:MAX_SHOWN - 3] + "..."
        return text
    text = _repr.repr(value)
    if len(text) > MAX_SHOWN:
        text = text[:MAX_SHOWN - 3] + "..."
    return text


def _shown_path(source) -> str:
    text = os.fspath(source) if isinstance(source, os.PathLike) else str(source)
    # a path comes from the user too (a scenario's file reference): escape, bound
    if not text.isprintable() or len(text) > 200:
        text = text.encode("unicode_escape").decode("ascii")
        if len(text) > 200:
            text = "..." + text[-197:]
    return text


class InputError(Exception):
    """A user input is wrong. ``str(err)`` is the one line the CLI prints:
    ``FILE: KEY: message`` (either part left out when unknown)."""

    def __init__(self, source: str | os.PathLike | None, key: str | None, message: str):
        self.source = _shown_path(source) if source is not None else None
        self.key = key
        self.message = " ".join(str(message).split())   # one line, whatever came in
        parts = [p for p in (self.source, key) if p]
        super().__init__(": ".join([*parts, self.message]))


def referenced_by(err: InputError, source, key: str) -> InputError:
    """``err`` (about a file a scenario points to) with the pointing file and key added:
    ``car.yaml: mass_kg: ... (referenced by s.yaml: vehicle)``.  Raise the result
    ``from None``."""
    if err.message.endswith(")") and "(referenced by " in err.message:
        return err
    return InputError(err.source, err.key,
                      f"{err.message} (referenced by {_shown_path(source)}: {key})")


@contextlib.contextmanager
def referenced(source, key: str):
    """Inside the block, an :class:`InputError` about another file gets ``(referenced by
    SOURCE: KEY)``; one without a file becomes ``SOURCE: KEY: message``."""
    try:
        yield
    except InputError as exc:
        if exc.source is None:
            raise InputError(source, key, exc.message) from None
        if source is not None and exc.source == _shown_path(source):
            raise
        raise referenced_by(exc, source, key) from None


#: notes already printed in this process: a file read once per scenario of a sweep or a
#: catalogue says its note once, not 10^4 times
_NOTED: set[str] = set()


def note(source, key: str | None, message: str) -> None:
    """Print ``dehb: note: FILE: KEY: message`` on stderr, once per process: an input that
    is accepted but read with a simplification the user should know of (a ``.tir`` of a
    newer Magic Formula read with the older equations).  Not an error: nothing stops."""
    line = str(InputError(source, key, message))
    if line not in _NOTED:
        _NOTED.add(line)
        print(f"dehb: note: {line}", file=sys.stderr)
