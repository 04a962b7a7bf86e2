#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer and runs every test but
# the minute-long ones (label `long`: the same code paths as the quick tests, on bigger models).
set -euo pipefail
cd "$(dirname "$0")/.."
# Benchmarks are left out: their code is measurement, not the library, and Google Benchmark is
# not built with the sanitizers.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXARM_SANITIZE=ON -DFLEXARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j"$(nproc)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE long
