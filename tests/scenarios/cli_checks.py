"""Checks shared by the command-line tests (not collected: no ``test_`` prefix)."""

from __future__ import annotations


def one_line(capsys, *needles) -> str:
    """The captured stderr is one line, with no traceback, holding every one of
    ``needles`` (a flag, a file, a key, the message); returns it."""
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    for n in needles:
        assert n in err, err
    return err
