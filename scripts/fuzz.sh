#!/usr/bin/env bash
# Builds the config-loader fuzzer with clang (libFuzzer + ASan + UBSan) and runs it for
# SECONDS (default 60) from the committed seed corpus. Usage: fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=build-fuzz
mkdir -p "$out/corpus"
cmake -S . -B build >/dev/null  # for the generated version.hpp
clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Iinclude -Ibuild/include -I/usr/include/eigen3 \
  fuzz/fuzz_load_scenario.cpp src/io/load_scenario.cpp -lyaml-cpp -o "$out/fuzz_load_scenario"
# Fresh inputs go to build-fuzz/corpus; the committed seeds are read only.
"$out/fuzz_load_scenario" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  -print_final_stats=1 "$out/corpus" fuzz/corpus 2>&1 | tail -25
