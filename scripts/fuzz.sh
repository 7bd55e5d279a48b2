#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for a bounded time and reports executions and findings.
#
#   BUILD_DIR=build-asan bash scripts/fuzz.sh [TARGET...]
#
# Builds the targets in ${BUILD_DIR:-build-asan} (an SFGMP_SANITIZER=address build, which
# configures SFGMP_BUILD_FUZZ), then runs each for FUZZ_SECONDS (20) from a working copy of its
# seed corpus (fuzz/corpus/NAME plus fuzz/regressions/NAME), FUZZ_JOBS (nproc) targets at a time.
# Prints a table (target, executions, exec/s, findings) and writes it as JSON to
# $BUILD_DIR/fuzz/report.json. A finding (crash, sanitizer report, leak, timeout, out-of-memory)
# leaves its input in $BUILD_DIR/fuzz/artifacts/NAME/ and makes the script fail: fix the reader,
# then copy the input to fuzz/regressions/NAME/ so ctest replays it from then on.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build-asan}"
SECONDS_EACH="${FUZZ_SECONDS:-20}"
JOBS="${FUZZ_JOBS:-$(nproc)}"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  BUILD_DIR="$BUILD_DIR" SFGMP_SANITIZER=address SFGMP_TARGETS=sfgmp_fuzzers bash scripts/build.sh
else
  cmake --build "$BUILD_DIR" -j"${SFGMP_JOBS:-$(nproc)}" --target sfgmp_fuzzers
fi
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$BUILD_DIR"/fuzz/fuzz_*; do
    name="$(basename "$exe")"
    [[ "$name" == *_replay ]] && continue
    [ -x "$exe" ] && targets+=("${name#fuzz_}")
  done
fi
out="$BUILD_DIR/fuzz"
mkdir -p "$out"
# The ASan build links the shared sanitizer runtime (scripts/build.sh), and a libFuzzer target
# lists libFuzzer's C++ library before it, so the runtime is preloaded to come first (the
# fork-mode children inherit it). Only the fuzzers get it: not the tools of this script.
PRELOAD=$(ldd "$BUILD_DIR/fuzz/fuzz_${targets[0]}" | awk '/libclang_rt\.asan/ { print $3 }')
# Leaks are findings too; libFuzzer's own limits bound each input: 25 s, 2 GiB of RSS, and no
# single allocation above it (the targets set a memory budget of 256 MiB, see fuzz_support.hpp).
# Inputs are at most 16 KiB: enough for every format's structure, and it keeps legitimate work
# (a Nystrom map's M x M eigendecomposition, M <= 680) far below the time limit.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export SFGMP_FUZZ_TMP="${SFGMP_FUZZ_TMP:-$(mktemp -d)}"
trap 'rm -rf "$SFGMP_FUZZ_TMP"' EXIT  # after the findings' replays below, which need it too

