"""Inspecting runs: the REPL's command interpreter, trace reading, plots, frame renders and the
self-contained HTML replay page.

Nothing here prints or exits (that is :mod:`icarus.cli`'s job) and nothing here imports ``sim``:
the simulator's map and snapshots reach this package as plain JSON-able data, either from a trace
file or handed over by the CLI.
"""
