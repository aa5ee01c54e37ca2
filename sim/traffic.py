"""Drone cars: lane following, IDM car following, lane changes, turns, intersection rules and
violations, as structure-of-arrays state.

Contract: `Traffic(city, cfg, traffic_rng, violation_rng, spawn_rng)` holds one array per
attribute: `path` (lane or turn connector), `s` (m along it), `v`, `v0` (desired speed), `lat`
(m left of the path, non-zero while changing lanes), `turn` (planned movement at the lane's end),
`violate` (this approach ignores the control), `broke_rule` (this movement -- until 10 m down the
next lane -- ran a red light, rolled a stop sign, failed to yield or turned from the wrong lane),
`granted` (may cross the stop line), `crashed`,
and the derived pose `x`, `y`, `hdg`. `step(t, dt, colors, obstacles, agent_int, agent_approach,
agent_parked)` advances one tick and returns event dicts; the agent's car is traffic, or once
parked an obstacle (docs/sim.md, "Right of way and standoffs"). Each tick, in order: leaders are found by sorting every car and virtual
obstacle (the agent, pedestrians crossing a lane) on (path, s); intersection permissions are
granted; IDM accelerations include a stopped "leader" at the stop line when a car must stop; cars
move and cross onto connectors and out lanes (choosing the next turn with the traffic stream and
drawing a violation with the violations stream, once per approach); lane changes are made where
the target lane has room. Crashed cars stand still; `respawn` moves them elsewhere, out of sight.
"""

from __future__ import annotations

from bisect import bisect_left, insort

import numpy as np

from .citymap import LEFT, RIGHT, STRAIGHT
from .idm import idm_accel

HALF_LEN = 2.25
BIG = 1.0e4              # key = path * BIG + s (paths are shorter than BIG metres)
LAT_RATE = 1.2           # m/s of lateral motion during a lane change
TURN_WEIGHTS = np.array([0.25, 0.5, 0.25])   # right, straight, left


