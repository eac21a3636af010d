"""Outputs: atomic, with the user's umask, JSON always valid."""

from __future__ import annotations

import json
import math
import os
import stat

import pytest

from dehb_io import (
    InputError,
    NullBecause,
    atomic_write_text,
    check_out_dir,
    check_out_file,
    json_text,
)


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_outputs_are_created_with_the_users_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        f = atomic_write_text(tmp_path / "out.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(f.stat().st_mode) == mode


def test_atomic_write_leaves_no_temporary_and_keeps_the_old_file_on_failure(tmp_path):
    f = atomic_write_text(tmp_path / "a.txt", "old")

    class Boom(Exception):
        pass

    from dehb_io.writing import _atomic

    def write(fh):
        fh.write(b"half")
        raise Boom

    with pytest.raises(Boom):
        _atomic(f, write)
    assert f.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_json_text_has_no_nan_token_and_says_why_a_value_is_null():
    doc = {"mfdd_mps2": NullBecause("the car did not slow to 10 % of v0"),
           "x": float("nan"), "y": [1.0, float("inf")], "z": 2.5}
    text = json_text(doc)
    back = json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} token in JSON"))
    assert back["mfdd_mps2"] is None
    assert back["mfdd_mps2_null_reason"] == "the car did not slow to 10 % of v0"
    assert back["x"] is None and "nan" in back["x_null_reason"]
    assert back["y"] == [1.0, None] and back["z"] == 2.5


def test_json_text_takes_numpy_values():
    np = pytest.importorskip("numpy")
    back = json.loads(json_text({"a": np.float64(1.5), "b": np.arange(3), "c": np.nan}))
    assert back == {"a": 1.5, "b": [0, 1, 2], "c": None, "c_null_reason": back["c_null_reason"]}
    assert not math.isnan(back["a"])


def test_out_folder_checks_create_nothing(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="not a folder") as exc:
        check_out_dir(tmp_path / "file")
    assert exc.value.key == "--out"
    with pytest.raises(InputError, match="not a folder"):
        check_out_dir(tmp_path / "file" / "sub")
    check_out_dir(tmp_path / "new" / "deeper")
    assert not (tmp_path / "new").exists()
    with pytest.raises(InputError, match="is a folder"):
        check_out_file(tmp_path, "--write")


def test_one_set_lands_every_file_of_a_call_or_none(tmp_path):
    # `dehb steps` interrupted half-way left two new plots beside three old files: each
    # file atomic, the set not
    from dehb_io import atomic_write_text, one_set

    for name in ("a.txt", "b.txt"):
        (tmp_path / name).write_text("old")
    with pytest.raises(KeyboardInterrupt), one_set():
        atomic_write_text(tmp_path / "a.txt", "new")
        assert (tmp_path / "a.txt").read_text() == "old"      # staged, not yet renamed
        raise KeyboardInterrupt
    assert [p.read_text() for p in sorted(tmp_path.iterdir())] == ["old", "old"]
    with one_set():
        atomic_write_text(tmp_path / "a.txt", "new")
        with one_set():                                        # nested: the outer renames
            atomic_write_text(tmp_path / "b.txt", "new")
        assert (tmp_path / "b.txt").read_text() == "old"
    assert [p.read_text() for p in sorted(tmp_path.iterdir())] == ["new", "new"]


def test_an_interrupted_steps_command_keeps_the_earlier_set_whole(tmp_path, monkeypatch):
    import dehb_io
    from scenarios import cli

    out = tmp_path / "st"
    assert cli.main(["steps", "--out", str(out), "--t-end", "0.3"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert len(before) >= 3
    calls = {"n": 0}
    real = dehb_io.atomic_savefig

    def flaky(fig, path, **kw):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(fig, path, **kw)

    monkeypatch.setattr(dehb_io, "atomic_savefig", flaky)   # write_steps imports it late
    assert cli.main(["steps", "--out", str(out), "--t-end", "0.5"]) == 130   # Ctrl-C
    assert calls["n"] == 2
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
