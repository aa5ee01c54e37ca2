"""The static city: a grid of streets, their segments, lanes, turn connectors, crosswalks,
sidewalk rings and buildings, as numpy arrays built once.

Contract: `CityMap(cfg, rng)` builds everything from the resolved configuration and the *map*
random stream (used only to draw intersection controls and signal offsets). Vertical street c runs
north-south at x = c*block, horizontal street r east-west at y = r*block; intersection (c, r) is at
(c*block, r*block). Directions are 0 east, 1 north, 2 west, 3 south. Every lane and every turn
connector is a *path*: K points equally spaced by arc length (`pts[path, K, 2]`), so a position
along any path is one vectorised interpolation (`path_pose`). Lanes run from intersection box edge
to box edge; the stop line is `crosswalk` metres before the lane's end.
"""

from __future__ import annotations

import math

import numpy as np

K = 12                       # points per path
DX = np.array([1.0, 0.0, -1.0, 0.0])
DY = np.array([0.0, 1.0, 0.0, -1.0])
DIR_NAMES = ("east", "north", "west", "south")
RIGHT, STRAIGHT, LEFT = 0, 1, 2
CONTROL_NAMES = ("none", "stop", "signal")

H_NAMES = ("oak", "elm", "pine", "maple", "cedar", "birch", "walnut", "ash", "spruce", "willow",
           "poplar", "cherry", "laurel", "hickory", "magnolia", "chestnut", "alder", "aspen",
           "juniper", "sycamore")


def _ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def street_names(h: int, v: int) -> tuple[list[str], list[str]]:
    hn = [f"{H_NAMES[r]}-street" if r < len(H_NAMES) else f"street-{r + 1}" for r in range(h)]
    vn = [f"{_ordinal(c + 1)}-avenue" for c in range(v)]
    return hn, vn


