"""Problem solving: generated problems per domain and size, solved by means-ends analysis.

Run: ``python benchmarks/solving.py`` (``--problems N`` per row, default 20; ``--quick`` for 5).
Prints one table: for each domain and size, solved / tried, and over the solved problems the
median cycles, nodes and failures, and the mean seconds per problem (all problems, wall clock).

The programs have primitive operators only, so every step is the solver's:
tests/solver/programs/blocksworld-ops.icr and hanoi-ops.icr, programs/classic/operators/gripper.icr,
logistics.icr and depots.icr. Problems:

- blocksworld N: N blocks in random towers (``random.Random(seed)``), the goal a random tower of
  all N as ``(on x y)`` literals listed bottom pair first;
- tower-of-hanoi N: the one problem of N disks, largest disk's goal first (tried once);
- gripper RxB: the world's generator (rooms, balls, 2 grippers, 1 robot: its seed changes
  nothing then, so the 3-4 room rows also use 2 robots), seeds 0..;
- logistics CxP: the world's generator (cities, packages), seeds 0..;
- depots: the world's generator (depots, trucks, crates, goals), seeds 0..;

each with a cycle budget (the Budget column); a problem not solved within it counts as tried.
The first line gives the machine's load average (timings are wall clock).
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import icarus  # noqa: E402
from icarus.cli.solving import world_problem  # noqa: E402
from icarus.runtime.query import parse_literal  # noqa: E402
from icarus.worlds import open_world  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PROGRAMS = ROOT / "tests" / "solver" / "programs"
CLASSIC = ROOT / "programs" / "classic" / "operators"


def blocks_problem(n: int, seed: int):
    rng = random.Random(seed)
    names = [chr(ord("a") + i) for i in range(n)]
    order = names[:]
    rng.shuffle(order)
    towers, current = [], []
    for name in order:
        current.append(name)
        if rng.random() < 0.4:
            towers.append(current)
            current = []
    if current:
        towers.append(current)
    goal = names[:]
    rng.shuffle(goal)
    goals = [f"(on {goal[i + 1]} {goal[i]})" for i in range(n - 1)]
    return "blocksworld:towers=" + "/".join(",".join(t) for t in towers), goals


def rows(count: int):
    for n in (3, 4, 5):
        yield "blocksworld", f"{n} blocks", PROGRAMS / "blocksworld-ops.icr", [blocks_problem(n, s) for s in range(count)], 200
    for n in (3, 4, 5):
        goals = [f"(on-peg disk{i} pegc)" for i in range(n, 0, -1)]
        yield "tower-of-hanoi", f"{n} disks", PROGRAMS / "hanoi-ops.icr", [(f"tower-of-hanoi:disks={n}", goals)], 400
    for rooms, balls, robots in ((2, 4, 1), (3, 4, 2), (4, 6, 2), (5, 8, 1)):
        specs = [(f"gripper:rooms={rooms},balls={balls},robots={robots},grippers={2 * robots},seed={s}", None)
                 for s in range(count)]
        size = f"{rooms} rooms, {balls} balls" + (f", {robots} robots" if robots > 1 else "")
        yield "gripper", size, CLASSIC / "gripper.icr", specs, 200
    for cities, packages in ((2, 1), (2, 2), (3, 2)):
        specs = [(f"logistics:cities={cities},packages={packages},seed={s}", None) for s in range(count)]
        yield "logistics", f"{cities} cities, {packages} packages", CLASSIC / "logistics.icr", specs, 800
    for depots, trucks, crates, goals in ((2, 1, 4, 1), (2, 1, 6, 2), (3, 2, 8, 2)):
        specs = [(f"depots:depots={depots},trucks={trucks},crates={crates},goals={goals},seed={s}", None)
                 for s in range(count)]
        yield "depots", f"{depots} depots, {crates} crates, {goals} goal{'s' if goals > 1 else ''}", \
            CLASSIC / "depots.icr", specs, 400


def solve(program, spec: str, goals, budget: int):
    world = open_world(spec)
    problem = [parse_literal(g) for g in goals] if goals else world_problem(world)
    agent = icarus.Agent(program, world, solve=True, problems=[problem])
    agent.run(max_cycles=budget, until=lambda a: not a.solver.active)
    result = agent.solver.results[0] if agent.solver.results else agent.solver.current
    return bool(result.solved) and world.satisfied(), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--problems", type=int, default=20)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    count = 5 if args.quick else args.problems
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'domain':16} {'size':28} {'solved':>8} {'cycles':>7} {'nodes':>6} {'failures':>8} {'s/problem':>9} {'budget':>6}")
    for domain, size, name, problems, budget in rows(count):
        program = icarus.load(name)
        solved, cycles, nodes, failures, seconds = 0, [], [], [], 0.0
        for spec, goals in problems:
            start = time.perf_counter()
            ok, result = solve(program, spec, goals, budget)
            seconds += time.perf_counter() - start
            if ok:
                solved += 1
                cycles.append(result.cycles)
                nodes.append(result.nodes)
                failures.append(result.failures)

        def med(values):
            return f"{statistics.median(values):g}" if values else "-"
        print(f"{domain:16} {size:28} {f'{solved}/{len(problems)}':>8} {med(cycles):>7} {med(nodes):>6} "
              f"{med(failures):>8} {seconds / len(problems):>9.3f} {budget:>6}")


if __name__ == "__main__":
    main()
