"""Agent-centred percepts.

Contract: `localise(world)` computes the agent's road context (segment, direction, lane, offsets,
next intersection, distance along the lane) once per tick; `percepts(world, ctx)` returns the
list of `(type, name, attributes)` tuples documented in `sim/vocabulary.py`, in a fixed order:
self, cars, pedestrians, street segments, intersections, signal, stop sign, lane lines,
buildings (each by index). Angles are degrees, + left; `forward`/`lateral` are in the agent frame.
"""

from __future__ import annotations

import math
from bisect import bisect_left

import numpy as np

from .citymap import DIR_NAMES, DX, DY, CONTROL_NAMES
from .pedestrians import CROSS, DEAD, HIDDEN, WAIT
from .signals import COLOR_NAMES

DEG = 180.0 / math.pi


def _wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


class Context:
    __slots__ = ("kind", "where", "d", "right_off", "lane", "along", "next_int", "stop_dist", "lane_angle")


def localise(world) -> Context:
    city, car = world.city, world.agent
    x, y, th = car.cx, car.cy, car.theta
    c = Context()
    c.kind, c.where = city.locate(x, y)
    c.d = c.lane = c.right_off = c.along = c.next_int = c.stop_dist = c.lane_angle = None
    if c.kind == "seg":
        s = c.where
        axis = city.seg_axis[s]
        if axis == 0:
            d = 0 if math.cos(th) >= 0 else 2
        else:
            d = 1 if math.sin(th) >= 0 else 3
        c.d = d
        cxl = city.seg_x0[s] if d in (0, 1) else city.seg_x1[s]
        cyl = city.seg_y0[s] if d in (0, 1) else city.seg_y1[s]
        rx, ry = DY[d], -DX[d]
        c.right_off = float((x - cxl) * rx + (y - cyl) * ry)
        c.along = float((x - cxl) * DX[d] + (y - cyl) * DY[d])
        c.lane = city.n - int(math.floor(c.right_off / city.lw))
        c.next_int = int(city.seg_b[s] if d in (0, 1) else city.seg_a[s])
        c.stop_dist = float(city.stop_s - c.along)
        c.lane_angle = _wrap_deg((th - math.atan2(DY[d], DX[d])) * DEG)
    return c


class _Static:
    """Per-city constants for percepts, as Python lists where they are read per object."""

    def __init__(self, city, n_cars: int, n_peds: int):
        self.car_names = [f"car{i + 1}" for i in range(n_cars)]
        self.ped_names = [f"ped{i + 1}" for i in range(n_peds)]
        self.seg_xlo = np.minimum(city.seg_x0, city.seg_x1)
        self.seg_xhi = np.maximum(city.seg_x0, city.seg_x1)
        self.seg_ylo = np.minimum(city.seg_y0, city.seg_y1)
        self.seg_yhi = np.maximum(city.seg_y0, city.seg_y1)
        self.seg_street = [city.street_names[st] for st in city.seg_street.tolist()]
        self.n_seg, self.n_int = len(city.seg_names), len(city.int_names)
        self.int_x, self.int_y = city.int_x.astype(float), city.int_y.astype(float)
        self.int_hs = city.int_r.tolist()
        self.int_vs = (city.H + city.int_c).tolist()
        self.int_control = [CONTROL_NAMES[c] for c in city.control.tolist()]
        self.path_seg = city.path_seg.tolist()
        self.path_kind = city.path_kind.tolist()
        self.bld = [(f"b-{a}", a, city.street_names[st], num)
                    for a, st, num in zip(city.bld_address, city.bld_street.tolist(), city.bld_number.tolist())]
        self.bld_near = None                 # (x, y, candidate indices) for building percepts


def _static(world) -> _Static:
    st = world.__dict__.get("_percept_static")
    if st is None:
        st = world._percept_static = _Static(world.city, world.traffic.n, world.peds.n)
    return st


def _near_buildings(world, st, ax, ay, reach):
    """Indices of buildings whose centre is within `reach` of (ax, ay): a superset kept from a
    reference point, recomputed once the agent has moved more than 20 m from it."""
    c = st.bld_near
    if c is None or math.hypot(ax - c[0], ay - c[1]) > 20.0 or c[3] != reach:
        city = world.city
        c = st.bld_near = (ax, ay, (np.hypot(city.bld_cx - ax, city.bld_cy - ay) <= reach + 20.0).nonzero()[0], reach)
    return c[2]


