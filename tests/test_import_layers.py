"""Imports go one way: ``dehb_io`` <- ``actuator``, ``vehicle``, ``controllers`` <-
``scenarios``.  Checked on the import graph of every module (ast, including imports inside
functions) and by importing the lower packages in a fresh interpreter."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
LOWER = ("actuator", "vehicle", "controllers")
PROJECT = ("dehb_io", *LOWER, "scenarios")


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports, anywhere in the file, as absolute dotted names."""
    tree = ast.parse(path.read_text(), filename=str(path))
    pkg = ".".join(path.relative_to(REPO).with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                mod = ".".join([*base, node.module] if node.module else base)
            else:
                mod = node.module or ""
            found.add(mod)
            found.update(f"{mod}.{a.name}" for a in node.names)
    return found


def _graph() -> dict[str, set[str]]:
    g = {}
    for top in PROJECT:
        for f in (REPO / top).rglob("*.py"):
            name = ".".join(f.relative_to(REPO).with_suffix("").parts).removesuffix(".__init__")
            g[name] = {m for m in _imports(f) if m.split(".")[0] in PROJECT}
    return g


GRAPH = _graph()


def _top(m: str) -> str:
    return m.split(".")[0]


@pytest.mark.parametrize("pkg", LOWER)
def test_no_lower_module_imports_scenarios(pkg):
    bad = {m: sorted(i for i in imps if _top(i) == "scenarios")
           for m, imps in GRAPH.items() if _top(m) == pkg}
    assert not {m: v for m, v in bad.items() if v}


#: the one exception: the console script's entry point sits in the lightest package so that
#: Ctrl-C while the rest loads is caught (dehb_io/launch.py); it imports the CLI inside its
#: handler, and no module of the project imports it but ``python -m scenarios``
ENTRY = "dehb_io.launch"


def test_dehb_io_imports_nothing_of_the_project():
    # its own submodules (dehb_io.reading, dehb_io.errors ...) and nothing else
    bad = {m: {i for i in imps if _top(i) != "dehb_io"}
           for m, imps in GRAPH.items() if _top(m) == "dehb_io" and m != ENTRY}
    assert any(_top(m) == "dehb_io" for m in GRAPH)
    assert not {m: v for m, v in bad.items() if v}
    assert {i for i in GRAPH[ENTRY] if _top(i) != "dehb_io"} == {"scenarios.cli",
                                                                 "scenarios.cli.main"}
    users = {m for m, imps in GRAPH.items() if any(i.startswith(ENTRY) for i in imps)}
    assert users == {"scenarios.__main__"}


def test_the_simulation_does_not_import_the_report_writer():
    # the trace columns belong to the result; the report imports them, not the other way
    for mod in ("scenarios.closed_loop", "scenarios.schema"):
        assert not {i for i in GRAPH[mod] if i.startswith("scenarios.report")}, mod
    code = ("import sys\nfrom scenarios import simulate, load_scenario, Result\n"
            "simulate, load_scenario, Result\n"
            "print('scenarios.report' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, check=True,
                         capture_output=True, text=True).stdout.split()
    assert out == ["False", "False"]


def test_importing_every_lower_module_loads_no_scenarios_module():
    mods = sorted(m for m in GRAPH if _top(m) in (*LOWER, "dehb_io"))
    code = ("import importlib, sys\n"
            f"for m in {mods!r}:\n    importlib.import_module(m)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scenarios'))")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, check=True,
                         capture_output=True, text=True).stdout.strip()
    assert out == "[]"


def test_the_api_imports_after_a_lower_package_without_a_cycle():
    code = ("import actuator.params, controllers.pid, vehicle.tir\n"
            "from scenarios import simulate, load_scenario, scenario_from_dict, Result\n"
            "assert callable(simulate) and simulate.__module__ == 'scenarios.closed_loop'\n")
    subprocess.run([sys.executable, "-c", code], cwd=REPO, check=True, capture_output=True)


def test_library_code_never_picks_a_matplotlib_backend_nor_uses_pyplot():
    # figures are matplotlib.figure.Figure objects; only the command line sets a backend
    # (MPLBACKEND in scenarios/cli.py), so the library works in notebooks as it is
    bad = []
    for top in PROJECT:
        for f in (REPO / top).rglob("*.py"):
            tree = ast.parse(f.read_text())
            for node in ast.walk(tree):
                if (isinstance(node, ast.Attribute) and node.attr == "use"
                        and isinstance(node.value, ast.Name) and node.value.id == "matplotlib"):
                    bad.append(f"{f.relative_to(REPO)}: matplotlib.use")
            if any(m.startswith("matplotlib.pyplot") for m in _imports(f)):
                bad.append(f"{f.relative_to(REPO)}: imports matplotlib.pyplot")
    assert not bad, bad
