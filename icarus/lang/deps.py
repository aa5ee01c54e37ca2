"""The concept dependency graph and its evaluation order (strata).

Shared by the analyzer (which reports recursion through negation) and the runtime (which
evaluates components in this order, recursive components to a fixpoint). Only defined concepts
are nodes; references to undefined names are ignored here (the analyzer reports them).
"""

from __future__ import annotations

from dataclasses import dataclass

from .ir import Negation, Program


@dataclass(frozen=True, slots=True)
class Edge:
    """``source`` uses ``target`` in a clause's relations, negated or not."""

    source: str
    target: str
    negated: bool


@dataclass(frozen=True, slots=True)
class Strata:
    """Strongly connected components of the concept graph, dependencies before their users.

    ``components[i]`` is a tuple of concept names; ``recursive[i]`` says whether it must be
    evaluated to a fixpoint. ``negative_cycles`` lists cycles that pass through a ``not``, each as
    the list of names along it (first name repeated at the end).
    """

    components: tuple[tuple[str, ...], ...]
    recursive: tuple[bool, ...]
    negative_cycles: tuple[tuple[str, ...], ...]

    def component_of(self) -> dict[str, int]:
        return {name: i for i, comp in enumerate(self.components) for name in comp}


def edges(program: Program) -> list[Edge]:
    """Every dependency edge between defined concepts, in source order, without repeats."""
    defined = set(program.concept_names())
    seen: dict[tuple[str, str, bool], Edge] = {}
    for clause in program.concepts:
        for rel in clause.relations:
            negated = isinstance(rel, Negation)
            if rel.pred in defined:
                seen.setdefault((clause.name, rel.pred, negated), Edge(clause.name, rel.pred, negated))
    return list(seen.values())


def strata(program: Program) -> Strata:
    """Components in evaluation order (Tarjan's algorithm, iterative, deterministic)."""
    names = program.concept_names()
    graph: dict[str, list[Edge]] = {n: [] for n in names}
    for edge in edges(program):
        graph[edge.source].append(edge)

    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    components: list[tuple[str, ...]] = []
    counter = 0
    order = {n: k for k, n in enumerate(names)}  # built once: per component it made strata() quadratic
    for root in names:
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            node, i = work.pop()
            if i == 0:
                index[node] = low[node] = counter
                counter += 1
                stack.append(node)
                on_stack.add(node)
            targets = graph[node]
            if i < len(targets):
                work.append((node, i + 1))
                target = targets[i].target
                if target not in index:
                    work.append((target, 0))
                elif target in on_stack:
                    low[node] = min(low[node], index[target])
                continue
            if low[node] == index[node]:
                comp = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    comp.append(member)
                    if member == node:
                        break
                components.append(tuple(sorted(comp, key=order.__getitem__)))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])

    where = {n: i for i, comp in enumerate(components) for n in comp}
    recursive = []
    cycles = []
    for i, comp in enumerate(components):
        inner = [e for n in comp for e in graph[n] if where[e.target] == i]
        recursive.append(len(comp) > 1 or bool(inner))
        for edge in inner:
            if edge.negated:
                cycles.append(_cycle_through(edge, graph, set(comp)))
    return Strata(tuple(components), tuple(recursive), tuple(cycles))


def _cycle_through(edge: Edge, graph: dict[str, list[Edge]], members: set[str]) -> tuple[str, ...]:
    """A shortest path back from ``edge.target`` to ``edge.source`` inside one component."""
    start, goal = edge.target, edge.source
    previous: dict[str, str | None] = {start: None}
    queue = [start]
    for node in queue:
        if node == goal:
            break
        for e in graph[node]:
            if e.target in members and e.target not in previous:
                previous[e.target] = node
                queue.append(e.target)
    path = [goal]
    while previous.get(path[-1]) is not None:
        path.append(previous[path[-1]])
    path.reverse()  # start ... goal
    return (edge.source, *path) if path[0] == start else (edge.source, start, edge.source)
