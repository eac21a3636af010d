"""The ``dehb`` command line: a thin dispatcher over the packages.

Each subcommand lives in ``scenarios/commands/<name>.py`` and provides
``add_arguments(parser)`` and ``run(args) -> int``; it is imported only when
called, so ``dehb --help`` stays fast.

:func:`main` is the one error boundary.  Whatever a user or the file system can cause
becomes one line on stderr, ``dehb CMD: FILE: KEY: message`` (either part left out when
there is none), and exit status 2:

- :class:`~dehb_io.InputError` (every validation below raises it, naming file and key);
- :class:`OSError` (missing, unreadable or unwritable files and folders, a folder where a
  file is wanted, a full disk), with the file the system names and the command-line
  option that gave it;
- YAML and pydantic validation errors that escaped a loader, :class:`UnicodeDecodeError`,
  :class:`RecursionError` (input nested too deeply) and :class:`MemoryError`;
- argparse's own errors (an option that is not an integer), in the same one-line form.

Anything else is a bug in dehb: it keeps its traceback and exit status 1.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys

from dehb_io import InputError, check_out_dir, check_out_file, shown

#: options that name a file the command writes (checked before the command runs)
_OUT_FILES = ("write",)

# name -> (module under scenarios.commands, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "size": ("size", "size one corner actuator with the analytic framework (eq. 1-10)"),
    "run": ("run", "simulate scenario files (default: the 130 km/h emergency stop)"),
    "catalogue": ("catalogue", "the ABS test catalogue (UN R13-H Annex 6 and stops), in parallel"),
    "compare": ("compare", "side-by-side report of two runs"),
    "sensitivity": ("sensitivity", "one-at-a-time sweeps over Table 1 (Fig. 3-5): PNGs and a CSV"),
    "optimise": ("optimise", "size the actuator with the paper's GA (Section 3.3), DE cross-check"),
    "crosscheck": ("crosscheck", "the framework against the multiphysics reference (Fig. 6-7)"),
    "tyre": ("tyre", "pure-slip curves of a .tir / Dugoff tyre at a load"),
    "vehicle-demo": ("vehicle_demo", "open-loop 130 km/h stops of the 14-DoF car (PNG + JSON)"),
    "tune": ("tune", "tune the corner's cascaded PIDs on the linearised corner; margins"),
    "fade": ("fade", "repeated-stop fade test: ten stops from 100 km/h, disc temperatures"),
    "faults": ("faults", "fault catalogue: every fault kind at every corner, 100 km/h stop"),
    "steps": ("steps", "pressure steps 20/100/150 bar, optimised vs Solution A (Fig. 10-13) "
                        "and the BLDC corner"),
    "list": ("list", "the shipped designs, vehicles, tyres, ABS sets and scenarios by name"),
    "schema": ("schema", "the JSON Schema of scenario files (for editors)"),
    "sweep": ("sweep", "a design of experiments over scenario keys on Dask: table and report"),
}


#: what argparse should read as a negative number, not an option: its own pattern (before
#: Python 3.13) misses the exponent form, so ``--cycle -1e-3`` was "expected one argument"
_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as one line (``dehb run: --out: expected one argument``)
    instead of the usage text and the message, and ``-1e-3`` read as a number."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):
        self.exit(2, f"{self.prog}: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; only ``command``'s module is imported (all of them when ``command`` is
    None, none when it names no command), so ``dehb --help`` and ``dehb size`` do not pay
    for the other commands' numba and scipy imports."""
    parser = _Parser(
        prog="dehb",
        description="Distributed electro-hydraulic brake-by-wire: sizing and simulation.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, (module, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if command is None or name == command:
            mod = importlib.import_module(f"scenarios.commands.{module}")
            mod.add_arguments(p)
            positionals = {a.dest: (a.metavar if isinstance(a.metavar, str) else a.dest)
                           for a in p._actions if not a.option_strings}
            p.set_defaults(_run=mod.run, _positionals=positionals)
    return parser


def main(argv: list[str] | None = None) -> int:
    # only the command line picks a matplotlib backend (files, no display); the library
    # makes Figure objects and leaves the choice to its caller
    os.environ.setdefault("MPLBACKEND", "Agg")
    argv = sys.argv[1:] if argv is None else list(argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(command if command in COMMANDS else "")
    args = parser.parse_args(argv)
    try:
        _check_outputs(args)
        return int(args._run(args) or 0)
    except BrokenPipeError:  # `dehb ... | head`: the reader left, nothing to report
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print(f"dehb {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 -- sorted: user-caused -> one line, else re-raised
        line = user_error_line(exc, args)
        if line is None:
            raise
        print(f"dehb {args.command}: {line}", file=sys.stderr)
        return 2


def _check_outputs(args) -> None:
    """``--out`` must be a folder that can be written, ``--write`` a file: checked before
    any work, creating nothing."""
    out = getattr(args, "out", None)
    if isinstance(out, str):
        check_out_dir(out, "--out")
    for name in _OUT_FILES:
        f = getattr(args, name, None)
        if isinstance(f, str):
            check_out_file(f, "--" + name)


def _option_for(path: str, args, exact: bool = False) -> str | None:
    """The command-line option (or positional) whose value is ``path`` or (unless
    ``exact``) a folder above it: ``--out`` for ``out/run/summary.json``."""
    try:
        target = os.path.abspath(path)
    except (TypeError, ValueError):
        return None
    best = None
    for name, value in vars(args).items():
        if name.startswith("_") or not isinstance(value, (str, list)):
            continue
        for v in value if isinstance(value, list) else [value]:
            if not isinstance(v, str) or not v:
                continue
            a = os.path.abspath(v)
            if target == a or (not exact and target.startswith(a.rstrip(os.sep) + os.sep)):
                if best is None or len(a) > best[0]:
                    pos = getattr(args, "_positionals", {})
                    opt = pos[name] if name in pos else "--" + name.replace("_", "-")
                    best = (len(a), opt)
    return best[1] if best else None


def user_error_line(exc: BaseException, args=None) -> str | None:
    """The one line for an exception a user or the file system caused (``FILE: KEY:
    message``), or None for a bug in dehb (which must keep its traceback)."""
    if isinstance(exc, InputError):
        if exc.key is None and exc.source is not None and args is not None:
            opt = _option_for(exc.source, args, exact=True)   # a file given to an option:
            if opt is not None and opt.startswith("--"):      # the option is the key
                return str(InputError(exc.source, opt, exc.message))
        return str(exc)
    if isinstance(exc, OSError):
        fname = exc.filename if isinstance(exc.filename, (str, bytes)) else None
        what = exc.strerror or type(exc).__name__
        if fname is None:
            return f"{what}"
        fname = os.fsdecode(fname)
        opt = _option_for(fname, args) if args is not None else None
        return str(InputError(fname, opt, what))
    if isinstance(exc, UnicodeDecodeError):
        return f"input is not UTF-8 text ({exc.reason} at byte {exc.start})"
    if isinstance(exc, RecursionError):
        return "input nested too deeply to read"
    if isinstance(exc, MemoryError):
        return "out of memory: an input (a size, a count, a file) is too large"
    mod = type(exc).__module__ or ""
    if mod.startswith("yaml"):
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        name = getattr(mark, "name", None) if mark is not None else None
        src = f"{name}: " if name and not name.startswith("<") else ""
        return f"{src}{where}malformed YAML: {shown(getattr(exc, 'problem', None) or exc)}"
    if mod.startswith("pydantic") and type(exc).__name__ == "ValidationError":
        try:
            err = exc.errors()[0]
            loc = ".".join(str(p) for p in err.get("loc", ()))
            return f"{loc}: {' '.join(str(err.get('msg', '')).split())}"
        except Exception:  # noqa: BLE001
            return " ".join(str(exc).split())[:200]
    return None


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
