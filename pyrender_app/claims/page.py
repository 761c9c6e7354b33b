"""claims.html: each claim with its verdict, numbers and the plots that make it visible.

One self-contained file (plots inline as PNG), so it is written whole or not at all.
"""

from __future__ import annotations

from ..shading import methods as M

import base64
import html as H
import io
import json

import numpy as np

from . import maths

COLOURS = {"holds": "#1a7f37", "fails": "#cf222e", "conditional": "#9a6700"}


def _figure(w=10, h=3.8):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)   # a renderer to measure labels with (plots.label_points)
    return fig, fig.subplots(1, 2)


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def spot_plot(spot: dict) -> str:
    fig, (a, b) = _figure()
    n = spot["exponent"]
    theta = np.linspace(0.0, np.radians(45), 901)
    deg = np.degrees(theta)
    bases = maths.spot_bases(theta, 1.0)
    a.plot(deg, np.clip(bases["exact"], 0, 1) ** n, "k", lw=2, label="exact (Eq. 35)")
    a.plot(deg, np.clip(bases["scaled"], 0, 1) ** n, "C2--", label="Eq. 37, F - P scaled (ours)")
    for i, d in enumerate((0.5, 2.0, 5.0)):
        lit = maths.spot_bases(theta, d)["literal"]
        a.plot(deg, np.clip(lit, 0, 1) ** n, f"C{i + 3}", label=f"Eq. 37 literal, ||F-P|| = {d:g}")
    a.axhline(0.5, color="grey", lw=0.5)
    a.set_xlabel("angle from the spot axis S (degrees)")
    a.set_ylabel(f"spot factor (S.L)^{n:g}")
    a.legend(fontsize=8)
    a.set_title("intensity profile")
    hw = spot["half_width_deg"]
    d = sorted(hw)
    b.plot(d, [hw[k]["exact"] for k in d], "k", lw=2, label="exact")
    b.plot(d, [hw[k]["literal"] for k in d], "C3o-", label="Eq. 37, literal F - P")
    b.plot(d, [hw[k]["scaled"] for k in d], "C2s--", label="Eq. 37, scaled (ours)")
    lo, hi = spot["scaled_band"]
    b.fill_between(d, min(lo, hi), max(lo, hi), color="C2", alpha=0.2, label="scaled, point 5% off the centroid")
    b.axvline(1.0, color="grey", lw=0.5)
    b.set_xscale("log")
    b.set_xticks(d, [f"{x:g}" for x in d])
    b.minorticks_off()
    b.set_xlabel("||F - P|| (scene units)")
    b.set_ylabel("half-width angle (degrees)")
    b.legend(fontsize=8)
    b.set_title("narrower only beyond ||F - P|| = 1")
    return _png(fig)


