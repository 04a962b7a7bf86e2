#!/usr/bin/env bash
# Installs what is missing, builds flexsim and the Python module, runs the default scenario
# (Morita PDS step) and plots it: out/pds_step.csv and out/pds_step.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target flexsim _flexarm
mkdir -p out
./build/apps/flexsim/flexsim run data/morita2002/pds_step.yaml -o out/pds_step.csv
/usr/bin/python3 scripts/plot_trace.py out/pds_step.csv -o out/pds_step.png --title "Morita 2002, PDS step (Fig. 2b)"
PYTHONPATH="$PWD/build/python" /usr/bin/python3 -c 'import flexarm' &&
  echo "Python: PYTHONPATH=$PWD/build/python /usr/bin/python3 -c 'import flexarm'  (docs/python.md)"
