"""Tests of the simulator; expected values come from independent formulas, not from the code."""

import math

import numpy as np
import pytest

import sim
from sim.config import ScenarioError, dumps_toml, load_config, resolve
import tomllib


def small(**kw):
    base = {"city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 10, "pedestrians.count": 10}
    base.update(kw)
    return sim.load_scenario("default", overrides=base)


def test_same_seed_same_hash_after_1000_ticks_and_different_seed_differs():
    a, b, c = small(seed=5), small(seed=5), small(seed=6)
    for w in (a, b, c):
        for _ in range(1000):
            w.execute("*gas", (10,))
            w.advance()
            w.percepts()
    assert a.state_hash() == b.state_hash()
    assert a.state_hash() != c.state_hash()


def test_adding_pedestrians_does_not_change_initial_cars():
    a, b = small(**{"pedestrians.count": 0}), small(**{"pedestrians.count": 40})
    assert np.array_equal(a.traffic.x, b.traffic.x) and np.array_equal(a.traffic.v0, b.traffic.v0)


def test_idm_steady_state_gap():
    # one lane, a long block: a slow leader at v=6 and a follower wanting 14
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 2, "city.v_streets": 2, "city.block": 2500.0, "city.lanes": 1,
        "traffic.cars": 0, "pedestrians.count": 0, "agent.street": "elm-street", "agent.direction": "west",
        "traffic.place": [
            {"street": "oak-street", "block": 1, "direction": "east", "lane": 1, "offset": 60.0,
             "speed": 6.0, "set_speed": 6.0, "turns": "straight"},
            {"street": "oak-street", "block": 1, "direction": "east", "lane": 1, "offset": 10.0,
             "speed": 6.0, "set_speed": 14.0, "turns": "straight"}]})
    w.step(1500)
    tr = w.traffic
    v, v0, T, s0, delta = 6.0, 14.0, 1.5, 2.0, 4.0
    expected = (s0 + v * T) / math.sqrt(1 - (v / v0) ** delta)
    gap = tr.s[0] - tr.s[1] - 4.5
    assert tr.v[1] == pytest.approx(6.0, abs=0.05)
    assert gap == pytest.approx(expected, rel=0.02)


def _open_world():
    return sim.load_scenario("default", overrides={
        "city.h_streets": 2, "city.v_streets": 2, "city.block": 3000.0, "traffic.cars": 0,
        "pedestrians.count": 0})


def test_bicycle_turning_circle():
    w = _open_world()
    car = w.agent
    car.place(1000.0, 1000.0, 0.0, 5.0)
    wheel = 90.0
    car.wheel = car.wheel_target = wheel
    pts = []
    for _ in range(400):
        car.apply("*gas", (0,))
        v = car.v
        car.step(0.05)
        car.v = 5.0  # hold speed: only the geometry matters here
        pts.append((car.rx, car.ry))
    pts = np.array(pts)
    delta = math.radians(wheel / 6.0)
    R = 2.7 / math.tan(delta)
    # centre of the circle for a left turn starting at heading 0 from (x0, y0): (x0, y0 + R)
    x0, y0 = 1000.0 - 1.35, 1000.0
    r = np.hypot(pts[:, 0] - x0, pts[:, 1] - (y0 + R))
    assert np.allclose(r, R, atol=1e-6)


def test_spring_loaded_pedals():
    w = _open_world()
    w.execute("*gas", (50,))
    w.advance()
    assert w.agent.throttle == 50.0
    w.advance()
    assert w.agent.throttle == 0.0
    w.execute("*brake", (30,))
    w.advance()
    assert w.agent.brake == 30.0 and w.agent.throttle == 0.0
    w.advance()
    assert w.agent.brake == 0.0


