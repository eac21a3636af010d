"""Run folders written whole: a safe name, built aside, swapped into place under a lock.

``with run_folder(out, name) as tmp: write everything into tmp`` does this:

1. ``name`` must be one safe path component (:func:`safe_folder_name`), so nothing is
   ever written outside ``out``.
2. The files are written into ``out/.NAME.tmp-PID-RANDOM``, a sibling of the final
   folder on the same file system; the writer holds an ``flock`` on that folder while it
   exists, which is how other runs tell a live build from a killed one.
3. On success the folder is swapped into ``out/NAME`` under an exclusive lock on ``out``
   itself: with Linux's ``renameat2(RENAME_EXCHANGE)`` one atomic exchange with an older
   run of that name (elsewhere: rename the old one aside, rename the new one in), then the
   old one is deleted.  A reader sees the old run or the new one, never a mix; at worst (a
   kill between the two renames of the fallback) no folder and a ``.NAME.old-*`` sibling.
4. Two runs into the same folder never interleave: each builds its own temporary folder,
   and the swap is serialised by the lock, so **the second waits** (milliseconds, for the
   swap only, not for the simulation) and the run that finishes last is the one that
   stays.  Nothing is refused.
5. Every run first deletes the leftovers of killed runs of the same name: ``.NAME.tmp-*``
   folders whose ``flock`` nobody holds, and ``.NAME.old-*`` folders.

An exception (or Ctrl-C) inside the ``with`` deletes the temporary folder and leaves any
older run untouched.

6. ``keep(name)``, if given, says which entries of the older folder are not the tool's
   (a user's ``notes.txt``): they are moved (renamed, not copied) into the new folder just
   before the swap, so a rerun replaces only the tool's own outputs and deletes nothing
   else; without ``keep`` the older folder is replaced whole.
7. Something that is not a folder where the run folder goes (a user's plain file
   ``out/NAME``) is an :class:`InputError`, and nothing is replaced (:func:`check_run_folder`
   checks it without writing anything, for a command to call before it runs).
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import secrets
import shutil
import unicodedata
from pathlib import Path

from dehb_io.errors import InputError, shown
from dehb_io.writing import ensure_out_dir

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no locks, the swap is still atomic-ish
    fcntl = None

#: longest folder name accepted, in characters and in UTF-8 bytes (file systems allow
#: 255 bytes; the temporary sibling adds ~30)
MAX_NAME_CHARS = 100
MAX_NAME_BYTES = 200
_FORBIDDEN = set('/\\:*?"<>|')   # separators, and what Windows and shells treat specially


def safe_folder_name(name, source=None, key: str = "name") -> str:
    """``name`` if it is one safe folder name, else :class:`InputError`: a string of
    1-100 printable characters (<= 200 UTF-8 bytes), none of ``/ \\ : * ? " < > |``, no
    control or format characters, not starting with a dot (``.``, ``..`` and hidden
    names), no leading or trailing white space."""
    if not isinstance(name, str):
        raise InputError(source, key, f"expected a folder name (a string), got {shown(name)}")
    why = None
    if not name:
        why = "is empty"
    elif len(name) > MAX_NAME_CHARS or len(name.encode("utf-8", "replace")) > MAX_NAME_BYTES:
        why = f"is longer than {MAX_NAME_CHARS} characters ({MAX_NAME_BYTES} bytes)"
    elif any(unicodedata.category(c)[0] == "C" for c in name):
        why = "contains control or unprintable characters"
    elif any(c in _FORBIDDEN for c in name):
        why = "contains a path separator or one of : * ? \" < > |"
    elif name.startswith("."):
        why = "starts with a dot ('.', '..' and hidden folders are not run folders)"
    elif name != name.strip():
        why = "starts or ends with white space"
    if why:
        raise InputError(source, key, f"{shown(name)} {why}; the run folder is "
                         "--out/NAME, so NAME must be one plain folder name")
    return name


def _flock(fd: int, blocking: bool) -> bool:
    if fcntl is None:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        return True
    except BlockingIOError:
        return False


def _open_dir(path: Path) -> int:
    return os.open(path, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0)
                   | getattr(os, "O_CLOEXEC", 0))


@contextlib.contextmanager
def _locked(root: Path):
    fd = _open_dir(root)
    try:
        _flock(fd, blocking=True)
        yield
    finally:
        os.close(fd)        # closing releases the lock


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


def clean_leftovers(root: Path, name: str) -> list[str]:
    """Delete what killed runs of ``name`` left in ``root``; call under the root lock.
    Returns the names removed."""
    removed = []
    for entry in list(root.iterdir()):
        n = entry.name
        if n.startswith(f".{name}.old-"):
            _remove(entry)
            removed.append(n)
        elif n.startswith(f".{name}.tmp-") and entry.is_dir() and not entry.is_symlink():
            try:
                fd = _open_dir(entry)
            except OSError:
                continue
            try:
                free = _flock(fd, blocking=False)
            finally:
                os.close(fd)
            if free:                 # nobody builds there any more: a killed run's
                _remove(entry)
                removed.append(n)
    return removed


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux renameat2); False where not supported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                   ctypes.c_uint]
    r = fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if r == 0:
        return True
    e = ctypes.get_errno()
    if e in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(e, os.strerror(e), str(b))


def _swap_into_place(tmp: Path, dest: Path, old: Path) -> None:
    if not os.path.lexists(dest):
        os.rename(tmp, dest)
        return
    if _exchange(tmp, dest):
        os.rename(tmp, old)          # the older run, now at tmp's name
    else:
        os.rename(dest, old)
        os.rename(tmp, dest)


def check_run_folder(root, name: str, source=None, key: str = "name") -> Path:
    """``root/name`` if a run folder may go there (nothing there yet, or a folder), else
    :class:`InputError` naming it; creates nothing."""
    name = safe_folder_name(name, source, key)
    dest = Path(root) / name
    if os.path.lexists(dest) and (dest.is_symlink() or not dest.is_dir()):
        raise InputError(dest, None, "exists and is not a folder; the run folder goes here, "
                         "so move it away or choose another --out (nothing was replaced)")
    return dest


def _carry_over(dest: Path, tmp: Path, keep) -> list[str]:
    """Move the entries of the older folder ``dest`` that ``keep`` claims for the user into
    the new folder ``tmp`` (which did not write one of that name); all or none."""
    moved: list[str] = []
    try:
        for n in sorted(os.listdir(dest)):
            if keep(n) and not os.path.lexists(tmp / n):
                os.rename(dest / n, tmp / n)
                moved.append(n)
    except BaseException:
        _move_back(moved, tmp, dest)
        raise
    return moved


def _move_back(moved: list[str], tmp: Path, home: Path) -> None:
    # the user's entries go back before the temporary folder is deleted: a failed swap
    # must not take them with it
    for n in moved:
        with contextlib.suppress(OSError):
            os.rename(tmp / n, home / n)


@contextlib.contextmanager
def run_folder(root, name: str, source=None, key: str = "name", out_key: str = "--out",
               keep=None):
    """Build a run folder ``root/name`` whole (see the module docstring); yields the
    temporary folder to write into.  ``keep(entry_name) -> bool``: the older folder's
    entries that are not the tool's, carried over into the new one (item 6)."""
    name = safe_folder_name(name, source, key)
    check_run_folder(root, name, source, key)
    root = ensure_out_dir(root, out_key)
    dest = root / name
    tag = f"{os.getpid()}-{secrets.token_hex(4)}"
    tmp = root / f".{name}.tmp-{tag}"
    with _locked(root):
        clean_leftovers(root, name)
        tmp.mkdir()
        fd = _open_dir(tmp)
        _flock(fd, blocking=True)    # ours (taken under the root lock, so no other run's
                                     # clean-up can see it unlocked)
    try:
        yield tmp
        with _locked(root):
            old = root / f".{name}.old-{tag}"
            check_run_folder(root, name, source, key)   # again: a file may have appeared
            moved = (_carry_over(dest, tmp, keep) if keep is not None and dest.is_dir()
                     else [])
            try:
                _swap_into_place(tmp, dest, old)
            except BaseException:
                _move_back(moved, tmp, dest if dest.is_dir() else old)
                raise
            clean_leftovers(root, name)  # the older run, and any leftover since
    except BaseException:
        _remove(tmp)
        raise
    finally:
        os.close(fd)