class Traffic:
    def __init__(self, city, cfg, traffic_rng, violation_rng, spawn_rng, n_random: int):
        self.city = city
        t = cfg["traffic"]
        self.p_illegal = t["illegal"]
        self.a, self.b = t["accel"], t["decel"]
        self.T, self.s0, self.delta = t["time_gap"], t["min_gap"], t["delta"]
        self.respawn_after = t["respawn"]
        self.lane_changes = t["lane_changes"]
        self.rng_t, self.rng_v, self.rng_s = traffic_rng, violation_rng, spawn_rng
        places = t["place"]
        n = len(places) + n_random
        self.n = n
        self.path = np.zeros(n, dtype=np.int64)
        self.s = np.zeros(n)
        self.v = np.zeros(n)
        self.v0 = np.zeros(n)
        self.lat = np.zeros(n)
        self.turn = np.full(n, STRAIGHT, dtype=np.int64)
        self.violate = np.zeros(n, dtype=bool)
        self.granted = np.zeros(n, dtype=bool)
        self.stopped_ok = np.zeros(n, dtype=bool)
        self.stopped_at = np.full(n, np.inf)      # time of that full stop at the line (inf: none yet)
        self.broke_rule = np.zeros(n, dtype=bool)   # ran a red, rolled a stop or turned illegally on this movement
        self.crashed = np.zeros(n, dtype=bool)
        self.crash_t = np.zeros(n)
        self.lc_cool = np.zeros(n)
        self.straight_only = np.zeros(n, dtype=bool)
        self.can_lc = np.full(n, bool(self.lane_changes))
        self.x = np.zeros(n); self.y = np.zeros(n); self.hdg = np.zeros(n)
        self.stats = {"approaches": 0, "violating_approaches": 0, "red_runs": 0, "stop_rolls": 0,
                      "illegal_turns": 0}
        speed, spread = t["speed"], t["speed_spread"]
        self.v0[:] = speed * (1.0 + spread * (2.0 * self.rng_t.random(n) - 1.0))
        for i, p in enumerate(places):
            s = city.seg_index.get(f"{p['street']}-{p['block']}")
            d = ("east", "north", "west", "south").index(p["direction"])
            if s is None or city.lane_id[s, d, min(p["lane"], city.n)] < 0 or p["lane"] > city.n:
                from .config import ScenarioError
                raise ScenarioError(f"traffic.place[{i}]: no lane {p['lane']} heading {p['direction']} on "
                                    f"{p['street']} block {p['block']} (streets: {', '.join(city.street_names)}; "
                                    f"blocks 1..{max(city.H, city.V) - 1}; lanes 1..{city.n})")
            self.path[i] = city.lane_id[s, d, p["lane"]]
            self.s[i] = min(p["offset"], city.stop_s - 1.0)
            self.v[i] = p["speed"]
            if p["set_speed"] > 0:
                self.v0[i] = p["set_speed"]
            self.straight_only[i] = p["turns"] == "straight"
            self.can_lc[i] = self.can_lc[i] and p["lane_changes"]
        self._ev = []
        self.t = 0.0
        self._half_len = np.full(n, HALF_LEN)
        self._true = np.ones(n, dtype=bool)
        self._control = city.control.tolist()

    # ------------------------------------------------------------------ spawning
    def place_random(self, idx: np.ndarray, avoid_xy, avoid_r: float, occupied_keys: np.ndarray) -> None:
        """Put cars idx on random free lane positions at least avoid_r from avoid_xy.

        Each car tries up to 50 random spots (lane, s) and takes the first whose key lane*BIG + s is
        at least 12 m from every occupied key and whose position is avoid_r from avoid_xy (else the
        50th).  The occupied keys are kept sorted, so a try looks at two neighbours (bisect) rather
        than every car placed so far: placing n cars is O(n log n), not O(n^2)."""
        city = self.city
        keys = sorted(float(k) for k in occupied_keys)
        for i in idx:
            for _ in range(50):
                lane = int(self.rng_s.integers(city.n_lanes_total))
                s = float(self.rng_s.uniform(5.0, city.stop_s - 5.0))
                k = lane * BIG + s
                pos = bisect_left(keys, k)
                if (pos < len(keys) and keys[pos] - k < 12.0) or (pos > 0 and k - keys[pos - 1] < 12.0):
                    continue
                if avoid_xy is not None:
                    x, y, _h = city.path_pose(np.array([lane]), np.array([s]))
                    if np.hypot(x[0] - avoid_xy[0], y[0] - avoid_xy[1]) < avoid_r:
                        continue
                break
            insort(keys, lane * BIG + s)
            self.path[i], self.s[i] = lane, s
            self.v[i] = 0.0
            self.lat[i] = 0.0
            self.crashed[i] = False
            self.granted[i] = False
            self.stopped_ok[i] = False
            self.stopped_at[i] = np.inf
            self.broke_rule[i] = False
        self._plan(np.asarray(idx, dtype=np.int64))
        self.update_pose()

    def keys(self) -> np.ndarray:
        return self.path * BIG + self.s

    def _plan(self, idx: np.ndarray) -> None:
        """Choose the movement at the end of the lane and draw this approach's violation."""
        if len(idx) == 0:
            return
        city = self.city
        lanes = self.path[idx]
        avail = city.lane_conn[lanes] >= 0
        w = avail * TURN_WEIGHTS
        w = w / w.sum(1, keepdims=True)
        u = self.rng_t.random(len(idx))
        turn = (u[:, None] > np.cumsum(w, 1)).sum(1)
        turn = np.minimum(turn, 2)
        so = self.straight_only[idx] & avail[:, STRAIGHT]
        turn[so] = STRAIGHT
        self.turn[idx] = turn
        self.violate[idx] = self.rng_v.random(len(idx)) < self.p_illegal
        self.granted[idx] = False
        self.stopped_ok[idx] = False
        self.stopped_at[idx] = np.inf
        self.stats["approaches"] += len(idx)
        self.stats["violating_approaches"] += int(self.violate[idx].sum())

    def update_pose(self) -> None:
        x, y, h = self.city.path_pose(self.path, self.s)
        self.x = x - np.sin(h) * self.lat
        self.y = y + np.cos(h) * self.lat
        self.hdg = h

    # ------------------------------------------------------------------ one tick
    def step(self, t, dt, colors, obstacles, agent_int: int, agent_approach=None, agent_parked=None,
             agent_waiting=None, agent_from=None):
        """obstacles: (path, s, v, half_len, car_like) arrays of virtual leaders (agent, pedestrians);
        agent_int: the intersection the agent is in, else -1; agent_approach: (intersection, direction)
        the agent is approaching within 35 m of its stop line, else None (left-turners yield to it);
        agent_parked: (x, y, heading) of the agent's car when it has stood still for PATIENCE s, else
        None: it is then an obstacle, not traffic -- drones go round it (lane changes) and cross an
        intersection it stands in when their movement passes clear of its body; agent_waiting:
        (intersection, time) when the agent's car stands at the line of an all-way stop since that
        time and is not parked -- drones that stopped there later wait for it (first come, first
        served); agent_from: (intersection, direction) of the approach the agent's car is in the box
        of, or over the line of, from (only for the fault rule of a violator turning left)."""
        city = self.city
        self.t = t
        ev = []
        n = self.n
        on_lane = city.path_kind[self.path] == 0
        ob_path, ob_s, ob_v, ob_hl, ob_like = obstacles
        all_path = np.concatenate([self.path, ob_path])
        all_s = np.concatenate([self.s, ob_s])
        all_v = np.concatenate([np.where(self.crashed, 0.0, self.v), ob_v])
        all_hl = np.concatenate([self._half_len, ob_hl])
        key = all_path * BIG + all_s
        order = key.argsort(kind="stable")
        sp = all_path[order]
        same = sp[1:] == sp[:-1]
        leader = np.full(len(key), -1, dtype=np.int64)
        leader[order[:-1][same]] = order[1:][same]
        leader = leader[:n]
        # first entity on each path, for cars whose leader is on the next path
        first = np.full(city.n_paths, -1, dtype=np.int64)
        starts = np.ones(len(sp), dtype=bool)   # not concatenate((True,), ...): with nothing on the roads sp is empty
        starts[1:] = ~same
        first[sp[starts]] = order[starts]
        conn = city.lane_conn[np.where(on_lane, self.path, 0), self.turn]
        nxt = np.where(on_lane, conn, city.path_out[self.path])
        has = leader >= 0
        lead = np.where(has, leader, np.where(nxt >= 0, first[np.maximum(nxt, 0)], -1))
        found = lead >= 0
        lead = np.maximum(lead, 0)
        # gaps to a leader on the same path and to one on the next path, each as it always was computed
        ls = all_s[lead]
        gap = np.where(has, ls - self.s, (city.path_len[self.path] - self.s) + ls) - HALF_LEN - all_hl[lead]
        gap = np.where(found, gap, np.inf)
        vl = np.where(found, all_v[lead], self.v)
        lead_is_car = has & np.concatenate([self._true, ob_like])[lead]

        # ---------------------------------------------------- intersection permissions
        # a granted car that a car not granted (a drone, or the agent's car) has got in front of (by
        # a lane change) cannot cross before it: its grant lapses until it is at the front again -- else it counts as in the
        # box while it waits behind that car, and the box is never free for the other ways (busy
        # city, seed 2, cycle ~10,500: a violator granted 28 m out, a car changed lanes in front of
        # it, and the whole all-way stop i-4-0 stood for good)
        behind = (self.granted & on_lane & has).nonzero()[0]
        if len(behind):
            ahead = leader[behind]
            drone = ahead < n
            like = np.concatenate([np.zeros(n, dtype=bool), ob_like])[ahead]   # the agent's car: never granted
            not_granted = np.where(drone, ~self.granted[np.minimum(ahead, n - 1)], like)
            self.granted[behind[not_granted]] = False
        stop_gap = self._permissions(on_lane, has, colors, agent_int, ev, agent_approach, agent_parked,
                                     agent_waiting, (first, all_s, all_v, all_hl))
        use_stop = stop_gap < gap
        gap = np.where(use_stop, stop_gap, gap)
        vl = np.where(use_stop, 0.0, vl)
        acc = idm_accel(self.v, self.v0, gap, self.v - vl, self.a, self.b, self.T, self.s0, self.delta)
        acc = np.minimum(np.maximum(acc, -9.0), self.a)
        v_new = np.maximum(self.v + acc * dt, 0.0)
        v_new[self.crashed] = 0.0
        ds = 0.5 * (self.v + v_new) * dt
        old_s = self.s
        self.s = self.s + ds
        self.v = v_new
        # stop sign: a full stop near the line counts
        near = on_lane & (city.stop_s - old_s - HALF_LEN < 4.0) & (self.v < 0.3)
        self.stopped_at[near & ~self.stopped_ok] = t
        self.stopped_ok |= near
        self._cross_stop_line(on_lane, old_s, colors, ev, agent_int, agent_approach, agent_from)
        # a rule broken on a movement stays broken until the car is well clear of that box (10 m
        # down its next lane): a crash just as it leaves the box is still its fault (default city,
        # seed 1, cycle 94,067: a car that ran a red light hit the agent as it left the box)
        now_on_lane = city.path_kind[self.path] == 0
        self.broke_rule[now_on_lane & (self.s > 10.0) & (self.s < city.stop_s - 5.0)] = False
        self._transitions(on_lane, ev)
        self.lat = np.sign(self.lat) * np.maximum(np.abs(self.lat) - LAT_RATE * dt, 0.0)
        self.lc_cool -= dt
        if self.lane_changes:
            self._lane_changes(key[order], order, all_s, all_v, n, gap, vl, lead_is_car, leader,
                               agent_parked is not None)
        self.update_pose()
        return ev

    def _permissions(self, on_lane, has_same_lane_leader, colors, agent_int, ev, agent_approach=None,
                     agent_parked=None, agent_waiting=None, exits=None):
        """Grant crossings for this tick; the distance to the stop line each car must stop at.

        exits: (first entity on each path, s, v, half length of every entity) from the leader sort,
        for the rule that keeps the box clear: a car is granted only when its out lane has room
        for it behind the last car there, counting the cars already in the box bound for it."""
        city = self.city
        n = self.n
        inter = city.path_int[self.path]
        d = city.path_dir[self.path]
        d_stop = city.stop_s - self.s - HALF_LEN
        approaching = on_lane & ~self.crashed
        front = (approaching & ~has_same_lane_leader & ~self.granted & (d_stop < 40.0)).nonzero()[0].tolist()
        # Left-turners granted further out keep yielding until they reach their stop line: the
        # grant is withdrawn while oncoming traffic comes and they can still stop comfortably.
        granted_left = (approaching & self.granted & ~self.violate & (self.turn == LEFT)).nonzero()[0].tolist()
        if not front and not granted_left:
            return np.where(approaching & ~self.granted & (d_stop < 60.0), np.maximum(d_stop, 0.0), np.inf)
        # occupancy (cars inside or granted) per intersection and approach direction
        ni = len(city.int_names)
        inside = (~on_lane) | self.granted
        occ = np.bincount((inter * 4 + d)[inside], minlength=4 * ni).reshape(ni, 4)
        if agent_int >= 0 and agent_parked is None:
            occ[agent_int] += 1
        elif agent_int >= 0:
            # a parked agent is an obstacle: a front car there whose movement would touch it waits
            # (its lane is taken out of the loop); the others decide as if the box were empty
            front = [i for i in front if int(inter[i]) != agent_int or self._clear_of(i, agent_parked)]
        # The decisions for these few cars run in plain Python: at small fleets that is cheaper than
        # ~40 numpy calls on whole arrays, and it does the same comparisons and IEEE +, -, *, / as
        # the array code it replaced (v * v is what numpy computes for v ** 2), so it is bit-identical.
        inter_l, d_l, ds_l, v_l = inter.tolist(), d.tolist(), d_stop.tolist(), self.v.tolist()
        violate, turn, stopped_ok = self.violate.tolist(), self.turn.tolist(), self.stopped_ok.tolist()
        control, colors, occ_l, b = self._control, colors.tolist(), occ.tolist(), self.b
        grant, left_go, waiting_left, stop_ints = [], [], [], set()
        # first come, first served: at an all-way stop the car that stopped first is considered
        # first (index order among equals and among cars that have not stopped)
        stopped_at = self.stopped_at.tolist()
        front.sort(key=lambda i: (stopped_at[i], i))
        if agent_waiting is not None and control[agent_waiting[0]] != 2:
            # the agent's car stopped at this all-way stop (or uncontrolled intersection) before
            # any drone waiting there: the turn is its own, so no drone is granted there this tick
            wait_int, since = agent_waiting
            if not any(inter_l[i] == wait_int and stopped_ok[i] and stopped_at[i] <= since for i in front):
                stop_ints.add(wait_int)
        has_room = self._exit_room(inside, exits)
        for i in front:
            it, di, ds, vi = inter_l[i], d_l[i], ds_l[i], v_l[i]
            ctl = control[it]
            if not has_room(i):
                # its out lane is full up to the box: entering would block the box for the
                # crossing streams (gridlock), so it waits; it does not hold the others up
                continue
            if violate[i]:                    # violators go regardless of the control
                if ds < 30.0:
                    grant.append(i)
            elif ctl == 2:                    # signals
                col = colors[it][di % 2]
                o = occ_l[it]
                if (col == 0 or (col == 1 and not ds > vi * vi / (2.0 * b) - 0.5)) and o[(di + 1) % 4] + o[(di + 3) % 4] == 0:
                    (left_go if turn[i] == LEFT else grant).append(i)
            elif (ctl == 1 and stopped_ok[i]) or (ctl == 0 and ds < max(8.0, vi * vi / (2 * b) + 4.0)):
                # stop signs and uncontrolled: one grant per intersection per tick, when clear
                if it not in stop_ints and sum(occ_l[it]) - occ_l[it][di] == 0:
                    stop_ints.add(it)
                    grant.append(i)
                elif stopped_ok[i]:
                    # it has stopped at its line and waits for the box: no car that came after it
                    # (the queue behind the cars in the box, ever renewed) goes before it, so a
                    # steady stream one way cannot starve the other ways for good
                    stop_ints.add(it)
        for i in granted_left:
            ds, vi = ds_l[i], v_l[i]
            if control[inter_l[i]] == 2 and ds > 0.5 and ds > vi * vi / (2.0 * b) - 0.5:
                waiting_left.append(i)
        if left_go or waiting_left:
            # oncoming cars close to their stop line and moving (an oncoming left-turner passes in
            # front, so it does not count)
            onc = approaching & (d_stop < 35.0) & (self.v > 1.0) & (self.turn != LEFT)
            busy = np.zeros((len(city.int_names), 4), dtype=bool)
            busy[inter[onc], d[onc]] = True
            # the agent's car is oncoming traffic too -- even standing at the line, as when its light
            # has just turned green: a left-turner that went then would turn across it
            if agent_approach is not None:
                busy[agent_approach] = True
            for i in left_go:
                opp = (d_l[i] + 2) % 4
                if not (busy[inter_l[i], opp] or occ_l[inter_l[i]][opp] > 0):
                    grant.append(i)
            for i in waiting_left:
                if busy[inter_l[i], (d_l[i] + 2) % 4]:
                    self.granted[i] = False
        self.granted[grant] = True
        must_stop = approaching & ~self.granted & (d_stop < 60.0)
        return np.where(must_stop, np.maximum(d_stop, 0.0), np.inf)

    def _exit_room(self, inside, exits):
        """A function: whether car i's out lane (after its planned movement) has room for it."""
        if exits is None:
            return lambda i: True
        city = self.city
        first, all_s, all_v, all_hl = exits
        # the out lane of each car inside the box or granted into it
        on_lane = city.path_kind[self.path] == 0
        conn = np.where(on_lane, city.lane_conn[np.where(on_lane, self.path, 0), self.turn], self.path)
        bound = np.bincount(city.path_out[conn[inside & (conn >= 0)]], minlength=city.n_paths)
        lane_conn, path_out, path, turn = city.lane_conn, city.path_out, self.path, self.turn
        need = 2 * HALF_LEN + self.s0

        def has_room(i: int) -> bool:
            c = int(lane_conn[path[i], turn[i]])
            if c < 0:
                return True
            out = int(path_out[c])
            f = int(first[out])
            if f < 0 or all_v[f] > 3.0:
                return True
            return all_s[f] - all_hl[f] >= (bound[out] + 1) * need
        return has_room

    def first_at_stop(self, it: int, since: float) -> bool:
        """Whether an agent's car that came to a stop at a line of all-way stop `it` at time `since`
        has the turn there: no drone is inside that box or granted into it, and none stopped at one
        of its lines at or before `since` (that one goes first)."""
        city = self.city
        here = (city.path_int[self.path] == it) & ~self.crashed
        on_lane = city.path_kind[self.path] == 0
        busy = here & (~on_lane | self.granted)
        earlier = here & on_lane & self.stopped_ok & (self.stopped_at <= since)
        return not bool((busy | earlier).any())

    def _clear_of(self, i: int, body) -> bool:
        """Whether car i's movement through its next intersection (the connector of its planned
        turn) keeps its body clear of a car body at body = (x, y, heading): at each sample point of
        the connector, along its heading, the drone's body grown by 0.4 m a side (and by the
        spacing of the points along it) does not overlap that body."""
        from .collisions import boxes_overlap
        city = self.city
        conn = int(city.lane_conn[self.path[i], self.turn[i]])
        if conn < 0:
            conn = int(city.lane_conn[self.path[i]].max())
        pts = city.pts[conn]
        hdg = np.append(city.path_hdg[conn], city.path_hdg[conn][-1])
        k = len(pts)
        step = float(city.path_len[conn]) / (k - 1)
        bx, by, h = body
        hit = boxes_overlap(pts[:, 0], pts[:, 1], hdg, 2 * HALF_LEN + 0.8 + step, 0.9 * 2 + 0.8,
                            np.full(k, bx), np.full(k, by), np.full(k, h), 4.5, 1.8)
        return not hit.any()

    def _cross_stop_line(self, on_lane, old_s, colors, ev, agent_int=-1, agent_approach=None, agent_from=None):
        city = self.city
        crossed = on_lane & (old_s < city.stop_s) & (self.s >= city.stop_s) & ~self.crashed
        if not crossed.any():
            return
        for i in (crossed & self.violate).nonzero()[0]:
            it = city.path_int[self.path[i]]
            ctl = city.control[it]
            if ctl == 2 and colors[it, city.path_dir[self.path[i]] % 2] == 2:
                self.stats["red_runs"] += 1
                self.broke_rule[i] = True
                ev.append({"kind": "car-ran-red-light", "car": f"car{i + 1}", "intersection": city.int_names[it],
                           "text": f"car{i + 1} ran the red light at {city.int_names[it]}"})
            elif ctl == 1 and not self.stopped_ok[i]:
                self.stats["stop_rolls"] += 1
                self.broke_rule[i] = True
                ev.append({"kind": "car-rolled-stop-sign", "car": f"car{i + 1}", "intersection": city.int_names[it],
                           "text": f"car{i + 1} rolled the stop sign at {city.int_names[it]}"})
            elif (ctl == 0 and self._box_taken_across(i, it, agent_int)) or (
                    ctl == 2 and self.turn[i] == LEFT and self._agent_oncoming(i, it, agent_approach, agent_from)):
                # a violator goes without yielding: without controls, into a box that a car of
                # another direction (or the agent's car) is in; turning left on green, across the
                # agent's car coming the other way (default city, seed 1, cycle 94,067)
                self.broke_rule[i] = True
                ev.append({"kind": "car-failed-to-yield", "car": f"car{i + 1}", "intersection": city.int_names[it],
                           "text": f"car{i + 1} failed to yield at {city.int_names[it]}"})

    def _agent_oncoming(self, i: int, it: int, agent_approach, agent_from=None) -> bool:
        """Whether the agent's car approaches intersection it (within 35 m or 4 s of its line, as
        left-turners yield to it), or is in its box, from the direction opposite car i's."""
        opposite = (it, (int(self.city.path_dir[self.path[i]]) + 2) % 4)
        return any(a is not None and tuple(a) == opposite for a in (agent_approach, agent_from))

    def _box_taken_across(self, i: int, it: int, agent_int: int) -> bool:
        """Whether the agent's car or a drone coming from another direction than car i's is in the
        box of intersection it."""
        if agent_int == it:
            return True
        city = self.city
        d = city.path_dir[self.path[i]]
        inside = (city.path_kind[self.path] == 1) & (city.path_int[self.path] == it) & ~self.crashed
        return bool((inside & (city.path_dir[self.path] != d)).any())

    def _transitions(self, on_lane, ev):
        city = self.city
        over = self.s >= city.path_len[self.path]
        if not over.any():
            return
        lane_end = (over & on_lane).nonzero()[0]
        if len(lane_end):
            lanes = self.path[lane_end]
            conn = city.lane_conn[lanes, self.turn[lane_end]]
            illegal = ~city.path_legal[np.maximum(conn, 0)] | (conn < 0)
            fix = illegal & ~self.violate[lane_end]
            straight = city.lane_conn[lanes, STRAIGHT]
            conn = np.where(fix & (straight >= 0), straight, conn)
            conn = np.where(conn < 0, city.lane_conn[lanes].max(1), conn)
            for j in (~city.path_legal[conn]).nonzero()[0]:
                i = lane_end[j]
                self.stats["illegal_turns"] += 1
                self.broke_rule[i] = True
                ev.append({"kind": "car-illegal-turn", "car": f"car{i + 1}",
                           "intersection": city.int_names[city.path_int[conn[j]]],
                           "text": f"car{i + 1} turned from the wrong lane at {city.int_names[city.path_int[conn[j]]]}"})
            self.s[lane_end] -= city.path_len[lanes]
            self.path[lane_end] = conn
            self.lat[lane_end] = 0.0
        conn_end = (over & ~on_lane).nonzero()[0]
        if len(conn_end):
            c = self.path[conn_end]
            self.s[conn_end] -= city.path_len[c]
            self.path[conn_end] = city.path_out[c]
            self._plan(conn_end)

    def _lane_changes(self, skeys, order, all_s, all_v, n, gap, vl, lead_is_car, leader, agent_parked=False):
        city = self.city
        on_lane = city.path_kind[self.path] == 0
        lane = city.path_lane[self.path]
        ok = (on_lane & ~self.crashed & ~self.granted & self.can_lc & (self.lc_cool <= 0)
              & (self.lat == 0.0) & (self.s < city.stop_s - 20.0) & (self.s > 3.0))
        if not ok.any():
            return
        # The rest runs in plain Python over the few eligible cars: at small fleets the ~45 numpy
        # calls this took on whole arrays cost more than the loop (comparisons and the same IEEE
        # +, * as before, so the decisions are bit-identical).
        turn, lanes, violate, v0, v, s = (a.tolist() for a in (self.turn, lane, self.violate, self.v0, self.v, self.s))
        path, crashed = self.path.tolist(), self.crashed.tolist()
        gap, vl, lead_is_car, leader = gap.tolist(), vl.tolist(), lead_is_car.tolist(), leader.tolist()
        lane_left, lane_right, path_lane, n_lanes = city.lane_left, city.lane_right, city.path_lane, city.n
        sk = skeys.tolist()
        m = len(sk)
        taken = set()          # at most one car per target lane per tick (two could otherwise merge into one gap)
        for i in ok.nonzero()[0].tolist():
            t = turn[i]
            if t == RIGHT:
                target = lane_right[path[i]] if lanes[i] > 1 and not violate[i] else -1
            elif t == LEFT:
                target = lane_left[path[i]] if lanes[i] < n_lanes and not violate[i] else -1
            else:
                li, vli = leader[i], vl[i]
                # a parked agent's car (obstacle 0, the first after the n drones) is passed like a crashed one
                slow = (li >= 0 and gap[i] < 40.0 and lead_is_car[i] and (
                    (li < n and crashed[li]) or (li >= n and agent_parked)
                    or (vli > 0.5 and vli < 0.7 * v0[i] and v0[i] > vli + 1.0)))
                if not slow:
                    continue
                target = lane_left[path[i]]
                if target < 0:
                    target = lane_right[path[i]]
            if target < 0 or target in taken:
                continue
            target = int(target)
            si = s[i]
            pos = bisect_left(sk, target * BIG + si)
            if pos < m and sk[pos] // BIG == target and not all_s[order[pos]] - si > 2 * HALF_LEN + 3.0 + 0.5 * v[i]:
                continue
            if pos > 0 and sk[pos - 1] // BIG == target and not (
                    si - all_s[order[pos - 1]] > 2 * HALF_LEN + 3.0 + 1.0 * all_v[order[pos - 1]]):
                continue
            taken.add(target)
            self.lat[i] = -city.lw if path_lane[target] > path_lane[path[i]] else city.lw
            self.path[i] = target
            self.lc_cool[i] = 4.0

    def respawn(self, t, agent_xy, sight, occupied_keys) -> list:
        """Move cars crashed for `respawn` s elsewhere; occupied_keys: array, or a function giving it."""
        if not self.crashed.any():
            return []
        due = (self.crashed & (t - self.crash_t >= self.respawn_after)).nonzero()[0]
        if len(due) == 0:
            return []
        if callable(occupied_keys):
            occupied_keys = occupied_keys()
        self.place_random(due, agent_xy, sight, occupied_keys)
        return [{"kind": "respawn", "object": f"car{i + 1}", "text": f"car{i + 1} respawned"} for i in due]
