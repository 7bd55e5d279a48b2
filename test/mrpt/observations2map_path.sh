#!/usr/bin/env bash
# The MRPT user's path, end to end: `sfgmp convert` writes a .simplemap (and held-out points),
# MRPT's own observations2map (Debian mrpt-apps), with the plugin preloaded, builds a Hilbert
# map from it and saves it (saveMetricMapRepresentationToFile: PNG + .hmap), and `sfgmp eval`
# and `sfgmp plan` use that map.
#
# usage: observations2map_path.sh SFGMP_CLI LIBSFGMP_MRPT CARMEN_LOG WORK_DIR
# Exit 77 (ctest: skipped) when observations2map is not installed.
set -euo pipefail
sfgmp=$1 plugin=$2 log=$3 work=$4

if ! command -v observations2map >/dev/null 2>&1; then
  echo "SKIPPED: observations2map is not installed (Debian package mrpt-apps)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() {
  echo "FAILED: $*" >&2
  exit 1
}
field() { python3 -c 'import json, sys; print(json.loads(sys.argv[1])[sys.argv[2]])' "$1" "$2"; }

# 1. The log into MRPT: training scans as a simple map, the other half as labelled points.
convert=$("$sfgmp" convert "$log" -o train.simplemap --holdout-every 2 --block-size 1 \
  --test-out test.hds --free-per-metre 4 --json -q)
[ "$(field "$convert" n_train_scans)" -ge 4 ] || fail "too few training scans: $convert"

# 2. MRPT's app builds the map; the plugin is loaded by LD_PRELOAD only.
cat > map.ini <<'INI'
[MappingApplication]
hilbertMap_count = 1

[MappingApplication_hilbertMap_00_creationOpts]
min_x = -1
max_x = 7
min_y = -1
max_y = 5
spacing = 0.1
gamma = 60

[MappingApplication_hilbertMap_00_insertOpts]
freePerMetre = 4
passes = 3
INI
# A sanitizer build's plugin needs its runtime loaded before anything else (MRPT's app is not
# instrumented; scripts/test.sh's asan stage links the shared runtime).
preload="$plugin"
runtime=$(ldd "$plugin" | awk '/libclang_rt\.(asan|tsan)/ { print $3 }')
[ -z "$runtime" ] || preload="$runtime $plugin"
LD_PRELOAD="$preload" observations2map map.ini train.simplemap out </dev/null >observations2map.log 2>&1 ||
  { cat observations2map.log; fail "observations2map failed"; }
map=out_sfgmp__mrpt__CHilbertMap_00.hmap
[ -s "$map" ] || { ls -l; fail "observations2map wrote no $map"; }
[ -s out_sfgmp__mrpt__CHilbertMap_00.png ] || fail "observations2map wrote no PNG"

# 3. sfgmp reads it: held-out beams classified (a map that learnt nothing scores 0.5), and a
#    collision-free plan across the room.
eval_json=$("$sfgmp" eval "$map" test.hds --json -q)
echo "eval: $eval_json"
python3 - "$eval_json" "$convert" <<'PY'
import json, sys
e, c = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert e["n_points"] == c["n_test"], (e, c)
assert e["auc"] >= 0.9, e
PY
plan=$("$sfgmp" plan "$map" --start 1,1 --goal 5,3 --json -q) || fail "plan failed: $plan"
python3 - "$plan" <<'PY'
import json, sys
p = json.loads(sys.argv[1])
assert p["success"] and p["max_occupancy"] < 0.5, p
PY
echo "observations2map path: OK"
