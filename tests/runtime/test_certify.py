"""Certified columns (runtime/certify.py): a clause whose numbers moved without crossing a point
its tests compare them with is not run again, and what it derives is exactly what running it
would derive. The certified variables, their points and the cells are worked out by hand; the
reuse is checked against running every clause (``Inference.reuse = False``) on random walks of
values that cross, touch and stay between the points, change type, sign and kind."""

import math
import random

import pytest

import icarus
from icarus.runtime.certify import CELL, cells, certified
from icarus.runtime.inference import Inference
from icarus.runtime.values import observe

from .test_reuse import _count_runs


def clause(text):
    """The first clause of ``text``, with a concept ``q`` for it to read."""
    return icarus.loads(f"(create-concepts {text} ((q ?x) :percepts ((thing ?x))))").concepts[0]


@pytest.mark.parametrize("text,expected", [
    ("((slow ?s) :percepts ((self ?s speed ?v)) :tests ((< ?v 6)))", {("self", "speed"): (6,)}),
    # (abs ?v) < 2.5 changes its outcome at -2.5 and at 2.5; (not (null ?v)) at no number
    ("((aligned ?s) :percepts ((self ?s angle ?a)) :tests ((not (null ?a)) (< (abs ?a) 2.5)))",
     {("self", "angle"): (-2.5, 2.5)}),
    # a chain: 40 < |h| < 140
    ("((crossing ?c) :percepts ((car ?c heading ?h)) :tests ((< 40 (abs ?h) 140)))",
     {("car", "heading"): (-140, -40, 40, 140)}),
    # two variables of one pattern, each compared with constants; the points of two tests together
    ("((band ?s) :percepts ((self ?s speed ?v angle ?a)) :tests ((> ?v 1) (< ?v 5) (> ?a 0)))",
     {("self", "speed"): (1, 5), ("self", "angle"): (0,)}),
    # another variable in the test: neither is certified
    ("((fast ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((> ?v ?l)))", {}),
    # ?v is also in the head, or in a relation, or compared by equality: not certified
    ("((speed ?s ?v) :percepts ((self ?s speed ?v)) :tests ((> ?v 1)))", {}),
    ("((p ?s) :percepts ((self ?s speed ?v)) :relations ((q ?v)) :tests ((> ?v 1)))", {}),
    ("((p ?s) :percepts ((self ?s speed ?v)) :tests ((= ?v 1)))", {}),
    # one test of ?v is not an ordering against constants: not certified
    ("((p ?s) :percepts ((self ?s speed ?v)) :tests ((> ?v 1) (< (* 2 ?v) 9)))", {}),
    # a type matched by two patterns: not certified
    ("((p ?a ?b) :percepts ((line ?a lateral ?x) (line ?b lateral ?y)) :tests ((> ?x 0) (< ?y 0)))", {}),
    # a pivot: its degrees follow its values
    ("((near ?s) :percepts ((self ?s d ?d)) :tests ((< ?d 5)) :pivot (?d))", {}),
    # only the certified one of two: ?f is compared with ?v, ?h with constants only
    ("((ahead ?s ?c) :percepts ((self ?s speed ?v) (car ?c forward ?f heading ?h)) "
     ":tests ((< ?f (* 2 ?v)) (< (abs ?h) 60)))", {("car", "heading"): (-60, 60)}),
])
def test_certified_variables_and_their_points_by_hand(text, expected):
    assert certified(clause(text)) == expected


class _P:
    def __init__(self, **attrs):
        self.attrs = attrs


def test_cells_by_hand():
    points = (0.3, 6)
    values = [0.1, 0.3, 1, 6, 7.5, 6.0, -0.0, None, "fast", True]
    got = cells([_P(v=x) for x in values], "v", points)
    # below 0.3: 0; at 0.3: 1; between: 2; at 6 (or 6.0): 3; above: 4; -0.0 is below 0.3
    assert got[:7] == [0, 1, 2, 3, 4, 3, 0]
    assert got[7:] == [(None,), ("fast",), (True,)]  # not numbers (True is not 1 here)
    nan, missing = cells([_P(v=math.nan), _P()], "v", points)
    assert nan not in (0, 1, 2, 3, 4) and nan == cells([_P(v=math.nan)], "v", points)[0]
    assert missing == (...,)


PROGRAM = """
(create-concepts
  ((slow ?s) :percepts ((self ?s speed ?v)) :tests ((< ?v 6)))
  ((stopped ?s) :percepts ((self ?s speed ?v)) :tests ((not (null ?v)) (<= ?v 0.3)))
  ((aligned ?s) :percepts ((self ?s angle ?a)) :tests ((< (abs ?a) 2.5)))
  ((crossing ?s ?c) :percepts ((self ?s) (car ?c heading ?h)) :tests ((< 40 (abs ?h) 140)))
  ((ahead ?s ?c) :percepts ((self ?s speed ?v) (car ?c forward ?f heading ?h))
                 :tests ((> ?f 0) (< ?f (+ 10 ?v)) (< (abs ?h) 60)))
  ((left-line ?s ?l) :percepts ((self ?s) (line ?l lateral ?d)) :tests ((> ?d 0)))
  ((careful ?s) :relations ((slow ?s) (not (crossing ?s ?c))))
  ((blocked ?s ?c) :relations ((ahead ?s ?c) (stopped ?s)))
  ((turning ?s) :percepts ((self ?s speed ?v)) :tests ((>= ?v 3) (<= ?v 5)) :pivot (?v) :tolerance 2))
"""

