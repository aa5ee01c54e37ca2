"""Inference speed: blocks-world hierarchies, classic-style programs and driving percept sets.

Run: ``python benchmarks/inference.py`` (``--quick`` for fewer repetitions; ``pip install -e
'.[bench]'`` for the CLIPS column). Prints

1. a table of median milliseconds per full recomputation over several runs, with the number of
   beliefs and the cost per belief, and, when clipspy is installed, the same rules run in CLIPS in
   the same process (reset + assert + run) and the ratio CLIPS / icarus;
2. the classic-style programs (benchmarks/programs/blocks-classic.icr and hanoi-classic.icr,
   written the way the Lisp ICARUS domains are: objects with positions, relations from tests)
   timed as ``icarus.infer``, beside CLIPS, and with the conditions of every clause shuffled
   (5 seeds): the worst and best of each seed's fastest run, and their spread;
3. the driving agent's cycle in the default city split into perception, inference, goals,
   skills and recording (``Agent.phase_seconds``), and the agent's own time per cycle as
   ``icarus run`` counts it at 400 and at 1000 cycles, alternately with another checkout's
   (``--baseline DIR``, each checkout on its own programs/driving.icr): medians, the ratio and
   the rounds' own ratios, and the same split of both; also at 3000 cycles (1000 is the length of
   ``icarus run``'s default run). The agent's time is measured the same way in both checkouts:
   ``Agent.step`` less the simulator's ``percepts()``, ``advance()`` and ``snapshot()`` inside it
   (an older checkout's own ``Drive`` may count some of those as the agent's). It comes from runs
   without the split's timing wrappers (their clock reads would count as the agent's), the split
   from a second run of each checkout with them. ``--agent-only`` prints only that.
   ``--same-program`` runs the baseline's engine (its ``icarus/``) on this checkout's
   ``programs/`` and ``sim/`` instead (copied together into a temporary folder), so that both
   agents drive the same drive and only the engines differ. The plan-code cache
   (docs/cli.md) of those runs is a temporary folder of the benchmark's own, filled first by one
   untimed run of each checkout, so that the timed runs read their compiled plans back as a
   user's second run of a program does; ``--cold`` turns it off (every run compiles, as a first
   run does; a checkout from before the cache always does).

Times are CPU time of the process (``time.process_time``), so that other work on a shared
machine does not count; CLIPS runs in the same process.

The workloads' concepts are written in ICARUS syntax below or in benchmarks/programs/.
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import icarus  # noqa: E402
from icarus.lang.ir import shuffle_conditions  # noqa: E402
from icarus.runtime.inference import Inference  # noqa: E402
from icarus.runtime.values import observe  # noqa: E402

BLOCKS = """
(create-concepts
  ((on ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))
              :tests ((= ?x1 ?x2) (= ?y1 (+ ?y2 ?h))))
  ((ontable ?x) :percepts ((block ?x ypos 0)))
  ((clear ?x) :percepts ((block ?x)) :relations ((not (on ?y ?x))))
  ((above ?x ?y) :relations ((on ?x ?y)))
  ((above ?x ?z) :relations ((on ?x ?y) (above ?y ?z))))
"""

DRIVING = """
(create-concepts
  ((ahead ?me ?c) :percepts ((self ?me lane ?l x ?mx) (car ?c lane ?l x ?cx)) :tests ((> ?cx ?mx)))
  ((close-ahead ?me ?c) :percepts ((self ?me x ?mx) (car ?c x ?cx)) :relations ((ahead ?me ?c))
                        :tests ((< (- ?cx ?mx) 30)))
  ((near-ped ?me ?p) :percepts ((self ?me x ?mx y ?my) (pedestrian ?p x ?px y ?py))
                     :tests ((< (abs (- ?px ?mx)) 40) (< (abs (- ?py ?my)) 10)))
  ((must-yield ?me ?p) :percepts ((pedestrian ?p crossing t)) :relations ((near-ped ?me ?p)))
  ((clear-road ?me) :percepts ((self ?me)) :relations ((not (close-ahead ?me ?c)) (not (must-yield ?me ?p)))))
