#!/usr/bin/env bash
# What a sampled law costs: Morita's PDS step (data/morita2002/pds_step.yaml, 5 s, 5001 rows)
# continuous and sampled at 1 kHz on the exact path, and through a torque limit that the step
# saturates (continuous: IDA; sampled: exact), run REPEAT times interleaved (this machine is
# shared and noisy), medians; then the cost per sample against the run's length (1 kHz over
# 5, 20 and 80 s), and the example's PID, continuous on IDA and sampled at 1 kHz.
#   bench/sampled_runs.sh [FLEXSIM] [REPEAT] [EXAMPLE]
set -euo pipefail
here=$(dirname "$0")
flexsim=${1:-$here/../build/apps/flexsim/flexsim}
repeat=${2:-5}
example=$(realpath "${3:-$here/../build/examples/custom_controller}")
config=$here/../data/morita2002/pds_step.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wall() { "$flexsim" run "$config" "$@" -o "$work/t.csv" --format json | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["wall_seconds"])'; }
median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
declare -A times
sampled="--set controller.sample_period=1e-3"
limit="--set actuators.hub_torque.limit=4"
cases=("continuous" "sampled" "continuous_limit" "sampled_limit")
for ((i = 0; i < repeat; i++)); do
  times[continuous]+="$(wall)"$'\n'
  times[sampled]+="$(wall $sampled)"$'\n'
  times[continuous_limit]+="$(wall $limit)"$'\n'
  times[sampled_limit]+="$(wall $sampled $limit)"$'\n'
done
declare -A m
for c in "${cases[@]}"; do m[$c]=$(median <<<"${times[$c]}"); done
echo "Morita PDS step, 5 s, 5001 rows; $repeat runs each, medians; $(nproc) cores, $(uname -m)"
printf '  continuous (exact) %.4f s; sampled at 1 kHz (exact, 5000 samples) %.4f s: ratio %s (goal <= 3)\n' \
  "${m[continuous]}" "${m[sampled]}" "$(ratio "${m[sampled]}" "${m[continuous]}")"
printf '  |tau| <= 4 N m: continuous (IDA) %.4f s; sampled at 1 kHz (exact) %.4f s: ratio %s\n' \
  "${m[continuous_limit]}" "${m[sampled_limit]}" "$(ratio "${m[sampled_limit]}" "${m[continuous_limit]}")"
echo "Cost per sample at 1 kHz (exact), (wall - the continuous run's wall) / samples:"
for t_end in 5 20 80; do
  c="" s=""
  for ((i = 0; i < repeat; i++)); do
    c+="$(wall --set solver.t_end=$t_end --set output.interval=0.01)"$'\n'
    s+="$(wall --set solver.t_end=$t_end --set output.interval=0.01 $sampled)"$'\n'
  done
  c=$(median <<<"$c")
  s=$(median <<<"$s")
  awk -v t="$t_end" -v c="$c" -v s="$s" 'BEGIN { printf "  t_end %3d s: %6d samples, continuous %.4f s, sampled %.4f s: %.2f us per sample\n", t, t * 1000, c, s, (s - c) / (t * 1000) * 1e6 }'
done
if [[ -x $example ]]; then
  echo "The example's PID (examples/custom_controller.cpp), 2 s:"
  (cd "$work" && "$example" example.csv | sed 's/^/  /')
fi
