"""A user environment for `--env` tests: a counter the agent increments until it reaches a limit.

Percepts: ``(counter c value V limit L)``. Action ``*inc`` (resource ``hand``) adds 1 at the next
``advance()``. ``finished()`` once value >= limit; ``metrics()`` gives the value.
"""


class Counter:
    def __init__(self, limit: int = 3, start: int = 0) -> None:
        self.limit, self.value, self.pending = limit, start, 0

    def percepts(self):
        return [("counter", "c", {"value": self.value, "limit": self.limit})]

    def actions(self):
        return {"*inc": ("hand",)}

    def execute(self, name, args=()):
        if name != "*inc":
            raise ValueError(f"unknown action {name}")
        self.pending += 1

    def advance(self):
        self.value, self.pending = self.value + self.pending, 0

    def vocabulary(self):
        return {"percepts": {"counter": ["value", "limit"]}, "actions": {"*inc": 0}}

    def metrics(self):
        return {"value": self.value}

    def finished(self):
        return self.value >= self.limit


def make(limit: int = 3, start: int = 0) -> Counter:
    return Counter(limit, start)


def broken(limit: int = 3):
    raise RuntimeError(f"no counter today (limit {limit})")


class _NoAdvance:
    def percepts(self):
        return []

    def actions(self):
        return {}

    def execute(self, name, args=()):
        pass


def lacking():
    return _NoAdvance()


def seeded(limit: int = 3, seed: int = 0) -> Counter:
    """A counter that starts at ``seed % 2``: what a sweep's seeds change."""
    return Counter(limit, start=seed % 2)
