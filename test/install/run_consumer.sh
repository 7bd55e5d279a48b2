#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and builds + runs an outside project against it.
set -euo pipefail
build="$1"; work="$2"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# The consumer is compiled as the project was (a sanitizer build's libraries need its runtime).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
cmake -S "$(dirname "$0")/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_COMPILER="$(cache CMAKE_CXX_COMPILER)" \
  -DCMAKE_CXX_FLAGS="$(cache CMAKE_CXX_FLAGS)" \
  -DCMAKE_EXE_LINKER_FLAGS="$(cache CMAKE_EXE_LINKER_FLAGS)" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer" "$work/consumer.hmap"
