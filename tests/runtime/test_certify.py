"""Certified columns (runtime/certify.py): a clause whose numbers moved without crossing a point
its tests compare them with is not run again, and what it derives is exactly what running it
would derive. The certified variables, their points and the cells are worked out by hand; the
reuse is checked against running every clause (``Inference.reuse = False``) on random walks of
values that cross, touch and stay between the points, change type, sign and kind."""

import math
import random

import pytest

import icarus
from icarus.runtime.certify import CELL, Column, Cuts, cells, certified
from icarus.runtime.degrees import curve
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
    # ?v is also in the head, or in a relation, or compared by equality: not certified
    ("((speed ?s ?v) :percepts ((self ?s speed ?v)) :tests ((> ?v 1)))", {}),
    ("((p ?s) :percepts ((self ?s speed ?v)) :relations ((q ?v)) :tests ((> ?v 1)))", {}),
    ("((p ?s) :percepts ((self ?s speed ?v)) :tests ((= ?v 1)))", {}),
    # one test of ?v is not an ordering against constants: not certified
    ("((p ?s) :percepts ((self ?s speed ?v)) :tests ((> ?v 1) (< (* 2 ?v) 9)))", {}),
    # a type matched by two patterns: not certified
    ("((p ?a ?b) :percepts ((line ?a lateral ?x) (line ?b lateral ?y)) :tests ((> ?x 0) (< ?y 0)))", {}),
    # a pivot with no tolerance known (the clause's own nor the program's): not certified
    ("((near ?s) :percepts ((self ?s d ?d)) :tests ((< ?d 5)) :pivot (?d))", {}),
    # compared with a variable of another pattern, or bound in a relation too: not certified
    ("((p ?s) :percepts ((self ?s speed ?v limit ?l)) :relations ((q ?l)) :tests ((> ?v ?l)))", {}),
    # compared with a function of the row other than + - * abs: not certified
    ("((p ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((> ?v (sin ?l))))", {}),
    ("((p ?s) :percepts ((self ?s wheel ?w speed ?v)) :tests ((< (abs ?w) (/ 150 (max ?v 3)))))", {}),
    # only the certified one of two: ?f is compared with ?v, ?h with constants only
    ("((ahead ?s ?c) :percepts ((self ?s speed ?v) (car ?c forward ?f heading ?h)) "
     ":tests ((< ?f (* 2 ?v)) (< (abs ?h) 60)))", {("car", "heading"): (-60, 60)}),
])
def test_certified_variables_and_their_points_by_hand(text, expected):
    got = certified(clause(text))
    assert {key: cuts.points for key, cuts in got.items()} == expected
    assert all(not cuts.ramps and not cuts.dynamic for cuts in got.values())


def _dynamic(cuts):
    return [(str(expr), absolute) for expr, absolute in cuts.dynamic]


def test_a_variable_compared_with_the_rows_own_values_has_points_of_the_row():
    """(>= ?v (- ?l 1.5)) changes its outcome where ?v passes the limit less 1.5, a point each
    row has of its own: kept as the expression of the row's attributes (?l is `limit`)."""
    got = certified(clause("((cruise ?s) :percepts ((self ?s speed ?v limit ?l)) "
                           ":tests ((>= ?v (- ?l 1.5)) (<= ?v ?l) (> ?v 0)))"))
    assert set(got) == {("self", "speed")}  # ?l is inside an expression: read as it is
    cuts = got[("self", "speed")]
    assert cuts.points == (0,) and not cuts.ramps
    assert sorted(_dynamic(cuts)) == [("(- limit 1.5)", False), ("limit", False)]
    # each side a subject: the first bound in the pattern is certified, with the other side as its
    # point (abs its flag); the other is read as it is
    both = certified(clause("((fast ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((> (abs ?v) ?l)))"))
    assert {key: _dynamic(c) for key, c in both.items()} == {("self", "speed"): [("limit", True)]}
    other = certified(clause("((fast ?s) :percepts ((self ?s limit ?l speed ?v)) :tests ((> (abs ?v) ?l)))"))
    assert {key: _dynamic(c) for key, c in other.items()} == {("self", "limit"): [("(abs speed)", False)]}


