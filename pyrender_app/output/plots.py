"""The error-against-time plot of `bench` (matplotlib, Agg, imported only here)."""

from __future__ import annotations

import io

import numpy as np

from ..shading import methods as M

ERROR_FLOOR = 1e-7  # exact methods sit at float32 rounding; a log axis needs a floor

# One colour per method, the same in every plot of methods (bench, advise, the claims page):
# matplotlib's tab10, then six more that tab10 lacks, in the registry's order.
_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
            "#bcbd22", "#17becf", "#000080", "#808000", "#00ced1", "#ff1493", "#556b2f", "#b8860b")
METHOD_COLOURS = dict(zip(M.ALL_NAMES, _PALETTE))
OTHER_COLOUR = "#444444"   # anything that is not a method (a program variant)


def method_colour(name: str) -> str:
    return METHOD_COLOURS.get(name, OTHER_COLOUR)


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
            ax.errorbar([x[i]], [y[i]], xerr=[[xerr[0][i]], [xerr[1][i]]], fmt="o", capsize=4, label=n,
                        color=method_colour(n))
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
    label_points(fig, [(ax, x, y, names) for ax, y in panels], dpi)
    return fig


def label_points(fig, panels, dpi):
    """Name each point (points that nearly coincide share one label), the labels kept apart
    and inside the frame; panels: (axes, x, y, names)."""
    fig.canvas.draw()
    fig.set_layout_engine("none")  # the axes stay where they are while labels are placed
    for ax, x, y, names in panels:
        px = ax.transData.transform(np.column_stack([x, y]))
        texts = [ax.annotate(", ".join(names[i] for i in group), (x[group[0]], y[group[0]]),
                             textcoords="offset points", xytext=(6, 6), fontsize=8, ha="left", va="bottom",
                             bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.8))
                 for group in _clusters(px)]
        _separate(ax, texts, px, dpi)


def error_vs_time(result: dict) -> bytes:
    """PNG bytes: one point per method at its median time, bars from min to max time.

    Left: max |error| (log axis); right: mean FLIP. Both against float64 Phong.
    Labels of points that nearly coincide are joined; the others are moved apart.
    """
    buf = io.BytesIO()
    figure(result).savefig(buf, format="png")
    return buf.getvalue()


def advise_figure(result: dict):
    """advise.png's Figure: each method's error (log axis) against its median ms per frame, in
    its own colour; the budget as a horizontal line, the Pareto front as a step line, the
    choice ringed and named in the title."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    names = list(result["methods"])
    ms = result["methods"]
    x = [ms[n]["median_ms"] for n in names]
    y = [max(ms[n]["error"], ERROR_FLOOR) for n in names]
    dpi = 110
    fig = Figure(figsize=(7.5, 4.6), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for i, n in enumerate(names):
        ax.scatter([x[i]], [y[i]], s=36, color=method_colour(n), zorder=3, label=n,
                   marker="o" if ms[n]["within_budget"] else "x")
    front = result["pareto"]
    ax.step([ms[n]["median_ms"] for n in front], [max(ms[n]["error"], ERROR_FLOOR) for n in front],
            where="post", color="grey", lw=0.8, ls="--", zorder=1, label="Pareto front")
    budget = max(result["budget"], ERROR_FLOOR)
    ax.axhline(budget, color="#cf222e", lw=1.0, zorder=2, label=f"budget {result['budget']:g}")
    c = result["choice"]
    if c is not None:
        ax.scatter([ms[c]["median_ms"]], [max(ms[c]["error"], ERROR_FLOOR)], s=220, facecolors="none",
                   edgecolors="black", lw=1.5, zorder=4, label=f"choice: {c}")
    ax.set_yscale("log")
    ax.margins(x=0.15, y=0.15)
    ax.set_xlabel("ms per frame (median over interleaved rounds, as bench times it)")
    ax.set_ylabel(f"{result['metric']} against float64 phong (floor {ERROR_FLOOR:g})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))   # outside: it hides no point
    verdict = f"choice: {c}" if c is not None else f"no method within budget; most accurate: {result['most_accurate']}"
    fig.suptitle(f"advise, {result['engine']} {result['width']}x{result['height']}: {verdict}\n"
                 f"{result['renderer']}", fontsize=9)
    label_points(fig, [(ax, x, y, names)], dpi)
    return fig


def advise_plot(result: dict) -> bytes:
    """advise.png's bytes (advise_figure)."""
    buf = io.BytesIO()
    advise_figure(result).savefig(buf, format="png")
    return buf.getvalue()
