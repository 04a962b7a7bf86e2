#!/usr/bin/env bash
# Side by side with Exudyn on data/endo/prescribed_rotation.yaml (optional, not in CI; needs
# PyPI). Makes a virtual environment with Exudyn 1.13.6 under bench/peers/.venv, then runs the
# Exudyn model (exudyn_prescribed_rotation.py) and flexsim at each element count and prints
# one line per run: tool, N, wall time, contact force at t_end.
#
#   bench/peers/run_exudyn.sh [t_end] [N ...]      (defaults: 5 s; N = 8 16 32 64 128)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flexsim="${FLEXSIM:-$root/build/apps/flexsim/flexsim}"
t_end="${1:-5}"
shift || true
counts=("$@")
[[ ${#counts[@]} -gt 0 ]] || counts=(8 16 32 64 128)
venv="$here/.venv"
if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q exudyn==1.13.6
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for n in "${counts[@]}"; do
  rtol=1e-7
  [[ $n -ge 128 ]] && rtol=1e-6  # bench/peers/README.md: Newton stalls at round-off otherwise
  "$venv/bin/python" -W ignore "$here/exudyn_prescribed_rotation.py" --elements "$n" --dt 1e-4 --t-end "$t_end" --newton-rtol "$rtol"
  for modes in all 16; do
    [[ $modes == 16 && $n -lt 16 ]] && continue
    start=$(date +%s.%N)
    "$flexsim" run "$root/data/endo/prescribed_rotation.yaml" --set solver.t_end="$t_end" \
      --set discretization.elements="$n" --set discretization.modes="$modes" -q -o "$out/f.csv"
    end=$(date +%s.%N)
    printf '{"tool": "flexsim", "elements": %d, "modes": "%s", "wall_s": %.4f, "force_end": %s}\n' "$n" "$modes" \
      "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "$(tail -1 "$out/f.csv" | cut -d, -f10)"
  done
done
