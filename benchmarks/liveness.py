"""Liveness: programs/driving.icr on long runs -- does the city ever lock up? (issue 13, section 1)

Runs the default city and a busy one (6x6 streets, 300 drones, 400 pedestrians, traffic.illegal
0.1, pedestrians.jaywalk 0.3) for many cycles over several seeds, one run after the other, and
prints per run:

- `agent stop s`: the longest stretch, in simulated seconds, with the agent stopped (under 0.3 m/s)
  other than at a red or yellow light: a stretch ends when the agent moves, and ticks where the
  light of its approach (on its segment) is not green do not count (waiting for a green is bounded
  by the signal cycle; only within 60 m of its line).  Waiting at a stop sign or for a car does
  count.  `at cycle`: where that
  stretch began.
- `drones stop s`: the longest stretch with every drone stopped (under 0.3 m/s; crashed ones
  stand still too), and where it began.
- the run's metrics: distance, average speed, collisions caused / involved, pedestrians hit, red
  lights run, stop signs rolled, tows back onto the road (sim: agent.tow), and cycles per second.

The goal (issue 13): no stretch longer than a few minutes of simulated time, on every seed.

    python benchmarks/liveness.py [--cycles 100000] [--seeds 1 2 3] [--city default busy]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import icarus
from icarus.drive import Drive, summary
import sim

ROOT = Path(__file__).resolve().parents[1]

CITIES = {
    "default": {},
    "busy": {"city.h_streets": 6, "city.v_streets": 6, "traffic.cars": 300, "pedestrians.count": 400,
             "traffic.illegal": 0.1, "pedestrians.jaywalk": 0.3},
}
STOPPED = 0.3          # m/s


class Stretches:
    """Longest runs of ticks with the agent stopped (not at a red/yellow light) and all drones stopped."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.agent = self.agent_best = self.agent_at = self.agent_start = 0
        self.drones = self.drones_best = self.drones_at = self.drones_start = 0

    def observe(self, world: sim.World, cycle: int) -> None:
        car = world.agent
        if car.v >= STOPPED:
            self.agent = 0
        elif not _at_light(world):
            if self.agent == 0:
                self.agent_start = cycle
            self.agent += 1
            if self.agent > self.agent_best:
                self.agent_best, self.agent_at = self.agent, self.agent_start
        tr = world.traffic
        if tr.n and bool((tr.v < STOPPED).all()):
            if self.drones == 0:
                self.drones_start = cycle
            self.drones += 1
            if self.drones > self.drones_best:
                self.drones_best, self.drones_at = self.drones, self.drones_start
        else:
            self.drones = 0


QUEUE = 60.0           # m before a light's stop line where standing counts as waiting for it


def _at_light(world: sim.World) -> bool:
    """The agent is within QUEUE m of the stop line of a signal that is not green for its approach
    (further back a red light does not hold it up: busy city, seed 5, the agent stood for good
    just past a corner, 100 m before a light, and only the green ticks counted)."""
    ctx = world.ctx
    if ctx.kind != "seg" or ctx.next_int is None or ctx.stop_dist is None or ctx.stop_dist > QUEUE:
        return False
    it = ctx.next_int
    return int(world.city.control[it]) == 2 and int(world.colors[it, ctx.d % 2]) != 0


def run(program, city: str, seed: int, cycles: int) -> dict:
    world = sim.load_scenario("default", overrides={**CITIES[city], "seed": seed})
    drive = Drive(program, world, record_world=False)
    st = Stretches(world.dt)
    for _ in range(cycles):
        outcome = drive.cycle()
        st.observe(world, outcome.cycle)
        if outcome.cycle % 10_000 == 0:
            print(f"  ({city} seed {seed}: cycle {outcome.cycle}, longest so far: agent stopped "
                  f"{st.agent_best * world.dt:.1f} s, all drones stopped {st.drones_best * world.dt:.1f} s)",
                  file=sys.stderr, flush=True)
    f = summary(drive)
    f.update(agent_stop=st.agent_best * world.dt, agent_at=st.agent_at,
             drones_stop=st.drones_best * world.dt, drones_at=st.drones_at)
    return f


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--city", nargs="+", choices=sorted(CITIES), default=["default", "busy"])
    args = parser.parse_args(argv)
    program = icarus.load(ROOT / "programs" / "driving.icr")
    print(f"liveness: {args.cycles} cycles per run; cities {', '.join(args.city)}; seeds {args.seeds}")
    print(f"{'city':>7} {'seed':>4} {'agent stop s':>12} {'at cycle':>8} {'drones stop s':>13} {'at cycle':>8} "
          f"{'dist m':>8} {'avg m/s':>7} {'caused':>6} {'invol':>5} {'peds':>4} {'reds':>4} {'stops':>5} {'tows':>4} {'cyc/s':>5}")
    worst_agent = worst_drones = 0.0
    for city in args.city:
        for seed in args.seeds:
            f = run(program, city, seed, args.cycles)
            worst_agent = max(worst_agent, f["agent_stop"])
            worst_drones = max(worst_drones, f["drones_stop"])
            print(f"{city:>7} {seed:>4} {f['agent_stop']:>12.1f} {f['agent_at']:>8} {f['drones_stop']:>13.1f} "
                  f"{f['drones_at']:>8} {f['distance']:>8.0f} {f['average-speed']:>7.2f} {f['collisions-caused']:>6} "
                  f"{f['collisions-involved']:>5} {f['pedestrians-hit']:>4} {f['red-lights-run']:>4} "
                  f"{f['stop-signs-run']:>5} {f['tows']:>4} {f['cycles-per-second']:>5.0f}", flush=True)
    print(f"longest: agent stopped {worst_agent:.1f} s, all drones stopped {worst_drones:.1f} s (simulated)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
