"""Reading user files without being hurt by them: size, type, encoding, YAML shape.

Limits (each a clear :class:`~dehb_io.InputError` line when passed):

=====================  ===========  ========================================================
limit                  value        why
=====================  ===========  ========================================================
MAX_INPUT_BYTES        1 MiB        the largest shipped input (a .tir) is 20 KB; a scenario
                                    is ~2 KB.  Read as a bounded prefix, so /dev/zero or a
                                    12 MB paste costs nothing
MAX_YAML_DEPTH         20           nested mappings/sequences; the deepest shipped file
                                    (pid.yaml) has 4
MAX_YAML_NODES         100 000      values that aliases may add to those the file spells out
                                    (an alias counts as often as it is used): stops "billion
                                    laughs" bombs, whose few shared nodes expand to 10^9
                                    leaves, before any consumer walks them.  Aliases below
                                    the bound are accepted
recursive aliases      refused      ``&a [*a]`` has no finite expansion
duplicate keys         refused      YAML says keys are unique; PyYAML keeps the last one
                                    silently.  Named by their key path and both lines
=====================  ===========  ========================================================

Only regular files are read (a FIFO, a device, a folder is refused before reading); the
file is opened non-blocking so that a FIFO swapped in after the check cannot hang the read.
YAML is parsed with libyaml (``yaml.CSafeLoader``) where PyYAML was built with it, ~10x
the pure-Python loader, and with the safe constructors only.
"""

from __future__ import annotations

import copy
import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from dehb_io.errors import InputError, shown

MAX_INPUT_BYTES = 1 << 20
MAX_YAML_DEPTH = 20
MAX_YAML_NODES = 100_000

_BaseLoader = getattr(yaml, "CSafeLoader", None) or yaml.SafeLoader


class _Loader(_BaseLoader):
    """The safe loader (libyaml where available) with YAML 1.2's core scalars instead of
    YAML 1.1's: ``true`` / ``false`` are the booleans (``yes``, ``no``, ``on``, ``off`` stay
    strings), integers are decimal without leading zeros, and floats are read also without
    a dot in the mantissa (``1e-6``, ``3.0e4``: YAML 1.1 wants the dot, which engineers
    rarely write).  YAML 1.1 read ``1:30`` as 90 (base 60), ``036`` as 30 (octal), ``1_0``
    as 10 and ``on`` as true: a scenario ran at 90 km/h from a typo.  Those are now
    strings, which the schema refuses where it wants a number, naming the key."""


_TAG_BOOL, _TAG_INT, _TAG_FLOAT = (f"tag:yaml.org,2002:{t}" for t in ("bool", "int", "float"))
_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_TAG_BOOL, _TAG_INT, _TAG_FLOAT)]
    for first, resolvers in _BaseLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver(_TAG_BOOL, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))
_Loader.add_implicit_resolver(_TAG_INT, re.compile(r"^[-+]?(?:0|[1-9][0-9]*)$"),
                              list("-+0123456789"))
