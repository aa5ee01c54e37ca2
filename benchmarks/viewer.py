"""Viewer speed and size: `icarus view` / `icarus plot` / `icarus render` on a recorded run
(median of several runs; the trace is recorded once with `icarus run`).

    python benchmarks/viewer.py [--cycles N] [--runs R]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from icarus.inspect.goalseries import belief_series, goal_series
from icarus.inspect.plot import goal_figure, save_png
from icarus.inspect.render import frame_figure
from icarus.inspect.replay import replay_html
from icarus.inspect.scene import dynamic_scene, signal_positions, static_scene
from icarus.inspect.tracefile import read_trace


def median_seconds(fn, runs: int) -> float:
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=1000)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        trace_path = Path(tmp) / "ambulance.jsonl"
        subprocess.run([sys.executable, "-c", "from icarus.cli import main; main()", "run", "programs/driving.icr",
                        "--scenario", "ambulance", "--cycles", str(args.cycles), "--trace-json", str(trace_path),
                        "--trace-beliefs", "-q"], check=True, stdout=subprocess.DEVNULL)
        trace = read_trace(trace_path)
        page = replay_html(trace)
        png = Path(tmp) / "goals.png"
        frame_png = Path(tmp) / "frame.png"

        def plot():
            save_png(goal_figure(goal_series(trace.cycles),
                                 beliefs=[("(emergency me)", belief_series(trace.cycles, "(emergency me)"))]), png)

        def render():
            m = trace.map
            save_png(frame_figure(static_scene(m), dynamic_scene(trace.cycles[-1]["world"]), signal_positions(m)),
                     frame_png)

        rows = [
            ("read trace", median_seconds(lambda: read_trace(trace_path), args.runs)),
            ("replay page (view)", median_seconds(lambda: replay_html(trace), args.runs)),
            ("goal plot (plot, with belief)", median_seconds(plot, args.runs)),
            ("frame render (render)", median_seconds(render, args.runs)),
        ]
        print(f"Ambulance run, {len(trace.cycles)} cycles; trace {trace_path.stat().st_size / 1024:.0f} KiB "
              f"(with beliefs), replay page {len(page.encode()) / 1024:.0f} KiB")
        print(f"{'step':32s} {'median s':>9s}")
        for label, seconds in rows:
            print(f"{label:32s} {seconds:9.3f}")


if __name__ == "__main__":
    main()
