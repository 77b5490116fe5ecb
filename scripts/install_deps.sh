#!/usr/bin/env bash
# Installs the Debian 12 packages fluidbed's build, tests and plots need, when missing.
set -euo pipefail
packages=(cmake g++ clang make libeigen3-dev catch2 libbenchmark-dev python3-matplotlib python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fluidbed: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
