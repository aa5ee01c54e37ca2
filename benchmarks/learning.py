"""Learning: a sequence of generated problems of growing size, solved with learning off and on.

Run: ``python benchmarks/learning.py`` (``--problems N`` per domain, default 50; ``--quick`` for
12; ``--domain NAME`` repeatable; ``--plot FILE.png``, default ``learning-curves.png`` in the
current directory, ``--plot ''`` for none; ``--per-problem`` prints every problem's row). For each
domain:

- *off*: every problem solved from scratch by means-ends analysis (``Agent(solve=True)``);
- *on*: the same problems in the same order by one learner: each problem's agent starts with the
  clauses learned on the problems before it (``Agent(learn=True, learned=...)``) and learns more.

It prints, per domain, the totals of nodes, cycles and seconds (wall clock, noisy on a shared
machine) off and on, how many problems were solved, and how far learning cut nodes and cycles;
with ``--per-problem``, each problem's size and figures. The learning curves (nodes per problem,
off and on) are saved with :func:`icarus.experiments.plots.learning_curve`, one PNG per domain
(``learning-curves-blocksworld.png``, ... beside the ``--plot`` path), since their scales differ.

Domains and programs (primitive operators only, so every step is the solver's or the learned
clauses'):

- blocksworld: tests/solver/programs/blocks-tr.icr (teleoreactive primitives) in the simple blocks
  world; N blocks (3 growing to 8) in random towers, the goal a random tower of all N
  (benchmarks/solving.py's generator);
- tower-of-hanoi: tests/solver/programs/hanoi-ops.icr; N disks (2 growing to 7) on pega, the goal
  the K smallest (K growing to N, at most 6) on pegc, then on pegb;
- hanoi-third: the same problems with tests/solver/programs/hanoi-third.icr, whose move names the
  third peg (every smaller disk must be on it), so the learned clauses can say where the smaller
  disks go (docs/learning.md);
- gripper: programs/classic/operators/gripper.icr; the world's generator, rooms 2 growing to 5,
  balls 2 growing to 6, seeds 0..;
- depots: programs/classic/operators/depots.icr when it exists; the world's generator, crates
  growing, one goal growing to two.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import icarus  # noqa: E402
from icarus.cli.solving import world_problem  # noqa: E402
from icarus.runtime.query import parse_literal  # noqa: E402
from icarus.worlds import open_world  # noqa: E402
from icarus.worlds.blocks import SimpleBlocks  # noqa: E402

TESTS = ROOT / "tests" / "solver" / "programs"
CLASSIC = ROOT / "programs" / "classic" / "operators"


def blocks(count: int):
    from solving import blocks_problem
    for i in range(count):
        n = 3 + (6 * i) // count
        spec, goals = blocks_problem(n, 1000 + i)
        towers = [t.split(",") for t in spec.split("=", 1)[1].split("/")]
        yield f"{n} blocks", (lambda towers=towers: SimpleBlocks.from_towers(towers)), goals, 60 * n


def hanoi(count: int):
    sizes = [(n, k, peg) for n in range(2, 10) for k in range(1, min(n, 6) + 1) for peg in ("pegc", "pegb")]
    sizes = sizes[:count] if count >= 40 else [sizes[(40 * i) // count] for i in range(count)]
    for n, k, peg in sizes:
        goals = [f"(on-peg disk{i} {peg})" for i in range(k, 0, -1)]
        yield f"{n} disks, {k} to {peg}", (lambda n=n: open_world(f"tower-of-hanoi:disks={n}")), goals, 1000


def gripper(count: int):
    for i in range(count):
        rooms = 2 + (4 * i) // count
        balls = 2 + (5 * i) // count
        spec = f"gripper:rooms={rooms},balls={balls},seed={i}"
        yield f"{rooms} rooms, {balls} balls", (lambda spec=spec: open_world(spec)), None, 400


def depots(count: int):
    for i in range(count):
        crates = 2 + (4 * i) // count
        goals = 1 + (2 * i) // count if crates >= 4 else 1
        spec = f"depots:depots=2,trucks=1,crates={crates},goals={goals},seed={i}"
        yield f"{crates} crates, {goals} goals", (lambda spec=spec: open_world(spec)), None, 800


DOMAINS = {"blocksworld": (TESTS / "blocks-tr.icr", blocks), "tower-of-hanoi": (TESTS / "hanoi-ops.icr", hanoi),
           "hanoi-third": (TESTS / "hanoi-third.icr", hanoi),
           "gripper": (CLASSIC / "gripper.icr", gripper), "depots": (CLASSIC / "depots.icr", depots)}


def solve(program, make_world, goals, budget, learned=None):
    world = make_world()
    problem = [parse_literal(g) for g in goals] if goals else world_problem(world)
    options = {"learn": True, "learned": learned} if learned is not None else {}
    agent = icarus.Agent(program, world, solve=True, problems=[problem], **options)
    started = time.perf_counter()
    agent.run(max_cycles=budget, until=lambda a: not a.solver.active)
    seconds = time.perf_counter() - started
    result = agent.solver.results[0] if agent.solver.results else agent.solver.current
    ok = bool(result.solved) and (goals is not None or world.satisfied())  # a world's own goals: it checks them
    kept = [e.clause for e in agent.learner.active] if agent.learner is not None else None
    return {"solved": ok, "nodes": result.nodes, "cycles": result.cycles, "seconds": seconds}, kept


def run_domain(name: str, count: int, per_problem: bool):
    path, generator = DOMAINS[name]
    if not path.exists():
        print(f"{name}: no program ({path.relative_to(ROOT)} does not exist): not measured")
        return None
    program = icarus.load(path)
    problems = list(generator(count))
    off, on, learned = [], [], []
    if per_problem:
        print(f"{name}")
        print(f"  {'#':>3} {'size':24} {'off: nodes':>10} {'cycles':>7} {'s':>6}   {'on: nodes':>9} {'cycles':>7} "
              f"{'s':>6} {'clauses':>7}")
    for i, (size, make_world, goals, budget) in enumerate(problems, 1):
        a, _ = solve(program, make_world, goals, budget)
        b, learned = solve(program, make_world, goals, budget, learned)
        off.append(a)
        on.append(b)
        if per_problem:
            mark = lambda r: "" if r["solved"] else "!"  # noqa: E731
            print(f"  {i:3} {size:24} {a['nodes']:>9}{mark(a):1} {a['cycles']:>7} {a['seconds']:6.2f}   "
                  f"{b['nodes']:>8}{mark(b):1} {b['cycles']:>7} {b['seconds']:6.2f} {len(learned):>7}")
    return off, on, len(learned)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--problems", type=int, default=50)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--domain", action="append", choices=list(DOMAINS))
    parser.add_argument("--plot", default="learning-curves.png")
    parser.add_argument("--per-problem", action="store_true")
    args = parser.parse_args()
    count = 12 if args.quick else args.problems
    rows, series = [], {}
    for name in args.domain or list(DOMAINS):
        measured = run_domain(name, count, args.per_problem)
        if measured is None:
            continue
        off, on, clauses = measured
        rows.append((name, off, on, clauses))
        series[name] = {"learning off": [float(r["nodes"]) for r in off],
                        "learning on": [float(r["nodes"]) for r in on]}
    print(f"{'domain':16} {'problems':>8} {'solved off/on':>13} {'nodes off':>9} {'on':>7} {'cut':>5} "
          f"{'cycles off':>10} {'on':>7} {'cut':>5} {'s off':>7} {'s on':>7} {'clauses':>7}")
    for name, off, on, clauses in rows:
        n_off, n_on = sum(r["nodes"] for r in off), sum(r["nodes"] for r in on)
        c_off, c_on = sum(r["cycles"] for r in off), sum(r["cycles"] for r in on)
        s_off, s_on = sum(r["seconds"] for r in off), sum(r["seconds"] for r in on)
        solved = f"{sum(r['solved'] for r in off)}/{sum(r['solved'] for r in on)}"
        cut = lambda a, b: f"{100 * (a - b) / a:4.0f}%" if a else "   -"  # noqa: E731
        print(f"{name:16} {len(off):>8} {solved:>13} {n_off:>9} {n_on:>7} {cut(n_off, n_on):>5} {c_off:>10} "
              f"{c_on:>7} {cut(c_off, c_on):>5} {s_off:7.2f} {s_on:7.2f} {clauses:>7}")
    if series and args.plot:
        try:
            from icarus.experiments.plots import learning_curve
        except ImportError as error:
            print(f"no plot: {error}")
            return
        base = Path(args.plot)
        for name, curves in series.items():
            target = base.with_name(f"{base.stem}-{name}{base.suffix or '.png'}")
            learning_curve(curves, "nodes", target, title=f"{name}: nodes per problem, learning off and on")
            print(f"learning curve (nodes per problem) saved to {target}")


if __name__ == "__main__":
    random.seed(0)
    main()