def blinn_plot(blinn: dict) -> str:
    fig, (a, b) = _figure()
    n = sorted(blinn["fits"])[len(blinn["fits"]) // 2]
    fit = blinn["fits"][n]
    alpha = np.linspace(0, np.radians(60), 601)
    a.plot(np.degrees(alpha), np.cos(alpha) ** n, "k", lw=2, label=f"(R.V)^{n:g}")
    for m, style, label in ((n, "C0--", f"(N.H)^{n:g}: same exponent"),
                            (fit["m"], "C1", f"(N.H)^{fit['m']:.0f}: hemisphere fit ({fit['factor']:.2f} n)"),
                            (4 * n, "C2:", f"(N.H)^{4 * n:g}: 4 n (in-plane)")):
        a.plot(np.degrees(alpha), np.cos(alpha / 2) ** m, style, label=label)
    a.set_xlabel("angle between R and V, L and V in N's plane (degrees)")
    a.set_ylabel("highlight")
    a.legend(fontsize=8)
    a.set_title("in the plane of incidence")
    nh, rv = blinn["samples"]
    k = np.random.default_rng(0).choice(len(nh), size=min(4000, len(nh)), replace=False)
    b.scatter(rv[k] ** n, nh[k] ** fit["m"], s=2, alpha=0.4)
    b.plot([0, 1], [0, 1], "k", lw=0.5)
    b.set_xlabel(f"(R.V)^{n:g}")
    b.set_ylabel(f"(N.H)^{fit['m']:.0f}")
    b.set_title("over the hemisphere (L, V uniform)")
    return _png(fig)


def wrap_plot(wrap: dict) -> str:
    fig, (a, b) = _figure()
    psi = np.radians(np.linspace(0, 180, 721))
    for length in (0.8, 0.9, 0.95, 0.99):
        a.plot(np.degrees(psi), maths.wrap_error_deg(psi, length), label=f"|N| = {length:g}")
    widest = wrap["face_normal"]["max_angle_N_axis_deg"]
    a.axvspan(0, widest, color="C2", alpha=0.2, label=f"face normal as axis, demo mesh (<= {widest:.0f} deg)")
    for k, style in (("light", "C3:"), ("view", "C1:")):
        a.axvline(wrap[k]["max_angle_N_axis_deg"], color=style[:2], ls=":",
                  label=f"{k} as axis: widest angle on the demo ({wrap[k]['max_angle_N_axis_deg']:.0f} deg)")
    a.set_xlabel("angle between N and the wrap axis (degrees)")
    a.set_ylabel("error of N' (degrees)")
    a.legend(fontsize=8)
    a.set_title("Eq. 27: error against the axis' angle")
    keys = ("face_normal", "light", "view")
    vals = [wrap[k]["max_error_deg"] for k in keys]
    b.bar(["face normal n", "light vector L", "view vector V"], vals, color=["C2", "C3", "C1"])
    for i, k in enumerate(keys):
        b.annotate(f"max {vals[i]:.2g} deg\n{wrap[k]['leaking_samples']} leaking", (i, vals[i]), ha="center",
                   va="bottom", fontsize=8)
    b.set_yscale("log")
    b.set_ylim(top=max(vals) * 20)
    b.set_ylabel("max error of N' on the demo (degrees)")
    b.set_title("the demo's torus: key light, local viewer")
    return _png(fig)


def _loop_of(name: str) -> str | None:
    """The span loop the scan-line engine runs for a method in the timing scene's setting."""
    loop = M.get(name).scanline.loops.get(M.DEFAULT_HIGHLIGHT)
    return M.LOOPS[loop].span if loop else None


def error_time_points(data: dict) -> list:
    """[(panel title, x label, {method: (time relative to that engine's phong, mean FLIP)})]: GL
    frames on the demo, and the scan-line engine's inner loops (each method's loop in the timing
    scene's setting against phong's loop), one x unit for both."""
    t = data["gl"]["timing"]["demo"]["relative_to_phong"]
    acc = data["gl"]["accuracy"]["cases"]["demo"]["methods"]
    gl = {n: (t[n], acc[n]["flip_mean"] if n in acc else 0.0) for n in t}   # phong: the reference, 0
    panels = [(f"GL engine, demo: {data['machine']['renderer']}", "frame time / phong's (GL, demo)", gl)]
    engine = data.get("scanline") or {}
    s, s_acc = engine.get("ns_per_pixel") or {}, engine.get("accuracy") or {}
    base = s.get(_loop_of(M.PHONG.name))
    shown = {n: (s[_loop_of(n)] / base, s_acc[n]["flip_mean"]) for n in s_acc if base and _loop_of(n) in s}
    panels.append(("scan-line engine: inner loops alone, 1 thread",
                   "inner-loop time per pixel / phong's (scan-line)", shown))
    return panels


def error_time_figure(data: dict):
    """What accuracy costs in time on both engines: mean FLIP against time relative to that
    engine's phong, each method in its one colour (output/plots.py) in both panels, named beside
    its point (labels kept apart and inside the frame)."""
    from ..output.plots import label_points, method_colour

    fig, axes = _figure(10, 4.2)
    panels = []
    for ax, (title, xlabel, pts) in zip(axes, error_time_points(data)):
        ax.set_title(title, fontsize=9)
        if not pts:
            ax.text(0.5, 0.5, "not measured", ha="center", va="center", transform=ax.transAxes)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        names = list(pts)
        x, y = [pts[n][0] for n in names], [pts[n][1] for n in names]
        for n in names:
            ax.scatter([pts[n][0]], [pts[n][1]], s=30, color=method_colour(n), label=n, zorder=3)
        ax.axvline(1.0, color="grey", lw=0.6, ls=":")
        ax.margins(x=0.25, y=0.18)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("mean FLIP against float64 phong")
        ax.grid(True, alpha=0.3)
        panels.append((ax, x, y, names))
    fig.suptitle("What accuracy costs in time: left of 1 is faster than phong, up is less accurate", fontsize=10)
    label_points(fig, panels, fig.dpi)
    return fig


def error_time_plot(data: dict) -> str:
    return _png(error_time_figure(data))


def refinement_plot(data: dict) -> str:
    fig, (a, b) = _figure()
    rows = data["gl"]["accuracy"]["refinement"]
    tri = [r["triangles"] for r in rows]
    for ax, key, label in ((a, "max_abs_error", "max |error|"), (b, "flip_mean", "mean FLIP")):
        ax.loglog(tri, [max(r["methods"][M.REFLECTION.name][key], 1e-7) for r in rows], "o-", label="icosphere")
        for name, c in data["gl"]["accuracy"]["cases"].items():
            ax.scatter([c["triangles"]], [c["methods"][M.REFLECTION.name][key]], marker="s", label=name)
        ax.set_xlabel("triangles")
        ax.set_ylabel(f"reflection: {label}")
        ax.legend(fontsize=8)
    fig.suptitle("reflection against float64 phong under refinement (GL engine)", fontsize=10)
    return _png(fig)


PLOTS = {"spot-narrower-eq37": lambda d: spot_plot(d["spot"]),
         "blinn-needs-higher-exponent": lambda d: blinn_plot(d["blinn"]),
         "wrap-axis-fails": lambda d: wrap_plot(d["wrap"]),
         "reflection-indistinguishable": refinement_plot}


def html(doc: dict, data: dict) -> str:
    m = doc["machine"]
    parts = ["<!doctype html><meta charset='utf-8'><title>The paper's claims, measured</title>",
             "<style>body{font:14px sans-serif;max-width:1100px;margin:auto}td,th{vertical-align:top;padding:4px}"
             ".v{font-weight:bold;color:white;padding:2px 6px;border-radius:4px}pre{font-size:11px;"
             "white-space:pre-wrap}</style>",
             "<h1>Hast, Barrera, Bengtsson (WSCG 2001): the claims, measured</h1>",
             f"<p>{H.escape(m['cpu'])}, {m['cores']} cores, {H.escape(m['system'])}, Python {m['python']}; "
             f"GL renderer <code>{H.escape(m['renderer'])}</code>; scan-line engine: "
             f"{H.escape(doc['engines']['scanline'])}; GPU: {H.escape(doc['engines']['gpu'])}. {doc['date']}, "
             f"{doc['seconds']} s.</p>",
             "<h2 id='accuracy-time'>What accuracy costs in time</h2>",
             f"<img style='max-width:100%' alt='mean FLIP against time relative to phong, GL and scan-line' "
             f"src='data:image/png;base64,{error_time_plot(data)}'>",
             "<table><tr><th>claim</th><th>section</th><th>verdict</th><th>why: the condition, or the "
             "numbers behind it</th></tr>"]
    for c in doc["claims"]:
        why = c["measured"].get("condition") or c["measured"].get("summary", "")
        parts.append(f"<tr><td><a href='#{c['id']}'>{c['id']}</a></td><td>{c['section']}</td><td><span class=v "
                     f"style='background:{COLOURS[c['verdict']]}'>{c['verdict']}</span></td>"
                     f"<td>{H.escape(why)}</td></tr>")
    parts.append("</table>")
    for c in doc["claims"]:
        cond = c["measured"].get("condition")
        parts.append(f"<h2 id='{c['id']}'>{c['id']} <span class=v style='background:{COLOURS[c['verdict']]}'>"
                     f"{c['verdict']}</span></h2><p><b>Section {c['section']}.</b> {H.escape(c['statement'])}</p>")
        if cond:
            parts.append(f"<p><b>Condition:</b> {H.escape(cond)}</p>")
        parts.append(f"<p><b>Measured:</b> {H.escape(c['measured'].get('summary', ''))}</p>")
        parts.append(f"<p><b>How:</b> {H.escape(c['how'])}</p>")
        if c["id"] == "hybrid-faster-than-phong":
            parts.append("<p>Every method's error against its time on both engines: "
                         "<a href='#accuracy-time'>the figure at the top</a>.</p>")
        if c["id"] in PLOTS:
            parts.append(f"<img style='max-width:100%' src='data:image/png;base64,{PLOTS[c['id']](data)}'>")
        parts.append(f"<details><summary>measured</summary><pre>{H.escape(json.dumps(c['measured'], indent=1))}"
                     "</pre></details>")
    return "\n".join(parts) + "\n"
