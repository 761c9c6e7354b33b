"""python -m pyrender_app.scanline [PRECISION ...]: compile the scan-line engine now (make setup).

Without arguments both precisions; with the numba cache warm it loads in a second or two.
"""

import sys

from . import compile


def main(argv=None) -> int:
    precisions = tuple(argv if argv is not None else sys.argv[1:]) or ("float32", "float64")
    for p, s in compile(precisions).items():
        print(f"scan-line engine ({p}) ready in {s:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
