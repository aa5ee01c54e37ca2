"""The paper's own comparison (§5; issue 9 point 6): reactive goal management against the
original ICARUS's fixed goals, on the same concepts and skills, in Cruiser (seed 1, 600 cycles).

programs/driving-fixed-goals.icr serves Cruiser's three goals as classic create-goals: always
present, in order. `(stopped-and-clear me ?ped)` is then an unsatisfied goal whenever the car is
not stopped next to some pedestrian, and it comes first: its skills brake whenever a pedestrian is
in sight. The reactive agent nominates that goal only for a pedestrian ahead. Measured in a review:
about 8.0 against 2.9 m/s; the test asks for a wide margin, not those digits.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import icarus
from icarus.drive import Drive, open_world, summary

ROOT = Path(__file__).resolve().parents[2]
REACTIVE = icarus.load(ROOT / "programs" / "driving.icr")
FIXED = icarus.load(ROOT / "programs" / "driving-fixed-goals.icr")


def clauses(clause_list) -> set[str]:
    """Clauses compared by their printed IR with the source positions taken out, so the test sees
    any edit to a clause of either file."""
    return {re.sub(r"\w*span=Span\([^)]*\)", "", repr(c)) for c in clause_list}


def test_the_fixed_goal_program_is_driving_icr_with_classic_goals():
    assert clauses(FIXED.concepts) <= clauses(REACTIVE.concepts)
    assert clauses(FIXED.skills) <= clauses(REACTIVE.skills)
    # what is left out is exactly what the signal goal alone uses: its skills and their concepts
    left_out = {c.name for c in REACTIVE.skills} - {c.name for c in FIXED.skills}
    assert left_out == {"okay-to-go"}
    assert [str(g.head) for g in FIXED.goals] == ["(stopped-and-clear me ?ped)", "(clear me ?car)",
                                                 "(cruising-in-lane me ?line1 ?line2)"]
    assert all(g.classic and g.priority == 1 and not g.nominate for g in FIXED.goals)


def drive(program):
    run = Drive(program, open_world("cruiser", 1), record_world=False)
    braking_not_ahead = 0
    for _ in range(600):
        outcome = run.cycle()
        by_goal = {a["goal"] for a in outcome.record["actions"] if a["action"] == "*brake"}
        ahead = run.agent.query("(pedestrian-ahead me ?p)")
        if any(g.startswith("(stopped-and-clear me") for g in by_goal) and not ahead:
            braking_not_ahead += 1  # braking for a pedestrian that is not ahead
    return summary(run), braking_not_ahead


@pytest.fixture(scope="module")
def both():
    return drive(REACTIVE), drive(FIXED)


def test_the_reactive_agent_is_far_faster_in_cruiser(both):
    (reactive, _), (fixed, _) = both
    assert reactive["collisions"] == 0 and fixed["collisions"] == 0
    assert reactive["pedestrians-hit"] == 0 and fixed["pedestrians-hit"] == 0
    # at least twice as fast on average (a review measured about 8.0 against 2.9 m/s)
    assert reactive["average-speed"] > 2 * fixed["average-speed"]


def test_only_the_fixed_goal_car_brakes_for_pedestrians_that_are_not_ahead(both):
    # the reactive goal exists only for a pedestrian ahead, so it never brakes for another one;
    # the fixed goal is always there and brakes whenever a pedestrian is in sight at all
    (_, reactive_brakes), (_, fixed_brakes) = both
    assert reactive_brakes == 0
    assert fixed_brakes >= 50