class CityMap:
    def __init__(self, cfg: dict, rng: np.random.Generator):
        c = cfg["city"]
        self.H, self.V = c["h_streets"], c["v_streets"]
        self.B = c["block"]
        self.n = c["lanes"]
        self.lw = c["lane_width"]
        self.hw = self.n * self.lw              # half-width of the roadway
        self.sw = c["sidewalk"]
        self.cw = c["crosswalk"]
        self.speed_limit = c["speed_limit"]
        self.h_names, self.v_names = street_names(self.H, self.V)
        self.street_names = self.h_names + self.v_names   # street id: h rows first, then v columns
        self._build_intersections(cfg, rng)
        self._build_segments()
        self._build_paths()
        self._build_blocks(c["lot"])

    # ---------------------------------------------------------------- intersections
    def _build_intersections(self, cfg, rng):
        c = cfg["city"]
        H, V = self.H, self.V
        ni = H * V
        self.int_c = np.tile(np.arange(V), H)
        self.int_r = np.repeat(np.arange(H), V)
        self.int_x = self.int_c * self.B
        self.int_y = self.int_r * self.B
        self.int_names = [f"i-{cc}-{rr}" for cc, rr in zip(self.int_c, self.int_r)]
        self.int_index = {n: i for i, n in enumerate(self.int_names)}
        mode = c["signal"]
        draw = rng.random(ni)
        offsets = rng.random(ni) * 2 * (c["green"] + c["yellow"] + c["all_red"])
        if mode == "random":
            ctl = np.where(draw < c["signal_share"], 2,
                           np.where(draw < c["signal_share"] + c["stop_share"], 1, 0))
        else:
            ctl = np.full(ni, CONTROL_NAMES.index(mode))
        # corners (two arms) never need control beyond a yield; keep them uncontrolled
        arms = np.zeros(ni, dtype=int)
        arms += (self.int_c > 0).astype(int) + (self.int_c < V - 1) + (self.int_r > 0) + (self.int_r < H - 1)
        for item in cfg["intersections"]:
            if item["at"] not in self.int_index:
                from .config import ScenarioError
                raise ScenarioError(f"intersections.at must be an intersection name like i-0-1 "
                                    f"(columns 0..{V - 1}, rows 0..{H - 1}); got {item['at']!r}")
            i = self.int_index[item["at"]]
            ctl[i] = CONTROL_NAMES.index(item["control"])
            offsets[i] = item["offset"]
        self.control = ctl.astype(np.int8)
        self.signal_offset = offsets
        self.arms = arms

    # ---------------------------------------------------------------- segments
    def _build_segments(self):
        H, V, B, hw = self.H, self.V, self.B, self.hw
        axis, street, k, a, b = [], [], [], [], []
        for r in range(H):                       # horizontal: from (k, r) to (k+1, r)
            for kk in range(V - 1):
                axis.append(0); street.append(r); k.append(kk)
                a.append(r * V + kk); b.append(r * V + kk + 1)
        for cc in range(V):                      # vertical: from (c, k) to (c, k+1)
            for kk in range(H - 1):
                axis.append(1); street.append(H + cc); k.append(kk)
                a.append(kk * V + cc); b.append((kk + 1) * V + cc)
        self.seg_axis = np.array(axis)
        self.seg_street = np.array(street)
        self.seg_k = np.array(k)
        self.seg_a = np.array(a)
        self.seg_b = np.array(b)
        ax = self.seg_axis == 0
        self.seg_x0 = np.where(ax, self.int_x[self.seg_a] + hw, self.int_x[self.seg_a])
        self.seg_y0 = np.where(ax, self.int_y[self.seg_a], self.int_y[self.seg_a] + hw)
        self.seg_x1 = np.where(ax, self.int_x[self.seg_b] - hw, self.int_x[self.seg_b])
        self.seg_y1 = np.where(ax, self.int_y[self.seg_b], self.int_y[self.seg_b] - hw)
        self.seg_len = B - 2 * hw
        self.seg_names = [f"{self.street_names[s]}-{kk + 1}" for s, kk in zip(self.seg_street, self.seg_k)]
        self.seg_index = {n: i for i, n in enumerate(self.seg_names)}
        # seg lookup by (axis, street-local index, k)
        self.h_seg = np.arange(H * (V - 1)).reshape(H, V - 1)
        self.v_seg = H * (V - 1) + np.arange(V * (H - 1)).reshape(V, H - 1)

    def seg_for(self, axis_street_k: tuple[int, int, int]) -> int:
        axis, s, kk = axis_street_k
        return int(self.h_seg[s, kk] if axis == 0 else self.v_seg[s, kk])

    def incoming_seg(self, ci: int, ri: int, d: int) -> int:
        """Segment by which traffic heading d arrives at intersection (ci, ri), or -1."""
        if d == 0:
            return int(self.h_seg[ri, ci - 1]) if ci >= 1 else -1
        if d == 2:
            return int(self.h_seg[ri, ci]) if ci <= self.V - 2 else -1
        if d == 1:
            return int(self.v_seg[ci, ri - 1]) if ri >= 1 else -1
        return int(self.v_seg[ci, ri]) if ri <= self.H - 2 else -1

    def outgoing_seg(self, ci: int, ri: int, d: int) -> int:
        """Segment by which traffic heading d leaves intersection (ci, ri), or -1."""
        return self.incoming_seg(ci, ri, (d + 2) % 4)

    # ---------------------------------------------------------------- paths
    def _lane_geometry(self, seg: int, d: int, i: int):
        """Start point, unit direction of lane i (1 = rightmost) heading d on seg."""
        off = (self.n - i + 0.5) * self.lw
        rx, ry = DY[d], -DX[d]                    # right-hand normal
        forward = d in (0, 1)
        sx = self.seg_x0[seg] if forward else self.seg_x1[seg]
        sy = self.seg_y0[seg] if forward else self.seg_y1[seg]
        return sx + off * rx, sy + off * ry, DX[d], DY[d]

    def _build_paths(self):
        n, L = self.n, self.seg_len
        nseg = len(self.seg_axis)
        pts, kind = [], []
        p_seg, p_dir, p_lane, p_int, p_in, p_out, p_turn, p_legal = [], [], [], [], [], [], [], []
        self.lane_id = np.full((nseg, 4, n + 1), -1, dtype=np.int64)
        for s in range(nseg):
            dirs = (0, 2) if self.seg_axis[s] == 0 else (1, 3)
            for d in dirs:
                for i in range(1, n + 1):
                    x0, y0, ux, uy = self._lane_geometry(s, d, i)
                    t = np.linspace(0.0, L, K)
                    pts.append(np.stack([x0 + ux * t, y0 + uy * t], axis=1))
                    self.lane_id[s, d, i] = len(kind)
                    kind.append(0); p_seg.append(s); p_dir.append(d); p_lane.append(i)
                    end_int = self.seg_b[s] if d in (0, 1) else self.seg_a[s]
                    p_int.append(end_int); p_in.append(-1); p_out.append(-1); p_turn.append(-1); p_legal.append(1)
        self.n_lanes_total = len(kind)
        self.lane_conn = np.full((self.n_lanes_total, 3), -1, dtype=np.int64)
        for lane in range(self.n_lanes_total):
            s, d, i = p_seg[lane], p_dir[lane], p_lane[lane]
            it = p_int[lane]
            ci, ri = int(self.int_c[it]), int(self.int_r[it])
            px, py = pts[lane][-1]
            for turn, dout in ((RIGHT, (d + 3) % 4), (STRAIGHT, d), (LEFT, (d + 1) % 4)):
                so = self.outgoing_seg(ci, ri, dout)
                if so < 0:
                    continue
                j = 1 if turn == RIGHT else (n if turn == LEFT else i)
                out = int(self.lane_id[so, dout, j])
                qx, qy = pts[out][0]
                if turn == STRAIGHT:
                    t = np.linspace(0.0, 1.0, K)[:, None]
                    path = np.array([px, py]) * (1 - t) + np.array([qx, qy]) * t
                else:
                    ux, uy = DX[d], DY[d]
                    a = (qx - px) * ux + (qy - py) * uy
                    cx, cy = px + a * ux, py + a * uy
                    path = _bezier_resampled((px, py), (cx, cy), (qx, qy))
                self.lane_conn[lane, turn] = len(kind)
                pts.append(path)
                kind.append(1); p_seg.append(-1); p_dir.append(d); p_lane.append(i)
                p_int.append(it); p_in.append(lane); p_out.append(out); p_turn.append(turn)
                legal = turn == STRAIGHT or (turn == RIGHT and i == 1) or (turn == LEFT and i == n)
                p_legal.append(int(legal))
        self.pts = np.array(pts)
        seg = np.diff(self.pts, axis=1)
        self.path_len = np.sqrt((seg ** 2).sum(-1)).sum(-1)
        self.path_hdg = np.arctan2(seg[..., 1], seg[..., 0])
        self._pts_x, self._pts_y = self.pts[..., 0].ravel(), self.pts[..., 1].ravel()
        # point j to point j + 1 (path_pose never steps from a path's last point into the next path)
        self._pts_dx, self._pts_dy = np.diff(self._pts_x, append=0.0), np.diff(self._pts_y, append=0.0)
        self._hdg_flat = self.path_hdg.ravel()
        self.path_kind = np.array(kind, dtype=np.int8)
        self.path_seg = np.array(p_seg)
        self.path_dir = np.array(p_dir)
        self.path_lane = np.array(p_lane)
        self.path_int = np.array(p_int)
        self.path_in = np.array(p_in)
        self.path_out = np.array(p_out)
        self.path_turn = np.array(p_turn)
        self.path_legal = np.array(p_legal, dtype=bool)
        self.n_paths = len(kind)
        self.stop_s = self.seg_len - self.cw         # stop line along an approach lane
        # the lane to the left / right of each lane in the same direction (-1 if none)
        self.lane_left = np.full(self.n_paths, -1, dtype=np.int64)
        self.lane_right = np.full(self.n_paths, -1, dtype=np.int64)
        for lane in range(self.n_lanes_total):
            s, d, i = p_seg[lane], p_dir[lane], p_lane[lane]
            if i < n:
                self.lane_left[lane] = self.lane_id[s, d, i + 1]
            if i > 1:
                self.lane_right[lane] = self.lane_id[s, d, i - 1]

    def path_pose(self, path: np.ndarray, s: np.ndarray):
        """Positions (x, y) and headings (rad) at distance s along each path (vectorised)."""
        f = np.minimum(np.maximum(s / self.path_len[path], 0.0), 1.0) * (K - 1)
        i = np.minimum(f.astype(np.int64), K - 2)
        w = f - i
        j = path * K + i                       # flat index into the (path, point) tables
        x = self._pts_x[j] + self._pts_dx[j] * w
        y = self._pts_y[j] + self._pts_dy[j] * w
        return x, y, self._hdg_flat[path * (K - 1) + i]

    # ---------------------------------------------------------------- blocks, sidewalks, buildings
    def _build_blocks(self, lot: float):
        H, V, B, hw, sw = self.H, self.V, self.B, self.hw, self.sw
        self.blocks = [(k, m) for m in range(H - 1) for k in range(V - 1)]
        self.block_index = {b: i for i, b in enumerate(self.blocks)}
        inset = hw + sw / 2
        self.ring_inset = inset
        self.ring_side = B - 2 * inset           # side length of each block's sidewalk ring
        Ls = self.ring_side
        self._ring_ax, self._ring_bx = np.array([0.0, Ls, Ls, 0.0]), np.array([1.0, 0.0, -1.0, 0.0])
        self._ring_ay, self._ring_by = np.array([0.0, 0.0, Ls, Ls]), np.array([0.0, 1.0, 0.0, -1.0])
        self.block_x0 = np.array([k * B for k, m in self.blocks], dtype=float)
        self.block_y0 = np.array([m * B for k, m in self.blocks], dtype=float)
        # building lots: inner area of each block
        setback = 1.0
        e = hw + sw + setback
        inner = B - 2 * e
        depth = min(15.0, inner / 2 - 1.0)
        nl = max(1, int(round(inner / lot)))
        nv = max(0, int(round((inner - 2 * depth) / lot))) if inner - 2 * depth > 5 else 0
        step = 100 * math.ceil((2 * max(nl, nv) + 2) / 100)
        rects, bstreet, bnumber = [], [], []
        for k, m in self.blocks:
            bx0, by0 = k * B + e, m * B + e
            bx1, by1 = (k + 1) * B - e, (m + 1) * B - e
            w = (bx1 - bx0) / nl
            for j in range(nl):
                # south side faces street m (block is north of it: odd side of an east-going street)
                rects.append((bx0 + j * w + 0.5, by0, bx0 + (j + 1) * w - 0.5, by0 + depth))
                bstreet.append(m); bnumber.append((k + 1) * step + 2 * j + 1)
                # north side faces street m+1 (block is south of it: even side)
                rects.append((bx0 + j * w + 0.5, by1 - depth, bx0 + (j + 1) * w - 0.5, by1))
                bstreet.append(m + 1); bnumber.append((k + 1) * step + 2 * j)
            if nv:
                h = (by1 - by0 - 2 * depth) / nv
                for j in range(nv):
                    ya, yb = by0 + depth + j * h + 0.5, by0 + depth + (j + 1) * h - 0.5
                    # west side faces avenue k (block is east of it: even side of a north-going street)
                    rects.append((bx0, ya, bx0 + depth, yb))
                    bstreet.append(H + k); bnumber.append((m + 1) * step + 2 * j)
                    # east side faces avenue k+1 (block is west of it: odd side)
                    rects.append((bx1 - depth, ya, bx1, yb))
                    bstreet.append(H + k + 1); bnumber.append((m + 1) * step + 2 * j + 1)
        self.bld = np.array(rects, dtype=float).reshape(-1, 4)
        self.bld_street = np.array(bstreet, dtype=np.int64)
        self.bld_number = np.array(bnumber, dtype=np.int64)
        x0, y0, x1, y1 = self.bld.T
        self.bld_corners = np.stack([np.stack([x0, y0], 1), np.stack([x1, y0], 1),
                                     np.stack([x1, y1], 1), np.stack([x0, y1], 1)], 1)
        self.bld_address = [f"{num}-{self.street_names[s]}" for num, s in zip(bnumber, bstreet)]
        self.bld_cx = (x0 + x1) / 2
        self.bld_cy = (y0 + y1) / 2

    def ring_point(self, block: np.ndarray, p: np.ndarray, with_side: bool = False):
        """Position on a block's sidewalk ring at perimeter parameter p (counter-clockwise from
        the south-west corner); with_side: also (p mod 4 Ls) // Ls, the side before clamping to 3
        (4 when the mod rounds up to 4 Ls)."""
        Ls = self.ring_side
        p = np.mod(p, 4 * Ls)
        q = (p // Ls).astype(np.int64)
        side = np.minimum(q, 3)
        t = p - side * Ls
        x0 = self.block_x0[block] + self.ring_inset
        y0 = self.block_y0[block] + self.ring_inset
        # per side x is x0 + t, x0 + Ls, x0 + Ls - t, x0 (y likewise), written as (x0 + a) + b * t
        # with a in {0, Ls}, b in {-1, 0, 1}: bit-identical, without building four arrays per axis
        x = (x0 + self._ring_ax[side]) + self._ring_bx[side] * t
        y = (y0 + self._ring_ay[side]) + self._ring_by[side] * t
        return (x, y, q) if with_side else (x, y)

    # ---------------------------------------------------------------- localisation
    def locate(self, x: float, y: float):
        """('int', i) inside an intersection box, ('seg', s) on a segment's pavement, or ('off', -1)."""
        B, hw = self.B, self.hw
        c = int(round(x / B)); r = int(round(y / B))
        near_v = 0 <= c < self.V and abs(x - c * B) <= hw
        near_h = 0 <= r < self.H and abs(y - r * B) <= hw
        if near_v and near_h:
            return "int", r * self.V + c
        if near_h and -hw <= x <= (self.V - 1) * B + hw:
            k = int(math.floor(x / B))
            if 0 <= k < self.V - 1:
                return "seg", int(self.h_seg[r, k])
        if near_v and -hw <= y <= (self.H - 1) * B + hw:
            k = int(math.floor(y / B))
            if 0 <= k < self.H - 1:
                return "seg", int(self.v_seg[c, k])
        return "off", -1

    def on_road(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Vectorised: point is on a roadway or intersection (within the network's extent)."""
        B, hw = self.B, self.hw
        dx = np.abs(x - np.round(x / B) * B)
        dy = np.abs(y - np.round(y / B) * B)
        inside = (x >= -hw) & (x <= (self.V - 1) * B + hw) & (y >= -hw) & (y <= (self.H - 1) * B + hw)
        return inside & ((dx <= hw) | (dy <= hw))

    def map_data(self) -> dict:
        """Static geometry for a viewer (JSON-able)."""
        n, lw = self.n, self.lw
        lines = []
        for s in range(len(self.seg_axis)):
            x0, y0, x1, y1 = (float(self.seg_x0[s]), float(self.seg_y0[s]),
                              float(self.seg_x1[s]), float(self.seg_y1[s]))
            horiz = self.seg_axis[s] == 0
            for j in range(-n, n + 1):
                off = j * lw
                kind = "centre" if j == 0 else ("edge" if abs(j) == n else "divider")
                a = (x0, y0 + off, x1, y1 + off) if horiz else (x0 + off, y0, x1 + off, y1)
                lines.append({"segment": self.seg_names[s], "kind": kind,
                              "color": "yellow" if j == 0 else "white", "line": list(a)})
        crosswalks = []
        for i in range(len(self.int_names)):
            ci, ri = int(self.int_c[i]), int(self.int_r[i])
            x, y = float(self.int_x[i]), float(self.int_y[i])
            hw, cw = self.hw, self.cw
            for d in range(4):
                if self.outgoing_seg(ci, ri, d) < 0:
                    continue
                if d == 0:
                    r = (x + hw, y - hw, x + hw + cw, y + hw)
                elif d == 2:
                    r = (x - hw - cw, y - hw, x - hw, y + hw)
                elif d == 1:
                    r = (x - hw, y + hw, x + hw, y + hw + cw)
                else:
                    r = (x - hw, y - hw - cw, x + hw, y - hw)
                crosswalks.append({"intersection": self.int_names[i], "rect": list(r)})
        sidewalks = []
        for b, (k, m) in enumerate(self.blocks):
            x0, y0 = k * self.B + self.hw, m * self.B + self.hw
            x1, y1 = (k + 1) * self.B - self.hw, (m + 1) * self.B - self.hw
            sidewalks.append({"block": [k, m], "outer": [x0, y0, x1, y1], "width": self.sw})
        return {
            "block": self.B, "lanes": n, "lane_width": lw, "half_width": self.hw,
            "streets": [{"name": nm, "axis": "east-west" if i < self.H else "north-south",
                         "at": float((i if i < self.H else i - self.H) * self.B)}
                        for i, nm in enumerate(self.street_names)],
            "segments": [{"name": self.seg_names[s], "street": self.street_names[self.seg_street[s]],
                          "from": [float(self.seg_x0[s]), float(self.seg_y0[s])],
                          "to": [float(self.seg_x1[s]), float(self.seg_y1[s])]}
                         for s in range(len(self.seg_axis))],
            "lanes_paths": [{"segment": self.seg_names[self.path_seg[p]], "direction": DIR_NAMES[self.path_dir[p]],
                             "lane": int(self.path_lane[p]),
                             "from": self.pts[p, 0].tolist(), "to": self.pts[p, -1].tolist()}
                            for p in range(self.n_lanes_total)],
            "lane_lines": lines,
            "intersections": [{"name": nm, "x": float(self.int_x[i]), "y": float(self.int_y[i]),
                               "street": self.h_names[self.int_r[i]], "cross-street": self.v_names[self.int_c[i]],
                               "control": CONTROL_NAMES[self.control[i]]}
                              for i, nm in enumerate(self.int_names)],
            "crosswalks": crosswalks,
            "sidewalks": sidewalks,
            "buildings": [{"address": self.bld_address[b], "street": self.street_names[self.bld_street[b]],
                           "rect": self.bld[b].tolist()} for b in range(len(self.bld))],
        }


def _bezier_resampled(p0, c, p1) -> np.ndarray:
    t = np.linspace(0.0, 1.0, 200)[:, None]
    p0, c, p1 = np.array(p0), np.array(c), np.array(p1)
    curve = (1 - t) ** 2 * p0 + 2 * (1 - t) * t * c + t ** 2 * p1
    d = np.r_[0.0, np.cumsum(np.sqrt((np.diff(curve, axis=0) ** 2).sum(1)))]
    target = np.linspace(0.0, d[-1], K)
    return np.stack([np.interp(target, d, curve[:, 0]), np.interp(target, d, curve[:, 1])], 1)
