"""The README's Python example runs as written and gives what ``dehb run`` gives."""

from __future__ import annotations

import doctest
import json
from pathlib import Path

from scenarios.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs_and_matches_dehb_run_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)          # the example must not depend on the current folder
    text = README.read_text()
    test = doctest.DocTestParser().get_doctest(text, {}, "README.md", str(README), 0)
    assert len(test.examples) >= 4
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    runner.run(test, clear_globs=False)
    assert runner.summarize(verbose=False).failed == 0
    s = test.globs["s"]
    assert main(["run", "emergency_130", "--out", str(tmp_path / "cli"), "--no-plots"]) == 0
    cli = json.loads((tmp_path / "cli" / "emergency_130" / "summary.json").read_text())
    assert s["mfdd_mps2"] == cli["mfdd_mps2"]
    assert s["stopping_distance_m"] == cli["stopping_distance_m"]


def test_readme_names_a_python_function_for_every_command_and_each_exists():
    # "a Python API as complete as the CLI": the README's command -> function table
    import importlib
    import re

    from scenarios.cli import COMMANDS

    text = README.read_text()
    block = text[text.index("| command | Python: compute | Python: write"):]
    block = block[:block.index("\n\n")]
    rows = {}
    for line in block.splitlines()[2:]:
        cmd, compute, write = (c.strip() for c in line.strip("|").split("|"))
        # every name in backticks, called (`f(...)`) or not (`f`)
        rows[cmd.strip("`").split()[1]] = re.findall(r"`([\w.]+)(?:\(|`)",
                                                     compute + " " + write)
    assert set(rows) == set(COMMANDS)
    for cmd, names in rows.items():
        assert names, cmd
        for name in names:
            if name.startswith("Result."):
                name = "scenarios.result." + name
            mod, _, attr = name.rpartition(".")
            try:
                obj = getattr(importlib.import_module(mod), attr)
            except ModuleNotFoundError:      # a method: module.Class.method
                mod, _, cls = mod.rpartition(".")
                obj = getattr(getattr(importlib.import_module(mod), cls), attr)
            assert callable(obj), name
