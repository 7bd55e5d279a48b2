#!/usr/bin/env bash
# The test command: installs what is missing, builds, then runs every test — the GoogleTest
# suites through ctest, and the Python suite through pytest. Exits non-zero if anything fails;
# a suite where nothing ran is a failure too (ctest finding no test, pytest collecting none, its
# exit code 5, or skipping all).
#
# SFGMP_STAGES (comma-separated; default "all" = every stage, what CI runs; "unit" for the
# Release suites alone) selects the builds:
#   unit   the Release build (build/): ctest and both pytest sessions;
#   asan   the ASan + UBSan build (build-asan/, clang): the same ctest and pytest suites, Python
#          (both suites, and the processes they start) with the sanitizer runtime preloaded;
#   fuzz   every libFuzzer target of fuzz/ for FUZZ_SECONDS (20) each, on the asan build's
#          objects (scripts/fuzz.sh);
#   tsan   the TSan build (build-tsan/, clang, only what the concurrent tests need): the
#          concurrency suite (batch queries on all cores, planners sharing a map, parallel SGD)
#          and the Python thread tests.
# e.g. `SFGMP_STAGES=unit bash scripts/test.sh` (about 7 min on 2 cores; all four about 25).
set -euo pipefail
cd "$(dirname "$0")/.."
STAGES="${SFGMP_STAGES:-all}"
[ "$STAGES" = all ] && STAGES="unit,asan,fuzz,tsan"
for s in ${STAGES//,/ }; do
  case "$s" in unit|asan|fuzz|tsan) ;; *) echo "test: unknown stage '$s' in SFGMP_STAGES" >&2; exit 2 ;; esac
done
has() { [[ ",$STAGES," == *",$1,"* ]]; }
PYTHON="${PYTHON:-python3}"
bash scripts/setup.sh
# Each stage's wall time, printed at the end (CI must stay within its budget).
TIMES=""
SUITES=""  # each test suite's wall time (run_suites)
LAST="$SECONDS"
LASTNAME=""
stage() {
  [ -n "$LASTNAME" ] && TIMES+="$(printf '  %-52s %5d s\n' "$LASTNAME" $((SECONDS - LAST)))"$'\n'
  LAST="$SECONDS"
  LASTNAME="$*"
  echo
  echo "== test: $* ($(date +%T))" >&2
}

# One pytest session (each suite has a conftest.py of its own): "$@" is the interpreter command up
# to `-m pytest` and the paths to test. Fails unless at least one test passed: no test collected
# (pytest's exit code 5) and a session where every test was skipped fail too, so a suite that
# cannot find its module or its tests cannot pass silently.
run_pytest() {
  local xml rc passed
  xml="$(mktemp --suffix=.xml)"
  set +e
  "$@" -q -W error -p no:cacheprovider --junitxml="$xml"
  rc=$?
  set -e
  if [ "$rc" -eq 0 ]; then
    passed=$(python3 - "$xml" <<'PY'
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
print(sum(int(s.get("tests", 0)) - int(s.get("skipped", 0)) - int(s.get("failures", 0))
          - int(s.get("errors", 0)) for s in suites))
PY
)
  fi
  rm -f "$xml"
  if [ "$rc" -eq 5 ]; then
    echo "test: pytest collected no tests in: ${*: -1} — failing" >&2
    exit 1
  fi
  [ "$rc" -eq 0 ] || exit "$rc"
  if [ "$passed" -lt 1 ]; then
    echo "test: no test passed in: ${*: -1} (all skipped) — failing" >&2
    exit 1
  fi
}

# ctest and both pytest sessions on the build in $1; the other arguments are environment
# settings for the Python interpreter of both suites: the CLI suite imports the module too
# (test_cli_mistakes, the README's Python examples), and the processes it starts inherit them.
run_suites() {
  local build="$1"
  shift
  local t0="$SECONDS"
  ctest --test-dir "$build" --output-on-failure --no-tests=error -j"$(nproc)" --timeout 900
  SUITES+="$(printf '  %-52s %5d s\n' "ctest ($build)" $((SECONDS - t0)))"$'\n'
  for suite in test/python test/apps; do
    [ -d "$suite" ] || { echo "test: suite $suite is missing — failing" >&2; exit 1; }
    t0="$SECONDS"
    run_pytest env PYTHONPATH="$PWD/$build/python${PYTHONPATH:+:$PYTHONPATH}" BUILD_DIR="$build" \
      "$@" "$PYTHON" -m pytest "$suite"
    SUITES+="$(printf '  %-52s %5d s\n' "pytest $suite ($build)" $((SECONDS - t0)))"$'\n'
  done
}

# Sanitizer runtimes: every report fails the run; Python (not instrumented) gets the runtime
# preloaded, and its own allocations are not leak-checked.
SAN_DIR="$PWD/scripts/sanitizers"
# detect_odr_violation=1: two definitions of a global that differ in size are reported; the same
# definition in two modules is not. The MRPT plugin is a shared library (MRPT applications load
# it) that links the static core and io libraries, and the executables that link the plugin link
# those libraries too: io/src/render.cpp's 'vtable for sfgmp::io::HorizontalSlice' (96 bytes in
# both, one source) is then registered by both modules at the one address the dynamic linker
# binds it to, which the default level (2) reports.
# intercept_tls_get_addr=0: LLVM 14's __tls_get_addr interceptor takes a dynamic TLS block for
# one with a glibc 2.19 header when its offset in the page happens to match, and LeakSanitizer's
# tracer then crashes at exit ("Tracer caught signal 11", google/sanitizers#1322; seen after
# MrptPlugin.LoadPluginModuleMakesCHilbertMapAvailable dlopens the plugin).
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:detect_odr_violation=1:intercept_tls_get_addr=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$SAN_DIR/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SAN_DIR/tsan.supp"
runtime() { clang++ -print-file-name="libclang_rt.$1-x86_64.so"; }

if has unit; then
  stage "unit: Release build"
  bash scripts/build.sh
  stage "unit: ctest and pytest"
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
  stage "fuzz: every target for ${FUZZ_SECONDS:-20} s"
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
  # (Run directly: GoogleTest passes when its filter selects nothing, so count the tests first.)
  conc=build-tsan/test/concurrency/test_concurrency
  ntests=$(TSAN_OPTIONS="$TSAN_OPTIONS:ignore_noninstrumented_modules=1" "$conc" --gtest_list_tests | grep -c '^  ' || true)
  [ "$ntests" -gt 0 ] || { echo "test: $conc lists no test — failing" >&2; exit 1; }
  TSAN_OPTIONS="$TSAN_OPTIONS:ignore_noninstrumented_modules=1" "$conc"
  # The TSan runtime cannot be preloaded into python3: the interpreter runs as an executable of
  # the TSan build (python_launcher) instead. The interpreter and numpy are not instrumented: TSan
  # ignores what they do on their own (ignore_noninstrumented_modules), and numpy's BLAS runs on
  # the calling thread.
  run_pytest env PYTHONPATH="$PWD/build-tsan/python" OPENBLAS_NUM_THREADS=1 \
    TSAN_OPTIONS="$TSAN_OPTIONS:ignore_noninstrumented_modules=1" \
    build-tsan/test/concurrency/python_launcher -m pytest test/python/test_threads.py
fi
stage "done"
printf 'test: wall time per step\n%s' "$TIMES" >&2
[ -z "$SUITES" ] || printf 'test: wall time per suite\n%s' "$SUITES" >&2
echo "test: all suites passed (stages: $STAGES)"
