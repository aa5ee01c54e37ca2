"""Plots of experiments: a sweep's metrics against its swept keys, and learning curves.

Contract: `plot(rows, setting_keys, metrics, out_dir)` writes ``OUT/plot-<key>.png`` per swept
key: one panel per metric, the metric's mean over the successful runs at each value of the key
(marginal over the other keys and the seeds) with its 95% interval as an error bar. Numeric keys
are placed on a numeric axis, others in the order the grid lists them. Returns the paths written.

`learning_curve(series, metric, path)` draws one line per series (``{"learning on": [nodes of
problem 1, 2, ...], "learning off": [...]}``): the metric of each problem against its place in
the sequence (1, 2, ...), a gap where a value is None (a run that failed), with each series'
total in the legend; the suffix of ``path`` chooses the format (.png, .svg, .pdf). Returns
``path``. Both use matplotlib's Agg backend (no display needed).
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


def learning_curve(series: dict[str, list[float | None]], metric: str, path: str | Path, title: str = "",
                   size: tuple[int, int] = (800, 450)) -> Path:
    """One line per series: ``metric`` per problem in the order solved (module docstring);
    ``size`` in pixels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not series or not any(series.values()):
        raise ValueError("a learning curve needs at least one series with a value")
    dpi = 100
    fig, ax = plt.subplots(figsize=(size[0] / dpi, size[1] / dpi))
    for label, values in series.items():
        ys = [float("nan") if v is None else float(v) for v in values]
        total = sum(v for v in ys if not math.isnan(v))
        ax.plot(range(1, len(ys) + 1), ys, marker="o", markersize=3, linewidth=1.2,
                label=f"{label} (total {total:g})")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("problem (in the order solved)")
    ax.set_ylabel(metric)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    ax.set_title(title or f"{metric} per problem", fontsize=11)
    fig.tight_layout()
    target = Path(path)
    fig.savefig(target, dpi=dpi)
    plt.close(fig)
    return target