"""

TOWER = 4  # blocks per tower: beliefs then grow linearly with the number of blocks


def blocks_percepts(n: int) -> list:
    return [("block", f"b{i}", {"xpos": (i // TOWER) * 2, "ypos": i % TOWER, "height": 1}) for i in range(n)]


def driving_percepts(cars: int, rng: random.Random) -> list:
    out = [("self", "me", {"lane": 2, "x": 0.0, "y": 0.0, "speed": 12.0})]
    for i in range(cars):
        out.append(("car", f"car{i}", {"lane": i % 4 + 1, "x": rng.uniform(-200, 200), "speed": rng.uniform(5, 15)}))
    for j in range(cars // 2):
        out.append(("pedestrian", f"ped{j}", {"x": rng.uniform(-100, 100), "y": rng.uniform(-15, 15),
                                              "crossing": rng.random() < 0.3}))
    return out


CLOCK = time.process_time  # CPU seconds of this process (CLIPS runs in it too): the machine may be shared


def timings_ms(fn, runs: int) -> tuple[float, float]:
    """(median, fastest) CPU milliseconds over ``runs`` calls; the fastest shows the cost without machine noise."""
    times = []
    for _ in range(runs):
        start = CLOCK()
        fn()
        times.append(CLOCK() - start)
    return statistics.median(times) * 1000, min(times) * 1000


def median_ms(fn, runs: int) -> float:
    return timings_ms(fn, runs)[0]


# ----------------------------------------------------------------------------- CLIPS, if present

CLIPS_BLOCKS = """
(deftemplate block (slot name) (slot xpos) (slot ypos) (slot height))
(deftemplate on (slot x) (slot y))
(deftemplate ontable (slot x))
(deftemplate clear (slot x))
(deftemplate above (slot x) (slot y))
(defrule on (block (name ?x) (xpos ?x1) (ypos ?y1)) (block (name ?y&~?x) (xpos ?x1) (ypos ?y2) (height ?h))
  (test (= ?y1 (+ ?y2 ?h))) => (assert (on (x ?x) (y ?y))))
(defrule ontable (block (name ?x) (ypos 0)) => (assert (ontable (x ?x))))
(defrule clear (logical (block (name ?x)) (not (on (y ?x)))) => (assert (clear (x ?x))))
(defrule above1 (on (x ?x) (y ?y)) => (assert (above (x ?x) (y ?y))))
(defrule above2 (on (x ?x) (y ?y)) (above (x ?y) (y ?z)) => (assert (above (x ?x) (y ?z))))
"""

CLIPS_DRIVING = """
(deftemplate self (slot name) (slot lane) (slot x) (slot y) (slot speed))
(deftemplate car (slot name) (slot lane) (slot x) (slot speed))
(deftemplate pedestrian (slot name) (slot x) (slot y) (slot crossing))
(deftemplate ahead (slot me) (slot c))
(deftemplate close-ahead (slot me) (slot c))
(deftemplate near-ped (slot me) (slot p))
(deftemplate must-yield (slot me) (slot p))
(deftemplate clear-road (slot me))
(defrule ahead (self (name ?me) (lane ?l) (x ?mx)) (car (name ?c) (lane ?l) (x ?cx&:(> ?cx ?mx)))
  => (assert (ahead (me ?me) (c ?c))))
(defrule close-ahead (self (name ?me) (x ?mx)) (ahead (me ?me) (c ?c)) (car (name ?c) (x ?cx&:(< (- ?cx ?mx) 30)))
  => (assert (close-ahead (me ?me) (c ?c))))
(defrule near-ped (self (name ?me) (x ?mx) (y ?my))
  (pedestrian (name ?p) (x ?px&:(< (abs (- ?px ?mx)) 40)) (y ?py&:(< (abs (- ?py ?my)) 10)))
  => (assert (near-ped (me ?me) (p ?p))))
(defrule must-yield (pedestrian (name ?p) (crossing TRUE)) (near-ped (me ?me) (p ?p))
  => (assert (must-yield (me ?me) (p ?p))))
(defrule clear-road (logical (self (name ?me)) (not (close-ahead (me ?me))) (not (must-yield (me ?me))))
  => (assert (clear-road (me ?me))))
