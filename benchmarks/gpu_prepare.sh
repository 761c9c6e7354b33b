#!/usr/bin/env bash
# Run HERE (a machine with network), once: fetches what benchmarks/gpu.sh needs on a
# GPU machine that has no network, into the git-ignored folders .gl/ and .whl/.
#   .gl/   the GL dispatch libraries (glvnd, EGL, GL) as amd64 .debs; gpu.sh unpacks them
#   .whl/  wheels for CPython 3.12 manylinux x86-64 of the Python packages the GPU image
#          lacks (it already has numpy, pillow, scipy, matplotlib, rich: carrying a second
#          version of those would break its install)
# Both must stay under the 64 MiB a device call carries (this prints their size).
set -euo pipefail
cd "$(dirname "$0")/.."

rm -rf .gl .whl
mkdir -p .gl .whl /tmp/amd64/partial
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
apt-get $o update -qq
(cd .gl && apt-get $o download -qq libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2)

PY=${PYTHON:-python3}
# charset-normalizer for trimesh's text files; numba + llvmlite (~61 MB) would not fit the 64 MiB a call
# carries: on the GPU the claims measure the GL engine, and the scan-line parts say "not measured"
for spec in moderngl==5.13.0 glcontext==3.1.0 trimesh==5.2.4 flip-evaluator==1.7 \
            charset-normalizer==3.5.3; do
  "$PY" -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
    --platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_17_x86_64 \
    --platform manylinux2014_x86_64 --platform manylinux1_x86_64 --platform manylinux_2_24_x86_64 \
    --platform manylinux_2_31_x86_64 --platform manylinux_2_34_x86_64 --platform manylinux_2_35_x86_64 \
    -d .whl "$spec"
done
ls -l .gl .whl
du -sh .gl .whl
