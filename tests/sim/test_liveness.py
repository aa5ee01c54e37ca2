"""Standoffs that locked the city up on long runs (issue 13), each rebuilt as a small scenario.

The geometries are those of the two lock-ups found: the default city at cycle 39,888 (the agent
standing in the box of i-0-2, heading north, a left-turner waiting at the far stop line 2.4 m to
its left) and the busy 6x6 city at cycle 11,852 (the agent out of a wide right turn, standing in
the box facing a drone that waits at its stop line 8 m ahead).  Here they are moved to i-1-1 of a
3x3 city of all-way stops at (120, 120).  Expected outcomes follow from the rules in docs/sim.md
("Right of way and standoffs"), not from running the code.
"""

import math
import sys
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


# ---------------------------------------------------------------------------------------------
# First come, first served at all-way stops (issue 13: in the busy 6x6 city, seed 5, the agent
# stood at the stop line of stop-5-0-southbound from cycle 2,268 on for good: it yielded to every
# car at another line, and drones kept arriving there).  The rules (docs/sim.md, "Right of way and
# standoffs"): a drone that stops at its line after the agent's car has stopped at its own waits
# for it while the agent is not parked; the agent's `waiting` percept and each car's `waiting`
# say how long each has stood at its line; driving.icr yields only to cars that waited as long.

def _stop_city(drones, agent_offset=20.0, signal="stop"):
    """A 3x3 city of all-way stops (or, signal "none", without controls), no pedestrians; the agent
    on oak-street-1 eastbound, heading for i-1-0, its stop line 83 m ahead at offset 20."""
    return sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": signal, "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": agent_offset,
        "traffic.place": drones})


def _southbound(offset):
    # on 2nd-avenue-1 going south, towards i-1-0 (its stop line at offset ~99)
    return {"street": "2nd-avenue", "block": 1, "direction": "south", "lane": 1, "offset": offset,
            "turns": "straight"}


def _stand_at_line(w):
    """The agent's car standing 3 m before i-1-0's west stop line."""
    w.agent.place(w.agent.cx + w.ctx.stop_dist - 3.0, w.agent.cy, w.agent.theta, 0.0)


def _entered_box(w, i):
    return w.city.path_kind[w.traffic.path[i]] != 0


def _time_entering(w, i, seconds):
    for _ in range(int(seconds / w.dt)):
        w.advance()
        if _entered_box(w, i):
            return w.t
    return None


@pytest.mark.parametrize("signal", ["stop", "none"])
def test_a_drone_that_stops_after_the_agent_waits_for_it_until_the_agent_has_let_its_turn_pass(signal):
    # at an uncontrolled intersection too (busy city, seed 1: the agent stood 317 s at the corner
    # i-5-0 while a stream of drones turned through it)
    alone = _stop_city([_southbound(60.0)], agent_offset=5.0, signal=signal)     # the agent far from i-1-0
    assert _time_entering(alone, 0, 30.0) < PATIENCE                # it (stops, then) crosses
    w = _stop_city([_southbound(60.0)], signal=signal)
    _stand_at_line(w)                                            # the agent stands there from t = 0
    w.step(int((PATIENCE - 0.5) / w.dt))
    assert w.traffic.v[0] < 0.3 and not w.traffic.granted[0] and not _entered_box(w, 0)
    assert w.traffic.stopped_at[0] > w.stop_wait[1] == 0.0      # it stopped second
    # the agent never goes: after PATIENCE s with the turn its own it goes to the back of the queue
    assert _time_entering(w, 0, 10.0) is not None
    assert _crashes(w) == 0


def test_a_drone_that_stopped_first_goes_first_while_the_agent_waits():
    alone = _stop_city([_southbound(60.0)], agent_offset=5.0)
    t_alone = _time_entering(alone, 0, 30.0)
    w = _stop_city([_southbound(60.0)])
    while not w.traffic.stopped_ok[0]:
        w.advance()
    w.step(5)
    _stand_at_line(w)                                            # the agent arrives 0.5 s later
    w.advance()
    assert w.stop_wait is not None and w.stop_wait[1] > w.traffic.stopped_at[0]
    assert not w.traffic.first_at_stop(w.ctx.next_int, w.stop_wait[1])
    assert _time_entering(w, 0, 30.0) == pytest.approx(t_alone)   # as if the agent were not there
    assert not w.traffic.first_at_stop(w.ctx.next_int, w.stop_wait[1])   # in the box: still its turn
    while _entered_box(w, 0):
        w.advance()
    assert w.traffic.first_at_stop(w.ctx.next_int, w.stop_wait[1])   # through: the agent's turn