"""


def clips_runner(rules: str, percepts: list):
    try:
        import clips
    except ImportError:
        return None
    env = clips.Environment()
    for construct in _constructs(rules):
        env.build(construct)
    templates = {}

    def run():
        env.reset()
        for type_, name, attrs in percepts:
            template = templates.get(type_) or templates.setdefault(type_, env.find_template(type_))
            slots = {"name": clips.Symbol(name)}
            for k, v in attrs.items():
                slots[k] = clips.Symbol("TRUE" if v else "FALSE") if isinstance(v, bool) else v
            template.assert_fact(**slots)
        env.run()
    return run


def _constructs(text: str) -> list[str]:
    out, depth, start = [], 0, None
    for i, ch in enumerate(text):
        if ch == "(":
            if depth == 0:
                start = i
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                out.append(text[start:i + 1])
    return out


# ----------------------------------------------------------------------------- classic-style programs

PROGRAMS = Path(__file__).resolve().parent / "programs"


def classic_blocks_percepts(n: int) -> list:
    """Towers of four blocks (width 2, height 2) standing on one table, hand empty."""
    columns = (n + TOWER - 1) // TOWER
    out = [("table", "t1", {"xpos": -1, "ypos": 0, "width": 3 * columns + 1, "height": 1}),
           ("hand", "h1", {"status": "empty"})]
    for i in range(n):
        column, level = divmod(i, TOWER)
        out.append(("block", f"b{i}", {"xpos": 3 * column, "ypos": 1 + 2 * level, "width": 2, "height": 2}))
    return out


def hanoi_percepts(n: int) -> list:
    """Three pegs; disk k (width k) on peg k mod 3, the disks of each peg stacked largest first."""
    out = [("peg", f"p{j}", {"xpos": 100 * j, "ypos": 0, "height": n + 2}) for j in range(3)]
    stacks: dict[int, list[int]] = {0: [], 1: [], 2: []}
    for k in range(n, 0, -1):
        stacks[k % 3].append(k)
    for j, disks in stacks.items():
        for level, k in enumerate(disks):
            out.append(("disk", f"d{k}", {"xpos": 100 * j, "ypos": 1 + level, "width": k, "height": 1}))
    return out


# The same rules in CLIPS. Salience follows the strata, so that a rule with a negation fires
# only after every rule it negates has fired (all percepts are asserted before run).
CLIPS_CLASSIC_BLOCKS = """
(deftemplate block (slot name) (slot xpos) (slot ypos) (slot width) (slot height))
(deftemplate table (slot name) (slot xpos) (slot ypos) (slot width) (slot height))
(deftemplate hand (slot name) (slot status))
(deftemplate is-block (slot b))
(deftemplate is-table (slot t))
(deftemplate on (slot x) (slot y))
(deftemplate ontable (slot b) (slot t))
(deftemplate clear (slot b))
(deftemplate holding (slot b))
(deftemplate hand-empty)
(deftemplate base (slot b) (slot t))
(deftemplate above (slot x) (slot y))
(deftemplate tower-top (slot b) (slot t))
(deftemplate unstackable (slot b) (slot from))
(defrule is-block (declare (salience 100)) (block (name ?b)) => (assert (is-block (b ?b))))
(defrule is-table (declare (salience 100)) (table (name ?t)) => (assert (is-table (t ?t))))
(defrule on (declare (salience 100)) (block (name ?u) (xpos ?x) (ypos ?yu))
  (block (name ?l&~?u) (xpos ?x) (ypos ?yl) (height ?hl)) (test (= ?yu (+ ?yl ?hl)))
  => (assert (on (x ?u) (y ?l))))
(defrule ontable (declare (salience 100)) (block (name ?b) (xpos ?xb) (ypos ?yb))
  (table (name ?t) (xpos ?xt) (ypos ?yt) (width ?wt) (height ?ht))
  (test (and (<= ?xt ?xb) (<= ?xb (+ ?xt ?wt)) (= ?yb (+ ?yt ?ht)))) => (assert (ontable (b ?b) (t ?t))))
(defrule holding (declare (salience 100)) (hand (status ?b)) (block (name ?b)) => (assert (holding (b ?b))))
(defrule hand-empty (declare (salience 100)) (hand (status empty)) => (assert (hand-empty)))
(defrule clear (declare (salience 90)) (block (name ?b)) (not (on (y ?b))) (not (holding (b ?b)))
  => (assert (clear (b ?b))))
