#!/usr/bin/env bash
# Installs every dependency of sfgmp on Debian 12, by package name: apt-get for system libraries,
# pip for Python packages. Idempotent, and quick when everything is already there.
set -euo pipefail

DEBIAN_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev
  libmrpt-maps-dev libmrpt-nav-dev libmrpt-obs-dev
  libmrpt-slam-dev mrpt-apps mrpt-common
  liboctomap-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libgtest-dev
  pybind11-dev libcli11-dev nlohmann-json3-dev libstb-dev
  python3 python3-pip python3-venv
  zlib1g-dev
  # The checked builds of scripts/test.sh (SFGMP_STAGES): clang with its sanitizer runtimes and
  # libFuzzer, and LLVM's OpenMP (whose Archer tool lets TSan follow OpenMP's synchronisation).
  clang libclang-rt-14-dev libomp-14-dev
)
PYTHON_PACKAGES=(numpy scikit-learn pytest pybind11 scikit-build-core matplotlib)

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing Debian packages: ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

PYTHON="${PYTHON:-python3}"
need=()
for p in "${PYTHON_PACKAGES[@]}"; do
  mod="${p//-/_}"
  case "$p" in scikit-learn) mod=sklearn ;; scikit-build-core) mod=scikit_build_core ;; esac
  "$PYTHON" -c "import $mod" 2>/dev/null || need+=("$p")
done
if ((${#need[@]})); then
  echo "setup: installing Python packages: ${need[*]}" >&2
  # Debian's system Python refuses pip installs outside a venv (PEP 668); allow them explicitly.
  "$PYTHON" -m pip install -q "${need[@]}" 2>/dev/null ||
    "$PYTHON" -m pip install -q --break-system-packages "${need[@]}"
fi
echo "setup: all dependencies present" >&2
