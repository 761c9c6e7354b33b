"""The error-against-time plot of `bench` (matplotlib, Agg, imported only here)."""

from __future__ import annotations

import io

import numpy as np

ERROR_FLOOR = 1e-7  # exact methods sit at float32 rounding; a log axis needs a floor


def _clusters(x, y, log):
    """Indices grouped where points nearly coincide (exact methods do), so their labels join."""
    groups = []
    span_y = (max(y) - min(y)) or 1.0
    for i in range(len(x)):
        for g in groups:
            j = g[0]
            near_x = abs(x[i] - x[j]) <= 0.04 * max(x[j], 1e-12)
            near_y = (abs(np.log10(y[i] / y[j])) < 0.3) if log else abs(y[i] - y[j]) < 0.04 * span_y
            if near_x and near_y:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


def error_vs_time(result: dict) -> bytes:
    """PNG bytes: one point per method at its median time, bars from min to max time.

    Left: max |error| (log axis); right: mean FLIP. Both against float64 Phong.
    """
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    names = list(result["methods"])
    ms = [result["methods"][n] for n in names]
    x = [m["median_ms"] for m in ms]
    xerr = [[m["median_ms"] - m["min_ms"] for m in ms], [m["max_ms"] - m["median_ms"] for m in ms]]
    fig = Figure(figsize=(10, 4.2), dpi=110, layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, key, label, log in ((axes[0], "max_abs_error", "max |error| (clamped RGB)", True),
                                (axes[1], "flip_mean", "mean FLIP error", False)):
        y = [max(m[key], ERROR_FLOOR) if log else m[key] for m in ms]
        for i, n in enumerate(names):
            ax.errorbar([x[i]], [y[i]], xerr=[[xerr[0][i]], [xerr[1][i]]], fmt="o", capsize=4, label=n)
        for group in _clusters(x, y, log):
            ax.annotate(", ".join(names[i] for i in group), (x[group[0]], y[group[0]]),
                        textcoords="offset points", xytext=(5, 5), fontsize=8)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel("ms per frame (median; bars: min..max over rounds)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[1].set_ylim(bottom=0)
    fig.suptitle(f"{result.get('scene', '')} {result['width']}x{result['height']} on {result['renderer']}",
                 fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