def test_waiting_percepts_say_how_long_each_car_has_stood_at_its_line():
    w = _stop_city([_southbound(60.0)])
    _stand_at_line(w)
    w.step(int(15.0 / w.dt))
    me = w.percepts()[0][2]
    car = next(p[2] for p in w.percepts() if p[0] == "car")
    assert me["waiting"] == pytest.approx(w.t - w.stop_wait[1]) and me["waiting"] > 14.0
    assert car["waiting"] == pytest.approx(w.t - w.traffic.stopped_at[0]) and 0.0 < car["waiting"] < me["waiting"]
    moving = _stop_city([_southbound(10.0)], agent_offset=5.0)
    moving.step(20)
    assert all(p[2]["waiting"] == 0.0 for p in moving.percepts() if p[0] in ("self", "car"))


def test_the_agent_goes_before_drones_that_stopped_after_it(driving):
    # three drones coming south on 2nd-avenue-1; the agent stops at its line first (at 13.6 s,
    # the first drone at 14.1 s): it crosses first, the drones after it.  Before the rule it
    # yielded to all three and crossed last.
    w = _stop_city([_southbound(o) for o in (40.0, 25.0, 10.0)])
    d = Drive(driving, w, record_world=False)
    agent_stop = agent_in = None
    drone_stop, drone_in = {}, {}
    for _ in range(int(40.0 / w.dt)):
        d.cycle()
        if w.stop_wait and agent_stop is None:
            agent_stop = w.stop_wait[1]
        if w.ctx.kind == "int" and agent_in is None:
            agent_in = w.t
        for i in range(3):
            if w.traffic.stopped_ok[i] and i not in drone_stop:
                drone_stop[i] = w.traffic.stopped_at[i]
            if _entered_box(w, i) and i not in drone_in:
                drone_in[i] = w.t
    assert agent_stop is not None and agent_in is not None and len(drone_in) == 3
    later = [i for i in drone_stop if drone_stop[i] > agent_stop]
    assert later and all(agent_in < drone_in[i] for i in later)
    assert _crashes(w) == 0


def test_the_busy_city_no_longer_keeps_the_agent_at_a_stop_sign(driving):
    # the reproducer: busy 6x6 city, seed 5: before first come, first served the agent stood at
    # stop-5-0-southbound from cycle 3,383 on for good (61.7 s by cycle 4,000, 111.7 s by 4,500)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import liveness
    finally:
        sys.path.pop(0)
    w = sim.load_scenario("default", overrides={**liveness.CITIES["busy"], "seed": 5})
    d = Drive(driving, w, record_world=False)
    st = liveness.Stretches(w.dt)
    for _ in range(4500):
        st.observe(w, d.cycle().cycle)
    assert st.agent_best * w.dt < 60.0


def test_at_a_corner_the_agent_turns_from_the_left_lane_before_a_drone_that_stopped_beside_it_later(driving):
    # the second lock-up of the busy city (seed 5, from cycle 11,972): at the city's corner i-0-5 the
    # agent stood at the line in the left lane, where the street ends and it must turn right; a drone
    # stopped beside it in the right lane after it.  The drone waited for the agent (it stopped
    # first), the agent for the drone (a car beside it blocked the turn), for good.  Rebuilt at
    # the corner i-0-2 of a 3x3 city: the agent turns first, onto pine-street-1, then the drone.
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "stop", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 20.0,
        "traffic.place": [{"street": "1st-avenue", "block": 2, "direction": "north", "lane": 1, "offset": 94.0}]})
    w.agent.place(1.75, 240.0 - 10.2, math.pi / 2, 0.0)    # lane 2 of 2, northbound, 0.2 m from the line
    d = Drive(driving, w, record_world=False)
    agent_in = drone_in = onto = None
    for _ in range(int(30.0 / w.dt)):
        d.cycle()
        if agent_in is None and w.ctx.kind == "int":
            agent_in = w.t
        if agent_in is not None and onto is None and w.ctx.kind == "seg":
            onto = w.city.seg_names[w.ctx.where]
        if drone_in is None and _entered_box(w, 0):
            drone_in = w.t
    assert agent_in is not None and drone_in is not None and agent_in < drone_in
    assert onto == "pine-street-1" and _crashes(w) == 0


