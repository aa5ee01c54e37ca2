"""A sweep's results on disk: a journal that survives a kill, and Parquet/CSV tables made from it.

Contract: `Results(out_dir, columns)` owns ``OUT/rows.jsonl`` (one JSON row per finished run,
appended and flushed as each run finishes: the journal a resumed sweep reads) and
``OUT/runs.parquet`` (every row so far, ordered by run index, rewritten atomically -- written to a
temporary file, then renamed -- at most every `flush_seconds` and at the end, so it is always a
complete, readable file). `existing_keys()` reads the journal (a torn last line from a killed run
is ignored) and gives the keys of the rows already there; `add(row)` appends one; `rows()` gives
them all, by index; `write_csv()` writes ``OUT/runs.csv``. Parquet needs pyarrow (a dependency of
the ``sweep`` command). An existing journal is only ever appended to with ``resume``; without it,
`Results` refuses a directory that already holds one, so nothing a user has is overwritten.
"""

from __future__ import annotations

import csv
import json
import os
import time
from pathlib import Path
from typing import Any

from .grid import RunSpec
from .runner import IDENTITY

JOURNAL = "rows.jsonl"
PARQUET = "runs.parquet"
CSV = "runs.csv"


class ResultsExist(FileExistsError):
    """The output directory already holds a sweep's rows and --resume was not given."""


def row_key(row: dict, setting_keys: list[str]) -> str:
    """The key of a row, equal to `RunSpec.key` of the spec that made it."""
    settings = {k: row[k] for k in setting_keys}
    return json.dumps([settings, row["seed"], row["cycles"], row["program-hash"], row["scenario-hash"]],
                      sort_keys=True)


class Results:
    def __init__(self, out_dir: str | Path, columns: list[str], setting_keys: list[str], *, resume: bool,
                 flush_seconds: float = 5.0) -> None:
        self.dir = Path(out_dir)
        self.columns = columns
        self.setting_keys = setting_keys
        self.flush_seconds = flush_seconds
        journal = self.dir / JOURNAL
        if journal.exists() and not resume:
            raise ResultsExist(f"{self.dir} already holds a sweep's rows ({JOURNAL}); use --resume to complete it, "
                               "or choose another --out")
        self.dir.mkdir(parents=True, exist_ok=True)
        self._rows: dict[str, dict] = {}
        if journal.exists():
            for row in self._read_journal(journal):
                if all(c in row for c in IDENTITY) and all(k in row for k in setting_keys):
                    self._rows[row_key(row, setting_keys)] = row
        torn = journal.exists() and journal.stat().st_size > 0 and not journal.read_bytes().endswith(b"\n")
        self._journal = open(journal, "a", encoding="utf-8")
        if torn:
            self._journal.write("\n")     # end a killed sweep's torn line, so the next row starts clean
        self._last_flush = 0.0

    @staticmethod
    def _read_journal(path: Path) -> list[dict]:
        rows = []
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue            # the torn last line of a killed sweep
                if isinstance(row, dict):
                    rows.append(row)
        return rows

    def existing_keys(self) -> set[str]:
        return set(self._rows)

    def pending(self, specs: list[RunSpec]) -> list[RunSpec]:
        done = self.existing_keys()
        return [s for s in specs if s.key not in done]

    def add(self, row: dict[str, Any]) -> None:
        key = row_key(row, self.setting_keys)
        if key in self._rows:
            return
        self._rows[key] = row
        self._journal.write(json.dumps(row, allow_nan=False, default=str) + "\n")
        self._journal.flush()
        if time.monotonic() - self._last_flush >= self.flush_seconds:
            self.write_parquet()

    def rows(self) -> list[dict]:
        return sorted(self._rows.values(), key=lambda r: (r["index"], r["seed"]))

    def write_parquet(self) -> Path:
        import pyarrow as pa
        import pyarrow.parquet as pq

        rows = self.rows()
        data = {c: [r.get(c) for r in rows] for c in self.columns}
        table = pa.table({c: pa.array(v, type=pa.string()) if c == "error" else pa.array(v)
                          for c, v in data.items()})
        target = self.dir / PARQUET
        tmp = target.with_suffix(".parquet.tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, target)
        self._last_flush = time.monotonic()
        return target

    def write_csv(self) -> Path:
        target = self.dir / CSV
        with open(target, "w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=self.columns, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(self.rows())
        return target

    def close(self) -> None:
        self._journal.close()
