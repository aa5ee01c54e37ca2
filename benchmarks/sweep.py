"""Sweep throughput: runs per second with 1 and 2 local workers and with local Ray, and the
overhead per run against `icarus run` in a loop.

    python benchmarks/sweep.py [--runs N] [--cycles C]

Every row runs the same N runs (driving.icr, default scenario, seeds 0..N-1, C cycles each) into
a fresh directory. "icarus run loop" starts one `icarus run -q` process per run, the way a
hand-written script around the CLI would. Overhead per run = (wall time - the runs' own
compute time, as the rows' wall-seconds add up) / N for the sweep rows; for the loop, wall time
per run minus the sweep's own per-run compute time. The machine may be shared: compare rows
of one run of this script, not figures across runs.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from icarus.experiments import Grid, sweep

PROGRAM = "programs/driving.icr"


def timed_sweep(runs: int, cycles: int, engine: str, jobs: int) -> tuple[float, float]:
    grid = Grid(PROGRAM, "default", [], tuple(range(runs)), cycles)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        outcome = sweep(grid, Path(out) / "s", engine=engine, jobs=jobs)
        wall = time.perf_counter() - t0
    compute = sum(r["wall-seconds"] for r in outcome.rows)
    return wall, compute


def cli_loop(runs: int, cycles: int) -> float:
    t0 = time.perf_counter()
    for seed in range(runs):
        subprocess.run([sys.executable, "-m", "icarus", "run", PROGRAM, "--seed", str(seed), "--cycles", str(cycles),
                        "-q"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--cycles", type=int, default=300)
    args = ap.parse_args()
    n = args.runs
    rows = []
    serial_wall, serial_compute = timed_sweep(n, args.cycles, "local", 1)
    per_run = serial_compute / n
    rows.append(("sweep --jobs 1", serial_wall, (serial_wall - serial_compute) / n))
    wall, compute = timed_sweep(n, args.cycles, "local", 2)
    rows.append(("sweep --jobs 2", wall, (wall * 2 - compute) / n))
    try:
        import ray  # noqa: F401
        wall, compute = timed_sweep(n, args.cycles, "ray", 2)
        rows.append(("sweep --engine ray (local, 2 CPUs, incl. start)", wall, (wall * 2 - compute) / n))
    except ImportError:
        print("(ray not installed: pip install -e '.[ray]' for its row)")
    wall = cli_loop(n, args.cycles)
    rows.append(("icarus run -q in a loop", wall, wall / n - per_run))
    print(f"{n} runs x {args.cycles} cycles; compute per run (serial) {per_run:.2f} s")
    print(f"{'engine':48} {'wall s':>8} {'runs/s':>8} {'overhead/run s':>15}")
    for label, wall, overhead in rows:
        print(f"{label:48} {wall:8.2f} {n / wall:8.2f} {overhead:15.3f}")


if __name__ == "__main__":
    main()
