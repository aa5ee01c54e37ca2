"""Keeping a run's long-lived objects out of the cyclic garbage collector's way.

Contract: ``with settled_heap():`` around the cycles of a run moves every object that exists on entry
(the loaded program, its compiled plans, the world, the interpreter's own modules) into the
collector's permanent generation (``gc.freeze()``), and moves them back on exit
(``gc.unfreeze()``). While the run lasts, the collector's passes do not traverse them; reference
counting frees them as always, so only cyclic garbage among them waits, until the scope ends, to be
collected. Nothing the agent computes depends on it: a run's trace is the same with or without.

Scopes nest and may overlap (two runs in two threads): the objects stay frozen until the last scope
ends. A process that froze objects of its own before the first scope (``gc.get_freeze_count()``
above 0) keeps its own policy: the scope then leaves the collector alone.

Why: loading a program leaves the collector's oldest generation due, so the first cycles of a run
paid a full collection over every object of the setup (about 46,000 for the driving agent and its
city, 12 ms), and the pass's walk over the whole heap slowed the cycles after it. That was about a
tenth of the agent's time over a 400-cycle drive; with the setup frozen, a 6,000-cycle drive of the
default city makes no full collection at all. ``Agent.run``, ``icarus run``, sweeps and the REPL's
``:step`` and ``:run`` run their cycles in this scope; code that steps an agent itself can use it
the same way, as ``icarus.settled_heap``.
"""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator
from contextlib import contextmanager

_lock = threading.Lock()
_open = 0            # scopes open now
_frozen_by_us = False  # whether the outermost open scope froze the heap (False: the process had frozen it)


@contextmanager
def settled_heap() -> Iterator[None]:
    """Freeze the objects that exist now out of the collector's passes until the scope ends (see the
    module docstring)."""
    global _open, _frozen_by_us
    with _lock:
        if _open == 0:
            _frozen_by_us = gc.get_freeze_count() == 0
            if _frozen_by_us:
                gc.freeze()
        _open += 1
    try:
        yield
    finally:
        with _lock:
            _open -= 1
            if _open == 0 and _frozen_by_us:
                gc.unfreeze()
                _frozen_by_us = False
