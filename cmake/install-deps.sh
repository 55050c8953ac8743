#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs what hifes needs from Debian when it is missing: a C++17 compiler, CMake, Ninja, Eigen,
# and (with "test") Catch2, clang, clang-format 14, pkg-config, KDL and urdfdom (cross-checks) and Doxygen. Fails loudly when it cannot.
set -euo pipefail
want=(g++ cmake ninja-build libeigen3-dev)
if [[ "${1:-}" == "test" ]]; then want+=(catch2 clang clang-format-14 pkg-config liborocos-kdl-dev liburdfdom-dev doxygen); fi
if [[ "${1:-}" == "bench" ]]; then want+=(libbenchmark-dev liborocos-kdl-dev); fi
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
echo "hifes: installing missing Debian packages: ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "hifes: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
else SUDO=""; fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "hifes: apt-get not found; install these yourself: ${missing[*]}" >&2; exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || { echo "hifes: apt-get update failed" >&2; exit 1; }
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
  { echo "hifes: apt-get install failed for: ${missing[*]}" >&2; exit 1; }
