"""Writing outputs: atomically, with the user's umask, into folders checked first."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from dehb_io.errors import InputError


def new_file_mode() -> int:
    """The mode ``open(..., "w")`` would give a new file under the process's umask."""
    umask = None
    try:  # Linux: read the umask without changing it (os.umask is a set-and-get)
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                umask = int(line.split()[1], 8)
                break
    except (OSError, ValueError):
        pass
    if umask is None:
        umask = os.umask(0o022)
        os.umask(umask)
    return 0o666 & ~umask


def _first_existing(p: Path) -> Path:
    q = p.absolute()
    while not os.path.lexists(q) and q != q.parent:
        q = q.parent
    return q


def _not_empty(path, key: str) -> None:
    if not str(os.fspath(path)).strip():
        raise InputError(key, None, "is empty: name an output folder (. for this one)")


def check_out_dir(path: str | os.PathLike, key: str = "--out") -> Path:
    """Raise :class:`InputError` unless ``path`` is, or can be created as, a writable
    folder; creates nothing (so that a run refused later leaves no trace).  An empty
    name is refused: ``Path("")`` is the current folder, which the user did not name."""
    _not_empty(path, key)
    p = Path(path)
    if os.path.lexists(p):
        if not p.is_dir():
            raise InputError(p, key, "exists and is not a folder")
        if not os.access(p, os.W_OK | os.X_OK):
            raise InputError(p, key, "the folder is not writable")
        return p
    anc = _first_existing(p)
    if not anc.is_dir():
        raise InputError(p, key, f"cannot create the folder: {anc} is not a folder")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(p, key, f"cannot create the folder: {anc} is not writable")
    return p


def check_out_file(path: str | os.PathLike, key: str) -> Path:
    """Raise :class:`InputError` unless ``path`` can be written as a file (it is not a
    folder, and its folder exists or can be created and is writable)."""
    p = Path(path)
    if p.is_dir():
        raise InputError(p, key, "is a folder; give a file name")
    if os.path.lexists(p) and not p.is_file():
        raise InputError(p, key, "exists and is not a regular file")
    check_out_dir(p.parent if str(p.parent) else Path("."), key)
    return p


def ensure_out_dir(path: str | os.PathLike, key: str = "--out") -> Path:
    """Create the output folder ``path`` (and parents), or raise one :class:`InputError`
    line: it names an existing file, a parent is not a folder, or it cannot be written
    (or it is empty: see :func:`check_out_dir`)."""
    _not_empty(path, key)
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(p, key, "exists and is not a folder")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise InputError(p, key, "a part of the path exists and is not a folder") from None
    except OSError as exc:
        raise InputError(p, key, f"cannot create the folder: {exc.strerror}") from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise InputError(p, key, "the folder is not writable")
    return p


#: inside :func:`one_set`: the (temporary, final) names whose renames wait for its end
_STAGED: list[list[tuple[str, Path]]] = []


@contextlib.contextmanager
def one_set():
    """Inside the block, atomic writes keep their temporary names; the renames run when it
    ends, one after the other (microseconds), so a command that writes several files (a
    figure and its JSON, a sweep of plots) leaves either the earlier set or the new one,
    not a mix of the two when it is interrupted.  On an exception (Ctrl-C too) the
    temporaries are removed and every earlier file is as it was."""
    staged: list[tuple[str, Path]] = []
    _STAGED.append(staged)
    try:
        yield
    except BaseException:
        _STAGED.pop()
        for tmp, _ in staged:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        raise
    _STAGED.pop()
    for tmp, dest in staged:
        if _STAGED:                       # nested: the outer set renames
            _STAGED[-1].append((tmp, dest))
        else:
            os.replace(tmp, dest)


def _atomic(path: str | os.PathLike, write) -> Path:
    dest = Path(path)
    if dest.parent != Path("."):
        dest.parent.mkdir(parents=True, exist_ok=True)
    if dest.is_dir():
        raise IsADirectoryError(21, "Is a directory", str(dest))
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    try:
        os.fchmod(fd, new_file_mode())
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        if _STAGED:
            _STAGED[-1].append((tmp, dest))
        else:
            os.replace(tmp, dest)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return dest


def atomic_write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` via a temporary file and a rename."""
    return _atomic(path, lambda fh: fh.write(data))


def atomic_write_text(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` via a temporary file and a rename."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_savefig(fig, path, **kwargs) -> Path:
    """``fig.savefig`` to a temporary name, then rename (format from ``path``'s suffix).

    PNG metadata carries no software version or date, so the same figure gives the same
    bytes on every run."""
    fmt = Path(path).suffix.lstrip(".") or "png"
    kwargs.setdefault("dpi", 120)
    if fmt == "png":
        kwargs.setdefault("metadata", {"Software": None})
        # zlib level 1: a third of the encoding time of the default 6, files ~15 % larger
        kwargs.setdefault("pil_kwargs", {"compress_level": 1})
    elif fmt in ("pdf", "svg"):
        kwargs.setdefault("metadata", {"Creator": None, "Date": None} if fmt == "svg"
                          else {"Creator": None, "Producer": None, "CreationDate": None})
    return _atomic(path, lambda fh: fig.savefig(fh, format=fmt, **kwargs))
