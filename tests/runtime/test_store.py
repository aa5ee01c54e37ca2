"""The percept index's lookups (runtime/store.py): one attribute, the name, two attributes, a name
with attributes, three attributes -- each build has a loop of its own, and each must put every
percept with the key's values in its bucket, in the percepts' order, and a percept without one of
the key's attributes in none. Expected buckets are written out by hand from the percepts below."""

from icarus.runtime.store import NAME, PerceptIndex
from icarus.runtime.values import observe

PERCEPTS = [
    ("car", "a", {"lane": 1, "lit": True, "colour": "Red"}),
    ("car", "b", {"lane": 2, "lit": True}),  # no colour
    ("car", "c", {"lane": 1, "lit": False, "colour": "red"}),
    ("car", "d", {"lit": True, "colour": "red"}),  # no lane
    ("self", "me", {"lane": 1}),
]


def names(found):
    return [p.name for p in found]


def test_each_kind_of_key_finds_exactly_its_percepts_in_order():
    index = PerceptIndex(observe(PERCEPTS))
    assert names(index.lookup("car", ("lane",), 1)) == ["a", "c"]  # d has no lane
    assert names(index.lookup("car", ("lane",), 1.0)) == ["a", "c"]  # a dict key: 1 and 1.0 are one
    assert names(index.lookup("car", ("lit",), "t")) == ["a", "b", "d"]
    assert names(index.lookup("car", ("lit",), None)) == ["c"]  # False is nil
    assert names(index.lookup("car", (NAME,), "c")) == ["c"]
    assert names(index.lookup("car", ("lane", "colour"), (1, "red"))) == ["a", "c"]  # canonical: lower-case
    assert names(index.lookup("car", ("lane", "colour"), (2, "red"))) == []  # b has no colour
    assert names(index.lookup("car", ("colour", "lit"), ("red", "t"))) == ["a", "d"]
    assert names(index.lookup("car", (NAME, "lane"), ("a", 1))) == ["a"]
    assert names(index.lookup("car", ("lane", NAME), (1, "d"))) == []  # d has no lane
    assert names(index.lookup("car", ("lane", "lit", "colour"), (1, None, "red"))) == ["c"]
    assert names(index.lookup("self", ("lane",), 1)) == ["me"]
    assert names(index.lookup("truck", ("lane",), 1)) == []
    assert index.by_attr[("car", ("lane",))] == {1: index.by_type["car"][0:1] + index.by_type["car"][2:3],
                                                 2: index.by_type["car"][1:2]}