run_one() {
  local name="$1" work="$out/corpus/$1" art="$out/artifacts/$1/"
  rm -rf "$work" "$art"
  mkdir -p "$work" "$art"
  cp fuzz/corpus/"$name"/* "$work"/ 2>/dev/null || true
  [ -d fuzz/regressions/"$name" ] && cp fuzz/regressions/"$name"/* "$work"/ 2>/dev/null || true
  # fuzz/NAME.options: libFuzzer flags of that target (one per line, '#' comments), after the
  # defaults so that they override them; each says why.
  local extra=()
  if [ -f fuzz/"$name".options ]; then
    while read -r flag; do extra+=("$flag"); done < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' fuzz/"$name".options)
  fi
  local rc=0
  LD_PRELOAD="$PRELOAD" "$BUILD_DIR/fuzz/fuzz_$name" -max_total_time="$SECONDS_EACH" -timeout=25 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 "${extra[@]}" -artifact_prefix="$art" "$work" \
    >"$out/$name.log" 2>&1 || rc=$?
  echo "$rc" >"$out/$name.rc"
}

pids=()
for name in "${targets[@]}"; do
  run_one "$name" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$JOBS" ]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p"; done

# An out-of-memory input is a finding unless the allocation that hit the limit is a third-party
# library's own (scripts/sanitizers/fuzz_oom.supp): replayed, the first frame of its stack outside
# the sanitizer, libFuzzer and the C++ standard library must match a listed pattern.
OOM_SUPP=scripts/sanitizers/fuzz_oom.supp
known_oom() {
  local name="$1" input="$2" frame
  # fast_unwind_on_malloc=0: the frame-pointer unwinder stops in the uninstrumented library that
  # allocated (e.g. after a std::deque frame of MRPT's), short of the frame that names the cause.
  frame=$(ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" LD_PRELOAD="$PRELOAD" \
    "$BUILD_DIR/fuzz/fuzz_$name" -malloc_limit_mb=256 -rss_limit_mb=2048 "$input" 2>&1 |
    sed -n 's/^ *#[0-9]* 0x[0-9a-f]* in //p' |
    grep -v -E '^(__sanitizer|__asan|__lsan|__interceptor|fuzzer::|operator new|malloc|calloc|realloc|aligned_alloc|posix_memalign|memalign|std::|void std::|__gnu_cxx::)' |
    head -1)
  [ -n "$frame" ] && grep -q -F -f <(grep -v -E '^[[:space:]]*(#|$)' "$OOM_SUPP") <<<"$frame"
}

total=0
failed=0
json="["
printf '%-22s %12s %10s %9s %11s\n' target executions exec/s findings "known OOMs"
for name in "${targets[@]}"; do
  log="$out/$name.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [ -z "$execs" ]; then  # fork mode (fuzz/NAME.options): its last status line
    last=$(grep -E '^#[0-9]+: cov:' "$log" | tail -1)
    execs=$(sed -n 's/^#\([0-9]*\):.*/\1/p' <<<"$last")
    rate=$(sed -n 's/.* exec\/s \([0-9]*\) .*/\1/p' <<<"$last")
  fi
  # Slow inputs (slow-unit-*) are reported by libFuzzer but are no finding: hangs end in a
  # timeout-* input (-timeout).
  findings=0
  known=0
  ooms=0
  for a in "$out/artifacts/$name"/*; do
    [ -f "$a" ] || continue
    case "$(basename "$a")" in
      slow-unit-*) ;;
      oom-*)
        ooms=$((ooms + 1))
        if known_oom "$name" "$a"; then known=$((known + 1)); else findings=$((findings + 1)); fi ;;
      *) findings=$((findings + 1)) ;;
    esac
  done
  rc=$(cat "$out/$name.rc")
  # Fork mode (-fork with -ignore_ooms) exits with the code of its last child: 71, libFuzzer's
  # out-of-memory exit code, when that child ran out of memory. Its input is among the oom-*
  # artifacts, each judged above; the exit code itself is no further finding.
  if [ "$rc" -eq 71 ] && [ "$ooms" -gt 0 ] && [ -f fuzz/"$name".options ] &&
     grep -q -E '^[[:space:]]*-ignore_ooms=1' fuzz/"$name".options; then
    rc=0
  fi
  [ "$rc" -ne 0 ] && [ "$findings" -eq 0 ] && findings=1  # e.g. a crash before any stats
  execs=${execs:-0}
  rate=${rate:-0}
  total=$((total + execs))
  [ "$findings" -gt 0 ] && failed=$((failed + 1))
  printf '%-22s %12s %10s %9s %11s\n' "$name" "$execs" "$rate" "$findings" "$known"
  json+="{\"target\":\"$name\",\"executions\":$execs,\"exec_per_sec\":$rate,\"findings\":$findings,\"known_third_party_ooms\":$known},"
done
json="${json%,}]"
printf '%-22s %12s\n' total "$total"
echo "{\"seconds_per_target\":$SECONDS_EACH,\"total_executions\":$total,\"targets\":$json}" \
  >"$out/report.json"
if [ "$failed" -gt 0 ]; then
  echo "fuzz: findings in $failed target(s); inputs in $out/artifacts/, logs in $out/*.log" >&2
  for name in "${targets[@]}"; do
    [ "$(cat "$out/$name.rc")" -ne 0 ] && { echo "--- $name"; grep -m20 -E "ERROR|SUMMARY|finding|runtime error|==[0-9]+==" "$out/$name.log" >&2 || true; }
  done
  exit 1
fi
echo "fuzz: no findings in ${#targets[@]} targets, $total executions"
