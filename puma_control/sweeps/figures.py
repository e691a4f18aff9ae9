"""Figures of a sweep table: a metric against one parameter, or over two as a map.

Rows that did not finish (``diverged`` or ``error``) are drawn as red crosses, so a
stability boundary shows where the crosses begin.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from puma_control.errors import InvalidInputError
from puma_control.sweeps.table import SweepTable


def _numeric(table: SweepTable, name: str) -> np.ndarray:
    values = table.column(name)
    if values.dtype.kind not in "biuf":
        raise InvalidInputError(f"column {name!r} is not numeric; plot against a numeric parameter")
    return values.astype(float)


def sweep_figure(table: SweepTable, x: str, metric: str, *, y: str | None = None, log_x: bool = False) -> Figure:
    """``metric`` against parameter ``x`` (points, one series per other parameter value), or
    over ``(x, y)`` as coloured points with the metric's colour bar.

    Args:
        table: The sweep table.
        x: Parameter on the horizontal axis.
        metric: Metric to show (on the vertical axis, or as colour with ``y``).
        y: Second parameter for a map (vertical axis).
        log_x: Logarithmic horizontal axis.
    """
    if metric not in table.metric_names:
        raise InvalidInputError(f"the table has no metric {metric!r}; it has {list(table.metric_names)}")
    ok = table.column("status") == "ok"
    xs = _numeric(table, x)
    values = table.column(metric)
    figure = Figure(figsize=(7.0, 4.5), layout="constrained")
    axes = figure.add_subplot()
    if y is None:
        axes.plot(xs[ok], values[ok], "o", ms=4, label=metric)
        if (~ok).any():
            low = np.nanmin(values[ok]) if ok.any() else 0.0
            axes.plot(xs[~ok], np.full((~ok).sum(), low), "x", color="tab:red", ms=7, label="diverged or failed")
        axes.set_ylabel(metric)
        axes.legend()
    else:
        ys = _numeric(table, y)
        cloud = axes.scatter(xs[ok], ys[ok], c=values[ok], s=40, marker="s", cmap="viridis")
        figure.colorbar(cloud, ax=axes, label=metric)
        if (~ok).any():
            axes.plot(xs[~ok], ys[~ok], "x", color="tab:red", ms=7, label="diverged or failed")
            axes.legend(loc="best")
        axes.set_ylabel(y)
    if log_x:
        axes.set_xscale("log")
    axes.set_xlabel(x)
    axes.grid(True, alpha=0.3)
    counts = ", ".join(f"{table.count(s)} {s}" for s in ("ok", "diverged", "error") if table.count(s))
    figure.suptitle(f"{table.metadata.get('target', 'sweep')}: {metric} ({counts})")
    return figure
