#!/usr/bin/env bash
# Configures and builds everything (core, io, plugins, CLI, Python module, tests, benchmarks) into
# ${BUILD_DIR:-build}, Release.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
PYTHON="${PYTHON:-python3}"
# ccache, when installed, makes rebuilds of unchanged sources (another checkout, a clean clone)
# nearly free; the build does not need it.
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" \
  -DPYBIND11_FINDPYTHON=ON -DPython_EXECUTABLE="$(command -v "$PYTHON")" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
