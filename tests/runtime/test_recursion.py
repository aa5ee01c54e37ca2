"""Semi-naive recursion agrees with a naive fixpoint written independently here, degrees included."""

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
    """Degrees by brute force: repeat every derivation over all facts until nothing rises."""
    near = {}
    for a, b, length in edges:
        d = 1.0 if length <= 5 else max(0.0, 1 - (length - 5) / 10)
        if d > 0:
            near[(a, b)] = max(near.get((a, b), 0.0), d)
    linked = dict(near)
    changed = True
    while changed:
        changed = False
        for (x, y), dn in near.items():
            for (y2, z), dl in list(linked.items()):
                if y2 != y:
                    continue
                d = math.sqrt((dn * dn + dl * dl) / 2)
                if d > linked.get((x, z), 0.0) + 1e-15:
                    linked[(x, z)] = d
                    changed = True
    return near, linked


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
