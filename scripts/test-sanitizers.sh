#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer and runs the tests but the
# minute-long ones (label `long`: the same code paths as the quick tests, on bigger models)
# and three end-to-end numerics checks (below).
set -euo pipefail
cd "$(dirname "$0")/.."
# Benchmarks are left out: their code is measurement, not the library, and Google Benchmark is
# not built with the sanitizers. So is the Python module: an instrumented extension does not
# load into Debian's python3 (its code paths are the verbs', which run here through flexsim).
# And the MPI engine: Open MPI's own allocations would be LeakSanitizer's reports.
# -O1 with line tables only: the sanitizers' advice, every report's file and line kept, and a
# fraction of -O2 -g's build time. With clang (install-deps.sh --fuzz), the config-loader fuzzer
# is built in the same tree (FLEXARM_BUILD_FUZZER: libFuzzer's coverage confined to
# flexarm::config), and scripts/fuzz.sh reuses it instead of building a third tree; without
# clang, the default compiler and no fuzzer. Measured on 2 cores: clang builds this tree, fuzzer
# included, in 10.5 minutes; gcc took 10.9 and a separate fuzzer tree 3 more.
compiler=${CXX:-$(command -v clang++ || true)}
fuzzer=OFF
[[ -n $compiler && $("$compiler" --version) == *clang* ]] && fuzzer=ON
CXX=${compiler:-c++} cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DFLEXARM_SANITIZE=ON -DFLEXARM_BUILD_FUZZER=$fuzzer -DFLEXARM_BUILD_BENCHMARKS=OFF -DFLEXARM_PYTHON=OFF -DFLEXARM_MPI=OFF >/dev/null
cmake --build build-sanitize -j"$(nproc)"
# Left out here, run by scripts/test.sh: flexsim_cli and exact_verifier (every verb end to end
# on the shipped configs: 218 and 104 s under the sanitizers) and the reference's agreement with
# the FE step responses (72 s). Their code paths run under the sanitizers all the same: the
# property test drives every verb with drawn configs, the CLI safety scripts every output path.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE long \
  -E '^(flexsim_cli|exact_verifier|reference: the FE step responses agree with it.*)$'
