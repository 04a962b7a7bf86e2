#!/usr/bin/env bash
# flexsim modes: like compared with like, no meaningless figures with exit 0, refusals before
# the work (sizes, times, rows), messages that name the option given. Every check runs in a
# fresh temporary directory and is refused or finished in well under a second.
# Usage: modes_checks.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
root=$(realpath "$root")
pds="$root/data/morita2002/pds_step.yaml"
endo="$root/data/endo/step.yaml"
full=(--set discretization.modes=all)
cd "$work" || exit 1
# expect RC FRAGMENT NAME CMD...: the exit code, a fragment of stderr, and (with limits) fast.
expect() {
  local rc=$1 fragment=$2 name=$3
  shift 3
  timeout 20 "$@" >stdout 2>stderr
  local got=$?
  if [[ $got -ne $rc ]]; then fail "$name: exit $got, expected $rc: $(head -c 500 stderr)"; return 1; fi
  if [[ "$(cat stderr)" != *"$fragment"* ]]; then fail "$name: message lacks '$fragment': $(head -c 500 stderr)"; return 1; fi
  return 0
}
json() { /usr/bin/python3 -c "import json, sys; d = json.load(open('stdout')); $1" 2>&1; }

# --hub free on prescribed_rotation.yaml (slider locked, motor prescribed): both drives hold
# their hubs, in the FE solve and in the exact count alike; the header says so.
expect 0 "" "hub free, drives holding" "$flexsim" modes "$root/data/endo/prescribed_rotation.yaml" --hub free --exact --count 2 &&
  grep -q "slider held by its drive, motor held by its drive" stdout &&
  awk '$1 == 1 || $1 == 2 { e = $5 < 0 ? -$5 : $5; if (e > 1e-3) bad = 1 } END { exit bad }' stdout &&
  ok "--hub free with locked and prescribed drives: like with like" || fail "hub free, drives holding: $(cat stdout)"
expect 0 "" "hub free json" "$flexsim" modes "$root/data/endo/prescribed_rotation.yaml" --hub free --exact --count 2 --format json &&
  r=$(json 'assert d["held"] == ["slider", "motor"], d; assert all(abs(f / e - 1) < 1e-3 for f, e in zip(d["fe_omega"], d["omega"])), d') &&
  [[ -z "$r" ]] && ok "json: held hubs, FE against exact below 1e-3" || fail "hub free json: $r"
# Only the slider locked: the motor is free in both (exact 1895.04 rad/s, not the free arm's 0).
expect 0 "" "slider locked" "$flexsim" modes "$endo" --set slider.drive=locked --set 'controller={type: none}' \
  --hub free --exact --count 3 --format json &&
  r=$(json 'assert d["held"] == ["slider"], d; w = d["omega"]; assert abs(w[0] - 1895.0441) < 1e-3, w; assert all(0 <= f / e - 1 < 3e-4 for f, e in zip(d["fe_omega"], w)), d') &&
  [[ -z "$r" ]] && ok "slider locked, motor free: 1895.04 rad/s, FE within 3e-4" || fail "slider locked: $r"

# Round-off (K's condition grows like N^4 on Hermite elements): a mesh whose bound exceeds 1e-2
# is refused before it is built, naming discretization.elements and the largest N; a bound
# above 1e-6 is a warning; each figure carries its bound.
for n in 4700 50000 200000; do
  expect 2 "--set discretization.elements: the round-off bound" "N = $n" "$flexsim" modes "$pds" "${full[@]}" \
    --set discretization.elements=$n --count 3 &&
    grep -q "use at most N = 46[0-9][0-9] elements" stderr && [[ ! -s stdout ]] &&
    ok "N = $n refused up front: $(cut -c1-120 stderr)" || fail "N = $n: $(cat stderr)"
done
expect 2 "use at most N = 46" "modal arm, N = 5000" "$flexsim" modes "$pds" --set discretization.elements=5000 &&
  ok "a modal arm on a fine mesh too" || true
expect 2 "use at most N = 46" "model arm, N = 5000" "$flexsim" modes "$root/data/arm/morita_pds_step.yaml" \
  --set discretization.elements=5000 && ok "model arm too" || true
expect 0 "may exceed 1e-06" "N = 1000 warns" "$flexsim" modes "$pds" "${full[@]}" --set discretization.elements=1000 --count 3 &&
  grep -q "at most N = 4[0-9][0-9] elements keep it below" stderr && grep -q "round-off" stdout &&
  ok "N = 1000: a warning and the bound per figure" || fail "N = 1000: $(cat stderr stdout)"
