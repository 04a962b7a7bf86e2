#!/usr/bin/env bash
# Runs the config-loader fuzzer (clang: libFuzzer + ASan + UBSan, CMake option
# FLEXARM_BUILD_FUZZER) for SECONDS (default 60): the one scripts/test-sanitizers.sh built, or
# one built here (build-fuzz). Seeds: the bad configs of tests/config/bad and the shipped
# configs of data/ (read only; new inputs go to the build's corpus/). Usage: fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=build-fuzz
if [[ -x build-sanitize/fuzz/fuzz_load_scenario ]]; then
  out=build-sanitize  # scripts/test-sanitizers.sh built it (clang) with the tests
else
  # -O1 with line tables only, as the sanitizer run (a fraction of -O2 -g's build time).
  CXX=clang++ cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DFLEXARM_BUILD_FUZZER=ON \
    -DFLEXARM_BUILD_TESTS=OFF -DFLEXARM_BUILD_APPS=OFF -DFLEXARM_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$out" -j"$(nproc)" --target fuzz_load_scenario >/dev/null
fi
mkdir -p "$out/corpus"
"$out/fuzz/fuzz_load_scenario" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  -print_final_stats=1 "$out/corpus" tests/config/bad data/morita2002 data/endo 2>&1 | tail -25
