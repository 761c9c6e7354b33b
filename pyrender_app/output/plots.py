"""The error-against-time plot of `bench` (matplotlib, Agg, imported only here)."""

from __future__ import annotations

import io

import numpy as np

ERROR_FLOOR = 1e-7  # exact methods sit at float32 rounding; a log axis needs a floor


def _clusters(points_px, radius_px=8.0):
    """Indices grouped where markers overlap on screen (exact methods do), so their labels join."""
    groups = []
    for i, p in enumerate(points_px):
        for g in groups:
            if np.hypot(*(p - points_px[g[0]])) <= radius_px:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


MARKER_R_PX = 5.0  # half the size of a point's marker on screen


def _separate(ax, texts, markers, dpi, gap_px=2.0, rounds=200):
    """Move labels vertically until none overlaps another, a marker (display px) or the frame."""
    renderer = ax.figure.canvas.get_renderer()
    px_to_pt = 72.0 / dpi
    frame = ax.get_window_extent(renderer)
    for _ in range(rounds):
        boxes = [t.get_window_extent(renderer) for t in texts]
        moved = False
        for i, t in enumerate(texts):
            b = boxes[i]
            dx, dy = t.xyann
            if b.x1 > frame.x1 and t.get_ha() == "left":  # no room on the right: put it on the left
                t.set_ha("right")
                t.xyann = (-abs(dx), dy)
                moved = True
            if b.y0 < frame.y0:
                t.xyann = (t.xyann[0], dy + (frame.y0 - b.y0 + gap_px) * px_to_pt)
                moved = True
            elif b.y1 > frame.y1:
                t.xyann = (t.xyann[0], dy - (b.y1 - frame.y1 + gap_px) * px_to_pt)
                moved = True
            for mx, my in markers:
                r = MARKER_R_PX
                if b.x1 <= mx - r or mx + r <= b.x0 or b.y1 <= my - r or my + r <= b.y0:
                    continue
                up = (b.y0 + b.y1) / 2 >= my
                shift = (my + r - b.y0 + gap_px) if up else -(b.y1 - (my - r) + gap_px)
                t.xyann = (t.xyann[0], t.xyann[1] + shift * px_to_pt)
                moved = True
                break
        for i in range(len(texts)):
            for j in range(i + 1, len(texts)):
                a, b = boxes[i], boxes[j]
                if a.x1 <= b.x0 or b.x1 <= a.x0 or a.y1 + gap_px <= b.y0 or b.y1 + gap_px <= a.y0:
                    continue
                lo, hi = (i, j) if (a.y0 + a.y1) <= (b.y0 + b.y1) else (j, i)
                push = (min(a.y1, b.y1) - max(a.y0, b.y0) + gap_px) / 2 * px_to_pt + 0.5
                texts[lo].xyann = (texts[lo].xyann[0], texts[lo].xyann[1] - push)
                texts[hi].xyann = (texts[hi].xyann[0], texts[hi].xyann[1] + push)
                moved = True
        if not moved:  # get_window_extent places each annotation afresh: no redraw needed
            return


def figure(result: dict):
    """The matplotlib Figure of error_vs_time; its axes' texts are the point labels."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    names = list(result["methods"])
    ms = [result["methods"][n] for n in names]
    x = [m["median_ms"] for m in ms]
    xerr = [[m["median_ms"] - m["min_ms"] for m in ms], [m["max_ms"] - m["median_ms"] for m in ms]]
    dpi = 110
    fig = Figure(figsize=(10, 4.2), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2)
    panels = []
    for ax, key, label, log in ((axes[0], "max_abs_error", "max |error| (clamped RGB)", True),
                                (axes[1], "flip_mean", "mean FLIP error", False)):
        y = [max(m[key], ERROR_FLOOR) if log else m[key] for m in ms]
        for i, n in enumerate(names):
            ax.errorbar([x[i]], [y[i]], xerr=[[xerr[0][i]], [xerr[1][i]]], fmt="o", capsize=4, label=n)
        panels.append((ax, y))
        if log:
            ax.set_yscale("log")
            ax.margins(y=0.12)
        else:
            top = max(y) or 1.0
            ax.set_ylim(-0.06 * top, 1.12 * top)  # points at 0 (exact methods) stay inside the frame
        ax.set_xlabel("ms per frame (median; bars: min..max over rounds)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{result.get('scene', '')} {result['width']}x{result['height']} on {result['renderer']}",
                 fontsize=10)
    fig.canvas.draw()
    fig.set_layout_engine("none")  # the axes stay where they are while labels are placed
    for ax, y in panels:
        px = ax.transData.transform(np.column_stack([x, y]))
        texts = [ax.annotate(", ".join(names[i] for i in group), (x[group[0]], y[group[0]]),
                             textcoords="offset points", xytext=(6, 6), fontsize=8, ha="left", va="bottom",
                             bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.8))
                 for group in _clusters(px)]
        _separate(ax, texts, px, dpi)
    return fig


def error_vs_time(result: dict) -> bytes:
    """PNG bytes: one point per method at its median time, bars from min to max time.

    Left: max |error| (log axis); right: mean FLIP. Both against float64 Phong.
    Labels of points that nearly coincide are joined; the others are moved apart.
    """
    buf = io.BytesIO()
    figure(result).savefig(buf, format="png")
    return buf.getvalue()
