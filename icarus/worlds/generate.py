"""Helpers of the problem generators (Gripper, Logistics, Depots): counts spread at random, names.

Contract: everything random takes a ``random.Random`` made from the caller's seed, so the same
sizes and seed give the same problem. :func:`spread` is the snapshot generators' ``random-distribute``
(``total`` split as evenly as possible into ``parts`` counts, in a random order); :func:`numbered`
their names (``room01`` ... ``room09``, ``room10``: two digits at least).
"""

from __future__ import annotations

import random

from .base import WorldError


def spread(total: int, parts: int, rng: random.Random) -> list[int]:
    """``total`` split into ``parts`` counts differing by at most one, shuffled."""
    if parts <= 0:
        return []
    base, extra = divmod(total, parts)
    counts = [base + 1] * extra + [base] * (parts - extra)
    rng.shuffle(counts)
    return counts


def numbered(prefix: str, i: int) -> str:
    return f"{prefix}{i:02d}"


def at_least(value: int, least: int, name: str) -> int:
    if value < least:
        raise WorldError(f"`{name}` must be at least {least}, not {value}")
    return value
