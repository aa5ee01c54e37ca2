"""Pedestrians: walk block sidewalk rings, cross at crosswalks when their signal allows, jaywalk
mid-block with the configured probability, ignore cars, die when hit, respawn later.

Contract: `Pedestrians(city, cfg, ped_rng, spawn_rng, n_reserved)`; arrays `mode` (WALK, WAIT,
CROSS, DEAD, HIDDEN), `block`, `p` (perimeter parameter on the block's ring, counter-clockwise
from the south-west corner), `dir` (+1 counter-clockwise, -1 clockwise), `speed`, pose `x`, `y`,
`hdg`, and the straight line of a crossing. `step(t, dt, red_remaining)` moves everyone and
returns events; `red_remaining` is the [intersection, axis] array of `Signals.red_remaining` or a
function (intersection, axis) -> seconds, asked only when somebody reaches a corner or waits. All random draws (corner choices, jaywalk decisions, speeds) use the pedestrian
stream; respawn positions use their own spawn stream. `stats` counts jaywalk decisions (one per
sidewalk side walked that faces a block across the street) and jaywalks. `obstacles()` gives, for
drones, a stopped virtual leader on every lane a crossing pedestrian is on or still has to cross.
`n_reserved` hidden pedestrians at the end of the arrays are for scenario events (`inject`).
"""

from __future__ import annotations

import math

import numpy as np

WALK, WAIT, CROSS, DEAD, HIDDEN = 0, 1, 2, 3, 4
RADIUS = 0.3
# corner q of a block ring: x/y sign (-1 west/south, +1 east/north)
CSX = np.array([-1, 1, 1, -1])
CSY = np.array([-1, -1, 1, 1])


class _Indexable:
    """Lets a function f(intersection, axis) stand in for the red_remaining array."""
    __slots__ = ("f",)

    def __init__(self, f):
        self.f = f

    def __getitem__(self, key):
        return self.f(*key)


