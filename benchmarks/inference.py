"""Inference speed: blocks-world hierarchies and driving percept sets, per full recomputation.

Run: ``python benchmarks/inference.py`` (``--quick`` for fewer repetitions). Prints a table of
median milliseconds per inference over several runs, with the number of beliefs and the cost
per belief, and, when clipspy is installed, the same rules run in CLIPS in the same process and
the ratio CLIPS / icarus. The workloads' concepts are written in ICARUS syntax below.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import icarus  # noqa: E402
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


def timings_ms(fn, runs: int) -> tuple[float, float]:
    """(median, fastest) milliseconds over ``runs`` calls; the fastest shows the cost without machine noise."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args()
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
    print(f"median (and fastest) of {runs} runs, one full recomputation of beliefs from percepts (observe + infer); "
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


if __name__ == "__main__":
    main()
