"""Clause order never matters: shuffling the conditions of every clause (percepts, relations and
tests of concepts; skill and goal conditions too) changes neither the beliefs, nor their degrees,
nor their order, nor what an agent does.

The programs: every shipped program (programs/**/*.icr, the classic ones in their worlds) and the
benchmark programs (benchmarks/programs/*.icr, classic-style Blocks World and Tower of Hanoi). The expected
values are the unshuffled program's own results, so what is checked is independence of the
written order, whatever the planner chooses; a few independent counts pin that the results are
not trivially empty.
"""

from __future__ import annotations

import json
import random
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import icarus
from icarus.lang.ir import shuffle_conditions
from icarus.worlds import make_world

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
from inference import classic_blocks_percepts, hanoi_percepts  # noqa: E402

SHIPPED = sorted((ROOT / "programs").glob("**/*.icr"))
BENCH = sorted((ROOT / "benchmarks" / "programs").glob("*.icr"))


def beliefs(program, percepts):
    return [(b.literal, b.degree) for b in icarus.infer(program, percepts)]


def test_every_program_is_covered():
    names = {p.name for p in SHIPPED + BENCH}
    assert {"driving.icr", "blocks.icr", "subtraction.icr", "blocks-classic.icr", "hanoi-classic.icr"} <= names


@settings(max_examples=12, deadline=None)
@given(st.integers(min_value=1, max_value=40), st.integers(min_value=0, max_value=10_000))
def test_classic_blocks_beliefs_do_not_depend_on_clause_order(n, seed):
    program = icarus.load(ROOT / "benchmarks" / "programs" / "blocks-classic.icr")
    percepts = classic_blocks_percepts(n)
    expected = beliefs(program, percepts)
    # towers of four: n - ceil(n / 4) on-pairs, one clear block per tower (hand empty)
    assert sum(lit[0] == "on" for lit, _ in expected) == n - (n + 3) // 4
    assert sum(lit[0] == "clear" for lit, _ in expected) == (n + 3) // 4
    assert beliefs(shuffle_conditions(program, random.Random(seed)), percepts) == expected


@settings(max_examples=10, deadline=None)
@given(st.integers(min_value=1, max_value=12), st.integers(min_value=0, max_value=10_000))
def test_classic_hanoi_beliefs_do_not_depend_on_clause_order(n, seed):
    program = icarus.load(ROOT / "benchmarks" / "programs" / "hanoi-classic.icr")
    percepts = hanoi_percepts(n)
    expected = beliefs(program, percepts)
    assert sum(lit[0] == "smaller-than" for lit, _ in expected) == n * (n - 1) // 2  # every pair once
    assert sum(lit[0] == "on-peg" for lit, _ in expected) == n
    assert beliefs(shuffle_conditions(program, random.Random(seed)), percepts) == expected


def _driving_percepts(cycles: int) -> list[list]:
    import sim
    from icarus.drive import Drive
    drive = Drive(icarus.load(ROOT / "programs" / "driving.icr"), sim.load_scenario("default"), record_world=False)
    out = []
    for _ in range(cycles):
        drive.cycle()
        out.append(drive.agent.percepts)
    return out


@pytest.mark.parametrize("seed", range(4))
def test_driving_beliefs_and_degrees_do_not_depend_on_clause_order(seed):
    program = icarus.load(ROOT / "programs" / "driving.icr")
    shuffled = shuffle_conditions(program, random.Random(seed))
    assert shuffled != program  # the shuffle changed something
    graded = 0
    for percepts in _driving_percepts(40)[::4]:
        expected = beliefs(program, percepts)
        graded += sum(0.0 < d < 1.0 for _, d in expected)
        assert beliefs(shuffled, percepts) == expected
    assert graded > 0  # some degrees are graded, so their combination order is exercised


@pytest.mark.parametrize("seed", range(3))
def test_an_agent_does_the_same_whatever_the_clause_order(seed):
    """The blocks and subtraction programs driven to their goals: identical cycle records."""
    for path, make in ((ROOT / "programs" / "blocks.icr", lambda: make_world("blocks", "b,a/c")),
                       (ROOT / "programs" / "subtraction.icr", lambda: make_world("subtraction", "432-187"))):
        program = icarus.load(path)
        runs = []
        for variant in (program, shuffle_conditions(program, random.Random(seed))):
            agent = icarus.Agent(variant, make(), record_beliefs=True)
            runs.append([json.dumps(r.as_dict(), sort_keys=True) for r in agent.run(max_cycles=30)])
        assert runs[0] == runs[1]
        assert any(json.loads(line)["actions"] for line in runs[0])  # the agent did something


def test_the_driving_agent_does_the_same_whatever_the_clause_order():
    import sim
    from icarus.drive import Drive
    program = icarus.load(ROOT / "programs" / "driving.icr")
    traces = []
    for variant in (program, shuffle_conditions(program, random.Random(7))):
        drive = Drive(variant, sim.load_scenario("default"), record_world=False, record_beliefs=True)
        traces.append([json.dumps(drive.cycle().record, sort_keys=True) for _ in range(60)])
    assert traces[0] == traces[1]


CLASSIC = sorted((ROOT / "programs" / "classic").glob("*.icr"))


@pytest.mark.parametrize("path", CLASSIC, ids=lambda p: p.name)
def test_classic_programs_do_the_same_whatever_the_clause_order(path):
    """Each programs/classic/ program in its own world (icarus.worlds): the cycle records of the
    program and of a shuffled copy are identical, beliefs included."""
    from icarus.worlds import make_world
    program = icarus.load(path)
    runs = []
    for variant in (program, shuffle_conditions(program, random.Random(path.name))):
        agent = icarus.Agent(variant, make_world(path.stem), record_beliefs=True)
        runs.append([json.dumps(r.as_dict(), sort_keys=True) for r in agent.run(max_cycles=12)])
    assert runs[0] == runs[1]
    assert any(json.loads(line)["beliefs"] for line in runs[0])
