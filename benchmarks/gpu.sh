#!/usr/bin/env bash
# `pyrender-app bench` on an NVIDIA GPU (H100/H200 class) through headless EGL and the
# NVIDIA driver, on a machine with NO network: the GL dispatch libraries (.gl/*.deb)
# and the missing Python wheels (.whl/*.whl) travel with the checkout. Prepare them
# once where there is network with benchmarks/gpu_prepare.sh. Then, on the GPU machine,
# from the repository root:
#     bash benchmarks/gpu.sh          # (device tool: carry [".gl", ".whl"], timeout_s 540)
# It prints the renderer string first and the tables last; results go to $OUT (the
# device tool's return folder) or out/gpu/. Budget: under 7 minutes (bench ~2, claims ~4).
set -uo pipefail
cd "$(dirname "$0")/.."
RESULTS=${OUT:-out/gpu}
mkdir -p "$RESULTS"
PY=${PYTHON:-python3}
SITE=/tmp/pyrender-site

# 1. GL dispatch (glvnd) libraries, unpacked over / as the device README's recipe says
#    (GPU_SH_SKIP_DEBS=1 skips it: for trying this script on a machine that has them)
if [ -z "${GPU_SH_SKIP_DEBS:-}" ] && compgen -G ".gl/*.deb" >/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done; ldconfig
  else
    echo "gpu.sh: not root, .gl/*.deb not unpacked (using the system's libEGL)" >&2
  fi
fi
# 2. Python wheels the image lacks (moderngl, glcontext, trimesh, flip-evaluator)
if [ -z "${GPU_SH_SKIP_WHEELS:-}" ] && compgen -G ".whl/*.whl" >/dev/null; then
  "$PY" -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target "$SITE" .whl/*.whl \
    || { echo "gpu.sh: wheel install failed" >&2; exit 1; }
fi
export PYTHONPATH="$SITE:$PWD${PYTHONPATH:+:$PYTHONPATH}"
# 3. EGL through the NVIDIA driver: glvnd must find NVIDIA's vendor file and library
for v in /usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json \
         /etc/glvnd/egl_vendor.d/10_nvidia.json; do
  if [ -f "$v" ]; then export __EGL_VENDOR_LIBRARY_FILENAMES="$v"; break; fi
done
for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib; do
  [ -d "$d" ] && export LD_LIBRARY_PATH="$d${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
done
export PYRENDER_APP_GL=egl PYTHONUNBUFFERED=1 MPLBACKEND=Agg
echo "EGL vendor file: ${__EGL_VENDOR_LIBRARY_FILENAMES:-none found, glvnd default search}"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null || echo "nvidia-smi: not available"

"$PY" - <<'PY' || exit 3
from pyrender_app.gl.platforms import create_context, renderer_string, gl_version_string
ctx = create_context()
r = renderer_string(ctx)
print("GL_RENDERER:", r, "|", "GL_VERSION:", gl_version_string(ctx))
if "llvmpipe" in r.lower() or "softpipe" in r.lower():
    print("gpu.sh: WARNING: this is Mesa's software renderer, not the NVIDIA GPU")
PY

# 4. The runs: the demo at its own size, the fragment-bound sphere at 1080p (and 4K on request:
#    GPU_SH_RUNS="demo 1080p 2160p"; on a GPU 1080p of this shader takes microseconds).
run() {  # name scene extra-args...
  local name=$1 scene=$2; shift 2
  echo "== bench $name: $scene $*"
  timeout 110 "$PY" -m pyrender_app bench "$scene" --out "out/gpu-$name" "$@" || echo "gpu.sh: bench $name failed ($?)"
  cp -f "out/gpu-$name/bench.json" "$RESULTS/gpu-$name.json" 2>/dev/null
  cp -f "out/gpu-$name/error_vs_time.png" "$RESULTS/gpu-$name.png" 2>/dev/null
}
RUNS=${GPU_SH_RUNS:-demo 1080p}   # 2160p too: ~4x the accuracy pass (float64 reference, FLIP)
for r in $RUNS; do
  case $r in
    demo)  run demo assets/demo.toml ;;
    1080p) run 1080p assets/bench_fullscreen.toml --width 1920 --height 1080 ;;
    2160p) run 2160p assets/bench_fullscreen.toml --width 3840 --height 2160 ;;
  esac
done

# 4b. The paper's claims on this machine (GL timings on the GPU; the scan-line engine's on
#     its CPU): claims.json feeds the README table's GPU column
#     (python benchmarks/claims_table.py out/claims/claims.json --gpu RESULTS/gpu-claims.json --write README.md)
if [ -z "${GPU_SH_SKIP_CLAIMS:-}" ]; then
  echo "== claims"
  timeout 240 "$PY" -m pyrender_app claims --out out/gpu-claims || echo "gpu.sh: claims failed ($?)"
  cp -f out/gpu-claims/claims.json "$RESULTS/gpu-claims.json" 2>/dev/null
  cp -f out/gpu-claims/claims.html "$RESULTS/gpu-claims.html" 2>/dev/null
fi

# 5. The tables, last
echo
"$PY" - "$RESULTS"/gpu-*.json <<'PY'
import json, sys
from pyrender_app.analysis.bench import table
for f in sys.argv[1:]:
    print(f"--- {f}")
    print(table(json.load(open(f))))
PY
