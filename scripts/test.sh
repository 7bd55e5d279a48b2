#!/usr/bin/env bash
# The test command: installs what is missing, builds, then runs every test — the GoogleTest
# suites through ctest, and the Python suite through pytest. Exits non-zero if anything fails
# (pytest finding no test, its exit code 5, is a failure too).
#
# SFGMP_STAGES (comma-separated, default "unit"; "all" = every stage, what CI runs) adds the
# checked builds:
#   unit   the Release build (build/): ctest and both pytest sessions;
#   asan   the ASan + UBSan build (build-asan/, clang): the same ctest and pytest suites, Python
#          with the sanitizer runtime preloaded;
#   fuzz   every libFuzzer target of fuzz/ for FUZZ_SECONDS (25) each, on the asan build's
#          objects (scripts/fuzz.sh);
#   tsan   the TSan build (build-tsan/, clang, only what the concurrent tests need): the
#          concurrency suite (batch queries on all cores, planners sharing a map, parallel SGD)
#          and the Python thread tests.
# e.g. `SFGMP_STAGES=unit,asan bash scripts/test.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."
STAGES="${SFGMP_STAGES:-unit}"
[ "$STAGES" = all ] && STAGES="unit,asan,fuzz,tsan"
for s in ${STAGES//,/ }; do
  case "$s" in unit|asan|fuzz|tsan) ;; *) echo "test: unknown stage '$s' in SFGMP_STAGES" >&2; exit 2 ;; esac
done
has() { [[ ",$STAGES," == *",$1,"* ]]; }
PYTHON="${PYTHON:-python3}"
bash scripts/setup.sh
# Each stage's wall time, printed at the end (CI must stay within its budget).
TIMES=""
LAST="$SECONDS"
LASTNAME=""
stage() {
  [ -n "$LASTNAME" ] && TIMES+="$(printf '  %-52s %5d s\n' "$LASTNAME" $((SECONDS - LAST)))"$'\n'
  LAST="$SECONDS"
  LASTNAME="$*"
  echo
  echo "== test: $* ($(date +%T))" >&2
}

# ctest and both pytest sessions on the build in $1; the other arguments are environment
# settings for the Python suite's interpreter (the CLI suite runs the instrumented sfgmp binary,
# which carries its own sanitizer runtime).
run_suites() {
  local build="$1"
  shift
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 900
  # Each pytest suite runs in its own session: both have a conftest.py of their own.
  for suite in test/python test/apps; do
    [ -d "$suite" ] || continue
    local extra=()
    [ "$suite" = test/python ] && extra=("$@")
    set +e
    env PYTHONPATH="$PWD/$build/python${PYTHONPATH:+:$PYTHONPATH}" BUILD_DIR="$build" \
      "${extra[@]}" "$PYTHON" -m pytest -q -W error -p no:cacheprovider "$suite"
    local rc=$?
    set -e
    if [ "$rc" -eq 5 ]; then
      echo "test: pytest collected no tests in $suite — failing" >&2
      exit 1
    fi
    [ "$rc" -eq 0 ] || exit "$rc"
  done
}

# Sanitizer runtimes: every report fails the run; Python (not instrumented) gets the runtime
# preloaded, and its own allocations are not leak-checked.
SAN_DIR="$PWD/scripts/sanitizers"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$SAN_DIR/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SAN_DIR/tsan.supp"
runtime() { clang++ -print-file-name="libclang_rt.$1-x86_64.so"; }

if has unit; then
  stage "unit: Release build"
  bash scripts/build.sh
  run_suites "${BUILD_DIR:-build}"
fi
if has asan; then
  stage "asan: ASan + UBSan build (serves the fuzzers too)"
  BUILD_DIR=build-asan SFGMP_SANITIZER=address bash scripts/build.sh
fi
if has asan; then
  stage "asan: ctest and pytest under ASan + UBSan"
  run_suites build-asan LD_PRELOAD="$(runtime asan)" \
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"
fi
if has fuzz; then
  # Without the asan stage, scripts/fuzz.sh builds only the fuzz targets (and what they link).
  stage "fuzz: every target for ${FUZZ_SECONDS:-25} s"
  BUILD_DIR=build-asan bash scripts/fuzz.sh
fi
if has tsan; then
  stage "tsan: the concurrent tests under TSan"
  BUILD_DIR=build-tsan SFGMP_SANITIZER=thread \
    SFGMP_TARGETS="test_concurrency sfgmp_python python_launcher" bash scripts/build.sh
  # LLVM's OpenMP reports its barriers and tasks to TSan through Archer.
  archer="$(dirname "$(clang++ -print-file-name=libomp.so)")/libarcher.so"
  [ -f "$archer" ] || archer=/usr/lib/llvm-14/lib/libarcher.so
  export OMP_TOOL_LIBRARIES="$archer"
  # libomp itself is not instrumented: Archer reports its own internal locking as races unless
  # TSan ignores what uninstrumented modules do on their own (what Archer asks for at start-up).
  TSAN_OPTIONS="$TSAN_OPTIONS:ignore_noninstrumented_modules=1" \
    build-tsan/test/concurrency/test_concurrency
  # The TSan runtime cannot be preloaded into python3: the interpreter runs as an executable of
  # the TSan build (python_launcher) instead. The interpreter and numpy are not instrumented: TSan
  # ignores what they do on their own (ignore_noninstrumented_modules), and numpy's BLAS runs on
  # the calling thread.
  env PYTHONPATH="$PWD/build-tsan/python" OPENBLAS_NUM_THREADS=1 \
    TSAN_OPTIONS="$TSAN_OPTIONS:ignore_noninstrumented_modules=1" \
    build-tsan/test/concurrency/python_launcher -m pytest -q -W error -p no:cacheprovider \
    test/python/test_threads.py
fi
stage "done"
printf 'test: wall time per step\n%s' "$TIMES" >&2
echo "test: all suites passed (stages: $STAGES)"