(defrule base (declare (salience 90)) (ontable (b ?b) (t ?t)) => (assert (base (b ?b) (t ?t))))
(defrule above1 (declare (salience 90)) (on (x ?x) (y ?y)) => (assert (above (x ?x) (y ?y))))
(defrule above2 (declare (salience 90)) (above (x ?y) (y ?z)) (on (x ?x) (y ?y)) => (assert (above (x ?x) (y ?z))))
(defrule tower-top (declare (salience 80)) (clear (b ?b)) (base (b ?b0) (t ?t)) (above (x ?b) (y ?b0))
  => (assert (tower-top (b ?b) (t ?t))))
(defrule unstackable (declare (salience 80)) (on (x ?b) (y ?f)) (clear (b ?b)) (hand-empty)
  => (assert (unstackable (b ?b) (from ?f))))
"""

CLIPS_HANOI = """
(deftemplate disk (slot name) (slot xpos) (slot ypos) (slot width) (slot height))
(deftemplate peg (slot name) (slot xpos) (slot ypos) (slot height))
(deftemplate on-peg (slot d) (slot p))
(deftemplate on-disk (slot u) (slot l))
(deftemplate smaller-than (slot a) (slot b))
(deftemplate top-disk (slot d) (slot p))
(deftemplate empty-peg (slot p))
(deftemplate between-on (slot s) (slot m) (slot l) (slot p))
(deftemplate largest-smaller-on (slot s) (slot d) (slot p))
(deftemplate blocked-to (slot d) (slot to))
(deftemplate moveable (slot d) (slot from) (slot to))
(deftemplate not-on-peg (slot d) (slot p))
(deftemplate all-disks-on (slot p))
(defrule on-peg (declare (salience 100)) (disk (name ?d) (xpos ?x) (ypos ?yd))
  (peg (name ?p) (xpos ?x) (ypos ?yp) (height ?hp)) (test (and (>= ?yd ?yp) (< ?yd (+ ?yp ?hp))))
  => (assert (on-peg (d ?d) (p ?p))))
(defrule on-disk (declare (salience 100)) (disk (name ?u) (xpos ?x) (ypos ?yu))
  (disk (name ?l&~?u) (xpos ?x) (ypos ?yl) (height ?hl)) (test (= ?yu (+ ?yl ?hl)))
  => (assert (on-disk (u ?u) (l ?l))))
(defrule smaller-than (declare (salience 100)) (disk (name ?a) (width ?wa)) (disk (name ?b) (width ?wb&:(< ?wa ?wb)))
  => (assert (smaller-than (a ?a) (b ?b))))
(defrule top-disk (declare (salience 90)) (disk (name ?d)) (on-peg (d ?d) (p ?p)) (not (on-disk (l ?d)))
  => (assert (top-disk (d ?d) (p ?p))))
(defrule empty-peg (declare (salience 90)) (peg (name ?p)) (not (on-peg (p ?p))) => (assert (empty-peg (p ?p))))
(defrule between-on (declare (salience 90)) (disk (name ?s)) (disk (name ?m)) (disk (name ?l)) (peg (name ?p))
  (on-peg (d ?s) (p ?p)) (on-peg (d ?m) (p ?p)) (smaller-than (a ?s) (b ?m)) (smaller-than (a ?m) (b ?l))
  => (assert (between-on (s ?s) (m ?m) (l ?l) (p ?p))))
(defrule not-on-peg (declare (salience 90)) (disk (name ?d)) (peg (name ?p)) (not (on-peg (d ?d) (p ?p)))
  => (assert (not-on-peg (d ?d) (p ?p))))
(defrule largest-smaller-on (declare (salience 80)) (disk (name ?s)) (disk (name ?d)) (peg (name ?p))
  (on-peg (d ?s) (p ?p)) (smaller-than (a ?s) (b ?d)) (not (between-on (s ?s) (l ?d) (p ?p)))
  => (assert (largest-smaller-on (s ?s) (d ?d) (p ?p))))
(defrule blocked-to (declare (salience 80)) (top-disk (d ?o) (p ?to)) (smaller-than (a ?o) (b ?d))
  => (assert (blocked-to (d ?d) (to ?to))))
(defrule all-disks-on (declare (salience 80)) (peg (name ?p)) (not (not-on-peg (p ?p))) => (assert (all-disks-on (p ?p))))
(defrule moveable (declare (salience 70)) (peg (name ?from)) (peg (name ?to&~?from)) (top-disk (d ?d) (p ?from))
  (not (blocked-to (d ?d) (to ?to))) => (assert (moveable (d ?d) (from ?from) (to ?to))))
