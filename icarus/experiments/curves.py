"""Learning curves from a sequence of runs: one metric per problem, read from run results or sweep rows.

Contract: `read_points(path, metric, order=None, by=None)` reads one source and returns
``{label: [value, ...]}`` (label None unless ``by`` splits the rows), one value per run in order,
None where the run has no value (a failed run). A source is

- a file holding one ``icarus run --format json`` object: one point;
- a JSON-lines file of such objects (``icarus run ... --format json >> on.jsonl``): one point a
  line, in the file's order;
- a sweep's output directory, its ``rows.jsonl`` or its ``runs.parquet``: one point a row, in
  run index order, or ordered by the column ``order`` (then index); with ``by``, one series per
  value of that column, labelled ``KEY=VALUE``.

``metric`` is a key of the run result (``nodes``, ``cycles``, ``failures``, ``backtracks``); in a
sweep's rows ``cycles`` is the cycles the run took (``cycles-run``; the row's ``cycles`` is the
budget). Anything else -- a missing file, a line that is not JSON, a metric or column no row has
-- is a `CurveError` naming the file. Nothing here prints or draws (`plots.learning_curve` draws).
"""

from __future__ import annotations

import json
from pathlib import Path

SWEEP_MARKS = ("index", "program-hash", "scenario-hash")  # columns every sweep row has
SWEEP_ALIASES = {"cycles": "cycles-run"}


class CurveError(ValueError):
    """A source cannot give the curve asked for; the message names the file and why."""


def read_points(path: str | Path, metric: str, order: str | None = None,
                by: str | None = None) -> dict[str | None, list[float | None]]:
    rows, name = _rows(Path(path))
    sweep = bool(rows) and all(all(k in r for k in SWEEP_MARKS) for r in rows)
    key = SWEEP_ALIASES.get(metric, metric) if sweep else metric
    if not any(key in r for r in rows):
        raise CurveError(f"{name}: no run has `{key}` (a run result has nodes, cycles, failures, backtracks, ...)")
    for column in (c for c in (order, by) if c is not None):
        if not any(column in r for r in rows):
            raise CurveError(f"{name}: no row has the column `{column}`")
    if sweep:
        rows = sorted(rows, key=lambda r: (_sortable(r.get(order)) if order else (0, 0), r["index"]))
    elif order is not None:
        rows = sorted(rows, key=lambda r: _sortable(r.get(order)))
    series: dict[str | None, list[float | None]] = {}
    for row in rows:
        label = f"{by}={row.get(by)}" if by is not None else None
        value = row.get(key)
        series.setdefault(label, []).append(None if value is None or row.get("error") else float(value))
    return series


def _sortable(value) -> tuple:
    return (0, value) if isinstance(value, (int, float)) and not isinstance(value, bool) else (1, str(value))


def _rows(path: Path) -> tuple[list[dict], str]:
    if path.is_dir():
        journal, table = path / "rows.jsonl", path / "runs.parquet"
        if journal.is_file():
            path = journal
        elif table.is_file():
            path = table
        else:
            raise CurveError(f"{path}: a directory, but not a sweep's output (no rows.jsonl or runs.parquet)")
    if not path.is_file():
        raise CurveError(f"{path}: no such file")
    if path.suffix == ".parquet":
        try:
            import pyarrow.parquet as pq
            return pq.read_table(path).to_pylist(), str(path)
        except Exception as error:  # pyarrow reports a damaged file with several exception types
            raise CurveError(f"{path}: cannot read it as Parquet: {error}") from None
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise CurveError(f"{path}: cannot read it: {getattr(error, 'strerror', None) or error}") from None
    try:
        whole = json.loads(text)
    except json.JSONDecodeError:
        whole = None
    if isinstance(whole, dict):
        return [whole], str(path)
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            if number == len(text.splitlines()) and path.name == "rows.jsonl":
                continue            # the torn last line of a killed sweep
            raise CurveError(f"{path}:{number}: not a JSON object (expected `icarus run --format json` "
                             "output, one object a line)") from None
        if not isinstance(row, dict):
            raise CurveError(f"{path}:{number}: not a JSON object")
        rows.append(row)
    if not rows:
        raise CurveError(f"{path}: holds no run")
    return rows, str(path)


__all__ = ["CurveError", "read_points"]
