"""Standoffs that locked the city up on long runs (issue 13), each rebuilt as a small scenario.

The geometries are those of the two lock-ups found: the default city at cycle 39,888 (the agent
standing in the box of i-0-2, heading north, a left-turner waiting at the far stop line 2.4 m to
its left) and the busy 6x6 city at cycle 11,852 (the agent out of a wide right turn, standing in
the box facing a drone that waits at its stop line 8 m ahead).  Here they are moved to i-1-1 of a
3x3 city of all-way stops at (120, 120).  Expected outcomes follow from the rules in docs/sim.md
("Right of way and standoffs"), not from running the code.
"""

import math
from pathlib import Path

import pytest

import icarus
import sim
from icarus.drive import Drive
from sim.citymap import LEFT
from sim.world import PATIENCE

ROOT = Path(__file__).resolve().parents[2]


def _world(drone, agent_xy, agent_heading, cars=0):
    """A 3x3 city of stop signs, no pedestrians, one placed drone (turning left), the agent standing at
    agent_xy with compass heading agent_heading."""
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "stop", "traffic.cars": cars,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 20.0,
        "traffic.place": [drone]})
    w.traffic.turn[0] = LEFT
    w.agent.place(agent_xy[0], agent_xy[1], math.radians(90.0 - agent_heading), 0.0)
    return w


def _default_standoff(**kw):
    # a southbound left-turner waiting at the stop line of i-1-1's north arm; the agent in the box
    # 5.9 m north of the centre, 1 m east of the centre line, heading 357
    drone = {"street": "2nd-avenue", "block": 2, "direction": "south", "lane": 2, "offset": 99.2}
    return _world(drone, (121.0, 125.9), 357.0, **kw)


def _busy_standoff():
    # a northbound left-turner at the stop line of i-1-1's south arm; the agent in the box, in the
    # northbound half, heading 179: it faces the drone 7.9 m ahead
    drone = {"street": "2nd-avenue", "block": 1, "direction": "north", "lane": 2, "offset": 98.8}
    return _world(drone, (121.2, 113.7), 179.0)


def _crashes(w):
    return w.metrics()["collisions-involved"]


def test_a_drone_waits_for_the_agent_in_the_box_then_goes_round_it_once_it_is_parked():
    w = _default_standoff()
    tr = w.traffic
    w.step(int((PATIENCE - 5.0) / w.dt))             # the agent stands in the box: traffic
    assert w.ctx.kind == "int" and not tr.granted[0] and tr.path[0] == w.city.lane_id[w.city.seg_index["2nd-avenue-2"], 3, 2]
    w.step(int(20.0 / w.dt))                         # parked for PATIENCE s: an obstacle its turn clears
    assert w.city.path_kind[tr.path[0]] == 0 and w.city.path_dir[tr.path[0]] == 0    # turned: eastbound now
    assert _crashes(w) == 0


def test_a_drone_whose_movement_the_parked_agent_blocks_keeps_waiting():
    # the agent stands right on the left-turner's connector (the box centre): going would hit it
    w = _default_standoff()
    w.agent.place(120.0, 120.0, math.radians(90.0 - 0.0), 0.0)
    w.step(int((PATIENCE + 40.0) / w.dt))
    assert not w.traffic.granted[0] and w.city.path_kind[w.traffic.path[0]] == 0 and w.city.path_dir[w.traffic.path[0]] == 3
    assert _crashes(w) == 0


def test_drones_pass_a_parked_agent_in_their_lane():
    # the agent parked in lane 1 of oak-street-1 eastbound at 60 m; a drone behind it in the same lane
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 60.0,
        "traffic.place": [{"street": "oak-street", "block": 1, "direction": "east", "lane": 1,
                           "offset": 20.0, "turns": "straight"}]})
    seg = w.city.seg_index["oak-street-1"]
    lane1 = w.city.lane_id[seg, 0, 1]
    w.step(int(15.0 / w.dt))                         # not yet parked: it queues behind the agent
    assert w.traffic.path[0] == lane1 and w.traffic.s[0] < 60.0 - 4.5 and w.traffic.v[0] < 0.3
    w.step(int((PATIENCE + 15.0) / w.dt))
    assert w.traffic.x[0] > w.agent.cx + 5.0          # past it, by the other lane
    assert _crashes(w) == 0


@pytest.fixture(scope="module")
def driving():
    return icarus.load(ROOT / "programs" / "driving.icr")


def _drive_until_out(program, w, seconds):
    d = Drive(program, w, record_world=False)
    for _ in range(int(seconds / w.dt)):
        d.cycle()
        if w.ctx.kind != "int" and w.agent.v > 1.0:
            return True
    return False


def test_the_agent_drives_out_of_a_standoff_with_a_left_turner_beside_its_path(driving):
    w = _default_standoff()
    w.step(30)                                       # the drone has stopped at its line
    assert _drive_until_out(driving, w, PATIENCE - 5.0)   # before the drone would give up on it
    assert w.metrics()["collisions-caused"] == 0 and _crashes(w) == 0


def test_the_agent_creeps_out_of_a_standoff_facing_a_waiting_drone(driving):
    w = _busy_standoff()
    w.step(30)
    assert _drive_until_out(driving, w, PATIENCE - 5.0)
    assert w.metrics()["collisions-caused"] == 0 and _crashes(w) == 0


def test_the_agent_standing_over_the_centre_line_gets_back_to_its_side(driving):
    # standing in the westbound lane 2 of oak-street-1, heading east (lane 3 of 2), nothing ahead:
    # steering alone moves nothing at 0 m/s, so it must also roll
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 20.0})
    w.agent.place(40.0, 1.75, 0.0, 0.0)
    w.advance()
    assert w.percepts()[0][2]["lane"] == 3
    d = Drive(driving, w, record_world=False)
    for _ in range(200):
        d.cycle()
    me = w.percepts()[0][2]
    assert me["lane"] in (1, 2) and me["speed"] > 1.0 and w.metrics()["collisions-involved"] == 0