"""


def classic_rows(runs: int) -> list:
    """(workload, beliefs, icarus median, CLIPS median, shuffled worst, shuffled best) per size."""
    rows = []
    for file, clips_rules, make, sizes in (("blocks-classic.icr", CLIPS_CLASSIC_BLOCKS, classic_blocks_percepts,
                                            (160, 640)),
                                           ("hanoi-classic.icr", CLIPS_HANOI, hanoi_percepts, (12, 24, 40))):
        program = icarus.load(PROGRAMS / file)
        shuffled = [shuffle_conditions(program, random.Random(seed)) for seed in range(5)]
        for n in sizes:
            percepts = make(n)
            beliefs = icarus.infer(program, percepts)
            ms = median_ms(lambda: icarus.infer(program, percepts), runs)
            others = []
            for variant in shuffled:  # each seed's fastest run: the order's cost, not the machine's noise
                assert icarus.infer(variant, percepts) == beliefs, "shuffling conditions changed the beliefs"
                others.append(timings_ms(lambda: icarus.infer(variant, percepts), runs)[1])
            clips_run = clips_runner(clips_rules, percepts)
            clips_ms = median_ms(clips_run, runs) if clips_run else None
            unit = "blocks" if "blocks" in file else "disks"
            rows.append((f"{file[:-4]}, {n} {unit}", len(beliefs), ms, clips_ms, max(others), min(others)))
    return rows


AGENT_SCRIPT = """
import sys, time
sys.path.insert(0, sys.argv[1])
import icarus, sim
import icarus.runtime.agent as agent_module
from icarus.drive import Drive
# Drive's clocks (read as time.perf_counter() at each call, in either checkout) count CPU time;
# patched after the imports, so that code holding perf_counter itself (the agent's phase timers)
# keeps the cheap clock `icarus run` gives it, not a CPU-time system call
time.perf_counter = time.process_time
drive = Drive(icarus.load(sys.argv[1] + "/programs/driving.icr"), sim.load_scenario("default"))
agent = drive.agent
# The agent's own time is measured here, the same way in either checkout, not read off its Drive:
# 22a2b5c's Drive counted the simulator's percepts() and snapshot() as the agent's time (about 110
# us a cycle of the default city). The time of the step, less the simulator's percepts(),
# advance() and snapshot() inside it.
def timed(totals, key, fn):  # the same wrapper around the same calls in either checkout
    def call(*args):
        t0 = time.process_time()
        try:
            return fn(*args)
        finally:
            totals[key] += time.process_time() - t0
    return call
outside = {"world": 0.0, "step": 0.0}
for name in ("percepts", "advance", "snapshot"):
    setattr(drive.world, name, timed(outside, "world", getattr(drive.world, name)))
agent.step = timed(outside, "step", agent.step)
spent = dict.fromkeys(("observe", "inference", "goals", "skill search"), 0.0)
if sys.argv[3] == "split":  # else no wrapper: the agent's time without this script's own timing
    agent_module.observe = timed(spent, "observe", agent_module.observe)
    agent.inference.run = timed(spent, "inference", agent.inference.run)
    agent.nominator.nominate = timed(spent, "goals", agent.nominator.nominate)
    agent.memory.update = timed(spent, "goals", agent.memory.update)
    agent.skills.path_for = timed(spent, "skill search", agent.skills.path_for)
cycles = int(sys.argv[2])
try:  # each checkout runs its cycles the way its own `icarus run` does
    from icarus import settled_heap  # the setup kept out of the collector's passes
except ImportError:  # a checkout from before icarus.settled_heap
    from contextlib import nullcontext as settled_heap
with settled_heap():
    for _ in range(cycles):
        drive.cycle()
