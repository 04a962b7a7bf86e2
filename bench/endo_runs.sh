#!/usr/bin/env bash
# Wall time, peak memory and method of every shipped Endo run at its defaults (the issue's
# target: data/endo/step.yaml in at most 1 s on a 2-core machine).
#   bench/endo_runs.sh [FLEXSIM] [REPEATS]     (default: build/apps/flexsim/flexsim, 3; best of REPEATS)
set -euo pipefail
cd "$(dirname "$0")/.."
flexsim=${1:-build/apps/flexsim/flexsim}
repeats=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf "%-36s %8s %10s %14s %10s %s\n" "config" "rows" "wall [s]" "peak RSS [MB]" "method" "solver"
for cfg in data/endo/*.yaml; do
  best=""
  for _ in $(seq "$repeats"); do
    /usr/bin/time -f "%e %M" -o "$out/time" "$flexsim" run "$cfg" -o "$out/trace.csv" >"$out/summary"
    read -r wall rss <"$out/time"
    if [[ -z "$best" ]] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$wall best_rss=$rss; fi
  done
  rows=$(($(wc -l <"$out/trace.csv") - 1))
  method=$(sed -n 's/^  method *\([a-z]*\).*/\1/p' "$out/summary")
  solver=$(sed -n 's/^  solver *//p' "$out/summary")
  printf "%-36s %8s %10s %14s %10s %s\n" "$cfg" "$rows" "$best" "$(awk -v k="$best_rss" 'BEGIN { printf "%.1f", k / 1024 }')" \
    "$method" "$solver"
done
