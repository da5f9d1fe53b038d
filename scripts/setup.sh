#!/usr/bin/env bash
# Installs, from Debian 12's packages, whatever sbmpo needs that is missing. Idempotent: it says
# what it installs and installs nothing when everything is present. Needs root or sudo.
set -euo pipefail
PKGS=(build-essential cmake libeigen3-dev libfcl-dev libccd-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev
      libbenchmark-dev python3-matplotlib python3-yaml libompl-dev
      pybind11-dev python3-numpy python3-distributed python3-pytest)  # the last line: the Python module (issue 24)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all packages present (${PKGS[*]})"
  exit 0
fi
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
