"""`pyrender-app claims --out DIR`: the paper's claims measured on this machine (pyrender_app/claims/)."""

from __future__ import annotations


def run(args) -> int:
    from ..claims import run_claims
    return run_claims(args)