split = [1e6 * v / cycles for v in spent.values()]
agent_us = 1e6 * (outside["step"] - outside["world"]) / cycles
print(agent_us, 1e6 * outside["world"] / cycles, *split, agent_us - sum(split))
"""
SPLIT = ("observe", "inference", "goals", "skill search", "the rest")
# Run lengths the agent's time is measured over: a short drive, where building plans and the first
# full garbage collection weigh most; `icarus run`'s default run (1000 cycles); a longer drive.
AGENT_WINDOWS = (400, 1000, 3000)


class BenchmarkError(Exception):
    """A baseline that cannot be run as asked; main() prints it and exits (no traceback)."""


def need_folder(root: Path, name: str) -> None:
    """Raise BenchmarkError unless ``root`` has the folder ``name`` a checkout of icarus has."""
    if not (root / name).is_dir():
        raise BenchmarkError(f"{root} has no {name}/ folder: --baseline must be a checkout of icarus")


def same_program_root(baseline: Path, here: Path, into: Path) -> Path:
    """A checkout in ``into`` made of ``baseline``'s engine (``icarus/``) and ``here``'s
    ``programs/`` and ``sim/`` (copies, without byte-code caches): the baseline's agent on this
    checkout's drive. Raises BenchmarkError when a folder is missing."""
    import shutil
    parts = (("icarus", baseline), ("programs", here), ("sim", here))
    for name, root in parts:
        need_folder(root, name)
    for name, root in parts:
        shutil.copytree(root / name, into / name, ignore=shutil.ignore_patterns("__pycache__"))
    return into


def run_agent(root: Path, cycles: int, mode: str) -> list[float]:
    """What AGENT_SCRIPT prints for ``root``'s agent driving ``cycles`` cycles (``mode`` "plain" or
    "split"), in a process of its own; BenchmarkError with its last line of error when it fails."""
    import subprocess
    done = subprocess.run([sys.executable, "-c", AGENT_SCRIPT, str(root), str(cycles), mode],
                          capture_output=True, text=True)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise BenchmarkError(f"the driving agent of {root} did not run: {last}")
    return [float(x) for x in done.stdout.split()]


@contextmanager
def plan_cache(cold: bool):
    """The plan-code cache (icarus/runtime/codecache.py) of every run inside: off when ``cold``,
    else a temporary folder of the benchmark's own (never the user's ~/.cache), removed after.
    Yields how the tables should name it; the variable is as it was afterwards."""
    import tempfile
    before = os.environ.get("ICARUS_CACHE_DIR")
    try:
        if cold:
            os.environ["ICARUS_CACHE_DIR"] = "off"
            yield "off (--cold: every run compiles its plans, as a program's first run)"
        else:
            with tempfile.TemporaryDirectory(prefix="icarus-bench-plan-cache-") as folder:
                os.environ["ICARUS_CACHE_DIR"] = folder
                yield "warm (a folder of its own, filled by one untimed run of each checkout first)"
    finally:
        if before is None:
            os.environ.pop("ICARUS_CACHE_DIR", None)
        else:
            os.environ["ICARUS_CACHE_DIR"] = before


def warm_up(roots: list[Path], cycles: int) -> None:
    """One untimed run of each checkout's agent, so that the plan-code cache holds what the timed
    runs compile: the drive is the same every run, and every window is a prefix of the longest."""
    for root in roots:
        run_agent(root, cycles, "plain")


def agent_us(root: Path, cycles: int) -> list[float]:
    """[agent, simulator, then the agent's split (SPLIT)] CPU microseconds per cycle of driving.icr
    in the default city, run by the icarus and sim found in ``root`` (another checkout too), as
    `icarus run` counts the agent's time now (measured alike in either checkout, see
    AGENT_SCRIPT); the split times the same calls in either checkout.
    The agent's and the simulator's figures come from a run without the split's wrappers (their
    clock reads would count as the agent's time), the split from a second run with them."""
    plain, split = run_agent(root, cycles, "plain"), run_agent(root, cycles, "split")
    parts = split[2:-1]
    return [plain[0], plain[1], *parts, plain[0] - sum(parts)]


