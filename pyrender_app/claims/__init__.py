"""The paper's claims, measured: `pyrender-app claims --out DIR`.

maths (float64 numpy), counts (counted recurrences), cpu (numba micro-loops),
gl (the GL engine), provider (the scan-line engine's measurements) -> data;
catalogue (one pure function per claim) -> records; page -> claims.html.
"""

from .command import run_claims

__all__ = ["run_claims"]
