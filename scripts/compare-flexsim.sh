#!/usr/bin/env bash
# Before/after check for refactorings: runs two flexsim binaries on the same inputs and
# compares their outputs byte for byte (traces of the shipped configs over 0.5 s,
# `equilibrium` in both formats, `validate` and `run` messages and exit codes for every
# shipped and bad config). Usage: compare-flexsim.sh OLD_FLEXSIM NEW_FLEXSIM [ROOT]
set -uo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
root=$(realpath "${3:-$(dirname "$0")/..}")  # absolute: the checks run in folders of their own
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
same=0
differ=0
check() {  # check LABEL CMD...: runs CMD with $BIN set to each binary, in its own folder
  local label=$1
  shift
  for side in old new; do
    mkdir -p "$work/$side"
    local bin=$old extra=""
    [[ $side == new ]] && bin=$new && extra=${NEW_RUN_ARGS:-}
    (cd "$work/$side" && rm -f ./*.csv && BIN=$bin EXTRA=$extra bash -c "$*" >stdout 2>stderr; echo "rc=$?" >>stdout
     for f in ./*.csv; do [[ -e $f ]] && cat "$f"; done >files)
  done
  local d=""
  for part in stdout stderr files; do
    # Wall times and the binary's own path are not part of the contract.
    sed -E 's/wall time +[0-9.]+ s/wall time/; s/\b[0-9.]+ s wall\b/wall/' "$work/old/$part" >"$work/a"
    sed -E 's/wall time +[0-9.]+ s/wall time/; s/\b[0-9.]+ s wall\b/wall/' "$work/new/$part" >"$work/b"
    cmp -s "$work/a" "$work/b" || d="$d $part"
  done
  if [[ -z $d ]]; then same=$((same + 1)); else differ=$((differ + 1)); echo "DIFFERS ($d ): $label"; diff "$work/a" "$work/b" | head -6; fi
}
for cfg in "$root"/data/*/*.yaml; do
  [[ $cfg == */sweeps/* ]] && continue  # sweep files (flexsim sweep), not configs
  check "run $cfg (0.5 s)" '"$BIN" run '"$cfg"' $EXTRA --set solver.t_end=0.5 -q -o trace.csv'
  check "equilibrium $cfg" '"$BIN" equilibrium '"$cfg"
  check "equilibrium --format json $cfg" '"$BIN" equilibrium '"$cfg"' --format json'
  check "equilibrium gauge at 0.4 $cfg" '"$BIN" equilibrium '"$cfg"' --set sensors.gauge_position=0.4 --set sensors.root_moment=strain_gauge --format json'
  check "validate $cfg" '"$BIN" validate '"$cfg"
done
for cfg in "$root"/tests/config/bad/*.yaml; do
  check "validate $cfg" '"$BIN" validate '"$cfg"
  check "run $cfg" '"$BIN" run '"$cfg"' -o trace.csv'
done
check "run --set typo" '"$BIN" run '"$root"'/data/morita2002/pds_step.yaml --set solver.rtoll=1e-3'
check "gauge run" '"$BIN" run '"$root"'/data/morita2002/pds_step.yaml --set solver.t_end=0.2 --set sensors.root_moment=strain_gauge --set sensors.gauge_position=0.1 $EXTRA -q -o g.csv'
check "linear torsion run" '"$BIN" run '"$root"'/data/morita2002/pd_step.yaml --set solver.t_end=0.2 --set discretization.torsion_element=linear $EXTRA -q -o l.csv'
echo "$same same, $differ differ"
[[ $differ -eq 0 ]]
