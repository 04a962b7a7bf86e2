#!/usr/bin/env bash
# Per-step cost of `flexsim run`, two binaries side by side (before/after a change): runs
# each REPEAT times, interleaved (this machine is shared and noisy), on CONFIG for T_END
# seconds, and prints the median wall time per IDA step. The step counts must be equal
# for the comparison to mean anything; the script says so.
#   bench/step_cost.sh OLD_FLEXSIM NEW_FLEXSIM [CONFIG] [T_END] [REPEAT]
set -euo pipefail
old=$1
new=$2
config=${3:-$(dirname "$0")/../data/morita2002/pds_step.yaml}
t_end=${4:-1}
repeat=${5:-7}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A per_step steps
for ((i = 0; i < repeat; i++)); do
  for side in old new; do
    bin=$old
    [[ $side == new ]] && bin=$new
    out=$("$bin" run "$config" --set solver.t_end="$t_end" -o "$work/$side.csv")
    n=$(sed -nE 's/.*solver +([0-9]+) steps.*/\1/p' <<<"$out")
    wall=$(sed -nE 's/.*wall time +([0-9.]+) s.*/\1/p' <<<"$out")
    steps[$side]=$n
    per_step[$side]+="$(awk -v w="$wall" -v n="$n" 'BEGIN { printf "%.4f", 1e6 * w / n }') "
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
mo=$(median <<<"${per_step[old]}")
mn=$(median <<<"${per_step[new]}")
echo "config $config, t_end = $t_end s, $repeat runs each, $(nproc) cores, $(uname -m)"
echo "old: ${steps[old]} steps, median $mo us/step   (runs: ${per_step[old]})"
echo "new: ${steps[new]} steps, median $mn us/step   (runs: ${per_step[new]})"
awk -v a="$mo" -v b="$mn" 'BEGIN { printf "new/old = %.3f\n", b / a }'
[[ ${steps[old]} == "${steps[new]}" ]] || echo "note: the step counts differ, so the runs are not the same work"