def test_a_pivot_variable_has_the_points_and_ramps_of_its_curves():
    """A graded test against a number has degree 1 on one side of it, 0 from the end of its ramp
    (the number plus or minus the tolerance) on, and follows the value in between."""
    ramp = certified(clause("((turning ?s) :percepts ((self ?s speed ?v)) "
                            ":tests ((<= 3 ?v 5)) :pivot (?v) :tolerance 2)"))[("self", "speed")]
    assert ramp == Cuts(points=(1.0, 3, 5, 7.0), ramps=((1.0, 3), (5, 7.0)))
    bell = certified(clause("((near ?s) :percepts ((self ?s d ?d)) :tests ((= ?d 4)) :pivot (?d))"), 1.0)
    assert bell[("self", "d")] == Cuts(points=(3.0, 4, 5.0), ramps=((3.0, 4), (4, 5.0)))
    # a crisp variable beside a pivot is certified as before; one tested with the pivot is not
    mixed = certified(clause("((p ?s) :percepts ((self ?s d ?d a ?a b ?b)) "
                             ":tests ((< ?d 5) (> ?a 0) (< ?b ?d)) :pivot (?d) :tolerance 1)"))
    assert set(mixed) == {("self", "a")} and mixed[("self", "a")].points == (0,)


@pytest.mark.parametrize("op,c,w", [("<", 0.7, 0.1), ("<=", 5, 2), (">", 0.3, 0.1), (">=", 1e16, 3.0), ("=", 0.7, 0.1)])
def test_a_ramp_ends_at_the_first_float_whose_degree_is_zero(op, c, w):
    """Where c + w rounds to a float whose degree is not quite 0 (0.7 + 0.1), the ramp ends a
    few floats further: beyond its end the degree is 0.0 exactly, just inside it is not."""
    cuts = certified(clause(f"((p ?s) :percepts ((self ?s d ?d)) :tests (({op} ?d {c})) :pivot (?d) :tolerance {w})"))
    for lo, hi in cuts[("self", "d")].ramps:
        end, inside = (hi, math.nextafter(hi, -math.inf)) if lo == c else (lo, math.nextafter(lo, math.inf))
        assert curve(op, end, c, w) == 0.0 and curve(op, inside, c, w) > 0.0


class _P:
    def __init__(self, **attrs):
        self.attrs = attrs


def test_cells_by_hand():
    points = Column([Cuts(points=(0.3, 6))])
    values = [0.1, 0.3, 1, 6, 7.5, 6.0, -0.0, None, "fast", True]
    got = cells([_P(v=x) for x in values], "v", points)
    # below 0.3: 0; at 0.3: 1; between: 2; at 6 (or 6.0): 3; above: 4; -0.0 is below 0.3
    assert got[:7] == [0, 1, 2, 3, 4, 3, 0]
    assert got[7:] == [(None,), ("fast",), (True,)]  # not numbers (True is not 1 here)
    nan, missing = cells([_P(v=math.nan), _P()], "v", points)
    assert nan not in (0, 1, 2, 3, 4) and nan == cells([_P(v=math.nan)], "v", points)[0]
    assert missing == (...,)


