#!/usr/bin/env bash
# Configures and builds everything (core, io, plugins, CLI, Python module, tests, benchmarks) into
# ${BUILD_DIR:-build}, Release.
#
# SFGMP_SANITIZER selects a checked build instead (clang; scripts/test.sh's stages use them):
#   address  ASan + UBSan, plus libFuzzer's coverage so that the same objects serve the
#            sanitizer test suite and the fuzz targets (SFGMP_BUILD_FUZZ); no benchmarks;
#   thread   TSan, with LLVM's OpenMP (its Archer tool makes TSan see OpenMP's synchronisation).
# Both compile at -O1 instead of Release's -O3 (what the sanitizers' documentation recommends:
# reports stay exact, and the instrumented code compiles in about half the time) and skip the
# Python module's link-time optimisation (pybind11's default): minutes of linking that a checked
# build does not need.
# SFGMP_TARGETS (space-separated) builds only those targets; SFGMP_JOBS sets the parallelism
# (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
PYTHON="${PYTHON:-python3}"
# ccache, when installed, makes rebuilds of unchanged sources (another checkout, a clean clone)
# nearly free; the build does not need it.
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
KIND=()
CHECKED=("-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF)
case "${SFGMP_SANITIZER:-}" in
  "") ;;
  address)
    # -gline-tables-only: symbolised reports at a fraction of -g's compile and link time.
    flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
    flags+=" -fno-omit-frame-pointer -gline-tables-only"
    # The shared sanitizer runtime, in every executable too: Python must have it preloaded to
    # import the instrumented module, and its child processes (the CLI tests run the instrumented
    # sfgmp binary) inherit the preload; an executable carrying its own static copy of the
    # runtime refuses to start beside the preloaded one ("incompatible ASan runtimes").
    rtdir="$(dirname "$(clang++ -print-file-name=libclang_rt.asan-x86_64.so)")"
    link="-fsanitize=address,undefined -shared-libsan -Wl,-rpath,$rtdir"
    KIND=(-DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS=$flags"
          "-DCMAKE_EXE_LINKER_FLAGS=$link"
          "-DCMAKE_SHARED_LINKER_FLAGS=$link"
          "-DCMAKE_MODULE_LINKER_FLAGS=$link"
          -DSFGMP_BUILD_FUZZ=ON -DSFGMP_BUILD_BENCH=OFF "${CHECKED[@]}")
    ;;
  thread)
    flags="-fsanitize=thread -fno-omit-frame-pointer -gline-tables-only"
    KIND=(-DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS=$flags"
          "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread"
          "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread"
          "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=thread"
          -DSFGMP_BUILD_BENCH=OFF "${CHECKED[@]}")
    ;;
  *) echo "build: SFGMP_SANITIZER must be address or thread, got '$SFGMP_SANITIZER'" >&2; exit 2 ;;
esac
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "${KIND[@]}" \
  -DPYBIND11_FINDPYTHON=ON -DPython_EXECUTABLE="$(command -v "$PYTHON")" >/dev/null
TARGETS=()
for t in ${SFGMP_TARGETS:-}; do TARGETS+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j"${SFGMP_JOBS:-$(nproc)}" "${TARGETS[@]}"
