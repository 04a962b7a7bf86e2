#!/usr/bin/env bash
# Configs are read strictly and every run is refused before the work, never after: the build
# and run estimates from the config alone, the notes every verb says before it starts, and
# --set attribution. Usage: refuse_early.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
cd "$work" || exit 1
now() { date +%s%N; }

# N = 10^6 for every model and every verb that builds one: refused from the config alone, in
# under 100 MB of address space and (generously, for a loaded machine) 2 s, nothing written.
# It was "out of memory ... please report" after 6-8 s under 4 GB, or a refusal after 17 s and
# 3.5 GB. AddressSanitizer cannot start in a limited address space: there the case is skipped.
if [[ -n "${ASAN_OPTIONS:-}" ]]; then
  echo "skip ulimit -v: AddressSanitizer cannot run in a limited address space"
else
  for cfg in morita2002/pds_step endo/step arm/morita_pds_step; do
    for verb in validate run equilibrium modes spectrum reference; do
      rm -rf out && mkdir out
      start=$(now)
      (cd out && ulimit -v 100000 && exec "$flexsim" $verb "$root/data/$cfg.yaml" --set discretization.elements=1000000 \
        --set discretization.modes=all) >stdout 2>stderr
      rc=$?
      ms=$((($(now) - start) / 1000000))
      msg=$(cat stderr)
      if [[ $rc -eq 2 && "$msg" =~ "--set discretization.elements: building the model ("[0-9]+" FE coordinates) needs about" &&
            "$msg" == *"of memory, more than this machine allows"* && $ms -lt 2000 && -z "$(ls -A out)" ]]; then
        ok "$cfg $verb N = 1e6: refused in $ms ms under 100 MB"
      else
        fail "$cfg $verb N = 1e6: exit $rc after $ms ms: $(head -c 300 stderr)"
      fi
    done
  done
fi
# On any machine, the run itself (exact: 6.7 PB) is refused before the build.
start=$(now)
"$flexsim" validate "$root/data/morita2002/pds_step.yaml" --set discretization.elements=1000000 \
  --set discretization.modes=all >stdout 2>stderr
rc=$?
ms=$((($(now) - start) / 1000000))
[[ $rc -eq 2 && "$(cat stderr)" == *"the run (exact, 8000002 states) needs about"* ]] &&
  ok "validate N = 1e6: the run refused in $ms ms" || fail "validate N = 1e6: exit $rc: $(head -c 300 stderr)"

# spectrum's dense closed loop (at most 120 s of eigen-decomposition) is refused before the build too.
start=$(now)
"$flexsim" spectrum "$root/data/endo/step.yaml" --set discretization.elements=1000000 --set discretization.modes=all \
  >stdout 2>stderr
rc=$?
ms=$((($(now) - start) / 1000000))
[[ $rc -eq 2 && ( "$(cat stderr)" == *"the closed loop has about 4000004 states"* ||
                  "$(cat stderr)" == *"of memory, more than this machine allows"* ) && $ms -lt 2000 ]] &&
  ok "spectrum N = 1e6: refused in $ms ms" || fail "spectrum N = 1e6: exit $rc after $ms ms: $(head -c 300 stderr)"
# ... and one that fits in memory but whose eigen-decomposition would take an hour (N = 700 full
# FE, 5602 states) the same way, saying how long.
start=$(now)
"$flexsim" spectrum "$root/data/morita2002/pds_step.yaml" --set discretization.elements=700 \
  --set discretization.modes=all >stdout 2>stderr
rc=$?
ms=$((($(now) - start) / 1000000))
[[ $rc -eq 2 && "$(cat stderr)" == *"5602 states; spectrum solves it densely, which would take about"* && $ms -lt 2000 ]] &&
  ok "spectrum N = 700: refused in $ms ms" || fail "spectrum N = 700: exit $rc after $ms ms: $(head -c 300 stderr)"

# A long set-up is said before it starts (exact propagation's at N = 400: about 3 min); the
# run is killed once the note is out.
(timeout -s KILL 2 "$flexsim" run "$root/data/morita2002/pds_step.yaml" -q -o slow.csv \
  --set discretization.elements=400 --set discretization.modes=all 2>stderr; true) 2>/dev/null
grep -q "note: exact propagation's set-up (3202 states) is expected to take about 3 min before the first row" stderr &&
  ok "a long exact set-up is announced: $(head -1 stderr)" || fail "set-up note: $(head -c 300 stderr)"
"$flexsim" validate "$root/data/morita2002/pds_step.yaml" --set discretization.elements=400 \
  --set discretization.modes=all >stdout 2>stderr &&
  grep -q "set-up: building the model under a second, exact propagation's set-up about 3 min" stdout &&
  ok "validate prints the set-up estimates" || fail "validate set-up: $(cat stdout stderr)"
# The field output counts in validate's figures.
"$flexsim" validate "$root/data/endo/step.yaml" >stdout 2>stderr &&
  grep -q "field: 10521 rows" stdout && ok "validate counts the field rows" || fail "validate field: $(cat stdout)"

# A torque pulse after t_end does not act: every verb says so, and runs.
for args in "run -q -o p.csv" validate spectrum; do
  "$flexsim" $args "$root/data/morita2002/pds_disturbance.yaml" --set solver.t_end=0.05 >stdout 2>stderr
  rc=$?
  [[ $rc -eq 0 && "$(cat stderr)" == *"disturbance.torque_pulses[0].start: starts at t = 1 s, at or after solver.t_end = 0.05 s: it does not act in this run"* ]] &&
    ok "${args%% *}: a pulse after t_end is noted" || fail "${args%% *} pulse note: exit $rc: $(head -c 300 stderr)"
done

# A typo in a section that a --set creates is the --set's, not the file's.
"$flexsim" validate "$root/data/arm/morita_pds_step.yaml" --set output.feild.stations=3 2>stderr
[[ $? -eq 2 && "$(cat stderr)" == *"--set output.feild.stations: output.feild: unknown key (did you mean 'field'?)"* ]] &&
  ok "--set typo in a new section: $(cat stderr)" || fail "--set new section: $(cat stderr)"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