def test_cells_inside_a_ramp_are_the_values_and_same_row_points_add_sides():
    """Ramp (5, 7) of one clause, point 6 of another, same-row point limit - 1.5 of a third."""
    from icarus.lang.ir import Call, Const, Var
    column = Column([Cuts(points=(5, 7.0), ramps=((5, 7.0),)), Cuts(points=(6,)),
                     Cuts(dynamic=((Call("-", (Var("limit"), Const(1.5))), False),))])
    rows = [_P(v=4.0, limit=10), _P(v=5.5, limit=10), _P(v=6, limit=10), _P(v=6.5, limit=8),
            _P(v=8.5, limit=10), _P(v=8.5, limit=None), _P(v=9, limit=math.nan)]
    got = cells(rows, "v", column)
    # points (5, 6, 7.0): 4.0 below 5 (cell 0); 5.5 and 6.5 inside the ramp: their own cells;
    # 6 is a point (cell 3) even inside the ramp; 8.5 above 7.0 (cell 6). Sides against limit - 1.5:
    # 4.0 < 8.5, 5.5 < 8.5, 6 < 8.5, 6.5 = 6.5, 8.5 = 8.5; a limit that is not a number: no side
    assert [c[0] for c in got] == [0, got[1][0], 3, got[3][0], 6, 6, 6]
    assert got[1][0] != got[3][0] and got[1][0] != 2 and got[1][0] == cells([_P(v=5.5, limit=0)], "v", column)[0][0]
    assert [c[1] for c in got[:5]] == [-1, -1, -1, 0, 0]
    assert got[5][1] == got[6][1] and got[5][1] not in (-1, 0, 1)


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
  ((turning ?s) :percepts ((self ?s speed ?v)) :tests ((>= ?v 3) (<= ?v 5)) :pivot (?v) :tolerance 2)
  ((near ?s ?c) :percepts ((self ?s) (car ?c forward ?f heading ?h)) :tests ((= ?f 5) (< (abs ?h) 60))
                :pivot (?f) :tolerance 0.7)
  ((cruising ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((>= ?v (- ?l 1.5)) (<= ?v ?l)))
  ((over ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((> (abs ?v) ?l)))
  ((under ?s) :percepts ((self ?s limit ?l speed ?v)) :tests ((< 0 ?l (abs ?v))))
  ((wide ?c) :percepts ((car ?c forward ?f heading ?h)) :tests ((< (* 2 (abs ?f)) ?h 100))))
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
    me = {"speed": 4.0, "angle": 0.0, "limit": 6}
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
    """The speed moves every cycle. Between 0.3 and 5 (the flat top of `turning`'s curve, 3 to
    5 with tolerance 2) `slow`, `stopped` and `turning` are not run again (the speed column
    changed, its cells did not); a move past 6 runs them again. Inside `turning`'s ramp (5 to 7)
    each value is a cell of its own, so every move there runs `turning`, and only it (its ramps
    have cells of their own); above 7 it rests again."""
    program = icarus.loads(PROGRAM)
    engine = Inference(program)
    speeds = [4.0, 4.1, 4.2, 4.3, 7.0, 6.5, 6.6, 8.0, 9.0]
    runs: dict = {}
    for component in engine._steps:
        for memo in component.fulls:
            runs[memo.pred] = []
            _count_runs(memo.plan, runs[memo.pred])
    held, turning = [], []
    for v in speeds:
        relations = engine.run(observe([("self", "me", {"speed": v, "angle": 0.0})]))
        held.append("slow" in relations and bool(relations["slow"].facts))
        turning.append(next(iter(relations["turning"].facts.values()), 0.0) if "turning" in relations else 0.0)
        assert ("self", "speed") in engine.dirty or v == speeds[0]
    assert held == [True, True, True, True, False, False, False, False, False]
    # degree 1 on the flat top; at 7.0 the ramp's end, 0; 6.5 is 1.5 m/s over 5 of 2: 0.25; 6.6: 0.2
    assert turning[:5] == [1.0, 1.0, 1.0, 1.0, 0.0] and turning[5:7] == pytest.approx([0.25, 0.2])
    assert turning[7:] == [0.0, 0.0]
    assert len(runs["slow"]) == len(runs["stopped"]) == 2  # the first cycle and 7.0 (past 6)
    # the first cycle, 7.0, 6.5, 6.6 and 8.0 (from the ramp to above it); not 9.0 (above 7, as 8.0)
    assert len(runs["turning"]) == 5
    assert not any(key[:2] == ("self", "speed") and key[2:3] == (CELL,) for key in engine.dirty)  # 8.0 -> 9.0


def test_a_clause_against_the_rows_own_limit_runs_when_the_speed_passes_it_or_the_limit_moves():
    """(> ?v ?limit) with ?limit read as it is: not run while the speed moves below the limit;
    run when it passes it, and when the limit moves (which may put the speed on its other side
    while the speed itself stays put: the cells follow the limit's column too)."""
    program = icarus.loads("""(create-concepts
      ((over ?s) :percepts ((self ?s speed ?v limit ?l)) :tests ((> ?v (- ?l 1)))))""")
    engine = Inference(program)
    memo = engine._steps[0].fulls[0]
    assert memo.reads >= {("self", "speed", CELL), ("self", "limit")}
    runs: list = []
    _count_runs(memo.plan, runs)
    rows = [(5, 10), (6, 10), (7, 10), (9.5, 10), (9.6, 10), (9.6, 12), (11.5, 12), (11.6, 12), (9.7, 9), (9.8, 9)]
    held = []
    for v, limit in rows:
        relations = engine.run(observe([("self", "me", {"speed": v, "limit": limit})]))
        held.append(bool(relations.get("over") and relations["over"].facts))
    assert held == [False, False, False, True, True, False, True, True, True, True]
    # the first; 9.5 passes 9; 9.6/12 (the limit moved); 11.5 passes 11 (on the side 9.6 was on
    # of the old limit: the cells of 9.6/12 were worked out against the new one); 9.7/9 (the limit
    # moved); not 6, 7, 9.6/10, 11.6/12 nor 9.8/9 (the speed moved on its side of the limit)
    assert len(runs) == 5


def test_cells_whose_readers_all_run_anyway_are_not_worked_out(monkeypatch):
    """`close` reads the forward distance as it is (it is in the head) and the heading as cells:
    while the distance moves, `close` runs anyway and the heading's cells are not worked out
    (after the first time); when only the heading moves, they are, and count as changed (there
    is nothing to compare them with): `close` runs and sees the heading past 60."""
    import icarus.runtime.inference as inference_module

    program = icarus.loads("""(create-concepts
      ((close ?c ?d) :percepts ((car ?c forward ?d heading ?h)) :tests ((< (abs ?h) 60))))""")
    engine = Inference(program)
    worked_out = []
    real_cells = inference_module.cells
    monkeypatch.setattr(inference_module, "cells", lambda *a: worked_out.append(a[1]) or real_cells(*a))
    runs: list = []
    _count_runs(engine._steps[0].fulls[0].plan, runs)
    held = []
    for forward, heading in [(1, 10), (2, 20), (3, 30), (4, 40), (4, 70), (4, 80), (4, 30)]:
        relations = engine.run(observe([("car", "c1", {"forward": forward, "heading": heading})]))
        held.append(bool(relations.get("close") and relations["close"].facts))
    assert held == [True, True, True, True, False, False, True]
    # the first cycle, then 70, 80 and 30 (the distance stood still): not 20, 30, 40
    assert worked_out == ["heading"] * 4
    # cycles 1-4 (the distance moved), 70 (its cells were not known), 30 (back under 60); not 80
    assert len(runs) == 6
    # the heading passes 60 while the distance moves (its cells not worked out), then comes back
    # while the distance stands still: the cells of 10, from before, must not be taken for known
    engine = Inference(program)
    held = [bool(engine.run(observe([("car", "c1", {"forward": f, "heading": h})])).get("close"))
            for f, h in [(1, 10), (2, 70), (2, 20)]]
    assert held == [True, False, True]


def test_the_driving_agent_reads_its_own_speed_as_cells():
    """The shipped driving program has clauses certified on the car's own speed and on the
    distances to what is ahead (else the reuse above would not matter to it)."""
    from pathlib import Path

    program = icarus.load(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")
    engine = Inference(program)
    keys = {key for component in engine._steps for memo in component.fulls for key in memo.reads}
    # (clauses comparing it with another car's speed read the values)
    assert ("self", "speed", CELL) in keys and ("self", "speed") in keys
    assert sum(1 for component in engine._steps for memo in component.fulls if memo.cells) >= 20
