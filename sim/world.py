"""The simulator's main class and the ICARUS environment protocol.

Contract: `World(config)` builds a city from a resolved configuration (see `sim.config`) and
implements `percepts()`, `actions()`, `execute(name, args)`, `advance()`, plus `vocabulary()`,
`events()`, `metrics()`, `snapshot()`, `map_data()`, `state_hash()` and `config`. One seed feeds
`numpy.random.SeedSequence`, spawned into independent streams: map, traffic, pedestrians,
violations, spawns (itself split for cars and pedestrians). The update order of `advance()` is
fixed: agent car, signals, drones, pedestrians, collisions, respawns, clock, scenario events.
Nothing depends on the wall clock; `sim.realtime > 0` only sleeps to pace the run.
"""

from __future__ import annotations

import hashlib
import math
import time as _time

import numpy as np

from . import perception
from .agentcar import LENGTH as A_LEN, WIDTH as A_WID, AgentCar
from .citymap import DIR_NAMES, DX, DY, CityMap
from .collisions import boxes_overlap, car_pairs, point_in_box
from .config import ScenarioError, dumps_toml, load_config
from .pedestrians import CROSS, DEAD, HIDDEN, RADIUS, Pedestrians
from .signals import COLOR_NAMES, RED, Signals
from .traffic import HALF_LEN, Traffic
from .vocabulary import ACTIONS, vocabulary as _vocabulary

CAR_W = 1.8
STILL = 0.1              # m/s: a car slower than this stands still (it hits nobody; see _collisions)
STOP_LINE_WAIT = 6.0     # m: standing this close to an all-way stop's line is waiting for the turn
PATIENCE = 20.0          # s: the agent's car standing still this long is parked (traffic.step)


