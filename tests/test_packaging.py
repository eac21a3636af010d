"""The product stands on its own: a wheel built from the repository, installed
non-editable in a new virtual environment, runs the default scenario from an unrelated
folder, and nothing in the product or the tests reads a file outside the repository."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("dehb_io", "actuator", "vehicle", "controllers", "scenarios")


def _sources():
    for top in (*PACKAGES, "tests"):
        yield from (p for p in (REPO / top).rglob("*") if p.suffix in (".py", ".yaml", ".tir"))
    yield REPO / "Makefile"
    yield REPO / "pyproject.toml"


def test_no_product_or_test_file_names_a_path_outside_the_repository():
    # a path that leaves the repository: a parent-directory hop, an absolute work or home
    # folder (Linux, macOS, a Windows drive) or the team's reference shelf beside the clone.
    # The fragments are joined here so that this guard does not itself spell such a path
    outside = (r"\.\./", "/" + "work/", "/" + "home/", "/" + "Users/", r"[A-Za-z]:\\\\",
               r"\bshared" + "/")
    bad = re.compile("(" + "|".join(outside) + ")")
    hits = [f"{p.relative_to(REPO)}:{i}: {line.strip()}"
            for p in _sources() if p != Path(__file__)
            for i, line in enumerate(p.read_text(errors="replace").splitlines(), 1)
            if bad.search(line)]
    assert not hits, "\n".join(hits)


def _copy_source(dest: Path) -> Path:
    keep = {*PACKAGES, "pyproject.toml", "README.md"}
    dest.mkdir()
    for name in keep:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.nbi", "*.nbc"))
        else:
            shutil.copy2(src, dest / name)
    return dest


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A new venv holding the wheel (not editable); the third-party dependencies come
    from this test's own environment through a path entry, so the test needs no network,
    and the repository itself is not on that path."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = _copy_source(tmp / "src")
    dist = tmp / "dist"
    subprocess.run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps",
                    "--no-build-isolation", "-q", "-w", str(dist)], check=True,
                   capture_output=True)
    wheel = next(dist.glob("dehb-*.whl"))
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps",
                    "--no-index", "-q", str(wheel)], check=True, capture_output=True)
    site = Path(subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()"
                                "['purelib'])"], check=True, capture_output=True,
                               text=True).stdout.strip())
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (site / "_dehb_test_deps.pth").write_text("\n".join(sorted(deps)) + "\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "NUMBA"))}
    return venv, env, tmp


def test_the_installed_package_is_the_wheel_not_the_repository(installed):
    venv, env, tmp = installed
    out = subprocess.run([str(venv / "bin" / "python"), "-c",
                          "import scenarios, vehicle, actuator, controllers, dehb_io; "
                          "print(scenarios.__file__, vehicle.__file__)"],
                         cwd=tmp, env=env, check=True, capture_output=True, text=True).stdout
    assert str(REPO) not in out and str(venv) in out


def test_the_wheel_runs_the_default_scenario_from_an_unrelated_folder(installed):
    venv, env, tmp = installed
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    r = subprocess.run([str(venv / "bin" / "dehb"), "run", "--out", "X"], cwd=elsewhere,
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    run = elsewhere / "X" / "emergency_130"
    assert {"summary.json", "trace.csv", "report.md", "speeds.png"} <= {
        p.name for p in run.iterdir()}
    s = json.loads((run / "summary.json").read_text())
    assert s["mfdd_mps2"] == pytest.approx(8.986, rel=0.03)        # paper Sec. 4.2
    assert s["stopping_distance_m"] == pytest.approx(82.21, rel=0.03)
