"""Safe driving: programs/driving.icr in the default city, many seeds (the issue's acceptance run).

Prints one row per seed (distance, average speed, collisions the agent caused / all it was
involved in -- the simulator's fault rule, docs/sim.md "Collisions" --, pedestrians hit, red lights
run outside an emergency, stop signs rolled, cycles per second, and the cycles of its crashes with
who was at fault) and the totals. Defaults: 20 seeds
x 3,000 cycles with jaywalking probability 0.05 (the default scenario's).

    python benchmarks/safe_driving.py [--seeds 20] [--cycles 3000] [--first-seed 0]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import icarus
from icarus.drive import Drive, open_world, summary

ROOT = Path(__file__).resolve().parents[1]


def run_seed(program, seed: int, cycles: int) -> dict:
    world = open_world("default", seed)
    drive = Drive(program, world, record_world=False)
    crash_cycles = []
    for _ in range(cycles):
        outcome = drive.cycle()
        for event in outcome.record["events"]:
            if isinstance(event, dict) and event.get("kind") == "crash" and "me" in event.get("objects", []):
                crash_cycles.append(f"{outcome.cycle}({'agent' if event.get('fault') == 'me' else event.get('fault')})")
    figures = summary(drive)
    figures["crash-cycles"] = crash_cycles
    return figures


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--cycles", type=int, default=3000)
    args = parser.parse_args(argv)
    program = icarus.load(ROOT / "programs" / "driving.icr")
    jaywalk = open_world("default", 0).config["pedestrians"]["jaywalk"]
    print(f"safe driving: default city, jaywalk {jaywalk}, {args.seeds} seeds x {args.cycles} cycles")
    print(f"{'seed':>4} {'dist m':>8} {'avg m/s':>8} {'caused':>6} {'invol':>5} {'peds':>5} {'reds':>5} {'stops':>5} "
          f"{'cyc/s':>6}  crash cycles (at fault)")
    rows = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        f = run_seed(program, seed, args.cycles)
        rows.append(f)
        print(f"{seed:>4} {f['distance']:>8.0f} {f['average-speed']:>8.2f} {f['collisions-caused']:>6} "
              f"{f['collisions-involved']:>5} {f['pedestrians-hit']:>5} "
              f"{f['red-lights-run']:>5} {f['stop-signs-run']:>5} {f['cycles-per-second']:>6.0f}  "
              f"{' '.join(map(str, f['crash-cycles'][:5]))}", flush=True)
    print(f"total: collisions caused {sum(r['collisions-caused'] for r in rows)} "
          f"(involved in {sum(r['collisions-involved'] for r in rows)}), pedestrians hit {sum(r['pedestrians-hit'] for r in rows)}, "
          f"red lights run {sum(r['red-lights-run'] for r in rows)}, stop signs rolled {sum(r['stop-signs-run'] for r in rows)}, "
          f"seeds with any incident {sum(1 for r in rows if r['collisions-caused'] or r['pedestrians-hit'] or r['red-lights-run'])}")
    print(f"average speed {statistics.mean(r['average-speed'] for r in rows):.2f} m/s "
          f"(slowest seed {min(r['average-speed'] for r in rows):.2f}); "
          f"median cycles/s {statistics.median(r['cycles-per-second'] for r in rows):.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
