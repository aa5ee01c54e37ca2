"""Fixed-time traffic signals for every signalised intersection.

Contract: `Signals(citymap, cfg)`; `colors(t)` returns an int8 array [n_intersections, 2] of the
colour shown to each axis (0 = east-west traffic, 1 = north-south) at time t: 0 green, 1 yellow,
2 red (uncontrolled intersections report green). The cycle per intersection, starting at its
offset, is: axis 0 green, axis 0 yellow, all red, axis 1 green, axis 1 yellow, all red.
`hold_red(i, axis, t, duration)` is the scenario hook: the axis turns yellow (if it was green) and
then red for `duration` s while the other axis is green, and the cycle resumes afterwards with the
held axis's green. `red_remaining(t)` gives, per intersection and axis, seconds until that axis
stops being red (0 if not red), used by pedestrians to decide whether they can cross.
`colors(t)` returns a shared read-only array, reused for as long as no phase changes (colours only
change at phase boundaries, and recomputing them every tick is a fixed cost of several numpy calls).
"""

from __future__ import annotations

import numpy as np

GREEN, YELLOW, RED = 0, 1, 2
COLOR_NAMES = ("green", "yellow", "red")


class Signals:
    def __init__(self, city, cfg: dict):
        c = cfg["city"]
        self.g, self.y, self.r = c["green"], c["yellow"], c["all_red"]
        self.cycle = 2 * (self.g + self.y + self.r)
        self.is_signal = city.control == 2
        self.offset = city.signal_offset.astype(float).copy()
        n = len(self.offset)
        self.hold_start = np.full(n, -1.0)
        self.hold_end = np.full(n, -1.0)
        self.hold_axis = np.zeros(n, dtype=np.int64)
        self.hold_yellow = np.zeros(n)
        g, y, r = self.g, self.y, self.r
        # phase boundaries within a cycle
        self.bounds = np.array([g, g + y, g + y + r, 2 * g + y + r, 2 * g + 2 * y + r, self.cycle])
        # colour of axis 0 and axis 1 in each of the six phases
        self.table = np.array([[GREEN, RED], [YELLOW, RED], [RED, RED],
                               [RED, GREEN], [RED, YELLOW], [RED, RED]], dtype=np.int8)
        self._cache = None                 # (colours, valid from t, valid until t)

    def phase(self, t: float) -> np.ndarray:
        tc = np.mod(t + self.offset, self.cycle)
        return np.searchsorted(self.bounds, tc, side="right").clip(0, 5)

    def colors(self, t: float) -> np.ndarray:
        c = self._cache
        if c is not None and c[1] <= t < c[2]:
            return c[0]
        tc = np.mod(t + self.offset, self.cycle)
        ph = np.searchsorted(self.bounds, tc, side="right").clip(0, 5)
        col = self.table[ph]
        held = (self.hold_end > t) & (self.hold_start <= t)
        if held.any():
            for i in held.nonzero()[0]:
                col[i] = self._held_color(i, t)
        col[~self.is_signal] = GREEN
        col.flags.writeable = False
        if (self.hold_end > t).any():
            self._cache = None             # a hold is running or pending: no caching
        else:
            # the phase of every intersection holds until its next bound; the 1e-6 s margin
            # absorbs the rounding of t + offset (mod cycle), so a cached t never disagrees
            left = (self.bounds[ph] - tc)[self.is_signal]
            self._cache = (col, t, t + (float(left.min()) if len(left) else np.inf) - 1e-6)
        return col

    def _held_color(self, i: int, t: float) -> np.ndarray:
        a = self.hold_axis[i]
        el = t - self.hold_start[i]
        left = self.hold_end[i] - t
        out = np.array([RED, RED], dtype=np.int8)
        if el < self.hold_yellow[i]:
            out[a] = YELLOW
        elif el < self.hold_yellow[i] + self.r:
            pass                                           # all red while the yellow clears
        elif left > self.y + self.r:
            out[1 - a] = GREEN
        elif left > self.r:
            out[1 - a] = YELLOW
        return out

    def hold_red(self, i: int, axis: int, t: float, duration: float) -> None:
        cur = self.colors(t)[i]
        self._cache = None
        self.hold_axis[i] = axis
        self.hold_start[i] = t
        self.hold_yellow[i] = self.y if cur[axis] == GREEN else (self.y / 2 if cur[axis] == YELLOW else 0.0)
        self.hold_end[i] = t + self.hold_yellow[i] + duration
        # resume the cycle at the start of the held axis's green when the hold ends
        start_green = 0.0 if axis == 0 else self.g + self.y + self.r
        self.offset[i] = np.mod(start_green - self.hold_end[i], self.cycle)

    def red_left(self, i: int, axis: int, t: float) -> float:
        """red_remaining(t)[i, axis], computed for one intersection in plain Python."""
        i, axis = int(i), int(axis)
        if not self.is_signal[i]:
            return 0.0
        if self.hold_end[i] > t and self.hold_start[i] <= t:
            return float(self.hold_end[i] - t) if axis == self.hold_axis[i] else 0.0
        g, y, r, cyc = self.g, self.y, self.r, self.cycle
        tc = (t + float(self.offset[i])) % cyc
        if axis == 0:
            return cyc - tc if tc >= g + y else 0.0
        if tc < g + y + r:
            return g + y + r - tc
        return cyc - tc + g + y + r if tc >= 2 * g + 2 * y + r else 0.0

    def red_remaining(self, t: float) -> np.ndarray:
        """Seconds until each axis stops being red, [n, 2] (0 where not red); holds included."""
        tc = np.mod(t + self.offset, self.cycle)
        g, y, r, cyc = self.g, self.y, self.r, self.cycle
        # axis 0 is red from g+y until the cycle end; axis 1 from 0 until g+y+r and after 2g+2y+r
        rem0 = np.where(tc >= g + y, cyc - tc, 0.0)
        rem1 = np.where(tc < g + y + r, g + y + r - tc, np.where(tc >= 2 * g + 2 * y + r, cyc - tc + g + y + r, 0.0))
        out = np.stack([rem0, rem1], 1)
        held = (self.hold_end > t) & (self.hold_start <= t)
        for i in held.nonzero()[0]:
            a = self.hold_axis[i]
            out[i, a] = self.hold_end[i] - t
            out[i, 1 - a] = 0.0
        out[~self.is_signal] = 0.0
        return out