class Pedestrians:
    def __init__(self, city, cfg, rng, spawn_rng, n_reserved: int = 0):
        self.city = city
        pc = cfg["pedestrians"]
        self.rng, self.rng_s = rng, spawn_rng
        self.p_jay = pc["jaywalk"]
        self.respawn_after = pc["respawn"]
        places = pc["place"]
        n_rand = pc["count"] if city.blocks else 0
        n = len(places) + n_rand + n_reserved
        self.n = n
        self.n_reserved = n_reserved
        self.next_reserved = n - n_reserved
        self.mode = np.full(n, WALK, dtype=np.int64)
        self.block = np.zeros(n, dtype=np.int64)
        self.p = np.zeros(n)
        self.dir = np.ones(n)
        self.speed = np.clip(pc["speed"] * (1 + 0.15 * rng.standard_normal(n)), 0.5 * pc["speed"], 1.6 * pc["speed"])
        self.x = np.zeros(n); self.y = np.zeros(n); self.hdg = np.zeros(n)
        self.lx0 = np.zeros(n); self.ly0 = np.zeros(n); self.lx1 = np.zeros(n); self.ly1 = np.zeros(n)
        self.prog = np.zeros(n)
        self.cross_len = np.ones(n)
        self.cross_to_block = np.full(n, -1, dtype=np.int64)
        self.cross_to_p = np.zeros(n)
        self.wait_axis = np.zeros(n, dtype=np.int64)
        self.wait_int = np.zeros(n, dtype=np.int64)
        self.jay_p = np.full(n, np.nan)
        self.dead_t = np.zeros(n)
        self.stats = {"jaywalk_decisions": 0, "jaywalks": 0, "crossings": 0}
        self._geo = None                  # static map data as Python lists, for obstacle_lists()
        self.Ls = city.ring_side
        for i, pl in enumerate(places):
            k, m = pl["block"]
            if (k, m) not in city.block_index:
                from .config import ScenarioError
                raise ScenarioError(f"pedestrians.place[{i}].block must be [column, row] with column "
                                    f"0..{city.V - 2} and row 0..{city.H - 2}; got {pl['block']}")
            self.block[i] = city.block_index[(k, m)]
            self.p[i] = pl["position"] % (4 * self.Ls)
            self.dir[i] = 1.0 if pl["direction"] >= 0 else -1.0
        rnd = np.arange(len(places), len(places) + n_rand)
        if len(rnd):
            self.block[rnd] = rng.integers(len(city.blocks), size=len(rnd))
            self.p[rnd] = rng.random(len(rnd)) * 4 * self.Ls
            self.dir[rnd] = np.where(rng.random(len(rnd)) < 0.5, 1.0, -1.0)
        self.mode[n - n_reserved:] = HIDDEN
        self._ring_pose(np.arange(n - n_reserved))
        for i in range(n - n_reserved):
            self._new_side(i)

    # ------------------------------------------------------------------ geometry helpers
    def _ring_pose(self, idx, p=None, dirs=None):
        """Pose of pedestrians idx on their rings; p, dirs: self.p[idx], self.dir[idx] if at hand."""
        if len(idx) == 0:
            return
        p = self.p[idx] if p is None else p
        x, y, side = self.city.ring_point(self.block[idx], p, with_side=True)
        base = (side % 4) * (math.pi / 2)
        self.hdg[idx] = np.where((self.dir[idx] if dirs is None else dirs) > 0, base, base + math.pi)
        self.x[idx], self.y[idx] = x, y

    def _neighbour(self, b: int, dk: int, dm: int) -> int:
        k, m = self.city.blocks[b]
        return self.city.block_index.get((k + dk, m + dm), -1)

    def _new_side(self, i: int) -> None:
        """On starting a side of the ring: decide whether to jaywalk somewhere along it."""
        self.jay_p[i] = np.nan
        Ls = self.Ls
        pm = self.p[i] % (4 * Ls)
        side = int(pm // Ls) % 4
        if self.dir[i] < 0 and abs(pm - side * Ls) < 1e-6:
            side = (side - 1) % 4                 # walking clockwise from a corner: the side behind it
        dk, dm = ((0, -1), (1, 0), (0, 1), (-1, 0))[side]
        if self._neighbour(self.block[i], dk, dm) < 0:
            return
        self.stats["jaywalk_decisions"] += 1
        if self.rng.random() < self.p_jay:
            self.stats["jaywalks"] += 1
            self.jay_p[i] = side * Ls + Ls * self.rng.uniform(0.2, 0.8)

    def _start_cross(self, i, x1, y1, to_block, to_p):
        self.mode[i] = CROSS
        self.lx0[i], self.ly0[i] = self.x[i], self.y[i]
        self.lx1[i], self.ly1[i] = x1, y1
        self.cross_len[i] = max(math.hypot(x1 - self.x[i], y1 - self.y[i]), 1e-6)
        self.prog[i] = 0.0
        self.cross_to_block[i] = to_block
        self.cross_to_p[i] = to_p
        self.hdg[i] = math.atan2(y1 - self.y[i], x1 - self.x[i])

    # ------------------------------------------------------------------ one tick
    def step(self, t, dt, red_remaining) -> list:
        ev = []
        if callable(red_remaining):
            red_remaining = _Indexable(red_remaining)
        city, Ls = self.city, self.Ls
        walk = (self.mode == WALK).nonzero()[0]
        if len(walk):
            old = self.p[walk]
            dw = self.dir[walk]
            new = old + dw * self.speed[walk] * dt
            # corners passed (a corner is a multiple of Ls)
            qo, qn = old / Ls, new / Ls
            nc = np.floor(qn)
            hit_corner = np.where(dw > 0, nc > np.floor(qo), np.ceil(qn) < np.ceil(qo))
            jp = self.jay_p[walk]
            hit_jay = (np.minimum(old, new) <= jp) & (jp <= np.maximum(old, new))   # False where jp is nan
            self.p[walk] = pw = np.mod(new, 4 * Ls)
            self._ring_pose(walk, pw, dw)
            for j in hit_jay.nonzero()[0]:
                self._jaywalk(walk[j], jp[j], t, ev)
            for j in (hit_corner & ~hit_jay).nonzero()[0]:
                i = walk[j]
                corner = nc[j] if self.dir[i] > 0 else np.ceil(new[j] / Ls)
                self.p[i] = np.mod(corner * Ls, 4 * Ls)
                self._ring_pose(np.array([i]))
                self._corner(i, int(corner) % 4, red_remaining, ev, t)
        wait = (self.mode == WAIT).nonzero()[0]
        for i in wait:
            if red_remaining[self.wait_int[i], self.wait_axis[i]] * self.speed[i] >= self.cross_len_pending(i):
                self._go(i, ev, t)
        # crossings, one pedestrian at a time: only a few cross at once, and the same arithmetic on
        # scalars beats ~25 numpy calls on short arrays
        for i in (self.mode == CROSS).nonzero()[0].tolist():
            self.prog[i] = prog = self.prog[i] + self.speed[i] * dt
            f = min(prog / self.cross_len[i], 1.0)
            self.x[i] = self.lx0[i] + (self.lx1[i] - self.lx0[i]) * f
            self.y[i] = self.ly0[i] + (self.ly1[i] - self.ly0[i]) * f
            if not f >= 1.0:
                continue
            b = self.cross_to_block[i]
            if b < 0:
                self.mode[i] = HIDDEN
                continue
            self.mode[i] = WALK
            self.block[i] = b
            self.p[i] = self.cross_to_p[i]
            self.dir[i] = 1.0 if self.rng.random() < 0.5 else -1.0
            self._ring_pose(np.array([i]))
            self._new_side(i)
        return ev

    def cross_len_pending(self, i) -> float:
        return 2 * self.city.ring_inset + 1.0

    def _corner(self, i, q, red_remaining, ev, t):
        b = self.block[i]
        k, m = self.city.blocks[b]
        options = [None]
        nb_h = self._neighbour(b, int(CSX[q]), 0)          # across the avenue at this corner
        nb_v = self._neighbour(b, 0, int(CSY[q]))          # across the street
        if nb_h >= 0:
            options.append(("h", nb_h))
        if nb_v >= 0:
            options.append(("v", nb_v))
        choice = options[int(self.rng.integers(len(options)))]
        if choice is None:
            self._new_side(i)
            return
        kind, nb = choice
        tq = {0: 1, 1: 0, 2: 3, 3: 2}[q] if kind == "h" else {0: 3, 3: 0, 1: 2, 2: 1}[q]
        it = (k + (CSX[q] > 0)) + (m + (CSY[q] > 0)) * self.city.V
        self.cross_to_block[i] = nb
        self.cross_to_p[i] = tq * self.Ls
        self.wait_int[i] = it
        self.wait_axis[i] = 1 if kind == "h" else 0        # the traffic axis being crossed
        if self.city.control[it] == 2:
            self.mode[i] = WAIT
            self.jay_p[i] = np.nan
            if red_remaining[it, self.wait_axis[i]] * self.speed[i] >= self.cross_len_pending(i):
                self._go(i, ev, t)
        else:
            self._go(i, ev, t)

    def _go(self, i, ev, t):
        nb, to_p = self.cross_to_block[i], self.cross_to_p[i]
        x1, y1 = self.city.ring_point(np.array([nb]), np.array([to_p]))
        self.stats["crossings"] += 1
        self._start_cross(i, float(x1[0]), float(y1[0]), nb, to_p)
        ev.append({"kind": "pedestrian-crossing", "object": f"ped{i + 1}",
                   "text": f"ped{i + 1} steps onto the crosswalk at {self.city.int_names[self.wait_int[i]]}"})

    def _jaywalk(self, i, jp, t, ev):
        Ls = self.Ls
        side = int(jp // Ls) % 4
        tpos = jp - side * Ls
        dk, dm = ((0, -1), (1, 0), (0, 1), (-1, 0))[side]
        nb = self._neighbour(self.block[i], dk, dm)
        self.jay_p[i] = np.nan
        if nb < 0:
            return
        self.p[i] = jp
        self._ring_pose(np.array([i]))
        to_side = (side + 2) % 4
        to_p = to_side * Ls + (Ls - tpos)
        x1, y1 = self.city.ring_point(np.array([nb]), np.array([to_p]))
        self._start_cross(i, float(x1[0]), float(y1[0]), nb, to_p)
        ev.append({"kind": "jaywalk", "object": f"ped{i + 1}", "text": f"ped{i + 1} jaywalks across the street"})

    # ------------------------------------------------------------------ scenario hook
    def inject(self, x0, y0, x1, y1, speed, t) -> int | None:
        """Bring a reserved pedestrian in at (x0, y0), crossing to (x1, y1), then onto that block."""
        if self.next_reserved >= self.n:
            return None
        i = self.next_reserved
        self.next_reserved += 1
        self.x[i], self.y[i] = x0, y0
        self.speed[i] = speed
        bx, by = int(math.floor(x1 / self.city.B)), int(math.floor(y1 / self.city.B))
        b = self.city.block_index.get((bx, by), -1)
        to_p = self._ring_param(b, x1, y1) if b >= 0 else 0.0
        if b >= 0:
            px, py = self.city.ring_point(np.array([b]), np.array([to_p]))
            x1, y1 = float(px[0]), float(py[0])
        self._start_cross(i, x1, y1, b, to_p)
        return i

    def _ring_param(self, b, x, y) -> float:
        Ls = self.Ls
        x0 = self.city.block_x0[b] + self.city.ring_inset
        y0 = self.city.block_y0[b] + self.city.ring_inset
        u, w = min(max(x - x0, 0), Ls), min(max(y - y0, 0), Ls)
        d = [abs(y - y0), abs(x - (x0 + Ls)), abs(y - (y0 + Ls)), abs(x - x0)]
        side = int(np.argmin(d))
        return (u, Ls + w, 2 * Ls + (Ls - u), 3 * Ls + (Ls - w))[side]

    # ------------------------------------------------------------------ for drones and the world
    def kill(self, i, t):
        self.mode[i] = DEAD
        self.dead_t[i] = t

    def respawn(self, t, agent_xy, sight) -> list:
        dead = self.mode == DEAD
        if not dead.any():
            return []
        due = (dead & (t - self.dead_t >= self.respawn_after)).nonzero()[0]
        ev = []
        for i in due:
            for _ in range(50):
                b = int(self.rng_s.integers(len(self.city.blocks)))
                p = float(self.rng_s.random() * 4 * self.Ls)
                x, y = self.city.ring_point(np.array([b]), np.array([p]))
                if math.hypot(x[0] - agent_xy[0], y[0] - agent_xy[1]) >= sight:
                    break
            self.block[i], self.p[i], self.mode[i] = b, p, WALK
            self._ring_pose(np.array([i]))
            self._new_side(i)
            ev.append({"kind": "respawn", "object": f"ped{i + 1}", "text": f"ped{i + 1} respawned"})
        return ev

    def obstacles(self):
        """(path, s) of a stopped virtual leader on every lane a crossing pedestrian blocks."""
        paths, ss = self.obstacle_lists()
        return np.array(paths, dtype=np.int64), np.array(ss, dtype=float)

    def obstacle_lists(self):
        """`obstacles()` as two Python lists (plain Python: few pedestrians cross at a time)."""
        idx = (self.mode == CROSS).nonzero()[0]
        if len(idx) == 0:
            return [], []
        city = self.city
        g = self._geo
        if g is None:
            n, lw = city.n, city.lw
            lane_off = [(n - i + 0.5) * lw for i in range(1, n + 1)]   # lane i's offset right of centre
            g = self._geo = (city.h_seg.tolist(), city.v_seg.tolist(), city.seg_x0.tolist(), city.seg_y0.tolist(),
                             city.seg_x1.tolist(), city.seg_y1.tolist(), city.lane_id.tolist(), lane_off)
        h_seg, v_seg, sx0, sy0, sx1, sy1, lane_id, lane_off = g
        B, hw, lw = city.B, city.hw, city.lw
        half_lw = lw / 2
        peds = list(zip(self.x[idx].tolist(), self.y[idx].tolist(), self.lx1[idx].tolist(), self.ly1[idx].tolist()))
        paths, ss = [], []
        for horiz in (True, False):
            nmax = city.H if horiz else city.V
            kmax = (city.V if horiz else city.H) - 1
            # right-hand traffic: eastbound lanes lie south of the centre line, northbound east of it
            pos_side = [-o for o in lane_off] if horiz else lane_off
            neg_side = [-c for c in pos_side]
            dpos, dneg = (0, 2) if horiz else (1, 3)
            for x, y, x1, y1 in peds:
                if horiz:
                    along, across, end_across = x, y, y + (y1 - y)
                else:
                    along, across, end_across = y, x, x + (x1 - x)
                r = round(across / B)
                u = across - r * B                               # + north (horiz) / + east (vert)
                k = math.floor(along / B)
                if not (abs(u) <= hw + 1.0 and 0 <= r < nmax and 0 <= k < kmax
                        and abs(along - k * B - B / 2) <= B / 2 - hw):
                    continue
                u_end = end_across - r * B
                sgn = float((u_end > u) - (u_end < u))
                lo = min(u - 1.5 * sgn, u_end) - half_lw
                hi = max(u - 1.5 * sgn, u_end) + half_lw
                seg = h_seg[r][k] if horiz else v_seg[r][k]
                start = sx0[seg] if horiz else sy0[seg]
                end = sx1[seg] if horiz else sy1[seg]
                for d, centres, s_val in ((dpos, pos_side, along - start), (dneg, neg_side, end - along)):
                    ids = lane_id[seg][d]
                    for li, c in enumerate(centres):
                        if lo <= c <= hi:
                            paths.append(ids[li + 1])
                            ss.append(s_val)
        return paths, ss
