#!/usr/bin/env bash
# What a contact that opens costs: Morita's PDS step (data/morita2002/pds_step.yaml) with the
# contact bilateral and unilateral, on each method, run REPEAT times interleaved (this machine
# is shared and noisy); prints the median wall time of each and their ratio. Then the cost per
# switch against the number of rows: the approach (data/morita2002/pds_approach.yaml, 48
# impacts) at two output intervals, less the same runs without switches.
#   bench/contact_runs.sh [FLEXSIM] [REPEAT]
set -euo pipefail
here=$(dirname "$0")
flexsim=${1:-$here/../build/apps/flexsim/flexsim}
repeat=${2:-5}
data=$here/../data/morita2002
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wall() {  # wall CONFIG SETS...: the run's wall_seconds and its number of switches
  "$flexsim" run "$@" -o "$work/t.csv" --format json |
    /usr/bin/python3 -c 'import json, sys; j = json.load(sys.stdin); c = j["contact"]; print(j["wall_seconds"], c.get("impacts", 0) + c.get("releases", 0) + c.get("closes", 0))'
}
median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
declare -A times switches
cases=("exact bilateral" "exact unilateral" "ida bilateral" "ida unilateral")
for ((i = 0; i < repeat; i++)); do
  for c in "${cases[@]}"; do
    read -r method type <<<"$c"
    read -r w n < <(wall "$data/pds_step.yaml" --set solver.method="$method" --set contact.type="$type")
    times[$c]+="$w"$'\n'
    switches[$method]=$n
  done
done
echo "Morita PDS step, 5 s, 5001 rows; $repeat runs each, medians; $(nproc) cores, $(uname -m)"
for method in exact ida; do
  b=$(median <<<"${times[$method bilateral]}")
  u=$(median <<<"${times[$method unilateral]}")
  printf '  %-5s bilateral %.4f s, unilateral %.4f s (%s switches): ratio %.2f\n' "$method" "$b" "$u" \
    "${switches[$method]}" "$(awk -v a="$u" -v b="$b" 'BEGIN { print a / b }')"
done
echo "Cost per switch (exact), the approach to t = 1.5 s: unilateral less bilateral, per switch"
for interval in 1e-3 1e-4; do
  u="" b=""
  for ((i = 0; i < repeat; i++)); do
    read -r w n < <(wall "$data/pds_approach.yaml" --set solver.t_end=1.5 --set output.interval=$interval)
    u+="$w"$'\n'
    read -r w0 _ < <(wall "$data/pds_step.yaml" --set solver.t_end=1.5 --set output.interval=$interval)
    b+="$w0"$'\n'
  done
  mu=$(median <<<"$u")
  mb=$(median <<<"$b")
  printf '  output.interval %s (%s rows): %.4f s with %s switches, %.4f s without: %.2f ms per switch\n' "$interval" \
    "$(awk -v i="$interval" 'BEGIN { printf "%d", 1.5 / i + 1 }')" "$mu" "$n" "$mb" \
    "$(awk -v a="$mu" -v b="$mb" -v n="$n" 'BEGIN { print 1e3 * (a - b) / n }')"
done