def test_steering_rate_limit():
    w = _open_world()
    w.execute("*steer", (-90,))
    w.step(20)
    assert w.agent.wheel == pytest.approx(-90.0)
    w.execute("*steer", (90,))
    per_tick = 120.0 * 0.1
    ticks = 0
    while w.agent.wheel < 90.0 - 1e-9:
        w.advance()
        ticks += 1
        assert w.agent.wheel <= -90.0 + per_tick * ticks + 1e-9
    assert ticks == math.ceil(180.0 / per_tick)
    w.execute("*straighten", ())
    w.advance()
    assert w.agent.wheel == pytest.approx(90.0 - per_tick)


def test_bad_actions_raise_value_error():
    w = _open_world()
    for name, args in (("*fly", ()), ("*gas", ()), ("*gas", (1, 2)), ("*steer", ("left",)),
                       ("*brake", (float("nan"),)), ("*gas", (True,))):
        with pytest.raises(ValueError):
            w.execute(name, args)


def test_signal_phase_order():
    w = sim.load_scenario("default", overrides={"city.signal": "signal", "traffic.cars": 0, "pedestrians.count": 0})
    sg = w.signals
    seq = []
    for k in range(int(sg.cycle * 10) * 2):
        c = tuple(sg.colors(k * 0.1)[0])
        if not seq or seq[-1] != c:
            seq.append(c)
    G, Y, R = 0, 1, 2
    cycle = [(G, R), (Y, R), (R, R), (R, G), (R, Y), (R, R)]
    start = cycle.index(seq[0])
    expected = [cycle[(start + i) % 6] for i in range(len(seq))]
    assert seq == expected
    assert len(seq) >= 12


def test_unique_addresses():
    w = sim.load_scenario("default", overrides={"city.h_streets": 6, "city.v_streets": 7, "city.lot": 10.0})
    addrs = w.city.bld_address
    assert len(addrs) > 100 and len(set(addrs)) == len(addrs)


def test_object_on_the_left_has_positive_angle():
    w = small()
    car = w.agent
    car.place(0.0, 0.0, math.pi / 2, 0.0)        # heading north
    w.traffic.x[:] = -10.0                        # west = the agent's left
    w.traffic.y[:] = 10.0
    w.traffic.hdg[:] = math.pi / 2
    w.ctx = sim.perception.localise(w)
    cars = [p for p in w.percepts() if p[0] == "car"]
    assert cars
    for _t, _n, a in cars:
        assert a["angle"] == pytest.approx(45.0) and a["forward"] == pytest.approx(10.0)
        assert a["lateral"] == pytest.approx(10.0)


def test_lane_and_lane_lines_percepts():
    w = sim.load_scenario("default", overrides={"traffic.cars": 0, "pedestrians.count": 0})
    s = w.percepts()[0][2]
    assert s["lane"] == 1 and s["lanes"] == 2 and s["lane-offset"] == pytest.approx(0.0)
    lines = {a["kind"]: a for t, n, a in w.percepts() if t == "lane-line" and a["kind"] != "divider"}
    assert lines["edge"]["lateral"] == pytest.approx(-1.75)   # right edge half a lane to the right
    assert lines["centre"]["lateral"] == pytest.approx(1.75 + 3.5) and lines["centre"]["color"] == "yellow"


def test_pedestrian_hit_dies_and_respawns():
    w = sim.load_scenario("default", overrides={"traffic.cars": 0, "pedestrians.count": 3, "pedestrians.respawn": 2.0})
    pd = w.peds
    pd.mode[0] = 2                               # crossing, stood still in front of the agent
    pd.speed[0] = 0.0
    pd.x[0], pd.y[0] = w.agent.cx + 3.0, w.agent.cy
    pd.lx0[0] = pd.lx1[0] = pd.x[0]; pd.ly0[0] = pd.ly1[0] = pd.y[0]
    pd.cross_len[0] = 1.0; pd.prog[0] = 0.0
    w.agent.v = 5.0
    w.advance()
    kinds = [e["kind"] for e in w.events()]
    assert "pedestrian-hit" in kinds
    p = {n: a for t, n, a in w.percepts() if t == "pedestrian"}
    assert p["ped1"]["alive"] is False
    assert w.metrics()["pedestrians-hit"] == 1
    w.step(25)
    assert pd.mode[0] != 3


