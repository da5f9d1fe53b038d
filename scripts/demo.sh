#!/usr/bin/env bash
# Quick-start command 1: install what is missing, build (Release), and plan the paper's cluttered
# rendezvous scenario, writing the trajectory CSV, the JSON summary and a PNG plot to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD=${SBMPO_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j"$(nproc)" --target sbmpo-plan
# The Python module too, when CMake found pybind11 (PYTHONPATH=$BUILD/python, README "Python").
if grep -q '^SBMPO_BUILD_PYTHON:BOOL=ON' "$BUILD/CMakeCache.txt"; then cmake --build "$BUILD" -j"$(nproc)" --target sbmpo_python; fi
mkdir -p out
"$BUILD"/src/sbmpo-plan examples/scenarios/paper-cluttered.yaml \
  --out out/paper-cluttered.csv --summary out/paper-cluttered.json --plot out/paper-cluttered.png
echo "wrote out/paper-cluttered.csv, out/paper-cluttered.json, out/paper-cluttered.png"
