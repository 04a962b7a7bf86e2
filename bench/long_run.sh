#!/usr/bin/env bash
# Long runs of the Morita PDS step: wall time and peak memory against the simulated time
# (the trace is streamed, so memory must not grow with the number of rows), with the
# constraint residual and the Lyapunov function from each run's summary.
#   bench/long_run.sh [FLEXSIM] [T ...]     (default: build/apps/flexsim/flexsim, T = 10 100 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
flexsim=${1:-build/apps/flexsim/flexsim}
shift || true
times=("${@:-10 100 1000}")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf "%10s %10s %12s %14s %16s %22s\n" "t_end [s]" "rows" "wall [s]" "peak RSS [MB]" "peak |Gq|/L" "largest rise of V [J]"
for T in ${times[@]}; do
  /usr/bin/time -f "%e %M" -o "$out/time" "$flexsim" run data/morita2002/pds_step.yaml --set solver.t_end="$T" \
    --set solver.max_steps=100000000 -o "$out/trace.csv" >"$out/summary"
  read -r wall rss <"$out/time"
  rows=$(($(wc -l <"$out/trace.csv") - 1))
  residual=$(sed -n 's/.*peak |G q|\/L = \([^,]*\),.*/\1/p' "$out/summary")
  rise=$(sed -n 's/.*running minimum \([^ ]*\) J.*/\1/p' "$out/summary")
  printf "%10s %10s %12s %14s %16s %22s\n" "$T" "$rows" "$wall" "$(awk -v k="$rss" 'BEGIN { printf "%.1f", k / 1024 }')" \
    "$residual" "$rise"
done
