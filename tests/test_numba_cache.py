"""numba's cache folder is keyed on the kernel sources: stale caches are never loaded and
nothing is deleted at import, so parallel workers cannot remove each other's files."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import dehb_io.numba_cache as nc

REPO = Path(__file__).resolve().parents[1]


def test_the_folder_key_changes_with_any_kernel_source(tmp_path, monkeypatch):
    for pkg in nc.KERNEL_PACKAGES:
        (tmp_path / pkg).mkdir()
        (tmp_path / pkg / "k.py").write_text("x = 1\n")
    monkeypatch.setattr(nc, "ROOT", tmp_path)
    before = nc.source_hash()
    assert nc.source_hash() == before                       # stable
    (tmp_path / "vehicle" / "k.py").write_text("x = 2\n")  # an edit to a called kernel
    assert nc.source_hash() != before


def test_a_user_numba_cache_dir_is_nested_once_and_an_inherited_one_kept(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    d = nc.cache_dir("abc")
    assert d == tmp_path / "dehb-abc"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(d))           # a child process inherits it
    assert nc.cache_dir("abc") == d
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "dehb-old"))  # another version's
    assert nc.cache_dir("abc") == d


def test_with_no_writable_install_or_home_the_cache_goes_to_the_temporary_folder(
        monkeypatch, tmp_path):
    # another user's read-only install and a read-only home: numba raised "cannot cache
    # function" at import.  A file stands in for each unwritable parent (mkdir fails)
    import tempfile

    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(nc, "ROOT", blocker / "install")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker / "home"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    d = nc.cache_dir("abc")
    assert d == tmp_path / "tmp" / f"dehb-numba-{os.getuid()}" / "dehb-abc"


def test_numba_uses_the_keyed_folder_and_import_deletes_nothing(tmp_path):
    # a fresh interpreter: importing the packages configures numba before any kernel and
    # leaves other versions' cache files alone (another worker may be using them)
    other = tmp_path / "dehb-0000000000000000" / "x"
    other.mkdir(parents=True)
    (other / "kernel.nbi").write_bytes(b"keep")
    code = ("import vehicle.chassis, numba, dehb_io.numba_cache as nc; "
            "print(numba.config.CACHE_DIR); print(nc.cache_dir())")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    assert out[0] == out[1] == str(tmp_path / f"dehb-{nc.source_hash()}")
    assert (other / "kernel.nbi").read_bytes() == b"keep"


def test_a_borrowed_view_reads_and_writes_the_owners_data():
    from numba import njit

    from dehb_io.jit import borrow

    @njit
    def inner(a, b):
        a = borrow(a)
        b = borrow(b)
        row = a[1]                 # a view of a borrowed array is borrowed too
        for j in range(row.size):
            row[j] += b[j]
        return a.sum()

    a = np.arange(6.0).reshape(2, 3)
    total = inner(a, np.ones(3))
    assert total == 18.0 and a.tolist() == [[0.0, 1.0, 2.0], [4.0, 5.0, 6.0]]
