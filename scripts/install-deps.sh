#!/usr/bin/env bash
# Installs the Debian packages srmesh builds and tests with, only those that are missing.
# See DESIGN.md §4 for why each is needed.
set -euo pipefail

packages=(build-essential cmake pkg-config python3 clang libclang-rt-14-dev libomp-dev
          libsuitesparse-dev liblbfgs-dev libcmocka-dev libstb-dev libopenblas0-pthread)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "srmesh: installing missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo=(sudo -n)
else
  echo "srmesh: these Debian packages are missing and I am not root (and have no password-less sudo):" >&2
  echo "    apt-get install -y --no-install-recommends ${missing[*]}" >&2
  echo "Run that as root, then run make again." >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