def test_the_agent_that_rolled_into_a_corner_box_before_turning_turns_there(driving):
    # busy city, seed 1, cycle ~5,760: at the corner i-0-5 the agent had rolled over its line into
    # the box before its turn began (it braked there for a crossing car); in the box only the
    # "straight on" clause applied, and it drove north off the end of the street, out of the city
    # (its goal then an impasse for good).  Rebuilt at the corner i-0-2: standing in the box in
    # the northbound right lane, it turns right onto pine-street-1 (the corner has no other arm).
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "stop", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 20.0})
    w.agent.place(5.25, 240.0 - 1.0, math.pi / 2, 0.0)
    w.advance()
    assert w.ctx.kind == "int" and w.city.int_names[w.ctx.where] == "i-0-2"
    d = Drive(driving, w, record_world=False)
    onto = None
    for _ in range(int(20.0 / w.dt)):
        d.cycle()
        if onto is None and w.ctx.kind != "int":
            onto = w.city.seg_names[w.ctx.where] if w.ctx.kind == "seg" else w.ctx.kind
    assert onto == "pine-street-1" and _crashes(w) == 0


def test_the_agent_keeps_its_lane_while_it_keeps_pace_behind_a_slower_car(driving):
    # default city, seed 3, cycles 53,176-53,214: keeping pace behind car10 (the `clear` goal's
    # brake) held the pedals, so the cruising path -- the one that steers -- did not run; the
    # wheel, left a little to the right, took the car off the road into a pedestrian and a
    # building, where it stood for good.  Rebuilt on a one-lane street: a car ahead at 6 m/s, and
    # the wheel turned 6 degrees right the moment keeping pace begins.  Without lane keeping in
    # that skill the car drifts over a metre off the lane centre within 2.5 s (measured: 1.03 m).
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "city.lanes": 1,
        "traffic.cars": 0, "traffic.speed": 6.0, "traffic.speed_spread": 0.0, "pedestrians.count": 0,
        "agent.street": "oak-street", "agent.block": 1, "agent.offset": 5.0,
        "traffic.place": [{"street": "oak-street", "block": 1, "direction": "east", "lane": 1,
                           "offset": 35.0, "turns": "straight"}]})
    d = Drive(driving, w, record_world=False)
    kicked, worst = None, 0.0
    for i in range(150):
        record = d.cycle().record
        pacing = any(p["skills"][-1].startswith("(keeping-pace") and p["executed"] for p in record["paths"])
        if pacing and kicked is None:
            w.agent.wheel = w.agent.wheel_target = -6.0
            kicked = i
        offset = w.percepts()[0][2]["lane-offset"]
        if kicked is not None and offset is not None:
            worst = max(worst, abs(offset))
    assert kicked is not None and worst < 0.3 and _crashes(w) == 0


