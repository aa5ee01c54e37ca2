"""Agent-centred percepts.

Contract: `localise(world)` computes the agent's road context (segment, direction, lane, offsets,
next intersection, distance along the lane) once per tick; `percepts(world, ctx)` returns the
list of `(type, name, attributes)` tuples documented in `sim/vocabulary.py`, in a fixed order:
self, cars, pedestrians, street segments, intersections, signal, stop sign, lane lines,
buildings (each by index). Angles are degrees, + left; `forward`/`lateral` are in the agent frame.
"""

from __future__ import annotations

import math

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


def _frame(world, px, py):
    car = world.agent
    c, s = math.cos(car.theta), math.sin(car.theta)
    dx, dy = px - car.cx, py - car.cy
    fwd = dx * c + dy * s
    lat = -dx * s + dy * c
    return fwd, lat, np.hypot(fwd, lat), np.degrees(np.arctan2(lat, fwd))


def percepts(world, ctx: Context) -> list:
    city, car, tr, pd = world.city, world.agent, world.traffic, world.peds
    vis = world.visibility
    out = []
    n, lw = city.n, city.lw
    on_seg = ctx.kind == "seg"
    seg_name = city.seg_names[ctx.where] if on_seg else None
    out.append(("self", "me", {
        "speed": car.v, "heading": (90.0 - math.degrees(car.theta)) % 360.0, "steering": car.wheel,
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
        "status": world.status, "level": world.level, "x": car.cx, "y": car.cy, "time": world.t,
    }))
    th_deg = math.degrees(car.theta)
    # cars
    fwd, lat, dist, ang = _frame(world, tr.x, tr.y)
    vis_c = np.nonzero(dist <= vis)[0]
    if len(vis_c):
        lanes = [None] * len(vis_c)
        if on_seg:
            p = tr.path[vis_c]
            same = (city.path_seg[p] == ctx.where) & (city.path_kind[p] == 0)
            if same.any():
                d = ctx.d
                cxl = city.seg_x0[ctx.where] if d in (0, 1) else city.seg_x1[ctx.where]
                cyl = city.seg_y0[ctx.where] if d in (0, 1) else city.seg_y1[ctx.where]
                ro = (tr.x[vis_c] - cxl) * DY[d] - (tr.y[vis_c] - cyl) * DX[d]
                rel = (n - np.floor(ro / lw)).astype(int) - ctx.lane
                lanes = [int(r) if s_ else None for r, s_ in zip(rel.tolist(), same.tolist())]
        hd = _wrap_deg(np.degrees(tr.hdg[vis_c]) - th_deg)
        for i, di, an, h, sp, f, la, ln, cr in zip(vis_c.tolist(), dist[vis_c].tolist(), ang[vis_c].tolist(),
                                                   hd.tolist(), tr.v[vis_c].tolist(), fwd[vis_c].tolist(),
                                                   lat[vis_c].tolist(), lanes, tr.crashed[vis_c].tolist()):
            out.append(("car", f"car{i + 1}", {"distance": di, "angle": an, "heading": h, "speed": sp,
                                              "forward": f, "lateral": la, "lane": ln, "crashed": cr}))
    # pedestrians
    if pd.n:
        fwd, lat, dist, ang = _frame(world, pd.x, pd.y)
        vis_p = np.nonzero((dist <= vis) & (pd.mode != HIDDEN))[0]
        if len(vis_p):
            mode = pd.mode[vis_p]
            in_road = city.on_road(pd.x[vis_p], pd.y[vis_p])
            in_path = np.zeros(len(vis_p), dtype=bool)
            if on_seg:
                d = ctx.d
                cxl = city.seg_x0[ctx.where] if d in (0, 1) else city.seg_x1[ctx.where]
                cyl = city.seg_y0[ctx.where] if d in (0, 1) else city.seg_y1[ctx.where]
                ro = (pd.x[vis_p] - cxl) * DY[d] - (pd.y[vis_p] - cyl) * DX[d]
                centre = (n - ctx.lane + 0.5) * lw
                in_path = in_road & (fwd[vis_p] > 0) & (np.abs(ro - centre) <= lw / 2 + 1.0)
            speed = np.where((mode == DEAD) | (mode == WAIT), 0.0, pd.speed[vis_p])
            hd = _wrap_deg(np.degrees(pd.hdg[vis_p]) - th_deg)
            for i, di, an, h, sp, al, f, la, ir, ip in zip(
                    vis_p.tolist(), dist[vis_p].tolist(), ang[vis_p].tolist(), hd.tolist(), speed.tolist(),
                    (mode != DEAD).tolist(), fwd[vis_p].tolist(), lat[vis_p].tolist(), in_road.tolist(),
                    in_path.tolist()):
                out.append(("pedestrian", f"ped{i + 1}", {"distance": di, "angle": an, "heading": h, "speed": sp,
                                                        "alive": al, "forward": f, "lateral": la, "in-road": ir,
                                                        "in-path": ip}))
    # street segments: closest point of the centre line
    ax, ay = car.cx, car.cy
    qx = np.clip(ax, np.minimum(city.seg_x0, city.seg_x1), np.maximum(city.seg_x0, city.seg_x1))
    qy = np.clip(ay, np.minimum(city.seg_y0, city.seg_y1), np.maximum(city.seg_y0, city.seg_y1))
    fwd, lat, dist, ang = _frame(world, qx, qy)
    for s in np.nonzero(dist <= vis)[0].tolist():
        out.append(("street-segment", city.seg_names[s], {
            "street": city.street_names[city.seg_street[s]], "distance": float(dist[s]), "angle": float(ang[s]),
            "on": on_seg and s == ctx.where}))
    # intersections
    fwd, lat, dist, ang = _frame(world, city.int_x, city.int_y)
    cur_street = city.seg_street[ctx.where] if on_seg else -1
    for i in np.nonzero(dist <= vis)[0].tolist():
        hs, vs = city.int_r[i], city.H + city.int_c[i]
        st, cs = (vs, hs) if cur_street == vs else (hs, vs)
        out.append(("intersection", city.int_names[i], {
            "street": city.street_names[st], "cross-street": city.street_names[cs], "distance": float(dist[i]),
            "angle": float(ang[i]), "forward": float(fwd[i]), "lateral": float(lat[i]),
            "control": CONTROL_NAMES[city.control[i]], "ahead": i == ctx.next_int}))
    # signal / stop sign of the next intersection
    if ctx.next_int is not None and ctx.stop_dist is not None and ctx.stop_dist > -city.cw:
        it = ctx.next_int
        ctl = city.control[it]
        d = ctx.d
        s = ctx.where
        cxl = city.seg_x0[s] if d in (0, 1) else city.seg_x1[s]
        cyl = city.seg_y0[s] if d in (0, 1) else city.seg_y1[s]
        px = cxl + city.stop_s * DX[d] + city.hw / 2 * DY[d]
        py = cyl + city.stop_s * DY[d] - city.hw / 2 * DX[d]
        f, la, di, an = _frame(world, np.array([px]), np.array([py]))
        base = f"{city.int_c[it]}-{city.int_r[it]}-{DIR_NAMES[d]}bound"
        if ctl == 2:
            out.append(("signal", f"sig-{base}", {
                "intersection": city.int_names[it], "color": COLOR_NAMES[world.colors[it, d % 2]],
                "distance": ctx.stop_dist, "angle": float(an[0]), "forward": float(f[0]), "lateral": float(la[0])}))
        elif ctl == 1:
            out.append(("stop-sign", f"stop-{base}", {
                "intersection": city.int_names[it], "distance": ctx.stop_dist, "angle": float(an[0]),
                "forward": float(f[0]), "lateral": float(la[0])}))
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
    bd = np.hypot(city.bld_cx - ax, city.bld_cy - ay)
    vb = np.nonzero(bd <= vis + 30.0)[0]
    if len(vb):
        cs = city.bld_corners[vb]
        f, la, di, an = _frame(world, cs[..., 0], cs[..., 1])
        o = np.argsort(di, axis=1)[:, :2]
        r = np.arange(len(vb))[:, None]
        d2, a2 = di[r, o], an[r, o]
        ok = d2[:, 0] <= vis
        for j in np.nonzero(ok)[0].tolist():
            b = int(vb[j])
            out.append(("building", f"b-{city.bld_address[b]}", {
                "address": city.bld_address[b], "street": city.street_names[city.bld_street[b]],
                "number": int(city.bld_number[b]), "distance1": float(d2[j, 0]), "angle1": float(a2[j, 0]),
                "distance2": float(d2[j, 1]), "angle2": float(a2[j, 1])}))
    return out
