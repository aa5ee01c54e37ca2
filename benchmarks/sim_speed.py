"""Simulator speed: ticks per second with percepts computed every tick (median of several runs).

    python benchmarks/sim_speed.py [--ticks N] [--runs R]
"""

from __future__ import annotations

import argparse
import statistics
import time

import sim

CASES = [
    # (label, city streets, block, cars, pedestrians)
    ("50 cars + 50 peds", 4, 120.0, 50, 50),
    ("1,000 cars + 500 peds", 12, 150.0, 1000, 500),
]
SCALING = [10, 50, 100, 200, 500, 1000, 2000]


def rate(streets, block, cars, peds, ticks, runs) -> float:
    out = []
    for r in range(runs):
        w = sim.load_scenario("default", overrides={
            "city.h_streets": streets, "city.v_streets": streets, "city.block": block,
            "traffic.cars": cars, "pedestrians.count": peds, "seed": r})
        w.step(20)
        t0 = time.perf_counter()
        for _ in range(ticks):
            w.execute("*gas", (20,))
            w.advance()
            w.percepts()
        out.append(ticks / (time.perf_counter() - t0))
    return statistics.median(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=500)
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    print(f"{'workload':<26}{'ticks/s':>10}{'target':>10}")
    for (label, st, bl, c, p), target in zip(CASES, (2000, 200)):
        r = rate(st, bl, c, p, a.ticks, a.runs)
        print(f"{label:<26}{r:>10.0f}{target:>10}")
    print("\nscaling (12x12 city, 150 m blocks, pedestrians = cars / 2)")
    print(f"{'cars':>6}{'peds':>6}{'ticks/s':>10}{'us/tick':>10}")
    for c in SCALING:
        r = rate(12, 150.0, c, c // 2, max(100, a.ticks // 2), a.runs)
        print(f"{c:>6}{c // 2:>6}{r:>10.0f}{1e6 / r:>10.0f}")


if __name__ == "__main__":
    main()
