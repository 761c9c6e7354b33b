"""`pyrender-app methods`: the registry, printed (pyrender_app/methods.py)."""

from __future__ import annotations

from .. import methods as M


def run(args) -> int:
    print(M.describe())
    return 0