class World:
    def __init__(self, config: dict):
        self.config = config
        self.dt = config["sim"]["tick"]
        self.realtime = config["sim"]["realtime"]
        ss = np.random.SeedSequence(config["seed"])
        s_map, s_traffic, s_peds, s_viol, s_spawn = ss.spawn(5)
        s_spawn_cars, s_spawn_peds = s_spawn.spawn(2)
        self.rng = {name: np.random.default_rng(s) for name, s in (
            ("map", s_map), ("traffic", s_traffic), ("pedestrians", s_peds), ("violations", s_viol),
            ("spawn-cars", s_spawn_cars), ("spawn-pedestrians", s_spawn_peds))}
        self.city = CityMap(config, self.rng["map"])
        self.signals = Signals(self.city, config)
        a = config["agent"]
        self.visibility = a["visibility"]
        self.status, self.level = a["status"], a["level"]
        self.agent = AgentCar(config)
        self._place_agent(a)
        self.t = 0.0
        self.tick = 0
        self.traffic = Traffic(self.city, config, self.rng["traffic"], self.rng["violations"],
                               self.rng["spawn-cars"], config["traffic"]["cars"])
        n_placed = len(config["traffic"]["place"])
        agent_key = self._agent_lane_key()
        self.traffic.place_random(np.arange(n_placed, self.traffic.n), (self.agent.cx, self.agent.cy), 30.0,
                                  np.r_[self.traffic.keys()[:n_placed], agent_key])
        self.traffic._plan(np.arange(n_placed))
        self.traffic.stats["approaches"] = self.traffic.stats["violating_approaches"] = 0
        self.traffic.update_pose()
        self._check_placements(n_placed)
        reserved = sum(ev["pedestrians"].get("count", 0) for ev in config["events"] if ev["pedestrians"])
        self.peds = Pedestrians(self.city, config, self.rng["pedestrians"], self.rng["spawn-pedestrians"], reserved)
        self._events_cfg = [dict(ev, fired=False, due=None) for ev in config["events"]]
        for ev in self._events_cfg:
            if ev["near"] and ev["near"] not in self.city.int_index:
                raise ScenarioError(f"events.near must be an intersection name like i-1-0; got {ev['near']!r}")
            if ev["signal"] and ev["signal"]["intersection"] not in self.city.int_index:
                raise ScenarioError(f"events.signal.intersection must be an intersection name like i-1-0; "
                                    f"got {ev['signal']['intersection']!r}")
        self.colors = self.signals.colors(self.t)
        self._events: list = []
        self.m_distance = 0.0
        self.m_collisions = self.m_ped_hits = self.m_red = self.m_stop = 0
        self.m_caused = 0                      # collisions the agent is at fault for (see _agent_at_fault)
        self.m_tows = 0
        self._off_since = None                 # time the agent's car last left the road (ctx "off")
        self._came_from = None                 # (intersection, direction) of the approach it is on or came from
        self._lane_entered = 0.0               # time the agent last entered its current lane
        self._in_building = False
        self._bld_near = None
        self._min_v_approach = math.inf
        self._still_since = None               # time the agent's car last came to a stand (speed < 0.3 m/s)
        self.stop_wait = None                  # (segment, time) it came to a stop at the line of an all-way stop
        self._turn_since = None                # since when that stop has had the turn there
        self._prev_ctx = None
        self.ctx = perception.localise(self)
        self._wall0 = None

    @classmethod
    def from_scenario(cls, source="default", **overrides) -> "World":
        return cls(load_config(source, **overrides))

    # ------------------------------------------------------------------ placement
    def _place_agent(self, a):
        city = self.city
        if a["random"] or not a["street"]:
            rng = self.rng["spawn-cars"] if a["random"] else None
            lane = int(rng.integers(city.n_lanes_total)) if rng is not None else int(city.lane_id[0, 0, 1])
            s = float(rng.uniform(10.0, city.stop_s - 10.0)) if rng is not None else min(a["offset"], city.stop_s - 5)
        else:
            seg = city.seg_index.get(f"{a['street']}-{a['block']}")
            d = DIR_NAMES.index(a["direction"])
            if seg is None:
                raise ScenarioError(f"agent.street/agent.block: no segment {a['street']}-{a['block']}; streets are: "
                                    f"{', '.join(city.street_names)} with blocks 1..{max(city.H, city.V) - 1}")
            if a["lane"] > city.n or city.lane_id[seg, d, a["lane"]] < 0:
                raise ScenarioError(f"agent.direction/agent.lane: {a['street']} has no lane {a['lane']} heading "
                                    f"{a['direction']} (lanes 1..{city.n}; east/west on streets, north/south on avenues)")
            lane = int(city.lane_id[seg, d, a["lane"]])
            s = min(a["offset"], city.stop_s - 5.0)
        x, y, h = city.path_pose(np.array([lane]), np.array([s]))
        self.agent.place(float(x[0]), float(y[0]), float(h[0]), a["speed"])

    def _check_placements(self, n_placed: int) -> None:
        """Placed drones must not overlap the agent's car or each other (ScenarioError naming the entry)."""
        tr, car = self.traffic, self.agent
        for i in range(n_placed):
            xi, yi, hi = tr.x[i:i + 1], tr.y[i:i + 1], tr.hdg[i:i + 1]
            if boxes_overlap(xi, yi, hi, 2 * HALF_LEN, CAR_W, np.array([car.cx]), np.array([car.cy]),
                             np.array([car.theta]), A_LEN, A_WID)[0]:
                raise ScenarioError(f"traffic.place[{i}] overlaps the agent's car (placed by agent.street, "
                                    f"agent.block, agent.direction, agent.lane, agent.offset); cars are "
                                    f"{2 * HALF_LEN:g} m long: place them at least that far apart along a lane")
            for j in range(i):
                if boxes_overlap(xi, yi, hi, 2 * HALF_LEN, CAR_W, tr.x[j:j + 1], tr.y[j:j + 1], tr.hdg[j:j + 1],
                                 2 * HALF_LEN, CAR_W)[0]:
                    raise ScenarioError(f"traffic.place[{i}] overlaps traffic.place[{j}]; cars are "
                                        f"{2 * HALF_LEN:g} m long: place them at least that far apart along a lane")

    def _agent_lane_key(self):
        from .traffic import BIG
        ctx = perception.localise(self)
        if ctx.kind != "seg" or not 1 <= ctx.lane <= self.city.n:
            return np.zeros(0)
        return np.array([self.city.lane_id[ctx.where, ctx.d, ctx.lane] * BIG + ctx.along])

    # ------------------------------------------------------------------ protocol
    def percepts(self) -> list:
        return perception.percepts(self, self.ctx)

    def actions(self) -> dict:
        return dict(ACTIONS)

    def vocabulary(self) -> dict:
        return _vocabulary()

    def execute(self, name: str, args: tuple = ()) -> None:
        """Record one action for the next advance(); a bad one raises sim.ActionError (a ValueError)."""
        self.agent.apply(name, args)

    def advance(self) -> None:
        dt = self.dt
        ev: list = []
        car = self.agent
        v_before = car.v
        car.step(dt)
        self.m_distance += 0.5 * (v_before + car.v) * dt
        prev = self.ctx
        self.ctx = ctx = perception.localise(self)
        old_colors = self.colors
        self._agent_rules(prev, ctx, ev)
        if ctx.kind == "seg" and (prev is None or prev.kind != "seg" or prev.where != ctx.where or prev.lane != ctx.lane):
            self._lane_entered = self.t
        ob = self._obstacles(ctx)
        agent_int = ctx.where if ctx.kind == "int" else -1
        if ctx.kind == "seg" and ctx.next_int is not None and (
                (ctx.stop_dist < 0.0 and car.v > 1.0)
                or (ctx.stop_dist < 3.0 and car.v > 0.5 and self.city.control[ctx.next_int] != 2)):
            # moving over its stop line, in the crosswalk: crossing already; at a stop sign or an
            # uncontrolled intersection, already when it sets off within 3 m of the line (a drone
            # granted then would set off at the same moment)
            agent_int = ctx.next_int
        # standing at (or queued for) a light that is not green is waiting, not parking: the clock
        # starts when the agent could go
        at_light = (ctx.kind == "seg" and ctx.next_int is not None and self.city.control[ctx.next_int] == 2
                    and self.colors[ctx.next_int, ctx.d % 2] != 0)
        # at an all-way stop or an uncontrolled intersection: the time it came to a stop at the line
        # (first come, first served);
        # waiting there for the drones that stopped first is waiting too, not parking
        wait = self.stop_wait
        if wait is not None and (ctx.kind != "seg" or ctx.where != wait[0]):
            wait = None
        if (wait is None and ctx.kind == "seg" and ctx.next_int is not None and car.v < 0.3
                and self.city.control[ctx.next_int] != 2 and 0.0 <= ctx.stop_dist < STOP_LINE_WAIT):
            wait = (ctx.where, self.t)
        their_turn = wait is not None and not self.traffic.first_at_stop(ctx.next_int, wait[1])
        if wait is None or their_turn:
            self._turn_since = None
        elif self._turn_since is None:
            self._turn_since = self.t
        elif self.t - self._turn_since >= PATIENCE - 1e-9:
            # it has had the turn for PATIENCE s without taking it: to the back of the queue (its
            # `waiting` starts again from 0, so the program sees the drones' turn as the drones do)
            wait, self._turn_since = (wait[0], self.t), None
            their_turn = not self.traffic.first_at_stop(ctx.next_int, wait[1])
        self.stop_wait = wait
        if car.v >= 0.3 or at_light or their_turn:
            self._still_since = None
        elif self._still_since is None:
            self._still_since = self.t
        parked = None
        if self._still_since is not None and self.t - self._still_since >= PATIENCE - 1e-9:
            parked = (car.cx, car.cy, car.theta)
        approach = None
        if (ctx.kind == "seg" and ctx.next_int is not None and ctx.stop_dist < max(35.0, 4.0 * self.agent.v)
                and not self.agent.crashed and parked is None):
            approach = (ctx.next_int, ctx.d)
        waiting = (ctx.next_int, wait[1]) if wait is not None and parked is None else None
        # the approach it is in the box from (kept while it is in that box), for the fault rule of
        # a violator turning left across it
        if ctx.kind == "seg" and ctx.next_int is not None:
            self._came_from = (ctx.next_int, ctx.d)
        elif ctx.kind != "int" or self._came_from is None or self._came_from[0] != ctx.where:
            self._came_from = None
        ev += self.traffic.step(self.t, dt, self.colors, ob, agent_int, approach, parked, waiting,
                                self._came_from if agent_int >= 0 else None)
        t = self.t
        ev += self.peds.step(t, dt, lambda i, axis: self.signals.red_left(i, axis, t))
        self._collisions(ev)
        self._tow_if_stranded(ev)
        ev += self.traffic.respawn(self.t, (car.cx, car.cy), self.visibility, self._occupied_keys)
        ev += self.peds.respawn(self.t, (car.cx, car.cy), self.visibility)
        self.tick += 1
        self.t = self.tick * dt
        self.colors = self.signals.colors(self.t)
        self._scenario_events(ev)
        self._light_events(old_colors, ev)
        for e in ev:
            e.setdefault("tick", self.tick)
        self._events = [{"tick": e.pop("tick"), "kind": e.pop("kind"), "text": e.pop("text"), **e} for e in ev]
        if self.realtime > 0:
            if self._wall0 is None:
                self._wall0 = _time.monotonic() - self.t / self.realtime
            lag = self._wall0 + self.t / self.realtime - _time.monotonic()
            if lag > 0:
                _time.sleep(lag)

    def step(self, n: int = 1) -> None:
        """Advance n ticks with no new actions (convenience for scripts and tests)."""
        for _ in range(n):
            self.advance()

    # ------------------------------------------------------------------ pieces of advance
    def _agent_rules(self, prev, ctx, ev):
        city = self.city
        if ctx.kind == "seg" and ctx.stop_dist is not None:
            if ctx.stop_dist > 30.0:
                self._min_v_approach = math.inf
            else:
                self._min_v_approach = min(self._min_v_approach, self.agent.v)
        if (prev is not None and prev.kind == "seg" and ctx.kind in ("seg", "int") and prev.stop_dist is not None
                and prev.stop_dist > 0 and (ctx.kind == "int" or (ctx.where == prev.where and ctx.stop_dist <= 0))):
            it = prev.next_int
            ctl = city.control[it]
            if ctl == 2 and self.colors[it, prev.d % 2] == RED:
                self.m_red += 1
                ev.append({"kind": "agent-ran-red-light", "intersection": city.int_names[it],
                           "text": f"the agent ran the red light at {city.int_names[it]}"})
            elif ctl == 1 and self._min_v_approach > 0.5:
                self.m_stop += 1
                ev.append({"kind": "agent-rolled-stop-sign", "intersection": city.int_names[it],
                           "text": f"the agent rolled the stop sign at {city.int_names[it]}"})
            self._min_v_approach = math.inf

    def _obstacles(self, ctx):
        city = self.city
        paths, ss, vs = [], [], []
        if ctx.kind == "seg" and not self.agent.crashed:
            off = (city.n - ctx.lane + 0.5) * city.lw - ctx.right_off
            lanes = [ctx.lane]
            if abs(off) > city.lw / 2 - 0.9:
                lanes.append(ctx.lane + (1 if off > 0 else -1))
            for ln in lanes:
                if 1 <= ln <= city.n:
                    paths.append(int(city.lane_id[ctx.where, ctx.d, ln])); ss.append(ctx.along)
                    vs.append(self.agent.v)
                elif city.n < ln <= 2 * city.n:
                    # over the centre line: an obstacle in the other direction's lane, standing for
                    # the cars that come towards it (they stop short of it; it does not lead them)
                    paths.append(int(city.lane_id[ctx.where, (ctx.d + 2) % 4, 2 * city.n + 1 - ln]))
                    ss.append(float(city.seg_len - ctx.along)); vs.append(0.0)
        n_a = len(paths)
        pp, ps = self.peds.obstacle_lists()
        n_p = len(pp)
        return (np.array(paths + pp, dtype=np.int64), np.array(ss + ps, dtype=float),
                np.array(vs + [0.0] * n_p), np.array([A_LEN / 2] * n_a + [0.5] * n_p),
                np.array([True] * n_a + [False] * n_p, dtype=bool))

    def _occupied_keys(self):
        return np.r_[self.traffic.keys(), self._agent_lane_key()]

    def _collisions(self, ev):
        tr, pd, car = self.traffic, self.peds, self.agent
        n = tr.n
        alive = (pd.mode < DEAD).nonzero()[0]                 # not DEAD, not HIDDEN
        xs = np.concatenate((tr.x, (car.cx,), pd.x[alive]))
        ys = np.concatenate((tr.y, (car.cy,), pd.y[alive]))
        i, j = car_pairs(xs, ys, n + 1, 5.0)       # no pedestrian pairs; hits lie well within 5 m
        if len(i):
            hs = np.concatenate((tr.hdg, (car.theta,)))
            # car-car (agent is index n); bodies can only touch within a diagonal (4.85 m)
            cc = (j <= n) & (np.hypot(xs[i] - xs[j], ys[i] - ys[j]) < 4.9)
            a, b = i[cc], j[cc]
            if len(a):
                hit = boxes_overlap(xs[a], ys[a], hs[a], 2 * HALF_LEN, CAR_W,
                                    xs[b], ys[b], hs[b], np.where(b == n, A_LEN, 2 * HALF_LEN),
                                    np.where(b == n, A_WID, CAR_W))
                for p, q in zip(a[hit].tolist(), b[hit].tolist()):
                    new = False
                    for c in (p, q):
                        if c < n and not tr.crashed[c]:
                            tr.crashed[c] = True
                            tr.crash_t[c] = self.t
                            tr.v[c] = 0.0
                            new = True
                    if q == n and new:
                        self.m_collisions += 1
                        standing = car.v < STILL
                        at_fault = not standing and self._agent_at_fault(p)
                        self.m_caused += at_fault
                        car.v = 0.0
                        why = "" if at_fault else (f" (car{p + 1} ran into it standing still)" if standing else
                                                   " (car{} ran a red light, rolled a stop sign, failed to yield or turned illegally)".format(p + 1)
                                                   if tr.broke_rule[p] else f" (car{p + 1} ran into it from behind)")
                        ev.append({"kind": "crash", "objects": [f"car{p + 1}", "me"],
                                   "fault": "me" if at_fault else f"car{p + 1}",
                                   "text": f"the agent collided with car{p + 1}{why}"})
                    elif new:
                        ev.append({"kind": "crash", "objects": [f"car{p + 1}", f"car{q + 1}"],
                                   "text": f"car{p + 1} and car{q + 1} crashed"})
            cp = (i <= n) & (j > n)
            a, b = i[cp], j[cp]
            if len(a):
                hit = point_in_box(xs[b], ys[b], RADIUS, xs[a], ys[a], hs[a],
                                   np.where(a == n, A_LEN, 2 * HALF_LEN), CAR_W)
                for p, q in zip(a[hit].tolist(), b[hit].tolist()):
                    k = int(alive[q - n - 1])
                    if pd.mode[k] == DEAD:
                        continue
                    if (car.v if p == n else tr.v[p]) < STILL:
                        continue           # a pedestrian walking into a standing car is not hit by it
                    pd.kill(k, self.t)
                    who = "the agent" if p == n else f"car{p + 1}"
                    if p == n:
                        self.m_ped_hits += 1
                    ev.append({"kind": "pedestrian-hit", "objects": [f"ped{k + 1}", "me" if p == n else f"car{p + 1}"],
                               "text": f"{who} hit ped{k + 1}"})
        # the agent against buildings whose centre is within 60 m
        cx, cy = car.cx, car.cy
        corners = car.corners()
        inside = False
        kx, ky = [px for px, _ in corners], [py for _, py in corners]
        xlo, xhi, ylo, yhi = min(kx), max(kx), min(ky), max(ky)
        for b, bx, by, x0, y0, x1, y1 in self._near_buildings(cx, cy):
            if math.hypot(bx - cx, by - cy) >= 60.0:
                continue
            if xhi < x0 or xlo > x1 or yhi < y0 or ylo > y1:     # no corner can be inside
                continue
            if any(x0 <= px <= x1 and y0 <= py <= y1 for px, py in corners):
                inside = True
                if not self._in_building:
                    self.m_collisions += 1
                    self.m_caused += 1
                    ev.append({"kind": "crash", "objects": ["me", f"b-{self.city.bld_address[b]}"], "fault": "me",
                               "text": f"the agent hit the building at {self.city.bld_address[b]}"})
                break
        if inside:
            car.v = 0.0
        self._in_building = inside

    def _tow_if_stranded(self, ev) -> None:
        """After `agent.tow` s off the road (on a sidewalk, in a building, outside the city), or
        standing that long over the centre line (in the other direction's lanes), the agent's car
        is towed back: put standing on the nearest free spot of a lane, heading down it.  The car
        never reverses, so from a building's wall, or nose to nose with the queue it faces in the
        other direction's lane (busy city, seed 5, cycle 95,985), it could never get back by
        itself; `agent.tow = 0` leaves it there."""
        ctx = self.ctx
        wrong_side = ctx.kind == "seg" and ctx.lane > self.city.n and self.agent.v < 0.3
        if ctx.kind != "off" and not wrong_side:
            self._off_since = None
            return
        if self._off_since is None:
            self._off_since = self.t
        tow = self.config["agent"]["tow"]
        if tow <= 0 or self.t - self._off_since < tow - 1e-9:
            return
        lane, s = self._nearest_free_lane_spot()
        city, car = self.city, self.agent
        x, y, h = city.path_pose(np.array([lane]), np.array([s]))
        car.place(float(x[0]), float(y[0]), float(h[0]), 0.0)
        car.wheel = car.wheel_target = 0.0
        car.throttle = car.brake = 0.0
        self.m_tows += 1
        self._off_since = self._still_since = None
        self._in_building = False
        self.stop_wait = self._turn_since = None
        self.ctx = perception.localise(self)
        self._lane_entered = self.t
        ev.append({"kind": "tow", "object": "me",
                   "text": f"the agent was towed back onto {city.seg_names[city.path_seg[lane]]}, lane "
                           f"{int(city.path_lane[lane])} heading {DIR_NAMES[city.path_dir[lane]]}, after "
                           f"{tow:g} s {'off the road' if ctx.kind == 'off' else 'standing over the centre line'}"})

    def _nearest_free_lane_spot(self) -> tuple[int, float]:
        """The lane and distance along it nearest the agent's car, at least 5 m from either end of
        the lane and 12 m along it from every drone (as drones are placed); the nearest spot
        overall if none is free."""
        city, car, tr = self.city, self.agent, self.traffic
        lanes = np.arange(city.n_lanes_total)
        p0 = city.pts[lanes, 0]
        u = (city.pts[lanes, -1] - p0) / city.path_len[lanes, None]
        s = np.clip((car.cx - p0[:, 0]) * u[:, 0] + (car.cy - p0[:, 1]) * u[:, 1], 5.0, city.stop_s - 5.0)
        d = np.hypot(p0[:, 0] + u[:, 0] * s - car.cx, p0[:, 1] + u[:, 1] * s - car.cy)
        order = np.lexsort((lanes, d))               # nearest first; ties by lane number
        for lane in order.tolist():
            here = tr.path == lane
            if not (np.abs(tr.s[here] - s[lane]) < 12.0).any():
                return lane, float(s[lane])
        return int(order[0]), float(s[order[0]])

    def _agent_at_fault(self, p: int) -> bool:
        """Whether the agent caused its crash with drone p (docs/sim.md, "Collisions"): not when the
        drone broke a rule on its current movement (ran a red light, rolled a stop sign, went into
        an uncontrolled box a car of another direction was in, turned left on green across the
        agent coming the other way, turned from the wrong lane), nor when
        the drone ran into the agent from behind -- both heading the same
        way (within 30 degrees), the agent more than 2 m ahead along the drone's heading and
        overlapping its width -- in a lane the agent had been in for at least 3 s (so not a cut-in,
        nor a turn or crossing into the drone's lane).  Every other crash is the agent's."""
        tr, car = self.traffic, self.agent
        if tr.broke_rule[p]:
            return False
        h = float(tr.hdg[p])
        dh = abs((car.theta - h + math.pi) % (2 * math.pi) - math.pi)
        dx, dy = car.cx - float(tr.x[p]), car.cy - float(tr.y[p])
        ahead = dx * math.cos(h) + dy * math.sin(h)
        side = -dx * math.sin(h) + dy * math.cos(h)
        settled = self.ctx.kind == "seg" and self.t - self._lane_entered >= 3.0
        rear_end = dh < math.radians(30) and ahead > 2.0 and abs(side) < CAR_W and settled
        return not rear_end

    def _near_buildings(self, x, y):
        """Buildings whose centre is within 80 m of a reference point less than 20 m from (x, y), by
        index, as (index, centre x, centre y, x0, y0, x1, y1); recomputed when the agent has moved on."""
        c = self._bld_near
        if c is None or math.hypot(x - c[0], y - c[1]) > 20.0:
            city = self.city
            idx = (np.hypot(city.bld_cx - x, city.bld_cy - y) < 80.0).nonzero()[0]
            rows = zip(idx.tolist(), city.bld_cx[idx].tolist(), city.bld_cy[idx].tolist(), *city.bld[idx].T.tolist())
            c = self._bld_near = (x, y, list(rows))
        return c[2]

    def _light_events(self, old, ev):
        if old is self.colors:               # Signals.colors returned its cached (read-only) array: no change
            return
        changed = (old != self.colors).any(1).nonzero()[0]
        if not len(changed):
            return
        d = np.hypot(self.city.int_x[changed] - self.agent.cx, self.city.int_y[changed] - self.agent.cy)
        for i in changed[d <= self.visibility].tolist():
            c = self.colors[i]
            ev.append({"kind": "light", "intersection": self.city.int_names[i],
                       "colors": {"east-west": COLOR_NAMES[c[0]], "north-south": COLOR_NAMES[c[1]]},
                       "text": f"{self.city.int_names[i]}: east-west {COLOR_NAMES[c[0]]}, "
                               f"north-south {COLOR_NAMES[c[1]]}"})

    def _scenario_events(self, ev):
        car = self.agent
        for e in self._events_cfg:
            if e["fired"]:
                continue
            if e["due"] is None:
                ok = True
                if e["at"] >= 0:
                    ok &= self.t >= e["at"] - 1e-9
                if e["near"]:
                    it = self.city.int_index[e["near"]]
                    ok &= math.hypot(self.city.int_x[it] - car.cx, self.city.int_y[it] - car.cy) <= e["within"]
                if e["speed_below"] >= 0:
                    ok &= car.v < e["speed_below"]
                if ok:
                    e["due"] = self.t + e["delay"]
            if e["due"] is not None and self.t >= e["due"] - 1e-9:
                e["fired"] = True
                self._fire(e, ev)

    def _fire(self, e, ev):
        car = self.agent
        for k, v in e["set"].items():
            if k == "agent.level":
                self.level = v
            elif k == "agent.status":
                self.status = v
        if e["signal"]:
            it = self.city.int_index[e["signal"]["intersection"]]
            axis = 0 if abs(math.cos(car.theta)) >= abs(math.sin(car.theta)) else 1
            self.signals.hold_red(it, axis, self.t, e["signal"]["red"])
        if e["pedestrians"]:
            p = e["pedestrians"]
            ctx = self.ctx
            city = self.city
            if ctx.kind == "seg":
                d, s = ctx.d, ctx.where
                sx = city.seg_x0[s] if d in (0, 1) else city.seg_x1[s]
                sy = city.seg_y0[s] if d in (0, 1) else city.seg_y1[s]
                ux, uy, rx, ry = DX[d], DY[d], DY[d], -DX[d]
                along0 = ctx.along
            else:
                sx, sy = car.cx, car.cy
                ux, uy = math.cos(car.theta), math.sin(car.theta)
                rx, ry = uy, -ux
                along0 = 0.0
            inset = city.ring_inset
            for j in range(p["count"]):
                a = min(along0 + p["ahead"] + j * p["spacing"], city.stop_s - 6.0) if ctx.kind == "seg" else \
                    p["ahead"] + j * p["spacing"]
                bx, by = sx + ux * a, sy + uy * a
                self.peds.inject(bx + rx * inset, by + ry * inset, bx - rx * inset, by - ry * inset, p["speed"], self.t)
        ev.append({"kind": "scenario-event", "text": e["text"] or "scenario event",
                   "set": dict(e["set"])})

    # ------------------------------------------------------------------ observation
    def events(self) -> list:
        return list(self._events)

    def metrics(self) -> dict:
        t = self.t
        return {"ticks": self.tick, "time": t, "distance": self.m_distance,
                "average-speed": self.m_distance / t if t > 0 else 0.0,
                "collisions": self.m_collisions, "collisions-involved": self.m_collisions,
                "collisions-caused": self.m_caused, "pedestrians-hit": self.m_ped_hits,
                "red-lights-run": self.m_red, "stop-signs-run": self.m_stop, "tows": self.m_tows}

    def snapshot(self) -> dict:
        car, tr, pd = self.agent, self.traffic, self.peds
        sig = self.signals.is_signal.nonzero()[0]
        return {
            "tick": self.tick, "time": self.t,
            "agent": {"x": car.cx, "y": car.cy, "heading": (90.0 - math.degrees(car.theta)) % 360.0,
                      "speed": car.v, "steering": car.wheel, "throttle": car.throttle, "brake": car.brake,
                      "status": self.status, "level": self.level},
            "cars": {"x": tr.x.tolist(), "y": tr.y.tolist(),
                     "heading": ((90.0 - np.degrees(tr.hdg)) % 360.0).tolist(),
                     "speed": tr.v.tolist(), "crashed": tr.crashed.tolist()},
            "pedestrians": {"x": pd.x.tolist(), "y": pd.y.tolist(), "alive": (pd.mode != DEAD).tolist(),
                            "visible": (pd.mode != HIDDEN).tolist()},
            "signals": {self.city.int_names[i]: {"east-west": COLOR_NAMES[self.colors[i, 0]],
                                                 "north-south": COLOR_NAMES[self.colors[i, 1]]}
                        for i in sig.tolist()},
        }

    def map_data(self) -> dict:
        return self.city.map_data()

    def state_hash(self) -> str:
        h = hashlib.sha256()
        car, tr, pd, sg = self.agent, self.traffic, self.peds, self.signals
        h.update(np.array([self.t, car.rx, car.ry, car.theta, car.v, car.wheel, car.wheel_target,
                           car.throttle, car.brake, self.level, self.m_distance], dtype=np.float64).tobytes())
        h.update(self.status.encode())
        for arr in (tr.path, tr.s, tr.v, tr.v0, tr.lat, tr.turn, tr.violate, tr.granted, tr.stopped_ok, tr.crashed,
                    tr.crash_t, tr.lc_cool, pd.mode, pd.block, pd.p, pd.dir, pd.speed, pd.x, pd.y, pd.prog,
                    pd.jay_p, pd.dead_t, sg.offset, sg.hold_end):
            h.update(np.ascontiguousarray(arr).tobytes())
        for name in sorted(self.rng):
            h.update(repr(self.rng[name].bit_generator.state).encode())
        return h.hexdigest()

    def config_toml(self) -> str:
        """The resolved scenario as TOML (load it back with sim.load_scenario(path))."""
        return dumps_toml(self.config)