def _binom_ok(k, n, p):
    return abs(k - n * p) <= 4 * math.sqrt(n * p * (1 - p)) + 1


def test_violation_and_jaywalk_rates_match_configuration():
    w = sim.load_scenario("default", overrides={"city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 60,
                                                "traffic.illegal": 0.2, "pedestrians.count": 80,
                                                "pedestrians.jaywalk": 0.3, "seed": 11})
    w.step(2000)
    st, ps = w.traffic.stats, w.peds.stats
    assert st["approaches"] > 300 and ps["jaywalk_decisions"] > 100
    assert _binom_ok(st["violating_approaches"], st["approaches"], 0.2)
    assert _binom_ok(ps["jaywalks"], ps["jaywalk_decisions"], 0.3)


def test_soak_no_nan_no_car_off_road():
    w = sim.load_scenario("default", overrides={"city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 40,
                                                "traffic.illegal": 0.05, "pedestrians.count": 40, "seed": 3})
    for k in range(10000):
        w.advance()
        if k % 50 == 0:
            tr = w.traffic
            assert np.isfinite(tr.x).all() and np.isfinite(tr.y).all() and np.isfinite(tr.v).all()
            assert np.isfinite(w.peds.x).all()
            ok = w.city.on_road(tr.x, tr.y) | tr.crashed
            assert ok.all()
    assert w.tick == 10000


def test_scenarios_load_and_round_trip():
    for name in ("default", "cruiser", "ambulance"):
        cfg = load_config(name)
        assert resolve(tomllib.loads(dumps_toml(cfg))) == cfg
    c = sim.load_scenario("cruiser")
    s = c.percepts()[0][2]
    assert s["lane"] == s["lanes"] == 2
    ahead = [a for t, n, a in c.percepts() if t == "car" and a["lane"] == 0 and a["forward"] > 0]
    assert ahead and 40 <= ahead[0]["forward"] <= 60


def test_bad_scenarios_name_the_key():
    with pytest.raises(ScenarioError, match=r"city\.signal must be one of: signal, stop, none, random"):
        load_config("default", city__signal="lights")
    with pytest.raises(ScenarioError, match=r"city\.lanes must be an integer in 1\.\.4"):
        load_config("default", city__lanes=9)
    with pytest.raises(ScenarioError, match=r"unknown key city\.lane.*did you mean 'lanes'"):
        load_config({"city": {"lane": 2}})
    with pytest.raises(ScenarioError, match="unknown scenario"):
        load_config("nosuch")


def test_protocol_shapes():
    w = small()
    assert w.actions()["*steer"] == ("steering",) and w.actions()["*gas"] == ("pedals",)
    voc = w.vocabulary()
    for t, n, attrs in w.percepts():
        assert set(attrs) <= set(voc["percepts"][t])
        for v in attrs.values():
            assert v is None or type(v) in (int, float, str, bool)
    import json
    json.dumps(w.snapshot()); json.dumps(w.map_data()); json.dumps(w.events())


def test_empty_roads_no_cars_no_pedestrians_step_through_an_intersection():
    # with no drones and no pedestrians, the agent is the only object on the lanes -- and none at
    # all once it is inside an intersection box; the leader search must cope with nothing to sort
    w = sim.load_scenario("default", overrides={"traffic.cars": 0, "pedestrians.count": 0, "city.signal": "none"})
    assert w.traffic.n == 0
    seen_inside = False
    for _ in range(400):
        w.execute("*gas", (30,))
        w.advance()
        seen_inside |= w.percepts()[0][2]["in-intersection"]
    assert seen_inside
    assert w.metrics()["distance"] > 100 and w.metrics()["collisions"] == 0


# -- who caused a crash (World._agent_at_fault, docs/sim.md "Collisions") --------------------------

def _one_drone(seed=1):
    return sim.load_scenario("default", overrides={"traffic.cars": 1, "pedestrians.count": 0, "seed": seed})


