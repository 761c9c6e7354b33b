"""The scan-line engine's plots in docs/benchmarks.md.

    .venv/bin/python benchmarks/scanline_plots.py [--out docs/images]

scanline-drift.png: max |float32 - float64| along one span against its length
(pyrender_app/measure/drift.py: the engine's own compiled loops, both
precisions), for the diffuse base N'.L, the highlight base R.V and the
highlight after the power (n = 40), without and with the restart remedy
(each span set up afresh from float64 every 256 pixels).
The error-against-time plot of `bench --engine scanline` beside GL's is written by
`pyrender-app bench ... --engine scanline` itself (error_vs_time.png).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

LENGTHS = (256, 512, 1024, 2048, 4096, 8192, 16384)
KINDS = {"duff_eq34_span": "duff (Eq. 3-8, 34)", "hybrid_span": "hybrid (Eq. 18-26)",
         "reflection_eq34_span": "reflection (Eq. 28-32)"}
RESTART = 256


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "docs" / "images"))
    args = ap.parse_args(argv)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pyrender_app.measure import drift as D

    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    for ax, (key, label) in zip(axes, (("NL", "N'.L"), ("RV", "R.V"), ("pow40", "(R.V)^40"))):
        for kind, name in KINDS.items():
            plain = [D.drift(kind, n)[key] for n in LENGTHS]
            fixed = [D.drift(kind, n, restart=RESTART)[key] for n in LENGTHS]
            line, = ax.loglog(LENGTHS, [max(v, 1e-9) for v in plain], "o-", label=name)
            ax.loglog(LENGTHS, [max(v, 1e-9) for v in fixed], "x--", color=line.get_color(),
                      label=f"{name}, restart {RESTART}")
        ax.axhline(1 / 510, color="0.5", lw=0.8, ls=":")   # half an 8-bit step
        ax.set_title(f"{label}: max |f32 - f64| on one span")
        ax.set_xlabel("span length (pixels)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("max abs difference (floor 1e-9)")
    axes[0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    out = Path(args.out) / "scanline-drift.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
