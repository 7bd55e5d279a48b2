#!/usr/bin/env bash
# The main job, end to end: installs what is missing, builds, and reproduces the paper's
# experiments on the real data, writing everything to ${RESULTS:-results}/:
#   intel/      the Intel-Lab Hilbert map: dataset, map, held-out metrics, map image
#   simulation/ the simulation study of §IV-A (RKHS vs SFGMP on a random world)
#   compare/    SFGMP against OMPL's RRT* and PRM* on the Intel map (Table I, Fig. 6)
#   README.md   the summary tables
# Data come from --data-dir / $SFGMP_DATA (default ../shared/datasets); a missing file is
# downloaded there from its public origin, and every file is checked (scripts/fetch_data.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
export SFGMP_DATA="${SFGMP_DATA:-$ROOT/../shared/datasets}"
RESULTS="${RESULTS:-$ROOT/results}"
BUILD_DIR="${BUILD_DIR:-build}"
QUICK=0
for a in "$@"; do
  case "$a" in
    --quick) QUICK=1 ;;
    --data-dir=*) export SFGMP_DATA="${a#--data-dir=}" ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "reproduce: unknown argument '$a'" >&2; exit 2 ;;
  esac
done

bash scripts/setup.sh
bash scripts/fetch_data.sh --data-dir "$SFGMP_DATA" intel/intel.gfs.log || {
  echo "reproduce: the Intel-Lab log is not in $SFGMP_DATA (see the message above)" >&2
  exit 1
}
bash scripts/build.sh
SFGMP="$ROOT/$BUILD_DIR/apps/sfgmp"
PYTHON="${PYTHON:-python3}"
# The figures (axes, legends, text) are sfgmp.plot's, drawn from the JSON and rasters the tools
# write; the package is the one just built.
plot() { PYTHONPATH="$ROOT/$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}" "$PYTHON" -m sfgmp.plot "$@"; }
mkdir -p "$RESULTS/intel"
step() { echo; echo "== $*" >&2; }

step "Intel-Lab: convert the CARMEN log (every 10th block of 10 scans held out)"
"$SFGMP" convert intel/intel.gfs.log -o "$RESULTS/intel/train.hds" \
  --holdout-every 10 --block-size 10 --test-out "$RESULTS/intel/test.hds" --json \
  > "$RESULTS/intel/convert.json"
step "Intel-Lab: fit the Hilbert map (sparse features, defaults)"
"$SFGMP" fit "$RESULTS/intel/train.hds" -o "$RESULTS/intel/intel.hmap" --json \
  > "$RESULTS/intel/fit.json"
step "Intel-Lab: evaluate on the held-out scans"
"$SFGMP" eval "$RESULTS/intel/intel.hmap" "$RESULTS/intel/test.hds" --json \
  > "$RESULTS/intel/eval.json"
step "Intel-Lab: render"
"$SFGMP" render "$RESULTS/intel/intel.hmap" -o "$RESULTS/intel/map.png" --json \
  > "$RESULTS/intel/render.json"
window=$("$PYTHON" -c 'import json, sys; print(",".join(map(str, json.load(open(sys.argv[1]))["window"])))' \
  "$RESULTS/intel/render.json")
plot map "$RESULTS/intel/map.png" --window="$window" \
  --title "Intel-Lab Hilbert map (sparse features)" -o "$RESULTS/intel/map_figure.png"

if "$SFGMP" simulate --help >/dev/null 2>&1; then
  step "Simulation study (§IV-A)"
  seeds=10; [ "$QUICK" -eq 1 ] && seeds=3
  "$SFGMP" simulate --seeds "$seeds" --out "$RESULTS/simulation" --json \
    > "$RESULTS/simulation.json"
  plot simulation "$RESULTS/simulation"
fi
if "$SFGMP" compare --help >/dev/null 2>&1; then
  step "SFGMP vs RRT* vs PRM* on the Intel map (Table I)"
  reps=10; [ "$QUICK" -eq 1 ] && reps=2
  "$SFGMP" compare "$RESULTS/intel/intel.hmap" --pairs datasets/intel_pairs.csv \
    --planners sfgmp,rrtstar,prmstar --reps "$reps" --budget 1.0 --out "$RESULTS/compare" --json \
    > "$RESULTS/compare.json"
  plot compare "$RESULTS/compare"
fi

step "Summary"
"$PYTHON" scripts/summarize.py "$RESULTS" > "$RESULTS/README.md"
cat "$RESULTS/README.md"