def driving_phases(cycles: int) -> dict[str, float]:
    """CPU microseconds per cycle of each phase of the driving agent in the default city."""
    import sim
    import icarus.runtime.agent as agent_module
    from icarus.drive import Drive
    agent_module.perf_counter = CLOCK
    try:
        program = icarus.load(Path(__file__).resolve().parents[1] / "programs" / "driving.icr")
        drive = Drive(program, sim.load_scenario("default"))
        with icarus.settled_heap():  # as `icarus run` runs its cycles
            for _ in range(cycles):
                drive.cycle()
    finally:
        agent_module.perf_counter = time.perf_counter
    phases = dict(drive.agent.phase_seconds)
    return {k: 1e6 * v / cycles for k, v in phases.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--baseline", type=Path, metavar="CHECKOUT",
                        help="another checkout (e.g. git worktree add /tmp/base 22a2b5c) whose driving agent "
                             "is timed alternately with this one")
    parser.add_argument("--agent-only", action="store_true",
                        help="only the driving agent's own time (against --baseline), at 400, 1000 and 3000 cycles")
    parser.add_argument("--same-program", action="store_true",
                        help="run --baseline's engine on this checkout's programs/ and sim/ (the same drive)")
    parser.add_argument("--rounds", type=int, metavar="N", help="alternating rounds of the agent's time (default 5)")
    parser.add_argument("--cold", action="store_true",
                        help="the agent's runs without the plan-code cache (default: warmed by one untimed run)")
    args = parser.parse_args()
    if args.same_program and args.baseline is None:
        parser.error("--same-program needs --baseline CHECKOUT")
    if args.rounds is not None and args.rounds < 1:
        parser.error("--rounds must be at least 1")
    here = Path(__file__).resolve().parents[1]
    try:
        with plan_cache(args.cold) as args.cache:
            checked_runs(args, here)
    except BenchmarkError as error:
        sys.exit(f"benchmarks/inference.py: error: {error}")


def checked_runs(args, here: Path) -> None:
    """run_benchmarks against the baseline main() was given (its engine on this checkout's
    programs with --same-program); raises BenchmarkError for a baseline that cannot run."""
    if args.baseline is not None:
        need_folder(args.baseline, "icarus")
    if args.same_program:
        import tempfile
        with tempfile.TemporaryDirectory(prefix="icarus-same-program-") as tmp:
            root = same_program_root(args.baseline.resolve(), here, Path(tmp))
            run_benchmarks(args, here, root, f"{args.baseline.name}'s engine, this program")
    else:
        run_benchmarks(args, here, args.baseline, str(args.baseline) if args.baseline else None)


def run_benchmarks(args, here: Path, baseline: Path | None, baseline_name: str | None) -> None:
    """Everything main() was asked for, against ``baseline`` (printed as ``baseline_name``)."""
    rounds = args.rounds or (3 if args.quick else 5)
    windows = (100,) if args.quick else AGENT_WINDOWS
    if not args.cold:  # first, so that the driving phases (in this process) read the same cache
        warm_up([here] + ([baseline] if baseline else []), max(windows))
    if args.agent_only:
        agent_tables(args, here, baseline, windows, rounds, baseline_name)
        return
    runs = 5 if args.quick else 21
    rows = []
    blocks = Inference(icarus.loads(BLOCKS))
    for n in (20, 40, 80, 160, 640):
        percepts = blocks_percepts(n)
        count = sum(len(r) for r in blocks.run(observe(percepts)).values())
        ms, best = timings_ms(lambda: blocks.run(observe(percepts)), runs)
        clips_run = clips_runner(CLIPS_BLOCKS, percepts)
        clips_ms = median_ms(clips_run, runs) if clips_run else None
        rows.append((f"blocks, {n} blocks", count, ms, best, clips_ms))
    driving = Inference(icarus.loads(DRIVING))
    for cars in (10, 40, 100):
        rng = random.Random(cars)
        ticks = [driving_percepts(cars, rng) for _ in range(runs)]
        count = statistics.median(sum(len(r) for r in driving.run(observe(t)).values()) for t in ticks)
        it = iter(ticks * 2)
        ms, best = timings_ms(lambda: driving.run(observe(next(it))), runs)
        clips_run = clips_runner(CLIPS_DRIVING, ticks[0])
        clips_ms = median_ms(clips_run, runs) if clips_run else None
        rows.append((f"driving, C={cars} cars + {cars // 2} pedestrians", count, ms, best, clips_ms))
    print(f"CPU time: median (and fastest) of {runs} runs, one full recomputation of beliefs from percepts (observe + infer); "
          "CLIPS: reset + assert + run, median\n")
    header = (f"| {'workload':<42} | {'beliefs':>7} | {'icarus ms':>9} | {'fastest':>7} | {'us/belief':>9} "
              f"| {'CLIPS ms':>8} | {'CLIPS/icarus':>12} |")
    print(header)
    print("|" + "|".join("-" * (len(c)) for c in header.split("|")[1:-1]) + "|")
    for name, count, ms, best, clips_ms in rows:
        clips_text = f"{clips_ms:8.3f}" if clips_ms is not None else "     n/a"
        ratio = f"{clips_ms / ms:12.2f}" if clips_ms is not None else "not installed"[:12]
        print(f"| {name:<42} | {count:>7.0f} | {ms:9.3f} | {best:7.3f} | {1000 * ms / max(count, 1):9.2f} "
              f"| {clips_text} | {ratio} |")
    if clips_runner("", []) is None:
        print("\nCLIPS column: clipspy is not installed (pip install clipspy) so no comparison was run.")

    print(f"\nclassic-style programs, icarus.infer (observe + infer + sorted beliefs), median of {runs} runs; "
          "shuffled: the conditions of every clause shuffled, 5 seeds, the worst and best of their fastest runs\n")
    header = (f"| {'workload':<28} | {'beliefs':>7} | {'icarus ms':>9} | {'CLIPS ms':>8} | {'CLIPS/icarus':>12} "
              f"| {'shuffled worst':>14} | {'shuffled best':>13} | {'spread':>6} |")
    print(header)
    print("|" + "|".join("-" * (len(c)) for c in header.split("|")[1:-1]) + "|")
    for name, count, ms, clips_ms, worst, best in classic_rows(runs):
        clips_text = f"{clips_ms:8.2f}" if clips_ms is not None else "     n/a"
        ratio = f"{clips_ms / ms:12.2f}" if clips_ms is not None else "         n/a"
        print(f"| {name:<28} | {count:>7} | {ms:9.2f} | {clips_text} | {ratio} | {worst:14.2f} | {best:13.2f} "
              f"| {worst / best:6.2f} |")

    cycles = 100 if args.quick else 400
    phases = driving_phases(cycles)
    print(f"\ndriving agent (programs/driving.icr) in the default city, {cycles} cycles: CPU microseconds per cycle\n")
    print("| phase        | us/cycle |")
    print("|--------------|----------|")
    for name, us in phases.items():
        print(f"| {name:<12} | {us:8.1f} |")
    agent_tables(args, here, baseline, windows, rounds, baseline_name)


