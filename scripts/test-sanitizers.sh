#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer and runs every test but
# the minute-long ones (label `long`: the same code paths as the quick tests, on bigger models).
set -euo pipefail
cd "$(dirname "$0")/.."
# Benchmarks are left out: their code is measurement, not the library, and Google Benchmark is
# not built with the sanitizers.
# -O1 with line tables only: the sanitizers' advice, every report's file and line kept, and a
# fraction of -O2 -g's build time. Measured on 2 cores with gcc: the whole build 10.9 minutes,
# its tests 7.6 (src/models/arm/continuum.cpp: -O2 -g 146 s, -O1 -g1 57 s). clang builds it in
# 9.2 minutes, but with libFuzzer's coverage in the same tree its tests take 15.8: the fuzzer
# keeps a build of its own (scripts/fuzz.sh).
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DFLEXARM_SANITIZE=ON -DFLEXARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j"$(nproc)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE long
