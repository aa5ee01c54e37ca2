"""Experiments at scale: a grid of runs (settings x seeds), executed locally or on Ray, as data.

Contract: `sweep(grid, out_dir, ...)` runs every `RunSpec` of `grid.runs()` that the output
directory does not already hold, on the chosen engine, appends each finished run's row to the
results (`results.Results`), calls `on_row(row, done, total)` after each, and returns a
`SweepOutcome` with all rows (ordered by run index), the summary (`summary.summarise`) and the
files written (``rows.jsonl``, ``runs.parquet``, ``summary.md``, optionally ``runs.csv`` and
``plot-<key>.png``). Rows do not depend on the engine, the number of workers or the order in
which runs finish, except for the `runner.TIMING_COLUMNS`. Nothing here prints; `icarus sweep`
presents it (docs/experiments.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .engines import ENGINES, EngineUnavailable, default_jobs, execute
from .grid import Grid, GridError, RunSpec, parse_seeds, parse_setting
from .results import Results, ResultsExist
from .runner import METRICS, TIMING_COLUMNS, WORLD_METRICS, columns, metrics_of, run_one
from .summary import markdown, summarise


@dataclass
class SweepOutcome:
    rows: list[dict]
    summary: list[dict]
    skipped: int
    ran: int
    failed: int
    files: list[Path] = field(default_factory=list)


def sweep(grid: Grid, out_dir: str | Path, *, engine: str = "local", jobs: int | None = None,
          address: str | None = None, resume: bool = False, csv: bool = False, plot: bool = False,
          on_row: Callable[[dict, int, int], None] | None = None, flush_seconds: float = 5.0) -> SweepOutcome:
    specs = grid.runs()
    keys = [k for k, _ in grid.settings]
    in_world, in_env = grid.world is not None, grid.env is not None
    results = Results(out_dir, columns(keys, in_world, in_env), keys, resume=resume, flush_seconds=flush_seconds)
    try:
        todo = results.pending(specs)
        failed = 0
        for done, row in enumerate(execute(todo, engine, jobs, address), start=1):
            results.add(row)
            failed += row["error"] is not None
            if on_row is not None:
                on_row(row, done, len(todo))
        files = [results.write_parquet()]
    finally:
        results.close()
    rows = results.rows()
    summary = summarise(rows, keys, metrics_of(in_world, in_env))
    target = Path(out_dir) / "summary.md"
    target.write_text(markdown(summary, keys), encoding="utf-8")
    files = [Path(out_dir) / "rows.jsonl", *files, target]
    if csv:
        files.append(results.write_csv())
    if plot and keys:
        from .plots import plot as draw

        files += draw(rows, keys, metrics_of(in_world, in_env), out_dir)
    return SweepOutcome(rows, summary, len(specs) - len(todo), len(todo), failed, files)


__all__ = ["ENGINES", "EngineUnavailable", "Grid", "GridError", "METRICS", "Results", "ResultsExist", "RunSpec",
           "SweepOutcome", "TIMING_COLUMNS", "WORLD_METRICS", "columns", "default_jobs", "markdown", "parse_seeds",
           "parse_setting", "run_one", "summarise", "sweep"]
