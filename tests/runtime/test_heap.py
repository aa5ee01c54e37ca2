"""The settled heap: a run's setup kept out of the garbage collector's passes while the run lasts."""

from __future__ import annotations

import gc
import weakref
from pathlib import Path

import pytest
from click.testing import CliRunner

import icarus
from icarus.cli import cli
from icarus import settled_heap

from .envs import ScriptedEnv

DRIVING = str(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")


@pytest.fixture(autouse=True)
def nothing_frozen():
    assert gc.get_freeze_count() == 0, "a test before this one left objects frozen"
    yield
    if gc.get_freeze_count():
        gc.unfreeze()
        pytest.fail("the test left objects frozen")


class _Cycle:
    """Garbage the collector alone can free: an object in a reference cycle with itself."""

    def __init__(self) -> None:
        self.me = self


def _cyclic_garbage() -> weakref.ref:
    return weakref.ref(_Cycle())


def test_the_objects_of_the_setup_are_frozen_for_the_scope_and_let_go_after_it():
    before = len(gc.get_objects())
    with settled_heap():
        assert gc.get_freeze_count() >= before - 50   # (a few objects come and go on the way in)
        assert len(gc.get_objects()) < 50
    assert gc.get_freeze_count() == 0
    assert len(gc.get_objects()) >= before - 50


def test_cyclic_garbage_of_the_setup_waits_for_the_end_of_the_scope_then_is_collected():
    gc.collect()
    gone = _cyclic_garbage()
    assert gone() is not None   # unreachable, but only the collector can free it
    with settled_heap():
        gc.collect()
        assert gone() is not None, "the collector reached a frozen object"
        during = _cyclic_garbage()   # garbage made inside the scope is collected as usual
        gc.collect()
        assert during() is None
    gc.collect()
    assert gone() is None


def test_nested_and_overlapping_scopes_keep_the_heap_frozen_until_the_last_ends():
    outer, inner = settled_heap(), settled_heap()
    outer.__enter__()
    frozen = gc.get_freeze_count()
    inner.__enter__()
    assert gc.get_freeze_count() == frozen   # one freeze for both
    outer.__exit__(None, None, None)         # the first to end is not the last (two runs in two threads)
    assert gc.get_freeze_count() == frozen
    inner.__exit__(None, None, None)
    assert gc.get_freeze_count() == 0


def test_a_run_that_raises_still_lets_the_heap_go():
    with pytest.raises(ZeroDivisionError):
        with settled_heap():
            1 / 0
    assert gc.get_freeze_count() == 0


def test_a_process_that_froze_its_own_objects_keeps_its_policy():
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with settled_heap():
            assert gc.get_freeze_count() == frozen   # nothing more frozen
        assert gc.get_freeze_count() == frozen       # and the process's own freeze not lifted
    finally:
        gc.unfreeze()


PROGRAM = """
(create-concepts ((moving ?me) :percepts ((self ?me speed ?s)) :tests ((> ?s 0))))
(create-skills ((moving ?me) :percepts ((self ?me speed ?s)) :actions ((*gas 1))))
(goals ((moving me) :priority 1))
"""


def test_agent_run_runs_its_cycles_settled_and_gives_the_records_stepping_gives():
    seen = []

    def script(cycle):
        seen.append(gc.get_freeze_count() > 0)
        return [("self", "me", {"speed": 0 if cycle < 2 else 3})]

    ran = icarus.Agent(icarus.loads(PROGRAM), ScriptedEnv(script, {"*gas": ("pedals",)})).run(max_cycles=4)
    assert seen and all(seen)
    assert gc.get_freeze_count() == 0
    seen.clear()
    agent = icarus.Agent(icarus.loads(PROGRAM), ScriptedEnv(script, {"*gas": ("pedals",)}))
    stepped = [agent.step() for _ in range(4)]
    assert not any(seen)
    assert [r.to_json() for r in ran] == [r.to_json() for r in stepped]


def test_icarus_run_a_sweep_and_the_repl_run_their_cycles_settled(monkeypatch, tmp_path):
    import icarus.runtime.agent as agent_module
    seen = []
    step = agent_module.Agent.step

    def watched(self):
        seen.append(gc.get_freeze_count() > 0)
        return step(self)
    monkeypatch.setattr(agent_module.Agent, "step", watched)
    result = CliRunner().invoke(cli, ["run", DRIVING, "--cycles", "3", "--quiet"])
    assert result.exit_code == 0, result.output
    assert seen == [True] * 3 and gc.get_freeze_count() == 0

    from icarus.experiments import Grid, parse_seeds, sweep
    seen.clear()
    rows = sweep(Grid(DRIVING, "default", [], parse_seeds("0"), 2), tmp_path / "sweep", jobs=1).rows
    assert rows[0]["error"] is None
    assert seen == [True] * 2 and gc.get_freeze_count() == 0

    from icarus.cli.repl import _factories
    from icarus.inspect.session import Session
    seen.clear()
    session = Session(_factories(DRIVING, "default", 1))
    assert "ran 2 cycles" in session.handle(":step 2")
    assert "believed" in session.handle(":run until (line-on-left me ?line)")
    assert seen == [True] * 3 and gc.get_freeze_count() == 0