def _stranded(tow=None, drone=False):
    # a 3x3 city with nothing else in it (but one drone, if asked: on pine-street, far away); the
    # agent's car standing in the middle of block (0, 0), 40 m north of oak-street's centre line,
    # off the road
    over = {"city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 0, "pedestrians.count": 0}
    if tow is not None:
        over["agent.tow"] = tow
    if drone:
        over["traffic.place"] = [{"street": "pine-street", "block": 2, "direction": "east", "lane": 1, "offset": 20.0}]
    w = sim.load_scenario("default", overrides=over)
    w.agent.place(60.0, 40.0, 0.0, 0.0)
    w.advance()
    assert w.ctx.kind == "off"
    return w


def test_a_car_stranded_off_the_road_is_towed_to_the_nearest_lane_after_agent_tow_seconds():
    w = _stranded()
    w.step(299)                              # 30 s off the road at the 301st tick, not before
    assert w.ctx.kind == "off" and w.metrics()["tows"] == 0
    w.advance()
    # nearest lane to (60, 40): oak-street-1 westbound lane 1, whose centre is 1.5 lane widths
    # (1.5 x 3.5 m) north of the centre line; heading west (180 deg counter-clockwise from east)
    assert w.ctx.kind == "seg" and w.city.seg_names[w.ctx.where] == "oak-street-1" and w.ctx.lane == 1
    assert (w.agent.cx, w.agent.cy, round(math.degrees(w.agent.theta))) == (60.0, 5.25, 180)
    assert w.agent.v == 0.0 and w.metrics()["tows"] == 1
    assert [e["kind"] for e in w.events()] == ["tow"] and "oak-street-1, lane 1 heading west" in w.events()[0]["text"]


def test_the_tow_skips_a_spot_a_drone_is_on():
    w = _stranded(drone=True)
    w.step(299)
    tr, city = w.traffic, w.city
    # the drone moved (by hand) onto the spot the tow would take: westbound lane 1 at x = 60,
    # 53 m down a lane that starts at x = 113 (the box's half width, 7 m, short of the avenue)
    tr.path[0], tr.s[0], tr.v[0] = city.lane_id[city.seg_index["oak-street-1"], 2, 1], 53.0, 0.0
    tr.update_pose()
    w.advance()
    # the next nearest: westbound lane 2, half a lane width north of the centre line
    assert w.ctx.lane == 2 and (w.agent.cx, w.agent.cy) == (60.0, 1.75)


def test_agent_tow_0_leaves_the_car_where_it_is():
    w = _stranded(tow=0)
    w.step(int(120.0 / w.dt))
    assert w.ctx.kind == "off" and w.metrics()["tows"] == 0


def test_the_agent_drives_on_after_being_towed(driving):
    w = _stranded()
    d = Drive(driving, w, record_world=False)
    for _ in range(301 + int(60.0 / w.dt)):
        d.cycle()
    assert w.metrics()["tows"] == 1 and w.ctx.kind != "off"
    assert w.metrics()["distance"] > 100.0 and _crashes(w) == 0


# ---------------------------------------------------------------------------------------------
# Busy city, seed 1, cycle ~10,000: at the uncontrolled corner i-5-0 a stream of eastbound cars
# turning left kept the box busy (each following the one in it), so the southbound queue waited
# 370 s at its line and grew back into the box of i-5-1 behind it, where the agent then stood.
# The rules (docs/sim.md, "Right of way and standoffs"): once a drone that has stopped at its line
# is refused, no drone is granted there after it that tick; a drone is granted only when its out
# lane has room for it.

def _uncontrolled_stream(waiter_offset):
    """A 3x3 city without controls: eight eastbound drones on elm-street-1, 10 m apart at 8 m/s,
    going straight through i-1-1, and one southbound on 2nd-avenue-2 (the last drone) starting
    waiter_offset m down its lane; the agent standing far away, on oak-street-1."""
    stream = [{"street": "elm-street", "block": 1, "direction": "east", "lane": 1, "offset": 85.0 - 10.0 * k,
               "speed": 8.0, "set_speed": 8.0, "turns": "straight", "lane_changes": False} for k in range(8)]
    waiter = {"street": "2nd-avenue", "block": 2, "direction": "south", "lane": 1, "offset": waiter_offset,
              "turns": "straight", "lane_changes": False}
    return sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1, "agent.offset": 5.0,
        "traffic.place": stream + [waiter]})


def test_a_steady_stream_through_an_uncontrolled_box_does_not_starve_a_car_stopped_at_another_line():
    w = _uncontrolled_stream(60.0)
    order = []
    for _ in range(int(60.0 / w.dt)):
        w.advance()
        order += [i for i in range(9) if i not in order and _entered_box(w, i)]
    assert sorted(order) == list(range(9)) and _crashes(w) == 0
    # it arrives while the stream flows (the first four cars are through or in the box when it has
    # stopped) and goes after the car in the box, before the rest of the stream -- under the old
    # rule it went last, after all eight
    assert 2 <= order.index(8) <= 5


def test_a_drone_waits_at_its_line_while_its_out_lane_is_full_to_the_box():
    # elm-street-2 eastbound lane 1: the agent's car standing at 12 m, a drone stopped behind it at
    # 5 m (its rear 2.75 m from the lane's start: no room for a car); a drone on elm-street-1 heading
    # straight on through i-1-1 into that lane
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "elm-street", "agent.block": 2, "agent.offset": 12.0,
        "traffic.place": [{"street": "elm-street", "block": 2, "direction": "east", "lane": 1, "offset": 5.0,
                           "turns": "straight", "lane_changes": False},
                          {"street": "elm-street", "block": 1, "direction": "east", "lane": 1, "offset": 60.0,
                           "turns": "straight", "lane_changes": False}]})
    tr = w.traffic
    w.step(int(15.0 / w.dt))                          # not yet PATIENCE s: the agent is traffic
    assert not tr.granted[1] and not _entered_box(w, 1) and tr.v[1] < 0.3
    assert w.city.stop_s - tr.s[1] - 2.25 < 4.0       # at its line, not in the box
    w.agent.place(w.agent.cx + 60.0, w.agent.cy, w.agent.theta, 10.0)   # the agent moves on
    assert _time_entering(w, 1, 15.0) is not None and _crashes(w) == 0