def agent_tables(args, here: Path, baseline: Path | None, windows: tuple[int, ...], rounds: int,
                 baseline_name: str | None) -> None:
    """agent_table for each window, saying how the plan-code cache was set up."""
    print(f"\nthe plan-code cache of the agent's runs: {args.cache}")
    for cycles in windows:
        agent_table(here, baseline, cycles, rounds, baseline_name)


def agent_table(here: Path, baseline: Path | None, cycles: int, rounds: int, baseline_name: str | None = None) -> None:
    """The agent's own time per cycle in the default city, this checkout and ``baseline`` run
    alternately (``rounds`` each, medians), with the split and, per round, the ratio."""
    ours, theirs = [], []
    for _ in range(rounds):  # alternating, so that machine noise hits both alike
        ours.append(agent_us(here, cycles))
        if baseline:
            theirs.append(agent_us(baseline, cycles))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"\nthe agent's own time per cycle as `icarus run` counts it (CPU us, {cycles} cycles, median of {rounds} "
          f"alternating runs; the simulator's time beside it; load average {load:.1f} after them)\n")
    print("| checkout                       | agent us | sim us |")
    print("|--------------------------------|----------|--------|")
    rows = [("this one", ours)] + ([(baseline_name or str(baseline), theirs)] if baseline else [])
    for name, values in rows:
        print(f"| {name[-30:]:<30} | {statistics.median(v[0] for v in values):8.0f} "
              f"| {statistics.median(v[1] for v in values):6.0f} |")
    if baseline:
        ratio = statistics.median(v[0] for v in theirs) / statistics.median(v[0] for v in ours)
        each = [t[0] / o[0] for t, o in zip(theirs, ours)]
        print(f"\n{cycles} cycles: baseline agent time / this agent time: {ratio:.2f} (the rounds' own ratios "
              f"{min(each):.2f} to {max(each):.2f})")
        print(f"\nthe same split of both ({cycles} cycles, CPU us per cycle, medians; the same calls timed in both)\n")
        print("| part         | baseline | this one | ratio |")
        print("|--------------|----------|----------|-------|")
        for k, name in enumerate(("agent", None, *SPLIT)):
            if name is None:
                continue
            b, o = statistics.median(v[k] for v in theirs), statistics.median(v[k] for v in ours)
            print(f"| {name:<12} | {b:8.0f} | {o:8.0f} | {b / o if o else float('inf'):5.2f} |")

if __name__ == "__main__":
    main()
