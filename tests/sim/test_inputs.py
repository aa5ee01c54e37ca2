"""Hostile inputs to the simulator (issue 13, section 3): scenario files and actions get a clear
error naming the key or the action, never a traceback.  Each test's input is the issue's reproducer."""

import numpy as np
import pytest

import sim
from sim.config import MAX_DEPTH


def _load(tmp_path, name, data: bytes):
    p = tmp_path / name
    p.write_bytes(data)
    return sim.load_scenario(str(p))


def test_a_utf8_byte_order_mark_is_accepted_in_toml_and_json(tmp_path):
    assert _load(tmp_path, "a.toml", b"\xef\xbb\xbfseed = 3\n").config["seed"] == 3
    assert _load(tmp_path, "a.json", b'\xef\xbb\xbf{"seed": 4}').config["seed"] == 4


def test_non_utf8_bytes_name_the_line_and_byte(tmp_path):
    # byte 20: 9 bytes of "seed = 3\\n", then 11 of "name = \"caf"
    with pytest.raises(sim.ScenarioError, match=r"not UTF-8 text \(line 2, byte 20 is 0xe9\)"):
        _load(tmp_path, "a.toml", b'seed = 3\nname = "caf\xe9"\n')


@pytest.mark.parametrize("name,text", [
    ("deep.toml", "name = " + "[" * 5000 + "]" * 5000),
    ("deep.json", '{"name": ' + "[" * 5000 + "]" * 5000 + "}"),
    ("table.toml", "name = " + "{a = " * 5000 + "1" + "}" * 5000),
    ("dotted.toml", "[events.set]\n" + "a." * 5000 + "b = 1"),          # tomllib builds these without recursion
    ("shallow.toml", "name = " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1)),
])
def test_nesting_5000_deep_is_a_scenario_error(tmp_path, name, text):
    with pytest.raises(sim.ScenarioError, match=rf"nested more than {MAX_DEPTH} levels deep"):
        _load(tmp_path, name, text.encode())


def test_values_nested_within_the_limit_are_shown_briefly():
    with pytest.raises(sim.ScenarioError, match=r"^name must be a string, got \[\[\[\[\.\.\.\]\]\]\]$"):
        sim.load_scenario({"name": [[[[[[1]]]]]]})


@pytest.mark.parametrize("name,text,message", [
    ("a.toml", "[traffic]\ncars = 1" + "1" * 5000, r"^traffic\.cars must be an integer in 0\.\.20000, got an integer of 5001 digits$"),
    ("a.json", '{"traffic": {"cars": 1' + "1" * 5000 + "}}", r"^traffic\.cars must be an integer in 0\.\.20000, got an integer of 5001 digits$"),
    ("b.toml", "seed = -" + "7" * 4400, r"^seed must be an integer in 0\.\.9223372036854775807, got an integer of 4400 digits$"),
    ("c.toml", '[[events]]\nat = 1.0\nset = { "agent.level" = 1' + "0" * 5000 + " }",
     r"^events\[0\]\.set\.agent\.level must be a number in .*, got an integer of 5001 digits$"),
    ("d.toml", "[[pedestrians.place]]\nblock = [1, " + "7" * 5000 + "]",
     r"^pedestrians\.place\[0\]\.block must be a pair of integers \[column, row\], got \[1, an integer of 5000 digits\]$"),
    ("e.toml", "[city]\nh_streets = " + "9" * 300, r"^city\.h_streets must be an integer in 2\.\.60, got an integer of 300 digits$"),
])
def test_integers_over_4300_digits_name_the_key_and_the_allowed_values(tmp_path, name, text, message):
    with pytest.raises(sim.ScenarioError, match=message):
        _load(tmp_path, name, text.encode())


def test_a_string_of_many_digits_is_still_a_string(tmp_path):
    assert _load(tmp_path, "a.toml", ('name = "' + "1" * 5000 + '"').encode()).config["name"] == "1" * 5000


def test_placement_overlapping_the_agent_or_another_drone_is_a_scenario_error():
    base = {"traffic.cars": 0, "agent.street": "elm-street", "agent.block": 1, "agent.offset": 20.0}
    on = {"street": "elm-street", "block": 1, "direction": "east", "lane": 1}
    with pytest.raises(sim.ScenarioError, match=r"^traffic\.place\[0\] overlaps the agent's car"):
        sim.load_scenario("default", overrides={**base, "traffic.place": [dict(on, offset=20.0)]})
    with pytest.raises(sim.ScenarioError, match=r"^traffic\.place\[1\] overlaps traffic\.place\[0\]"):
        sim.load_scenario("default", overrides={**base, "traffic.place": [dict(on, offset=60.0), dict(on, offset=63.0)]})
    # bodies are 4.5 m long: 5 m apart along the lane, or side by side in two lanes, do not touch
    w = sim.load_scenario("default", overrides={**base, "traffic.place": [dict(on, offset=25.0), dict(on, lane=2, offset=20.0)]})
    w.step(1)
    assert w.metrics()["collisions-involved"] == 0


def test_random_placement_keeps_12_m_between_cars_on_a_lane():
    # the city has room (a 10x10 city holds thousands): every car's key lane*BIG + s is at least
    # 12 m from every other's, as the quadratic placement guaranteed
    from sim.traffic import BIG
    w = sim.load_scenario("default", overrides={"traffic.cars": 2000, "pedestrians.count": 0,
                                                "city.h_streets": 10, "city.v_streets": 10})
    keys = np.sort(w.traffic.path * BIG + w.traffic.s)
    assert np.diff(keys).min() >= 12.0


# -- execute --------------------------------------------------------------------------------------

def test_execute_accepts_finite_numpy_scalars_and_lists():
    w = sim.load_scenario("default")
    w.execute("*gas", (np.float32(40.0),)); assert w.agent.throttle == 40.0
    w.execute("*brake", (np.int64(30),)); assert w.agent.brake == 30.0
    w.execute("*steer", [np.float64(-12.5)]); assert w.agent.wheel_target == -12.5


@pytest.mark.parametrize("name,args,message", [
    ("*gas", (float("inf"),), r"^\*gas needs a finite number, got inf$"),
    ("*gas", (float("nan"),), r"^\*gas needs a finite number, got nan$"),
    ("*gas", (np.float64("nan"),), r"^\*gas needs a finite number, got np\.float64\(nan\)$"),
    ("*gas", ("fast",), r"^\*gas needs a finite number, got 'fast'$"),
    ("*gas", (10 ** 400,), r"^\*gas needs a finite number, got an integer of 401 digits \(too large\)$"),
    ("*gas", (True,), r"^\*gas needs a finite number, got True$"),
    ("*gas", (np.True_,), r"^\*gas needs a finite number, got np\.True_$"),
    ("*gas", 40, r"^\*gas: the arguments must be a tuple \(or list\), got int 40$"),
    ("*gas", "40", r"^\*gas: the arguments must be a tuple \(or list\), got str '40'$"),
    ("*gas", (), r"^\*gas takes 1 argument\(s\), got 0: \(\)$"),
    ("*fly", (), r"^unknown action '\*fly'; known actions: \*gas, \*brake, \*cruise, \*steer, \*straighten$"),
])
def test_execute_rejects_bad_actions_with_an_action_error(name, args, message):
    w = sim.load_scenario("default")
    with pytest.raises(sim.ActionError, match=message):
        w.execute(name, args)
    assert issubclass(sim.ActionError, ValueError)
