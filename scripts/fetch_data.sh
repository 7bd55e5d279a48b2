#!/usr/bin/env bash
# Puts the datasets where every sfgmp tool looks for them, checking each file's sha256:
#   scripts/fetch_data.sh [--data-dir DIR] [--check] [FILE ...]
# The folder is found as the tools find it: --data-dir, else $SFGMP_DATA, else
# ../shared/datasets beside the repository (created when missing). FILE names a dataset by its
# path in that folder (intel/intel.gfs.log, octomap/geb079.bt, ...); default: all of them.
# A file that is there is checked; a missing one is downloaded from the public origin that
# datasets/README.md names (raw GitHub files at the recorded commits), checked, then moved into
# place. --check: check only, download nothing. Exit codes: 0 every file present and correct,
# 1 a checksum mismatch, 2 bad arguments, 3 a file could not be downloaded (no network).
# The list of files, their checksums and origins is read from datasets/README.md (its
# "Files, sizes and checksums" table); SFGMP_FETCH_URL_BASE replaces https://raw.githubusercontent.com
# (the tests serve files from a local folder with file://).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
README="${SFGMP_DATASETS_README:-$ROOT/datasets/README.md}"
BASE="${SFGMP_FETCH_URL_BASE:-https://raw.githubusercontent.com}"
DIR=""
CHECK_ONLY=0
WANTED=()
while (($#)); do
  case "$1" in
    --data-dir) [ $# -ge 2 ] || { echo "fetch_data: --data-dir needs a folder" >&2; exit 2; }
                DIR="$2"; shift ;;
    --data-dir=*) DIR="${1#--data-dir=}" ;;
    --check) CHECK_ONLY=1 ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fetch_data: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) WANTED+=("$1") ;;
  esac
  shift
done
if [ -z "$DIR" ]; then
  if [ -n "${SFGMP_DATA:-}" ]; then DIR="$SFGMP_DATA"; else DIR="$ROOT/../shared/datasets"; fi
fi

# The table rows: | `path` | bytes | `sha256` | origin | licence |, origin either
# "`owner/repo` : `path` @ `ref` ..." or "same repository and commit : `path`" (the row above's).
manifest() {
  awk -F'|' '
    /^## Files, sizes and checksums/ { table = 1; next }
    /^## / { table = 0 }
    table && $2 ~ /^ *`/ {
      file = $2; sha = $4; origin = $5
      gsub(/[ `]/, "", file); gsub(/[ `]/, "", sha)
      n = split(origin, part, "`")
      if (origin ~ /same repository and commit/) { path = part[2] }
      else { repo = part[2]; path = part[4]; ref = part[6] }
      print file, sha, repo, ref, path
    }' "$README"
}
rows="$(manifest)"
[ -n "$rows" ] || { echo "fetch_data: no dataset table found in $README" >&2; exit 2; }
for f in "${WANTED[@]}"; do
  grep -q "^$f " <<<"$rows" || {
    echo "fetch_data: '$f' is not a dataset of $README (known: $(cut -d' ' -f1 <<<"$rows" | tr '\n' ' '))" >&2
    exit 2
  }
done

sha256() { sha256sum "$1" | cut -d' ' -f1; }
download() {  # URL DEST
  if command -v curl >/dev/null 2>&1; then
    curl -fsSL --retry 2 --connect-timeout 20 -o "$2" "$1"
  elif command -v wget >/dev/null 2>&1; then
    wget -q -O "$2" "$1"
  else
    echo "fetch_data: neither curl nor wget is installed" >&2
    return 1
  fi
}

mkdir -p "$DIR" 2>/dev/null || { echo "fetch_data: cannot create the data folder $DIR" >&2; exit 3; }
status=0
while read -r file sha repo ref path; do
  if ((${#WANTED[@]})) && ! printf '%s\n' "${WANTED[@]}" | grep -qx "$file"; then continue; fi
  target="$DIR/$file"
  if [ -f "$target" ]; then
    got="$(sha256 "$target")"
    if [ "$got" = "$sha" ]; then
      echo "fetch_data: $file: present, sha256 ok"
    else
      echo "fetch_data: $target: sha256 $got, expected $sha (datasets/README.md): the file is" \
           "not the published one; delete it to download it again" >&2
      status=1
    fi
    continue
  fi
  url="$BASE/$repo/$ref/$path"
  if ((CHECK_ONLY)); then
    echo "fetch_data: $file: missing (its origin: $url)" >&2
    status=$((status == 0 ? 3 : status))
    continue
  fi
  mkdir -p "$(dirname "$target")"
  part="$(dirname "$target")/.$(basename "$target").part.$$"
  echo "fetch_data: $file: downloading $url"
  if ! download "$url" "$part"; then
    rm -f "$part"
    echo "fetch_data: cannot download $url (no network?). Without a network, copy the files" \
         "by hand into $DIR (layout, origins and checksums: datasets/README.md), or set" \
         "SFGMP_DATA to a folder that holds them, then run this again to check them." >&2
    status=$((status == 0 ? 3 : status))
    continue
  fi
  got="$(sha256 "$part")"
  if [ "$got" != "$sha" ]; then
    rm -f "$part"
    echo "fetch_data: $url: downloaded file has sha256 $got, expected $sha; it was not kept" >&2
    status=1
    continue
  fi
  mv -f "$part" "$target"
  echo "fetch_data: $file: downloaded, sha256 ok"
done <<<"$rows"
exit "$status"