def test_a_granted_drone_stuck_behind_one_that_is_not_loses_its_grant_and_does_not_hold_the_box():
    # busy city, seed 2, cycle ~10,500: a violator granted 28 m before the all-way stop i-4-0, a
    # car changed lanes in front of it; counted as in the box while it waited behind that car, it
    # kept every other way waiting, and they (having stopped first) kept its leader waiting
    w = _stop_city([{"street": "elm-street", "block": 2, "direction": "west", "lane": 1, "offset": 98.0,
                     "turns": "straight", "lane_changes": False},                          # 0: at i-1-1's east line
                    {"street": "2nd-avenue", "block": 2, "direction": "south", "lane": 1, "offset": 98.0,
                     "turns": "straight", "lane_changes": False},                          # 1: at its north line
                    {"street": "2nd-avenue", "block": 2, "direction": "south", "lane": 1, "offset": 88.0,
                     "turns": "straight", "lane_changes": False}], agent_offset=5.0)     # 2: behind 1
    w.step(5)
    assert w.traffic.stopped_ok[:2].all()
    w.traffic.granted[2] = True                       # as if granted before 1 got in front of it
    w.advance()
    assert not w.traffic.granted[2]
    assert _time_entering(w, 0, 10.0) is not None and _crashes(w) == 0


@pytest.mark.parametrize("illegal", [1.0, 0.0])
def test_a_violator_going_into_an_uncontrolled_box_the_agent_is_in_fails_to_yield(illegal):
    # default city, seed 3, cycle 68,357: an oncoming violator turned left across the agent, who
    # was in the box of the uncontrolled i-0-1 going straight on; the crash was charged to the agent
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0,
        "traffic.illegal": illegal, "pedestrians.count": 0, "agent.street": "oak-street", "agent.block": 1,
        "traffic.place": [{"street": "elm-street", "block": 1, "direction": "east", "lane": 1, "offset": 80.0,
                           "speed": 8.0, "turns": "straight", "lane_changes": False}]})
    w.agent.place(123.5, 117.0, math.pi / 2, 0.0)           # in i-1-1's box, heading north, standing
    w.advance()
    assert w.ctx.kind == "int"
    kinds = []
    for _ in range(int(6.0 / w.dt)):
        w.advance()
        kinds += [e["kind"] for e in w.events()]
    if illegal:
        assert "car-failed-to-yield" in kinds and w.traffic.broke_rule[0]
    else:      # it waits for the box: nothing failed
        assert "car-failed-to-yield" not in kinds and not _entered_box(w, 0) and not w.traffic.broke_rule[0]


def test_a_car_stopped_just_out_of_a_turn_and_off_its_lane_drives_on(driving):
    # busy city, seed 5, cycle 73,197: stopped just out of the turn at the corner i-0-0, 40 degrees
    # off its new lane, the agent's turn path steered at full lock and gave no gas: a standing car's
    # wheel turns nothing, so it stood there for good (the drones queued behind it, 2,600 s).
    # Rebuilt: turning right from oak-street-1 onto 1st-avenue-1, it is held standing for 3 s
    # the moment it is on the avenue over 20 degrees off the lane, steering to align.
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "none", "traffic.cars": 0, "pedestrians.count": 0,
        "agent.street": "oak-street", "agent.block": 1, "agent.direction": "west", "agent.offset": 60.0,
        "agent.speed": 8.0})
    d = Drive(driving, w, record_world=False)
    held = None
    for k in range(int(60.0 / w.dt)):
        record = d.cycle().record
        angle = w.percepts()[0][2]["lane-angle"]
        aligning = any(p["skills"][-1] == "(aligned-with-lane me)" and p["executed"] for p in record["paths"])
        if held is None and aligning and w.city.seg_names[w.ctx.where] == "1st-avenue-1" and abs(angle) > 20:
            held = k                 # the path that steers is kept from a cycle the car was moving
        if held is not None and k < held + 30:
            w.agent.v = 0.0
        if held is not None and k == held + int(30.0 / w.dt):
            break
    assert held is not None
    me = w.percepts()[0][2]
    assert me["segment"] in ("1st-avenue-1", "1st-avenue-2") and abs(me["lane-angle"]) < 5 and w.agent.v > 5.0
    assert _crashes(w) == 0


