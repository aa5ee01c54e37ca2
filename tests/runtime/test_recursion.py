"""Semi-naive recursion agrees with a naive fixpoint written independently here, degrees included.

No belief supports itself (docs/language.md, "Continuous matching"): inside a recursive component a belief keeps the
degree of the round of the fixpoint in which it is first derived; later rounds never raise it.
"""

import itertools
import math
import random

import pytest

import icarus

PROGRAM = icarus.loads("""
(options :tolerance 10)
(create-concepts
  ((near ?x ?y) :percepts ((edge ?e from ?x to ?y length ?l)) :tests ((<= ?l 5)) :pivot (?l))
  ((linked ?x ?y) :relations ((near ?x ?y)))
  ((linked ?x ?z) :relations ((near ?x ?y) (linked ?y ?z))))
""")


def naive(edges):
    """Degrees by brute force, round by round: each round joins every edge with every fact known
    after the last round; a fact not known before takes the highest degree of this round's
    derivations of it, a known fact keeps its degree; stop when a round finds nothing new."""
    near = {}
    for a, b, length in edges:
        d = 1.0 if length <= 5 else max(0.0, 1 - (length - 5) / 10)
        if d > 0:
            near[(a, b)] = max(near.get((a, b), 0.0), d)
    linked = dict(near)
    while True:
        found = {}
        for (x, y), dn in near.items():
            for (y2, z), dl in linked.items():
                if y2 == y and (x, z) not in linked:
                    found[(x, z)] = max(found.get((x, z), 0.0), math.sqrt((dn * dn + dl * dl) / 2))
        if not found:
            return near, linked
        linked.update(found)


def test_a_chain_by_hand():
    edges = [("e1", {"from": "a", "to": "b", "length": 9}), ("e2", {"from": "b", "to": "c", "length": 7})]
    got = {b.literal: b.degree for b in icarus.infer(PROGRAM, [("edge", n, a) for n, a in edges])}
    assert got[("near", "a", "b")] == pytest.approx(0.6)          # 1 - 4/10
    assert got[("linked", "b", "c")] == pytest.approx(0.8)        # 1 - 2/10
    assert got[("linked", "a", "c")] == pytest.approx(math.sqrt((0.36 + 0.64) / 2))


@pytest.mark.parametrize("seed", range(6))
def test_random_graphs_with_cycles_match_the_naive_fixpoint(seed):
    rng = random.Random(seed)
    nodes = [f"n{i}" for i in range(6)]
    edges = [(a, b, rng.choice([1, 6, 8, 11, 14])) for a, b in itertools.permutations(nodes, 2) if rng.random() < 0.3]
    percepts = [("edge", f"e{i}", {"from": a, "to": b, "length": l}) for i, (a, b, l) in enumerate(edges)]
    got = {b.literal: b.degree for b in icarus.infer(PROGRAM, percepts)}
    near, linked = naive(edges)
    assert {k[1:]: v for k, v in got.items() if k[0] == "near"} == pytest.approx(near)
    assert {k[1:]: v for k, v in got.items() if k[0] == "linked"} == pytest.approx(linked)


def test_a_belief_does_not_raise_itself_round_a_cycle():
    # Edges a->b of length 5 (degree 1) and b->a of length 10 (1 - 5/10 = 0.5).
    # Round 1 (the base clause): linked(a,b) = 1, linked(b,a) = 0.5.
    # Round 2: linked(a,a) = l2(near(a,b) 1, linked(b,a) 0.5) = sqrt(1.25/2) = 0.7906, and
    #          linked(b,b) = l2(near(b,a) 0.5, linked(a,b) 1) = 0.7906.
    # Round 3 would give linked(b,a) = l2(0.5, 0.7906) = sqrt(0.4375) = 0.661 > 0.5 and, repeated,
    # climb to 0.707; but linked(b,a) was first derived in round 1 and keeps 0.5.
    edges = [("e1", {"from": "a", "to": "b", "length": 5}), ("e2", {"from": "b", "to": "a", "length": 10})]
    got = {b.literal: b.degree for b in icarus.infer(PROGRAM, [("edge", n, a) for n, a in edges])}
    assert got[("linked", "b", "a")] == pytest.approx(0.5)
    assert got[("linked", "a", "b")] == pytest.approx(1.0)
    assert got[("linked", "a", "a")] == pytest.approx(math.sqrt(1.25 / 2))
    assert got[("linked", "b", "b")] == pytest.approx(math.sqrt(1.25 / 2))


def test_two_derivations_in_the_first_round_keep_the_higher():
    # Two parallel edges a->b: lengths 9 (1 - 4/10 = 0.6) and 7 (0.8), both found in round 1:
    # near(a,b) = linked(a,b) = 0.8, the higher of the round's two derivations.
    edges = [("e1", {"from": "a", "to": "b", "length": 9}), ("e2", {"from": "a", "to": "b", "length": 7})]
    got = {b.literal: b.degree for b in icarus.infer(PROGRAM, [("edge", n, a) for n, a in edges])}
    assert got[("linked", "a", "b")] == pytest.approx(0.8)


def test_a_belief_from_round_one_keeps_its_degree_though_a_longer_path_gives_more():
    # a->b (0.6), b->c (0.8), a->c (0.5, length 10). linked(a,c) is first derived in round 1 by
    # the base clause at 0.5; round 2's l2(0.6, 0.8) = sqrt(0.5) = 0.707 would raise it, but it keeps 0.5.
    edges = [("e1", {"from": "a", "to": "b", "length": 9}), ("e2", {"from": "b", "to": "c", "length": 7}),
             ("e3", {"from": "a", "to": "c", "length": 10})]
    got = {b.literal: b.degree for b in icarus.infer(PROGRAM, [("edge", n, a) for n, a in edges])}
    assert got[("linked", "a", "c")] == pytest.approx(0.5)
