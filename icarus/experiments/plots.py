"""Plots of a sweep: each metric against each swept key, as PNG files.

Contract: `plot(rows, setting_keys, metrics, out_dir)` writes ``OUT/plot-<key>.png`` per swept
key: one panel per metric, the metric's mean over the successful runs at each value of the key
(marginal over the other keys and the seeds) with its 95% interval as an error bar. Numeric keys
are placed on a numeric axis, others in the order the grid lists them. Returns the paths written.
Uses matplotlib's Agg backend (no display needed).
"""

from __future__ import annotations

import math
import statistics
from pathlib import Path

from .summary import interval


def plot(rows: list[dict], setting_keys: list[str], metrics: tuple[str, ...], out_dir: str | Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("error") is None]
    written = []
    for key in setting_keys:
        values = list(dict.fromkeys(r[key] for r in rows))
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        xs = values if numeric else list(range(len(values)))
        cols = min(3, len(metrics))
        nrows = math.ceil(len(metrics) / cols)
        fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.2 * nrows), squeeze=False)
        for ax, metric in zip(axes.flat, metrics):
            means, errs = [], []
            for v in values:
                ys = [float(r[metric]) for r in ok if r[key] == v and r.get(metric) is not None]
                means.append(statistics.fmean(ys) if ys else float("nan"))
                errs.append(interval(ys) if ys else 0.0)
            ax.errorbar(xs, means, yerr=errs, marker="o", capsize=3)
            ax.set_title(metric, fontsize=10)
            ax.set_xlabel(key)
            if not numeric:
                ax.set_xticks(xs, [str(v) for v in values])
            ax.grid(alpha=0.3)
        for ax in list(axes.flat)[len(metrics):]:
            ax.set_visible(False)
        fig.suptitle(f"mean and 95% interval over {len(ok)} runs, by {key}", fontsize=11)
        fig.tight_layout()
        target = Path(out_dir) / f"plot-{key}.png"
        fig.savefig(target, dpi=90)
        plt.close(fig)
        written.append(target)
    return written