def percepts(world, ctx: Context) -> list:
    city, car, tr, pd = world.city, world.agent, world.traffic, world.peds
    st = _static(world)
    vis = world.visibility
    out = []
    n, lw = city.n, city.lw
    on_seg = ctx.kind == "seg"
    seg_name = city.seg_names[ctx.where] if on_seg else None
    ax, ay, th = car.cx, car.cy, car.theta
    out.append(("self", "me", {
        "speed": car.v, "heading": (90.0 - math.degrees(th)) % 360.0, "steering": car.wheel,
        "throttle": car.throttle, "max-throttle": car.max_throttle, "brake": car.brake,
        "segment": seg_name, "street": city.street_names[city.seg_street[ctx.where]] if on_seg else None,
        "lane": ctx.lane, "lanes": n if on_seg else None,
        "lane-offset": ((n - ctx.lane + 0.5) * lw - ctx.right_off) if on_seg else None,
        "lane-angle": ctx.lane_angle, "lane-width": lw,
        "in-intersection": ctx.kind == "int",
        "intersection": city.int_names[ctx.where] if ctx.kind == "int" else None,
        "next-intersection": city.int_names[ctx.next_int] if ctx.next_int is not None else None,
        "stop-distance": ctx.stop_dist, "speed-limit": float(city.speed_limit),
        "ped-hits": world.m_ped_hits, "collisions": world.m_collisions,
        "status": world.status, "level": world.level, "x": ax, "y": ay, "time": world.t,
        "waiting": world.t - world.stop_wait[1] if world.stop_wait is not None else 0.0,
    }))
    th_deg = math.degrees(th)
    cos_t, sin_t = math.cos(th), math.sin(th)
    atan2, degrees = math.atan2, math.degrees
    if on_seg:
        d = ctx.d
        cxl = float(city.seg_x0[ctx.where] if d in (0, 1) else city.seg_x1[ctx.where])
        cyl = float(city.seg_y0[ctx.where] if d in (0, 1) else city.seg_y1[ctx.where])
        ux, uy = float(DX[d]), float(DY[d])
    # every point-like object in one pass: cars, pedestrians, closest points of segments, intersections
    nc, npd = tr.n, pd.n
    car_names, ped_names = st.car_names, st.ped_names
    qx = np.minimum(np.maximum(ax, st.seg_xlo), st.seg_xhi)
    qy = np.minimum(np.maximum(ay, st.seg_ylo), st.seg_yhi)
    px = np.concatenate((tr.x, pd.x, qx, st.int_x))
    py = np.concatenate((tr.y, pd.y, qy, st.int_y))
    dx, dy = px - ax, py - ay
    fwd = dx * cos_t + dy * sin_t
    lat = dy * cos_t - dx * sin_t
    dist = np.hypot(fwd, lat)
    vi = (dist <= vis).nonzero()[0]
    fwd_l, lat_l, dist_l = fwd[vi].tolist(), lat[vi].tolist(), dist[vi].tolist()
    vi = vi.tolist()
    n_vc = bisect_left(vi, nc)
    n_vp = bisect_left(vi, nc + npd, n_vc)
    n_vs = bisect_left(vi, nc + npd + st.n_seg, n_vp)
    # cars
    if n_vc:
        vc = vi[:n_vc]
        hd_l, v_l, cr_l = tr.hdg[vc].tolist(), tr.v[vc].tolist(), tr.crashed[vc].tolist()
        t_now = world.t
        wt_l = [t_now - a if a != math.inf else 0.0 for a in tr.stopped_at[vc].tolist()]
        if on_seg:
            path_l, x_l, y_l = tr.path[vc].tolist(), px[vc].tolist(), py[vc].tolist()
            where, lane0, path_seg, path_kind = ctx.where, ctx.lane, st.path_seg, st.path_kind
        for j, i in enumerate(vc):
            f, la = fwd_l[j], lat_l[j]
            ln = None
            if on_seg:
                p = path_l[j]
                if path_seg[p] == where and path_kind[p] == 0:
                    ro = (x_l[j] - cxl) * uy - (y_l[j] - cyl) * ux
                    ln = int(n - math.floor(ro / lw)) - lane0
            out.append(("car", car_names[i], {"distance": dist_l[j], "angle": degrees(atan2(la, f)),
                                              "heading": (degrees(hd_l[j]) - th_deg + 180.0) % 360.0 - 180.0,
                                              "speed": v_l[j], "forward": f, "lateral": la, "lane": ln,
                                              "crashed": cr_l[j], "waiting": wt_l[j]}))
    # pedestrians
    if n_vp > n_vc:
        vp = [i - nc for i in vi[n_vc:n_vp]]
        mode_l, sp_l, hd_l = pd.mode[vp].tolist(), pd.speed[vp].tolist(), pd.hdg[vp].tolist()
        x_l, y_l = pd.x[vp].tolist(), pd.y[vp].tolist()
        B, hw = city.B, city.hw
        xmax, ymax = (city.V - 1) * B + hw, (city.H - 1) * B + hw
        if on_seg:
            centre = (n - ctx.lane + 0.5) * lw
            near = lw / 2 + 1.0
        for j, i in enumerate(vp):
            m = mode_l[j]
            if m == HIDDEN:
                continue
            k = n_vc + j
            f, la = fwd_l[k], lat_l[k]
            x, y = x_l[j], y_l[j]
            in_road = (-hw <= x <= xmax and -hw <= y <= ymax
                       and (abs(x - round(x / B) * B) <= hw or abs(y - round(y / B) * B) <= hw))
            in_path = False
            if on_seg and in_road and f > 0:
                ro = (x - cxl) * uy - (y - cyl) * ux
                in_path = abs(ro - centre) <= near
            out.append(("pedestrian", ped_names[i], {
                "distance": dist_l[k], "angle": degrees(atan2(la, f)),
                "heading": (degrees(hd_l[j]) - th_deg + 180.0) % 360.0 - 180.0,
                "speed": 0.0 if m == DEAD or m == WAIT else sp_l[j], "alive": m != DEAD, "forward": f,
                "lateral": la, "in-road": in_road, "in-path": in_path}))
    # street segments: closest point of the centre line
    base = nc + npd
    for k in range(n_vp, n_vs):
        s = vi[k] - base
        out.append(("street-segment", city.seg_names[s], {
            "street": st.seg_street[s], "distance": dist_l[k], "angle": degrees(atan2(lat_l[k], fwd_l[k])),
            "on": on_seg and s == ctx.where}))
    # intersections
    base += st.n_seg
    cur_street = city.seg_street[ctx.where] if on_seg else -1
    names = city.street_names
    for k in range(n_vs, len(vi)):
        i = vi[k] - base
        hs, vs = st.int_hs[i], st.int_vs[i]
        a, b = (vs, hs) if cur_street == vs else (hs, vs)
        out.append(("intersection", city.int_names[i], {
            "street": names[a], "cross-street": names[b], "distance": dist_l[k],
            "angle": degrees(atan2(lat_l[k], fwd_l[k])), "forward": fwd_l[k], "lateral": lat_l[k],
            "control": st.int_control[i], "ahead": i == ctx.next_int}))
    # signal / stop sign of the next intersection
    if ctx.next_int is not None and ctx.stop_dist is not None and ctx.stop_dist > -city.cw:
        it = ctx.next_int
        ctl = city.control[it]
        if ctl:
            sx = cxl + city.stop_s * ux + city.hw / 2 * uy - ax
            sy = cyl + city.stop_s * uy - city.hw / 2 * ux - ay
            f = sx * cos_t + sy * sin_t
            la = sy * cos_t - sx * sin_t
            an = degrees(atan2(la, f))
            base_name = f"{city.int_c[it]}-{city.int_r[it]}-{DIR_NAMES[d]}bound"
            if ctl == 2:
                out.append(("signal", f"sig-{base_name}", {
                    "intersection": city.int_names[it], "color": COLOR_NAMES[world.colors[it, d % 2]],
                    "distance": ctx.stop_dist, "angle": an, "forward": f, "lateral": la}))
            elif ctl == 1:
                out.append(("stop-sign", f"stop-{base_name}", {
                    "intersection": city.int_names[it], "distance": ctx.stop_dist, "angle": an,
                    "forward": f, "lateral": la}))
    # lane lines of the agent's segment and direction
    if on_seg:
        ang_line = -ctx.lane_angle
        dn = DIR_NAMES[ctx.d]
        for k in range(n + 1):
            lat_k = ctx.right_off - k * lw
            out.append(("lane-line", f"{seg_name}-{dn}bound-l{k}", {
                "color": "yellow" if k == 0 else "white", "kind": "centre" if k == 0 else ("edge" if k == n else "divider"),
                "distance": abs(lat_k), "angle": ang_line, "lateral": lat_k, "segment": seg_name}))
    # buildings: the two closest corners
    cand = _near_buildings(world, st, ax, ay, vis + 30.0)
    if len(cand):
        bd = np.hypot(city.bld_cx[cand] - ax, city.bld_cy[cand] - ay)
        vb = cand[bd <= vis + 30.0]
        if len(vb):
            cs = city.bld_corners[vb]
            cdx, cdy = cs[..., 0] - ax, cs[..., 1] - ay
            f = cdx * cos_t + cdy * sin_t
            la = cdy * cos_t - cdx * sin_t
            di = np.hypot(f, la)
            o = di.argsort(axis=1)[:, :2]
            d2 = di[np.arange(len(o))[:, None], o]
            ok = (d2[:, 0] <= vis).nonzero()[0]
            if len(ok):
                o = o[ok]
                d2 = d2[ok].tolist()
                r = ok[:, None]
                a2 = np.degrees(np.arctan2(la[r, o], f[r, o])).tolist()
                for b, (d1, dd2), (a1, aa2) in zip(vb[ok].tolist(), d2, a2):
                    name, addr, street, num = st.bld[b]
                    out.append(("building", name, {
                        "address": addr, "street": street, "number": num, "distance1": d1, "angle1": a1,
                        "distance2": dd2, "angle2": aa2}))
    return out
