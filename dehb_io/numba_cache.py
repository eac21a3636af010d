"""numba's on-disk cache in a folder keyed on the kernels' sources (safe across processes).

numba keys a cached function on its own file only: a cached loop that calls a kernel in
another file keeps the old kernel after that file changes.  Rather than deleting stale
cache files (which races when several processes start at once: one deletes what another
has just written or is loading), every version of the sources gets its own folder,
``dehb-<hash>``, where ``<hash>`` covers every ``.py`` file of the packages that hold
kernels and the numba version.  A stale cache is never looked at again; nothing is ever
deleted at import; parallel workers of one version share the folder (numba writes each
file to a temporary name and renames it into place).

The folder, first that applies:

1. ``$NUMBA_CACHE_DIR/dehb-<hash>`` if the user set ``NUMBA_CACHE_DIR``
   (a value that already ends in ``dehb-<hash>``, inherited by a child process, is kept);
2. ``<root>/.numba_cache/dehb-<hash>``, ``<root>`` the folder holding the packages (the
   repository, or ``site-packages`` when installed), if it is writable;
3. ``$XDG_CACHE_HOME/dehb/numba/dehb-<hash>`` (default ``~/.cache``), if it is writable;
4. ``<tmp>/dehb-numba-<uid>/dehb-<hash>``, the system's temporary folder.

:func:`configure` runs when this module is imported, which each package's
``__init__`` does first, before any of its ``@njit(cache=True)`` kernels is defined
(numba fixes a function's cache folder when it is decorated).  It does not import numba:
it sets ``NUMBA_CACHE_DIR``, read when numba is imported, and, if numba is already
loaded, ``numba.config.CACHE_DIR`` too.  ``make clean`` removes ``<root>/.numba_cache``.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: packages whose modules define or call kernels
KERNEL_PACKAGES = ("actuator", "controllers", "vehicle", "scenarios", "dehb_io")


def source_hash() -> str:
    """16 hex digits of SHA-256 over the kernel packages' ``.py`` files and numba's version."""
    h = hashlib.sha256()
    for pkg in KERNEL_PACKAGES:
        for f in sorted((ROOT / pkg).glob("*.py")):
            h.update(f"{pkg}/{f.name}\0".encode())
            h.update(f.read_bytes())
    try:
        h.update(metadata.version("numba").encode())
    except metadata.PackageNotFoundError:
        pass
    return h.hexdigest()[:16]


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK | os.X_OK)


def cache_dir(key: str | None = None) -> Path:
    """The cache folder for this version of the sources (rules in the module docstring)."""
    name = f"dehb-{key or source_hash()}"
    user = os.environ.get("NUMBA_CACHE_DIR", "")
    if user:
        p = Path(user)
        if p.name == name:
            return p
        return (p.parent if p.name.startswith("dehb-") else p) / name
    local = ROOT / ".numba_cache" / name
    if _writable(local):
        return local
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    home = Path(xdg) / "dehb" / "numba" / name
    if _writable(home):
        return home
    # neither the install nor the home folder is writable (another user's install, a
    # read-only home): numba raised "cannot cache function" at import.  A folder of this
    # user's own in the temporary directory
    return Path(tempfile.gettempdir()) / f"dehb-numba-{os.getuid()}" / name


def configure() -> Path:
    """Point numba's cache at :func:`cache_dir`; returns the folder."""
    folder = cache_dir()
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = str(folder)
    return folder


CACHE_DIR = configure()