# values near and on the points the tests compare with, of both number types and both zeros,
# and some that are not numbers
NEAR = [-140, -100, -60, -40, -2.5, -1.0, -0.0, 0, 0.0, 0.3, 0.2, 1, 2.5, 3, 4, 5, 5.5, 6, 6.0, 7, 40, 41, 60,
        100, 140, 150.5]


def _walk(rng, value):
    roll = rng.random()
    if roll < 0.5:  # a small move: mostly stays in its cell
        return (value if isinstance(value, (int, float)) and not isinstance(value, bool) else 1.0) + rng.uniform(-0.2, 0.2)
    if roll < 0.9:
        return rng.choice(NEAR)
    if roll < 0.95:
        return rng.choice([None, math.nan, "x"])
    return value  # unchanged


def _cycles(seed, n):
    rng = random.Random(seed)
    me = {"speed": 4.0, "angle": 0.0}
    cars = {f"c{i}": {"heading": 90.0, "forward": 5.0} for i in range(3)}
    lines = {f"l{i}": {"lateral": 1.5 - i} for i in range(3)}
    out = []
    for _ in range(n):
        for attrs in (me, *cars.values(), *lines.values()):
            for k in attrs:
                if rng.random() < 0.6:
                    attrs[k] = _walk(rng, attrs[k])
        if cars and rng.random() < 0.1:
            del cars[rng.choice(sorted(cars))]
        if rng.random() < 0.1:
            cars[f"c{rng.randrange(9)}"] = {"heading": rng.choice(NEAR), "forward": rng.choice(NEAR)}
        if rng.random() < 0.05:
            me.pop("angle", None)  # a missing attribute, back next cycle
        elif "angle" not in me:
            me["angle"] = 1.0
        out.append([("self", "me", dict(me)), *(("car", c, dict(a)) for c, a in sorted(cars.items())),
                    *(("line", name, dict(a)) for name, a in lines.items())])
    return out


def _derived(engine, percepts):
    relations = engine.run(observe(percepts))
    return ([(pred, [(tuple(map(repr, args)), d) for args, d in r.facts.items()]) for pred, r in sorted(relations.items())],
            engine.ctx.meter.candidates)


@pytest.mark.parametrize("seed", range(6))
def test_reuse_through_cells_derives_what_running_every_clause_derives(seed):
    """Beliefs (arguments as repr: 1 and 1.0, 0.0 and -0.0 apart), degrees, their order in each
    relation and the join candidates, cycle by cycle."""
    program = icarus.loads(PROGRAM)
    reusing, running = Inference(program), Inference(program)
    running.reuse = False
    for percepts in _cycles(seed, 300):
        assert _derived(reusing, percepts) == _derived(running, percepts)


def test_a_certified_clause_is_not_run_while_its_values_stay_in_their_cells():
    """The speed moves every cycle but stays between 0.3 and 6: `slow` and `stopped` are not run
    again (the speed column changed, its cells did not) while `turning` (a pivot: not certified)
    is; a move past 6 runs `slow` again, and `slow` no longer holds."""
    program = icarus.loads(PROGRAM)
    engine = Inference(program)
    speeds = [4.0, 4.1, 4.2, 4.3, 7.0]
    runs: dict = {}
    for component in engine._steps:
        for memo in component.fulls:
            runs[memo.pred] = []
            _count_runs(memo.plan, runs[memo.pred])
    held = []
    for v in speeds:
        relations = engine.run(observe([("self", "me", {"speed": v, "angle": 0.0})]))
        held.append("slow" in relations and bool(relations["slow"].facts))
        assert ("self", "speed") in engine.dirty or v == speeds[0]
    assert held == [True, True, True, True, False]
    assert len(runs["slow"]) == 2 and len(runs["stopped"]) == 2  # the first cycle and the last
    assert len(runs["turning"]) == len(speeds)
    assert ("self", "speed", CELL) in engine.dirty  # 4.3 -> 7.0 crossed 6


def test_the_driving_agent_reads_its_own_speed_as_cells():
    """The shipped driving program has clauses certified on the car's own speed and on the
    distances to what is ahead (else the reuse above would not matter to it)."""
    from pathlib import Path

    program = icarus.load(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")
    engine = Inference(program)
    keys = {key for component in engine._steps for memo in component.fulls for key in memo.reads}
    assert ("self", "speed", CELL) in keys and ("self", "speed") in keys  # graded clauses read the values
    assert sum(1 for component in engine._steps for memo in component.fulls if memo.cells) >= 20
