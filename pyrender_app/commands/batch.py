"""`pyrender-app batch JOBS.jsonl --out DIR`: many renders on worker processes or a dask cluster (docs/batch.md).

Exit status: 0 every job done, 1 some failed (each in the manifest with its error), 2 a bad
jobs file or option (one line naming the file's line; no job has run).
"""

from __future__ import annotations

from ..batch.run import render_many


def run(args) -> int:
    summary = render_many(args.jobs, args.out, workers=args.workers, executor=args.executor,
                          address=args.address, progress=True, _out_option="--out")
    return 1 if summary["failed"] else 0