expect 0 "" "N = 64 is quiet" "$flexsim" modes "$pds" "${full[@]}" --count 3 --format json &&
  [[ ! -s stderr ]] && r=$(json 'b = d["roundoff"]; assert len(b) == 3 and all(0 < x / w < 1e-8 for x, w in zip(b, d["omega"])), b') && [[ -z "$r" ]] &&
  ok "N = 64: no warning, roundoff in JSON" || fail "N = 64: $r $(cat stderr)"
expect 0 "" "endo timoshenko" "$flexsim" modes "$endo" "${full[@]}" --set discretization.elements=320 --count 3 &&
  [[ ! -s stderr ]] && ok "endo (N^2) at N = 320: no warning" || fail "endo N = 320: $(cat stderr)"
expect 0 "" "rigid" "$flexsim" modes "$endo" "${full[@]}" --hub free --count 2 && grep -qE "^ +1 .* rigid$" stdout &&
  ok "a rigid motion is not a round-off failure" || fail "rigid: $(cat stdout stderr)"

# Sizes before the work: the dense solver's memory and time, Lanczos for many modes, --exact.
expect 2 "--method dense: the arm has 11999 free coordinates" "dense N = 3000" "$flexsim" modes "$pds" "${full[@]}" \
  --set discretization.elements=3000 --method dense && grep -q "use --method lanczos" stderr &&
  ok "dense at N = 3000 refused (memory)" || fail "dense N = 3000: $(cat stderr)"
expect 2 "(at most 120 s)" "dense just above the time limit" "$flexsim" modes "$pds" "${full[@]}" \
  --set discretization.elements=679 --method dense && ok "dense at 2715 free coordinates refused (time)" || true
expect 2 "--count 2000: that many modes" "count for dense" "$flexsim" modes "$pds" "${full[@]}" \
  --set discretization.elements=1000 --count 2000 && grep -q "ask for at most 1319 modes" stderr &&
  ok "--count that needs the dense solver refused" || fail "count 2000: $(cat stderr)"
expect 2 "--count 251 --exact" "exact count" "$flexsim" modes "$pds" "${full[@]}" --exact --count 251 &&
  ok "--exact beyond 250 roots refused" || true
expect 0 "" "exact count 100" "$flexsim" modes "$pds" "${full[@]}" --exact --count 100 &&
  ok "--exact --count 100 on the 64-element arm" || true

# --shapes: rows bounded by output.max_rows up front, nothing written; messages name --shapes.
expect 2 "--count 100000 --stations 100000: the shapes file would have 25500000 rows" "shapes rows" \
  "$flexsim" modes "$pds" "${full[@]}" --count 100000 --stations 100000 --shapes big.csv &&
  grep -q "output.max_rows = 10000000" stderr && [[ -z "$(ls -A | grep -v '^std')" ]] &&
  ok "shapes rows refused up front, nothing written" || fail "shapes rows: $(cat stderr; ls -A)"
small=(--set output.max_rows=100 --set solver.t_end=0.05)
expect 2 "the shapes file would have 102 rows" "shapes max_rows" "$flexsim" modes "$pds" --count 3 --stations 34 \
  --shapes s.csv "${small[@]}" && [[ ! -e s.csv ]] && expect 0 "" "shapes within max_rows" "$flexsim" modes "$pds" \
  --count 3 --stations 33 --shapes s.csv "${small[@]}" && [[ $(wc -l <s.csv) -eq 100 ]] &&
  ok "shapes: 102 rows refused, 99 written under output.max_rows = 100" || fail "shapes max_rows"
cp "$pds" cfg.yaml
expect 2 "writing the mode shapes there would destroy it: choose another name" "shapes onto config" \
  "$flexsim" modes cfg.yaml --shapes cfg.yaml && cmp -s cfg.yaml "$pds" && [[ "$(cat stderr)" != *"trace"* ]] &&
  ok "--shapes onto the config: names --shapes, not the trace or -o" || true
mkdir d
expect 2 "name a file for the mode shapes" "shapes directory" "$flexsim" modes "$pds" --shapes d &&
  ok "--shapes a directory" || true

# Options that would be ignored, and fewer modes than asked.
expect 2 "--stations requires --shapes" "stations alone" "$flexsim" modes "$pds" --stations 10 &&
  ok "--stations without --shapes refused" || true
expect 0 "" "count beyond the basis" "$flexsim" modes "$pds" --count 100000 &&
  grep -q "16 modes, not the 100000 asked for by --count: the modal arm has no more" stdout &&
  ok "a modal arm's 16 modes, said so" || fail "count beyond the basis: $(head -3 stdout)"
expect 0 "" "count json" "$flexsim" modes "$pds" --count 100000 --format json &&
  r=$(json 'assert d["requested"] == 100000 and d["available"] == 16 and len(d["omega"]) == 16, d') && [[ -z "$r" ]] &&
  ok "json: requested and available" || fail "count json: $r"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
