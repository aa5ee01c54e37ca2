"""A toy environment for solver tests: named flags that actions set and clear.

Percepts: ``(flag NAME on t|nil)``, plus ``(thing NAME)`` for each name in ``things``. Actions
(each uses the ``hand``): ``*set f``, ``*clear f``, ``*noop f`` (changes nothing). Actions take
effect at ``advance()``.
"""

from __future__ import annotations


class FlagWorld:
    def __init__(self, flags: dict[str, bool], things=()) -> None:
        self.flags = dict(flags)
        self.things = list(things)
        self.pending: list[tuple[str, tuple]] = []
        self.history: list[tuple[str, tuple]] = []

    def percepts(self):
        out = [("flag", name, {"on": value}) for name, value in sorted(self.flags.items())]
        return out + [("thing", t, {}) for t in self.things]

    def actions(self):
        return {"*set": ("hand",), "*clear": ("hand",), "*noop": ("hand",)}

    def execute(self, name, args):
        self.pending.append((name, tuple(args)))

    def advance(self):
        for name, args in self.pending:
            if name == "*set":
                self.flags[args[0]] = True
            elif name == "*clear":
                self.flags[args[0]] = False
            self.history.append((name, args))
        self.pending = []
