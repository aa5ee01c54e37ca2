"""benchmarks/inference.py's comparison of the driving agent with another checkout's: the
``--same-program`` checkout it puts together, and what it says about a baseline it cannot run."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "inference.py"


def _bench():
    spec = importlib.util.spec_from_file_location("inference_benchmark", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _checkout(at: Path, marker: str) -> Path:
    for name in ("icarus", "programs", "sim"):
        (at / name / "__pycache__").mkdir(parents=True)
        (at / name / "which.txt").write_text(f"{marker} {name}")
        (at / name / "__pycache__" / "stale.pyc").write_text("")
    return at


def test_same_program_takes_the_baselines_engine_and_this_checkouts_program_and_city(tmp_path):
    bench = _bench()
    baseline, here = _checkout(tmp_path / "old", "old"), _checkout(tmp_path / "new", "new")
    root = bench.same_program_root(baseline, here, tmp_path / "both")
    assert (root / "icarus" / "which.txt").read_text() == "old icarus"
    assert (root / "programs" / "which.txt").read_text() == "new programs"
    assert (root / "sim" / "which.txt").read_text() == "new sim"
    assert not any(root.rglob("__pycache__"))
    assert (baseline / "icarus" / "which.txt").exists() and (here / "sim" / "which.txt").exists()  # copies, not moves


def test_same_program_names_the_missing_folder(tmp_path):
    bench = _bench()
    here = _checkout(tmp_path / "new", "new")
    (tmp_path / "old").mkdir()
    with pytest.raises(bench.BenchmarkError, match=r"old has no icarus/ folder"):
        bench.same_program_root(tmp_path / "old", here, tmp_path / "both")


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=300)


def test_a_baseline_that_is_not_a_checkout_gets_one_line_not_a_traceback(tmp_path):
    done = _run("--agent-only", "--quick", "--rounds", "1", "--baseline", str(tmp_path))
    assert done.returncode == 1
    assert done.stderr.strip() == f"benchmarks/inference.py: error: {tmp_path} has no icarus/ folder: " \
                                  "--baseline must be a checkout of icarus"
    assert "Traceback" not in done.stderr


def test_a_baseline_whose_agent_fails_is_named_with_its_last_message(tmp_path):
    (tmp_path / "icarus").mkdir()
    (tmp_path / "icarus" / "__init__.py").write_text("raise ImportError('this engine is broken')\n")
    done = _run("--agent-only", "--quick", "--rounds", "1", "--baseline", str(tmp_path), "--same-program")
    assert done.returncode == 1
    assert "did not run: ImportError: this engine is broken" in done.stderr
    assert "Traceback" not in done.stderr


def test_same_program_against_this_checkout_runs_both_agents_on_one_drive():
    done = _run("--agent-only", "--quick", "--rounds", "1", "--baseline", str(ROOT), "--same-program")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert re.search(r"\| \S*'s engine, this program +\| +\d+ \| +\d+ \|", out)  # the baseline's row, named as what it is
    ratio = float(out.split("baseline agent time / this agent time: ")[1].split()[0])
    assert 0.3 < ratio < 3.0  # the same engine, program and city twice: alike up to the machine's noise


def test_the_agents_runs_use_a_plan_cache_of_the_benchmarks_own_or_none(monkeypatch, tmp_path):
    bench = _bench()
    mine = str(tmp_path / "the-users-cache")
    monkeypatch.setenv("ICARUS_CACHE_DIR", mine)
    with bench.plan_cache(cold=False) as how:
        folder = Path(os.environ["ICARUS_CACHE_DIR"])
        assert "warm" in how and folder.is_dir() and str(folder) != mine
        bench.warm_up([ROOT], 30)          # an untimed run fills it
        assert list(folder.rglob("*.plan"))
    assert not folder.exists() and os.environ["ICARUS_CACHE_DIR"] == mine
    with bench.plan_cache(cold=True) as how:
        assert "off" in how and os.environ["ICARUS_CACHE_DIR"] == "off"
    assert os.environ["ICARUS_CACHE_DIR"] == mine
    assert not (tmp_path / "the-users-cache").exists()
