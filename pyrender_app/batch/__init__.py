"""Many renders: a jobs file run on a pool of worker processes or a dask cluster (docs/batch.md).

jobs.py (the jobs file, checked whole first) -> run.py (pa.render_many: skip what is done,
the manifest, progress) -> local.py or cluster.py (the executors) -> worker.py (one
renderer a process, a job's files written whole).
"""
