#!/usr/bin/env bash
# Fuzzes the scenario reader (include/sbmpo/io/scenario_yaml.hpp) with libFuzzer (clang) for a bounded time: scripts/fuzz.sh [SECONDS].
# Seeds: the shipped example scenarios. Fails if the fuzzer finds a crash, a leak, undefined
# behaviour, or an exception other than ScenarioError.
set -euo pipefail
cd "$(dirname "$0")/.."
SECS=${1:-60}
need=()
command -v clang++ >/dev/null || need+=(clang)
[[ -n "$(ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a 2>/dev/null)" ]] || need+=(libclang-rt-14-dev)
if [[ ${#need[@]} -gt 0 ]]; then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  echo "fuzz: installing ${need[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
OUT=build-fuzz
mkdir -p "$OUT/corpus"
cp examples/scenarios/*.yaml "$OUT/corpus/"
clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Iinclude -I/usr/include/eigen3 \
  tests/fuzz/fuzz_scenario.cpp -lyaml-cpp -o "$OUT/fuzz_scenario"
"$OUT/fuzz_scenario" -max_total_time="$SECS" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 "$OUT/corpus" 2>&1 | tail -n 25
echo "fuzz: no crash in ${SECS} s"