def _put_drone_behind_agent(w, gap):
    """Drone 0 in the agent's own lane, its centre `gap` m behind the agent's, closing at 10 m/s."""
    ctx, tr = w.ctx, w.traffic
    tr.path[0] = w.city.lane_id[ctx.where, ctx.d, ctx.lane]
    tr.s[0] = ctx.along - gap
    tr.v[0] = 10.0
    tr.lat[0] = 0.0


def _crash_fault(w):
    w.advance()
    crashes = [e for e in w.events() if e["kind"] == "crash" and "me" in e["objects"]]
    assert len(crashes) == 1
    return crashes[0]["fault"], w.metrics()


def test_rear_end_into_the_settled_agent_is_the_drones_fault():
    w = _one_drone()
    w.step(40)                                      # 4 s standing in its lane
    _put_drone_behind_agent(w, 4.0)                 # bodies 4.5 m long: they overlap at once
    fault, m = _crash_fault(w)
    assert fault == "car1"
    assert m["collisions-involved"] == m["collisions"] == 1 and m["collisions-caused"] == 0


def test_rear_end_right_after_the_agent_entered_the_lane_is_the_agents():
    w = _one_drone()
    w.step(5)                                       # placed 0.5 s ago: as good as cutting in
    _put_drone_behind_agent(w, 4.0)
    w.agent.v = 3.0                                 # moving (a standing car causes nothing)
    fault, m = _crash_fault(w)
    assert fault == "me" and m["collisions-caused"] == 1 and m["collisions-involved"] == 1


def _put_drone_across_agent(w, broke_rule):
    """Drone 0 crossing the agent's path right at its front, at right angles, as in an intersection."""
    tr, car = w.traffic, w.agent
    w.step(40)
    # a lane of the cross direction that passes near the agent is not needed: the collision test
    # uses the drone's pose, which update_pose derives from (path, s, lat); put it on a north-south
    # lane and move it with lat so that its centre sits 2 m ahead of the agent's centre
    cross = int(np.flatnonzero((w.city.path_kind == 0) & (w.city.path_dir % 2 == 1))[0])
    tr.path[0], tr.s[0], tr.v[0] = cross, 10.0, 0.0
    tr.update_pose()
    tr.x[0], tr.y[0] = car.cx + 2.0 * math.cos(car.theta), car.cy + 2.0 * math.sin(car.theta)
    tr.hdg[0] = car.theta + math.pi / 2
    tr.broke_rule[0] = broke_rule
    w.traffic.step = lambda *a, **k: []             # hold the drone where it was put for this tick
    return w


def test_side_impact_with_a_rule_breaker_is_not_the_agents_fault_otherwise_it_is():
    fault, m = _crash_fault(_put_drone_across_agent(_one_drone(), broke_rule=True))
    assert fault == "car1" and m["collisions-caused"] == 0
    w = _put_drone_across_agent(_one_drone(), broke_rule=False)
    w.agent.v = 2.0                                 # the agent drives into it
    fault, m = _crash_fault(w)
    assert fault == "me" and m["collisions-caused"] == 1


def test_a_standing_agent_causes_no_crash_and_hits_no_pedestrian():
    # the same side impact as above, but the agent stands still (speed 0 < STILL): the drone drove
    # into it, so the crash is involved, not caused
    fault, m = _crash_fault(_put_drone_across_agent(_one_drone(), broke_rule=False))
    assert fault == "car1" and m["collisions-involved"] == 1 and m["collisions-caused"] == 0
    # a pedestrian put inside the standing agent's body is not hit (and not killed)
    w = sim.load_scenario("default", overrides={"traffic.cars": 0, "pedestrians.count": 1})
    w.step(10)
    pd = w.peds
    pd.x[0], pd.y[0] = w.agent.cx + 1.0, w.agent.cy       # 1 m ahead of the centre: inside the 4.5 m body
    w.peds.step = lambda *a, **k: []                       # hold it there for this tick
    w.advance()
    assert w.metrics()["pedestrians-hit"] == 0 and pd.mode[0] != sim.world.DEAD
    # the same pedestrian against the agent moving at 2 m/s is hit
    w.agent.v = 2.0
    w.execute("*gas", (20,))
    w.advance()
    assert w.metrics()["pedestrians-hit"] == 1


