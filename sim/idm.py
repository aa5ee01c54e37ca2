"""The Intelligent Driver Model, vectorised.

Contract: `idm_accel(v, v0, gap, dv, a, b, T, s0, delta)` returns the IDM acceleration
    a * (1 - (v/v0)^delta - (s*/gap)^2),  s* = s0 + max(0, v T + v dv / (2 sqrt(a b)))
with dv = v - v_leader and gap the bumper-to-bumper distance (inf for a free road). At
equilibrium (dv = 0, accel 0) the gap is (s0 + v T) / sqrt(1 - (v/v0)^delta).
"""

from __future__ import annotations

import math

import numpy as np


def idm_accel(v, v0, gap, dv, a, b, T, s0, delta):
    s_star = s0 + np.maximum(0.0, v * T + v * dv / (2.0 * math.sqrt(a * b)))
    g = np.maximum(gap, 0.05)
    return a * (1.0 - (v / v0) ** delta - (s_star / g) ** 2)


def equilibrium_gap(v, v0, T, s0, delta):
    """The steady-state gap at speed v (independent closed form, for tests and docs)."""
    return (s0 + v * T) / np.sqrt(1.0 - (v / v0) ** delta)
