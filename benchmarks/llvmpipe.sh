#!/usr/bin/env bash
# The llvmpipe numbers of docs/benchmarks.md: each bench twice, back to back, then the
# tables with the spread of relative_to_phong between the two runs. Check `uptime`
# first: other work on the machine makes the runs disagree.
#     benchmarks/llvmpipe.sh [DEMO_REPEATS] [HD_REPEATS]   (results in out/bench-*/)
set -euo pipefail
cd "$(dirname "$0")/.."
APP=${APP:-.venv/bin/pyrender-app}
PY=${PYTHON:-.venv/bin/python}
R=${1:-41}    # the demo's frames are ~2 ms: more rounds for a steady ratio
RH=${2:-21}   # 1080p frames are 10-20 ms
uptime
for run in 1 2; do
  $APP bench assets/demo.toml --repeats "$R" --out "out/bench-demo-$run" >/dev/null
  $APP bench assets/bench_fullscreen.toml --width 1920 --height 1080 --repeats "$RH" --out "out/bench-1080p-$run" >/dev/null
  $APP bench assets/bench_diffuse.toml --width 1920 --height 1080 --repeats "$RH" --no-specialization --out "out/bench-diffuse-$run" >/dev/null
done
uptime
$PY benchmarks/bench_table.py out/bench-demo-1/bench.json out/bench-demo-2/bench.json
echo
$PY benchmarks/bench_table.py out/bench-1080p-1/bench.json out/bench-1080p-2/bench.json
echo
$PY benchmarks/bench_table.py out/bench-diffuse-1/bench.json out/bench-diffuse-2/bench.json