_Loader.add_implicit_resolver(
    _TAG_FLOAT,
    re.compile(r"""^(?:[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9]+[eE][-+]?[0-9]+
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)

_MERGE_TAG = "tag:yaml.org,2002:merge"


def not_a_file(path: str | os.PathLike) -> str:
    """Why a reference to ``path``, found not to be a regular file, cannot be read: the words
    of :func:`read_bytes`'s own lines (a folder, or nothing there)."""
    p = Path(path)
    if p.is_dir():
        return "is a folder, not a file"
    if p.exists():
        return "not a regular file (a device, socket or pipe)"   # read_bytes' words
    return "no such file"


def read_bytes(path: str | os.PathLike, limit: int = MAX_INPUT_BYTES,
               key: str | None = None) -> bytes:
    """The content of the regular file ``path`` (at most ``limit`` bytes, else refused)."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        why = "no such file (a broken symlink)" if p.is_symlink() else "no such file"
        raise InputError(p, key, why) from None
    except IsADirectoryError:
        raise InputError(p, key, "is a folder, not a file") from None
    except PermissionError:
        raise InputError(p, key, "cannot read the file: permission denied") from None
    except OSError as exc:
        raise InputError(p, key, f"cannot read the file: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise InputError(p, key, "is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise InputError(p, key, "not a regular file (a device, socket or pipe)")
        if st.st_size > limit:
            raise InputError(p, key, f"file of {st.st_size} bytes is larger than the "
                             f"{limit} bytes accepted")
        chunks, n = [], 0
        while n <= limit:
            b = os.read(fd, min(1 << 16, limit + 1 - n))
            if not b:
                break
            chunks.append(b)
            n += len(b)
    except OSError as exc:
        raise InputError(p, key, f"cannot read the file: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if n > limit:
        raise InputError(p, key, f"file is larger than the {limit} bytes accepted")
    return b"".join(chunks)


def read_text(path: str | os.PathLike, limit: int = MAX_INPUT_BYTES,
              key: str | None = None) -> str:
    """The UTF-8 text of ``path`` (a leading byte-order mark dropped), bounded in size."""
    data = read_bytes(path, limit, key)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise InputError(path, key or f"line {line}",
                         "not a UTF-8 text file (binary or another encoding)") from None
    if "\x00" in text:
        line = text[:text.index("\x00")].count("\n") + 1
        raise InputError(path, key or f"line {line}", "not a text file (contains NUL bytes)")
    return text.removeprefix("\ufeff")


def _line(node) -> str:
    return f"line {node.start_mark.line + 1}"


def _children(node):
    if isinstance(node, yaml.SequenceNode):
        return node.value
    if isinstance(node, yaml.MappingNode):
        return [n for kv in node.value for n in kv]
    return ()


def _check_graph(root, src) -> None:
    """Depth, expanded size, recursion and duplicate keys of a composed YAML node graph.

    The graph has one node per anchor, however often it is aliased, so everything here
    costs the file's size, never the expansion's."""
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    on_path: set[int] = set()
    stack = [(root, False)]
    while stack:                                    # iterative post-order over the DAG
        node, done = stack.pop()
        nid = id(node)
        if done:
            on_path.discard(nid)
            kids = _children(node)
            size[nid] = 1 + sum(size[id(k)] for k in kids)
            depth[nid] = (1 + max((depth[id(k)] for k in kids), default=0)
                          if isinstance(node, (yaml.SequenceNode, yaml.MappingNode)) else 0)
            continue
        if nid in size:
            continue
        if nid in on_path:
            raise InputError(src, _line(node), "recursive YAML alias (a value that contains "
                             "itself) is not accepted")
        on_path.add(nid)
        stack.append((node, True))
        for k in _children(node):
            if id(k) in on_path:
                raise InputError(src, _line(k), "recursive YAML alias (a value that "
                                 "contains itself) is not accepted")
            if id(k) not in size:
                stack.append((k, False))

    def worst_path(measure, bound):
        """Key path down to the deepest node still over ``bound`` (where to look)."""
        node, path = root, ""
        while True:
            nxt = None
            if isinstance(node, yaml.MappingNode):
                for k, v in node.value:
                    if measure[id(v)] > bound:
                        nxt, step = v, _key_text(k)
                        path = f"{path}.{step}" if path else step
                        break
            elif isinstance(node, yaml.SequenceNode):
                for i, v in enumerate(node.value):
                    if measure[id(v)] > bound:
                        nxt = v
                        path = f"{path}[{i}]"
                        break
            if nxt is None:
                return path or None
            node = nxt

    if depth[id(root)] > MAX_YAML_DEPTH:
        raise InputError(src, worst_path(depth, MAX_YAML_DEPTH - 1) or _line(root),
                         f"nested deeper than {MAX_YAML_DEPTH} levels")
    # aliases may add at most MAX_YAML_NODES values to what the file spells out itself
    # (a file without aliases is bounded by its size alone)
    if size[id(root)] > MAX_YAML_NODES + len(size):
        raise InputError(src, worst_path(size, MAX_YAML_NODES), "YAML aliases expand it by "
                         f"more than {MAX_YAML_NODES} values (an alias used many times over)")
    _check_duplicates(root, src)


def _key_text(node) -> str:
    if isinstance(node, yaml.ScalarNode):
        return shown(node.value, quote=False)
    return "<" + type(node).__name__.removesuffix("Node").lower() + " key>"


def _check_duplicates(root, src) -> None:
    seen: set[int] = set()
    stack = [(root, "")]
    while stack:
        node, path = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            first: dict[tuple, object] = {}
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode) and k.tag != _MERGE_TAG:
                    ident = (k.tag, k.value)
                    name = _key_text(k)
                    kpath = f"{path}.{name}" if path else name
                    if ident in first:
                        raise InputError(src, kpath, f"duplicate key ({_line(first[ident])} "
                                         f"and {_line(k)}); give each key once")
                    first[ident] = k
                else:
                    kpath = f"{path}.{_key_text(k)}" if path else _key_text(k)
                stack.append((v, kpath))
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                stack.append((v, f"{path}[{i}]"))


def _yaml_error(exc: yaml.YAMLError, src) -> InputError:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    where = f"line {mark.line + 1}" if mark is not None else None
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return InputError(src, where, f"malformed YAML: {shown(problem, quote=False)}")


#: documents parsed in this process, by their text: a parameter file is parsed once (a
#: sweep validates and runs 10^4 scenarios that read the same few files); keyed on the
#: text, not the name or the modification time, so an edited file is parsed again
_PARSED: dict[str, Any] = {}
_PARSED_MAX = 256


def read_yaml(path: str | os.PathLike, key: str | None = None) -> Any:
    """Parse a YAML file within the limits of this module's table; any problem (missing,
    unreadable, too large, not UTF-8, malformed, too deep, alias bomb, duplicate key)
    becomes :class:`~dehb_io.InputError` naming the file and, where there is one, the key
    path or the line.  ``key`` names the file's role when it has no better place (the
    CLI option or scenario key that pointed to it).  The file is read every call; a text
    parsed before returns a fresh copy of that parse."""
    text = read_text(path, key=key)
    if text in _PARSED:
        return copy.deepcopy(_PARSED[text])
    doc = _parse(text, path, key)
    if len(_PARSED) >= _PARSED_MAX:
        _PARSED.pop(next(iter(_PARSED)))
    _PARSED[text] = doc
    return copy.deepcopy(doc)


def _parse(text: str, path, key) -> Any:
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_graph(node, path)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, path) from None
    except RecursionError:
        raise InputError(path, key, f"nested deeper than {MAX_YAML_DEPTH} levels") from None
    finally:
        loader.dispose()
