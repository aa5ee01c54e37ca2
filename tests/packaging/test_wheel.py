"""The wheel a user installs: built from this checkout, installed into a fresh venv, used outside it.

One wheel per test session (``pip wheel --no-deps --no-build-isolation`` on a copy of the
checkout, so nothing is written into it), installed with ``--no-deps`` into a venv made without
pip whose only extra path is this interpreter's site-packages (the dependencies: lark, numpy,
click, ...). That path's .pth files are not processed, so the editable install of this checkout
is invisible there: ``import icarus`` must find the wheel's copy. Every command runs with the
working directory outside the checkout.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
# What a build needs from the checkout (setup.py and MANIFEST.in name the rest).
SOURCES = ("icarus", "sim", "programs", "docs/diagnostics", "pyproject.toml", "setup.py", "MANIFEST.in",
           "README.md", "LICENSE")


def _run(args, cwd, **kw) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env["NO_COLOR"] = "1"
    return subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600, **kw)


@pytest.fixture(scope="session")
def wheel(tmp_path_factory) -> Path:
    source = tmp_path_factory.mktemp("source")
    for name in SOURCES:
        origin = REPO / name
        if origin.is_dir():
            shutil.copytree(origin, source / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(origin, source / name)
    out = tmp_path_factory.mktemp("wheels")
    built = _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", out, source],
                 cwd=out)
    assert built.returncode == 0, built.stderr
    wheels = list(out.glob("*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.fixture(scope="session")
def installed(wheel, tmp_path_factory) -> Path:
    """The fresh venv's bin/ directory, with the wheel installed in it."""
    venv = tmp_path_factory.mktemp("venv")
    made = _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=venv)
    assert made.returncode == 0, made.stderr
    python = venv / "bin" / "python"
    site = _run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=venv).stdout.strip()
    (Path(site) / "test-dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    done = _run([sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps", "--no-index", wheel],
                cwd=venv)
    assert done.returncode == 0, done.stderr
    return venv / "bin"


def test_the_distribution_is_icarus_cognitive_with_a_licence_and_every_program(wheel) -> None:
    assert wheel.name.startswith("icarus_cognitive-")
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        metadata = archive.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert "Name: icarus-cognitive" in metadata
    assert "License :: OSI Approved :: MIT License" in metadata
    assert any(n.endswith(".dist-info/licenses/LICENSE") or n.endswith(".dist-info/LICENSE") for n in names)
    # every file of the checkout's programs/ is in the wheel at icarus/programs/, and the scenarios too
    expected = {p.relative_to(REPO / "programs").as_posix() for p in (REPO / "programs").rglob("*.icr")}
    shipped = {n[len("icarus/programs/"):] for n in names if n.startswith("icarus/programs/")}
    assert expected and expected <= shipped
    assert "sim/scenarios/default.toml" in names and "icarus/lang/sexpr.lark" in names


def test_installed_icarus_runs_a_shipped_program_by_name_outside_the_checkout(installed, tmp_path) -> None:
    where = _run([installed / "python", "-c", "import icarus, sim; print(icarus.__file__); print(sim.__file__)"],
                 cwd=tmp_path)
    assert where.returncode == 0, where.stderr
    assert all(Path(line).is_relative_to(installed.parent) for line in where.stdout.split()), where.stdout
    ran = _run([installed / "icarus", "run", "driving", "--cycles", "50"], cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    assert "cycles             50  (5.0 s simulated)" in ran.stdout


def test_installed_icarus_lists_and_checks_its_programs(installed, tmp_path) -> None:
    listed = _run([installed / "icarus", "programs"], cwd=tmp_path)
    assert listed.returncode == 0 and listed.stdout.split("\n")[0].split()[0] == "blocks", listed.stdout
    names = [line.split()[0] for line in listed.stdout.splitlines()[:-1]]
    assert {"driving", "blocks", "subtraction"} <= set(names)
    path = _run([installed / "icarus", "programs", "subtraction"], cwd=tmp_path).stdout.strip()
    assert Path(path).is_file() and Path(path).is_relative_to(installed.parent)
    checked = _run([installed / "icarus", "check", "driving", path], cwd=tmp_path)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "in 2 files" in checked.stdout
    module = _run([installed / "python", "-m", "icarus", "--version"], cwd=tmp_path)
    assert module.returncode == 0 and "icarus, version" in module.stdout
    explained = _run([installed / "icarus", "explain", "E0301"], cwd=tmp_path)
    assert explained.returncode == 0 and "not installed" not in explained.stdout and "E0301" in explained.stdout
