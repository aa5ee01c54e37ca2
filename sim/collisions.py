"""Collision detection: grid-pruned candidate pairs, then exact tests.

Contract: `near_pairs(x, y, cell)` returns index pairs (i < j) of points whose grid cells (of side
`cell`) are equal or adjacent, found by sorting cell keys rather than comparing all pairs; every
pair of points closer than `cell` is included. `car_pairs(x, y, m, cell)` keeps only pairs with
i < m (the first m points are cars), in (i, j) order: a dense all-pairs test for small sets, else
`near_pairs`; either way every such pair closer than `cell` on both axes is included.
`boxes_overlap(...)` is the separating-axis test for oriented rectangles; `point_in_box(...)` tests
a disc against an oriented rectangle. Both take the trigonometry from numpy and, for a few pairs
(the usual case), do the rest in plain Python with the same operations in the same order, so the
results are bit-identical to the all-numpy path.
"""

from __future__ import annotations

import numpy as np


def near_pairs(x: np.ndarray, y: np.ndarray, cell: float):
    n = len(x)
    empty = np.zeros(0, dtype=np.int64)
    if n < 2:
        return empty, empty
    # each point's square of side `cell` centred on it covers at most 4 grid cells; two points
    # closer than `cell` on both axes have overlapping squares, hence share a cell
    h = cell / 2
    cx = np.floor(np.concatenate((x - h, x + h)) / cell).astype(np.int64)
    cy = np.floor(np.concatenate((y - h, y + h)) / cell).astype(np.int64)
    x0, x1, y0, y1 = cx[:n], cx[n:], cy[:n], cy[n:]
    M = 1 << 20
    kx = np.concatenate((x0, x1, x0, x1))
    ky = np.concatenate((y0, y0, y1, y1))
    ex, ey = x1 != x0, y1 != y0
    keep = np.concatenate((np.ones(n, dtype=bool), ex, ey, ex & ey)).nonzero()[0]
    keys = ((kx + M) * (2 * M) + (ky + M))[keep]
    ids = keep % n
    order = np.argsort(keys, kind="stable")
    k, d = keys[order], ids[order]
    ii, jj = [], []
    step = 1
    while step < len(k):
        same = k[step:] == k[:-step]
        if not same.any():
            break
        ii.append(d[:-step][same]); jj.append(d[step:][same])
        step += 1
    if not ii:
        return empty, empty
    i = np.concatenate(ii); j = np.concatenate(jj)
    pairs = np.sort(np.minimum(i, j) * n + np.maximum(i, j))
    pairs = pairs[np.concatenate(((True,), pairs[1:] != pairs[:-1]))]
    return pairs // n, pairs % n


DENSE_MAX = 20000         # m * len(x) up to which the all-pairs test beats sorting cell keys


def car_pairs(x: np.ndarray, y: np.ndarray, m: int, cell: float):
    n = len(x)
    if m * n > DENSE_MAX:
        i, j = near_pairs(x, y, cell)
        keep = i < m
        return i[keep], j[keep]
    near = np.abs(x[:m, None] - x) < cell
    near &= _upper(m, n)
    k = near.ravel().nonzero()[0]          # 1-d nonzero is several times faster than 2-d
    i, j = k // n, k % n
    keep = np.abs(y[i] - y[j]) < cell      # the y test on the few pairs near in x only
    return i[keep], j[keep]


_UPPER = {}


def _upper(m, n):
    """The (m, n) mask j > i, cached: m is fixed and n takes few values."""
    u = _UPPER.get((m, n))
    if u is None:
        if len(_UPPER) > 64:
            _UPPER.clear()
        u = _UPPER[(m, n)] = np.arange(n) > np.arange(m)[:, None]
    return u


FEW = 24                  # pairs up to which plain Python beats a few dozen numpy calls


def _lists(n, *arrays):
    return [a.tolist() if isinstance(a, np.ndarray) else [a] * n for a in arrays]


def boxes_overlap(xa, ya, ha, la, wa, xb, yb, hb, lb, wb) -> np.ndarray:
    """Separating-axis test for pairs of oriented rectangles (centre, heading, length, width)."""
    ca, sa, cb, sb = np.cos(ha), np.sin(ha), np.cos(hb), np.sin(hb)
    n = len(ca)
    if n <= FEW:
        out = []
        for xa, ya, ca, sa, la, wa, xb, yb, cb, sb, lb, wb in zip(
                *_lists(n, xa, ya, ca, sa, la, wa, xb, yb, cb, sb, lb, wb)):
            dx, dy = xb - xa, yb - ya
            nsa, nsb = -sa, -sb
            p = abs(ca * cb + sa * sb)
            q = abs(nsa * cb + ca * sb)
            naa = ca * ca + sa * sa
            nbb = cb * cb + sb * sb
            hla, hwa, hlb, hwb = 0.5 * la, 0.5 * wa, 0.5 * lb, 0.5 * wb
            out.append(abs(dx * ca + dy * sa) <= hla * naa + (hlb * p + hwb * q)
                       and abs(dx * nsa + dy * ca) <= hwa * naa + (hlb * q + hwb * p)
                       and abs(dx * cb + dy * sb) <= (hla * p + hwa * q) + hlb * nbb
                       and abs(dx * nsb + dy * cb) <= (hla * q + hwa * p) + hwb * nbb)
        return np.array(out, dtype=bool)
    dx, dy = xb - xa, yb - ya
    nsa, nsb = -sa, -sb
    # dot products of the unit axes fa = (ca, sa), ga = (-sa, ca), fb, gb; fa.ga = fb.gb = 0
    # exactly, |fa.gb| = |ga.fb| = |q| and ga.gb = fa.fb = p, so each is computed once
    p = np.abs(ca * cb + sa * sb)
    q = np.abs(nsa * cb + ca * sb)
    naa = ca * ca + sa * sa
    nbb = cb * cb + sb * sb
    hla, hwa, hlb, hwb = 0.5 * la, 0.5 * wa, 0.5 * lb, 0.5 * wb
    ok = np.abs(dx * ca + dy * sa) <= hla * naa + (hlb * p + hwb * q)
    ok &= np.abs(dx * nsa + dy * ca) <= hwa * naa + (hlb * q + hwb * p)
    ok &= np.abs(dx * cb + dy * sb) <= (hla * p + hwa * q) + hlb * nbb
    ok &= np.abs(dx * nsb + dy * cb) <= (hla * q + hwa * p) + hwb * nbb
    return ok


def point_in_box(px, py, r, bx, by, bh, bl, bw) -> np.ndarray:
    c, s = np.cos(bh), np.sin(bh)
    n = len(c)
    if n <= FEW:
        out = []
        for px, py, r, bx, by, c, s, bl, bw in zip(*_lists(n, px, py, r, bx, by, c, s, bl, bw)):
            dx, dy = px - bx, py - by
            out.append(abs(dx * c + dy * s) <= bl / 2 + r and abs(-dx * s + dy * c) <= bw / 2 + r)
        return np.array(out, dtype=bool)
    dx, dy = px - bx, py - by
    f = dx * c + dy * s
    lat = -dx * s + dy * c
    return (np.abs(f) <= bl / 2 + r) & (np.abs(lat) <= bw / 2 + r)