def _left_turner_towards_signal(granted):
    """Drone 0 on an approach lane to a signalled intersection, 8 m/s, ~18 m before its stop line,
    planning a left turn; every light green; returns (world, intersection, its direction)."""
    from sim.citymap import LEFT
    w = sim.load_scenario("default", overrides={"traffic.cars": 1, "pedestrians.count": 0, "city.signal": "signal",
                                                "traffic.illegal": 0.0})
    city, tr = w.city, w.traffic
    lane = next(p for p in range(city.n_paths) if city.path_kind[p] == 0 and city.path_lane[p] == city.n
                and city.lane_conn[p, LEFT] >= 0)
    tr.path[0], tr.s[0], tr.v[0], tr.turn[0], tr.granted[0] = lane, city.stop_s - 20.0, 8.0, LEFT, granted
    tr.violate[0] = False
    return w, int(city.path_int[lane]), int(city.path_dir[lane])


def _step_drones(w, agent_approach):
    tr = w.traffic
    green = np.zeros_like(w.colors)
    nothing = (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, dtype=bool))
    tr.step(0.0, 0.1, green, nothing, -1, agent_approach)
    return bool(tr.granted[0])


def test_left_turner_yields_to_the_agent_as_oncoming_traffic():
    w, it, d = _left_turner_towards_signal(granted=False)
    assert _step_drones(w, None) is True                     # nobody oncoming: it may go
    w, it, d = _left_turner_towards_signal(granted=False)
    assert _step_drones(w, (it, (d + 2) % 4)) is False       # the agent oncoming: it waits
    w, it, d = _left_turner_towards_signal(granted=True)
    assert _step_drones(w, (it, (d + 2) % 4)) is False       # granted further out: gives it back
    w, it, d = _left_turner_towards_signal(granted=False)
    assert _step_drones(w, (it, (d + 1) % 4)) is True        # the agent on a cross street is not oncoming


def test_trajectory_pinned_to_the_tuned_simulator():
    # the driving agent's safety results were tuned against these exact trajectories: speed work must
    # keep them bit-identical (hash and counters recorded with the code of commit d0f1526, re-pinned
    # when pedestrians stopped dying by walking into a standing car -- issue 13: a standing car hits
    # nobody; with that one rule switched off the d0f1526 values still come out -- and again when the
    # agent setting off within 3 m of a stop sign's line started to count as in the box; and again
    # when drones at all-way stops started to take turns first come, first served -- with the one
    # line that orders them by the time of their stop switched off, the previous hash 9d3133f8...
    # still comes out; and again when a drone refused after its stop started to hold its turn, drones
    # started to wait for room on their out lane, and the agent took its turn at uncontrolled
    # intersections too -- with those three switched off, abebdb64... still comes out)
    w = sim.load_scenario("default", overrides={
        "city.h_streets": 3, "city.v_streets": 3, "traffic.cars": 60, "pedestrians.count": 80,
        "traffic.illegal": 0.3, "pedestrians.jaywalk": 0.9, "city.lanes": 3, "seed": 5})
    for t in range(600):
        w.execute("*gas", (15,) if t % 200 < 120 else (0,))
        w.advance()
        w.percepts()
    assert w.traffic.stats == {"approaches": 78, "violating_approaches": 20, "red_runs": 6, "stop_rolls": 6,
                               "illegal_turns": 18}
    assert w.peds.stats == {"jaywalk_decisions": 96, "jaywalks": 87, "crossings": 27}
    assert w.state_hash() == "1e7a70dff90bfb0b7385d3458bdbac2e264cd17d2300cecd2c0de10180132418"
