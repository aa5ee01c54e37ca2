"""The shape of programs/driving.icr, computed from its IR (icarus.load): the concept hierarchy's
depth and the skill hierarchy's depth with its recursion (the issue: about five and about three
levels), and the paper's long-term goals with their priorities.

Depths count levels, primitive concepts (percepts and tests only) being level 1; a skill head's
depth is the longest chain of distinct skill heads reached through subgoals (a recursive subgoal
adds no level here; at run time it nests, see test_turns_and_lanes.py). The expected chains were
read off the program by hand and are checked link by link below.
"""

from functools import lru_cache
from pathlib import Path

import icarus
from icarus.lang.ir import Negation

PROGRAM = icarus.load(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")


def _pred(condition):
    return (condition.literal if isinstance(condition, Negation) else condition).pred


CONCEPTS: dict[str, list] = {}
for _clause in PROGRAM.concepts:
    CONCEPTS.setdefault(_clause.head.pred, []).append(_clause)
SKILLS: dict[str, list] = {}
for _clause in PROGRAM.skills:
    SKILLS.setdefault(_pred(_clause.head), []).append(_clause)


@lru_cache(maxsize=None)
def concept_level(pred: str) -> int:
    return max(1 + max([concept_level(_pred(r)) for r in c.relations if _pred(r) in CONCEPTS] or [0])
               for c in CONCEPTS[pred])


def skill_depth(pred: str, seen=frozenset()) -> int:
    seen = seen | {pred}
    below = [skill_depth(_pred(g), seen) for c in SKILLS[pred] for g in c.subgoals
             if _pred(g) in SKILLS and _pred(g) not in seen]
    return 1 + max(below, default=0)


def test_concept_hierarchy_is_six_levels_counting_the_primitive_ones():
    chain = ["line-on-left", "lane-between", "in-lane", "centered-in-lane", "aligned-and-centered",
             "cruising-in-lane"]
    for lower, higher in zip(chain, chain[1:]):
        assert any(_pred(r) == lower for c in CONCEPTS[higher] for r in c.relations), (lower, higher)
    assert all(not c.relations for c in CONCEPTS["line-on-left"])
    assert [concept_level(p) for p in chain] == [1, 2, 3, 4, 5, 6]
    assert max(concept_level(p) for p in CONCEPTS) == 6


def test_skill_hierarchy_depth_and_recursion():
    chain = ["cruising-in-lane", "ready-for-right-turn", "in-rightmost-lane", "aligned-and-centered",
             "centered-in-lane"]
    for upper, lower in zip(chain, chain[1:]):
        assert any(_pred(g) == lower for c in SKILLS[upper] for g in c.subgoals), (upper, lower)
    assert all(c.actions and not c.subgoals for c in SKILLS["centered-in-lane"])
    assert skill_depth("cruising-in-lane") == 5
    assert skill_depth("clear") == 2 and skill_depth("okay-to-go") == 1 and skill_depth("stopped-and-clear") == 1
    recursive = sorted(p for p, cs in SKILLS.items() if any(_pred(g) == p for c in cs for g in c.subgoals))
    assert recursive == ["in-lane"]


def test_long_term_goals_of_tables_6_8_9():
    goals = {_pred(g.head): (g.priority, sorted(_pred(n) for n in g.nominate)) for g in PROGRAM.goals}
    assert goals == {"stopped-and-clear": (10, ["pedestrian-ahead"]), "clear": (5, ["vehicle-ahead"]),
                     "okay-to-go": (2, ["not-emergency", "signal-ahead"]), "cruising-in-lane": (1, [])}
    pivots = sorted(c.head.pred for c in PROGRAM.concepts if c.pivot)
    assert "at-turning-speed" in pivots and "emergency" in pivots