def test_a_broken_rule_stays_with_the_car_until_it_is_10_m_down_its_next_lane():
    # default city, seed 1, cycle 94,067: a car that ran a red light hit the agent the tick it left
    # the box, when its next movement began -- and the crash was charged to the agent
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 0, "pedestrians.count": 0,
        "agent.street": "oak-street", "agent.block": 1, "agent.offset": 5.0,
        "traffic.place": [{"street": "elm-street", "block": 2, "direction": "east", "lane": 1, "offset": 2.0,
                           "speed": 5.0, "set_speed": 5.0, "turns": "straight", "lane_changes": False}]})
    tr = w.traffic
    tr.broke_rule[0] = True                          # as if it had just run the light behind it
    w.advance()
    assert tr.broke_rule[0] and tr.s[0] < 10.0
    while tr.s[0] <= 10.0:
        assert tr.broke_rule[0]
        w.advance()
    w.advance()
    assert not tr.broke_rule[0]


def _left_turner_on_green(agent_offset, agent_speed, drone_offset, drone_speed, violator):
    """A 3x3 city of signals: the agent coasting east on elm-street-1 towards i-1-1 (green), one
    drone coming west on elm-street-2 that turns left there; a violator or not."""
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "city.signal": "signal", "traffic.cars": 0,
        "pedestrians.count": 0, "agent.street": "elm-street", "agent.block": 1, "agent.offset": agent_offset,
        "agent.speed": agent_speed,
        "traffic.place": [{"street": "elm-street", "block": 2, "direction": "west", "lane": 2,
                           "offset": drone_offset, "speed": drone_speed, "set_speed": drone_speed,
                           "lane_changes": False}]})
    w.traffic.turn[0] = LEFT
    w.traffic.violate[0] = violator
    return w, w.city.int_index["i-1-1"]


@pytest.mark.parametrize("violator", [True, False])
def test_a_violator_turning_left_on_green_across_the_agent_coming_the_other_way_fails_to_yield(violator):
    # default city, seed 1, cycle 94,067: an oncoming violator turned left on green across the
    # agent going straight through the box, and the crash was charged to the agent.  Here the agent
    # coasts east at 8 m/s towards i-1-1 (42 m from its line, green), a drone comes west turning left
    w, it = _left_turner_on_green(60.0, 8.0, 85.0, 5.0, violator)
    kinds = []
    for _ in range(int(10.0 / w.dt)):
        w.advance()
        assert w.colors[it, 0] == 0                      # green for both of them throughout
        kinds += [e["kind"] for e in w.events()]
    if violator:
        assert "car-failed-to-yield" in kinds and "crash" in kinds
        assert w.metrics()["collisions-involved"] == 1 and w.metrics()["collisions-caused"] == 0
    else:      # it yields to the agent coming the other way
        assert "car-failed-to-yield" not in kinds and _crashes(w) == 0


def test_a_violator_turning_left_on_green_across_the_agent_already_in_the_box_fails_to_yield():
    # default city, seed 3, cycle 68,357: the oncoming violator crossed its line when the agent was
    # already in the box (no longer "approaching"), and the crash was charged to the agent
    w, it = _left_turner_on_green(95.0, 6.0, 94.0, 4.0, True)
    kinds, in_box_when_crossed = [], None
    for _ in range(int(8.0 / w.dt)):
        w.advance()
        assert w.colors[it, 0] == 0
        if in_box_when_crossed is None and w.traffic.s[0] >= w.city.stop_s:
            in_box_when_crossed = w.ctx.kind == "int"
        kinds += [e["kind"] for e in w.events()]
    assert in_box_when_crossed and "car-failed-to-yield" in kinds


@pytest.mark.parametrize("tow", [30.0, 0.0])
def test_a_car_standing_over_the_centre_line_for_agent_tow_seconds_is_towed(tow):
    # busy city, seed 5, cycle 95,985: standing in the other direction's inner lane nose to nose with
    # a drone 5.5 m ahead (too close to creep round it), the queue behind that drone waiting for it:
    # the car cannot reverse, so it stood for good.  Here: standing in oak-street-1's westbound
    # lane 2 heading east, no program driving it
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 0, "pedestrians.count": 0,
        "agent.street": "oak-street", "agent.block": 1, "agent.offset": 50.0, "agent.tow": tow})
    w.agent.place(w.agent.cx, 1.75, 0.0, 0.0)            # half a lane width north of the centre line
    w.advance()
    assert w.ctx.kind == "seg" and w.ctx.lane == 3
    w.step(int(30.0 / w.dt) + 1)
    if tow:
        assert w.metrics()["tows"] == 1 and w.ctx.lane in (1, 2) and w.agent.v == 0.0
    else:
        assert w.metrics()["tows"] == 0 and w.ctx.lane == 3
