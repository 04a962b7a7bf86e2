#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (and, with clang, the
# config-loader fuzzer in the same tree: scripts/fuzz.sh runs it) and runs the tests but the
# minute-long ones (label `long`: the same code paths as the quick tests, on bigger models)
# and three end-to-end numerics checks (below).
set -euo pipefail
cd "$(dirname "$0")/.."
# Benchmarks are left out: their code is measurement, not the library, and Google Benchmark is
# not built with the sanitizers.
# -O1 with line tables only: the sanitizers' advice, every report's file and line kept, and a
# fraction of -O2 -g's build time. clang where it is installed: it builds the tree faster than
# gcc (9.2 against 10.9 minutes on 2 cores) and gives the fuzzer, whose coverage is confined to
# the config loader so that the tests run at plain sanitizer speed.
compiler=()
if command -v clang++ >/dev/null; then compiler=(-DCMAKE_CXX_COMPILER=clang++ -DFLEXARM_BUILD_FUZZER=ON); fi
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DFLEXARM_SANITIZE=ON -DFLEXARM_BUILD_BENCHMARKS=OFF "${compiler[@]}" >/dev/null
cmake --build build-sanitize -j"$(nproc)"
# Left out here, run by scripts/test.sh: flexsim_cli and exact_verifier (every verb end to end
# on the shipped configs: 218 and 104 s under the sanitizers) and the reference's agreement with
# the FE step responses (72 s). Their code paths run under the sanitizers all the same: the
# property test drives every verb with drawn configs, the CLI safety scripts every output path.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE long \
  -E '^(flexsim_cli|exact_verifier|reference: the FE step responses agree with it.*)$'
