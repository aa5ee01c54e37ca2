"""A sweep's summary: each metric by the swept settings, with mean, 95% interval, min and max.

Contract: `summarise(rows, setting_keys, metrics)` groups the rows that have no error by their
values of `setting_keys` (in the grid's order) and gives, per group and metric, `n`, `mean`, the
half-width of a 95% confidence interval of the mean (Student's t with n - 1 degrees of freedom;
0 for a single run), `min` and `max`; failed runs are counted per group in `failed`.
`markdown(summary)` renders it as a Markdown table, one row per group and metric.
"""

from __future__ import annotations

import math
import statistics
from typing import Any

# Two-sided 95% quantiles of Student's t, t_{0.975, df}, df = 1..30 (standard tables).
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
         2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
         2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t975(df: int) -> float:
    """t_{0.975, df}: the table up to 30, then the normal quantile with the usual 1/df correction."""
    if df < 1:
        raise ValueError("degrees of freedom must be at least 1")
    if df <= 30:
        return _T975[df - 1]
    z = 1.959964
    return z + (z ** 3 + z) / (4 * df)


def interval(values: list[float]) -> float:
    n = len(values)
    if n < 2:
        return 0.0
    return t975(n - 1) * statistics.stdev(values) / math.sqrt(n)


def summarise(rows: list[dict], setting_keys: list[str], metrics: tuple[str, ...]) -> list[dict[str, Any]]:
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row.get(k) for k in setting_keys), []).append(row)
    out = []
    for values, members in groups.items():
        ok = [r for r in members if r.get("error") is None]
        for metric in metrics:
            xs = [float(r[metric]) for r in ok if r.get(metric) is not None]
            out.append({
                **dict(zip(setting_keys, values)), "metric": metric, "n": len(xs),
                "failed": len(members) - len(ok),
                "mean": statistics.fmean(xs) if xs else None,
                "ci95": interval(xs) if xs else None,
                "min": min(xs) if xs else None, "max": max(xs) if xs else None,
            })
    return out


def _fmt(x) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def markdown(summary: list[dict], setting_keys: list[str]) -> str:
    head = [*setting_keys, "metric", "n", "failed", "mean", "± 95%", "min", "max"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summary:
        cells = [*(s[k] for k in setting_keys), s["metric"], s["n"], s["failed"], s["mean"], s["ci95"],
                 s["min"], s["max"]]
        lines.append("| " + " | ".join(_fmt(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"
