#!/usr/bin/env bash
# The run summary and the messages of a run that ends at the numerics' limits: the linear
# model's range, readable numbers, the JSON summary, unproven gains, the start that IDA or the
# consistent initialisation cannot make, the equilibrium of a locked hub.
# Usage: summary_checks.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
cd "$work" || exit 1
rotation="$root/data/arm/morita_prescribed_rotation.yaml"
small=(--set discretization.elements=8 --set discretization.modes=all)
# json FILE EXPR: evaluates a Python expression of the parsed object j (strict: NaN and
# Infinity are not JSON), exit 0 when it is true.
json() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
def bad(token): raise ValueError("not JSON: " + token)
j = json.load(open(sys.argv[1], encoding="utf-8"), parse_constant=bad)
sys.exit(0 if eval("(" + sys.argv[2] + ")") else 1)
PY
}
# The CSV's last row's value of a column.
last() {
  /usr/bin/python3 -c 'import csv, sys; r = list(csv.DictReader(open(sys.argv[1]))); print(r[-1][sys.argv[2]])' "$1" "$2"
}

# ---------------------------------------------------------------- 1. the linear range
# θ prescribed to 1 rad: |w_tip| ≈ L θ on the 0.85 m arm. Exit 0 (the linear model's answer),
# but said: LEFT in the text, a warning on stderr, within = false in the JSON.
hold=(--set "motor.motion={type: table, times: [0, 0.1], values: [1, 1]}" --set solver.t_end=0.02)
"$flexsim" run "$rotation" -o hold.csv "${hold[@]}" >stdout 2>stderr
rc=$?
if [[ $rc -eq 0 ]] && grep -q "linear range      LEFT: past the limit of 0.2 rad" stdout &&
  grep -q "^ *|theta| up to 1 rad, past the limit from t = 0 s$" stdout &&
  grep -q "warning: the run left the linear model's range (limit 0.2 rad): |theta| up to 1 rad, past the limit from t = 0 s;" stderr; then
  ok "theta held at 1 rad: exit 0, the summary and stderr say the run left the linear range"
else
  fail "theta held at 1 rad: exit $rc: $(cat stdout stderr)"
fi
"$flexsim" run "$rotation" -o hold.csv "${hold[@]}" --format json >hold.json 2>stderr
json hold.json 'not j["linear_range"]["within"] and j["linear_range"]["limit"] == 0.2
  and abs(j["linear_range"]["measures"]["hub_rotation"]["peak"] - 1) < 1e-9
  and j["linear_range"]["measures"]["hub_rotation"]["exceeded"]
  and j["linear_range"]["measures"]["hub_rotation"]["exceeded_from"] == 0
  and j["linear_range"]["measures"]["tip_deflection"]["peak"] > 0.9
  and set(j["linear_range"]["measures"]) == {"hub_rotation", "tip_deflection", "tip_slope", "tip_twist"}' &&
  grep -q "warning: the run left" stderr && ok "theta held at 1 rad, JSON: within false, peaks 1 rad and w_tip/L > 0.9" ||
  fail "theta held at 1 rad, JSON: $(cat hold.json stderr)"
# The shipped scenario stays inside, without a warning; Morita's preset is measured on its
# tip slope too, although its trace has no rotation_tip column.
"$flexsim" run "$pds" -o pds.csv --set solver.t_end=0.5 --format json >pds.json 2>stderr
json pds.json 'j["linear_range"]["within"] and 0.09 < j["linear_range"]["measures"]["hub_rotation"]["peak"] < 0.11
  and 0.1 < j["linear_range"]["measures"]["tip_slope"]["peak"] < 0.2
  and j["linear_range"]["measures"]["tip_slope"]["column"] == "rotation_tip"' && [[ ! -s stderr ]] &&
  ! head -1 pds.csv | grep -q rotation_tip && ok "the PDS step stays in the linear range, no warning" ||
  fail "PDS step range: $(cat pds.json stderr)"
"$flexsim" run "$pds" -o pds.csv --set solver.t_end=0.5 >stdout 2>&1
grep -q "linear range      within: peak |theta| 0.09[0-9]* rad, |w_tip|/L 0.0[0-9]*, |rotation_tip| 0.1[0-9]* rad" stdout && ok "text: 'linear range within'" ||
  fail "text range line: $(cat stdout)"

# ---------------------------------------------------------------- 2. the JSON summary
json pds.json 'j["method"] == "exact" and j["solver"] is None and j["desired_force"] == 2
  and j["controller"] == "PDS" and j["gains_proven"] and j["lyapunov_watched"] and j["spectral_abscissa"] is None
  and j["rows"] == 501 and j["t_end"] == 0.5 and j["trace"] == "pds.csv" and j["overflowed"] == []
  and j["field"] is None and isinstance(j["settled"], bool) and "phi_tip" in j["peaks"]' &&
  json pds.json "j['final_force'] == float('$(last pds.csv contact_force)')" &&
  ok "JSON summary of the PDS step: keys, values, final_force = the trace's last contact_force" ||
  fail "JSON summary: $(cat pds.json)"
"$flexsim" run "$pds" -o ida.csv --set solver.t_end=0.05 --set solver.method=ida --format json >ida.json 2>stderr
json ida.json 'j["method"] == "ida" and j["solver"]["steps"] > 0 and j["solver"]["residual_evaluations"] > 0' &&
  ok "JSON under IDA has the solver's counters" || fail "JSON under IDA: $(cat ida.json stderr)"
# No control: no target, so the target's figures are null (never NaN).
"$flexsim" run "$rotation" -o free.csv --set solver.t_end=0.02 "${small[@]}" --format json >free.json 2>stderr
json free.json 'j["desired_force"] is None and j["overshoot"] is None and j["settled"] is None
  and j["settling_time"] is None and j["force_error"] is None and j["controller"] == "none"
  and j["linear_range"]["within"] and j["peak_lyapunov_increase"] is None' &&
  ok "JSON of a run without control: null where undefined" || fail "JSON without control: $(cat free.json stderr)"
# A path that is not UTF-8 is still valid JSON (U+FFFD for the bad byte).
cp "$pds" $'bad\xff.yaml'
"$flexsim" run $'bad\xff.yaml' -o bad.csv --set solver.t_end=0.01 --format json >bad.json 2>stderr
json bad.json 'j["config"] == "bad\ufffd.yaml"' && ok "a non-UTF-8 config path: valid JSON" ||
  fail "non-UTF-8 path: $(od -c bad.json | head -3) $(cat stderr)"
"$flexsim" run "$pds" -o q.csv -q --format json --set solver.t_end=0.01 >stdout 2>stderr
[[ $? -eq 2 && ! -e q.csv ]] && ok "-q with --format json: refused" || fail "-q --format json: $(cat stderr)"

# ---------------------------------------------------------------- 3. readable numbers
# A force of 1e11 N (the linear loop scales; the inputs are bounded at 1e12) and one of 1e-30 N: %g
# forms, not 12 digits or 0.000000.
for f in 1e+11 1e-30; do
  "$flexsim" run "$pds" -o big.csv --set solver.t_end=0.01 --set contact.desired_force=$f >stdout 2>stderr
  if [[ $? -eq 0 ]] && grep -q "desired $f N" stdout && ! grep -qE '[0-9]{12}|0\.000000' stdout; then
    ok "desired_force $f: the summary reads '$(grep -o 'desired [^ ]* N' stdout)'"
  else
    fail "desired_force $f: $(cat stdout stderr)"
  fi
done
# The rotary inertia of 1e300: whatever becomes of the run, no number of 300 digits.
"$flexsim" run "$root/data/arm/endo_step.yaml" -o ri.csv --set arm.rotary_inertia_per_length=1e300 \
  --set solver.t_end=0.01 >stdout 2>stderr
rc=$?
! grep -qE '[0-9]{20}' stdout stderr && ok "rotary_inertia_per_length=1e300 (exit $rc): no 20-digit number printed" ||
  fail "rotary inertia 1e300: $(head -c 600 stdout stderr)"

# ---------------------------------------------------------------- 4. unproven gains
# K_d = −10: V is no Lyapunov function, the loop is unstable (+45.5 1/s). Not an integration
# failure under either method: the run is traced, and the summary says unstable.
unproven=(--set controller.allow_unproven_gains=true --set controller.kd=-10 --set solver.t_end=0.05)
for method in exact ida; do
  "$flexsim" run "$pds" -o un.csv "${unproven[@]}" --set solver.method=$method >stdout 2>stderr
  rc=$?
  if [[ $rc -eq 0 ]] && grep -q "closed loop       UNSTABLE: spectral abscissa +45" stdout &&
    grep -q "not watched" stdout && [[ $(wc -l <un.csv) -eq 52 ]] && ! grep -q "max_order" stdout stderr; then
    ok "K_d = -10 under $method: exit 0, the 51 rows traced, 'UNSTABLE: spectral abscissa +45.5'"
  else
    fail "K_d = -10 under $method: exit $rc: $(cat stdout stderr)"
  fi
done
"$flexsim" run "$pds" -o un.csv "${unproven[@]}" --format json >un.json 2>/dev/null
json un.json 'not j["gains_proven"] and not j["lyapunov_watched"] and j["spectral_abscissa"] > 45
  and j["peak_lyapunov_increase"] > 0' && ok "K_d = -10, JSON: gains_proven false, spectral_abscissa > 45" ||
  fail "K_d = -10, JSON: $(cat un.json)"
# Run long enough, e^(45.5 t) leaves double precision: exit 3, saying why, no IDA advice.
"$flexsim" run "$pds" -o long.csv --set controller.allow_unproven_gains=true --set controller.kd=-10 \
  --set solver.t_end=20 -q >stdout 2>stderr
rc=$?
[[ $rc -eq 3 ]] && grep -q "the closed loop is unstable: its spectral abscissa is +45" stderr &&
  ! grep -q "max_order" stderr && [[ -s long.partial.csv ]] &&
  ok "K_d = -10 to t = 20 s: exit 3 when it overflows, the instability named" || fail "K_d = -10 long: exit $rc $(cat stderr)"

# Under exact propagation there is no step to shorten: a rise of V (here an output filter of
# 1e8 rad/s, too stiff for the propagator) never gets IDA's advice, whatever becomes of the run.
"$flexsim" run "$pds" -o bw.csv -q --set sensors.force_filter_bandwidth=1e8 --set solver.t_end=0.2 2>stderr
rc=$?
if grep -q "lyapunov rose" stderr; then
  [[ $rc -eq 3 ]] && grep -q "more than round-off explains .*: the exact propagation lost accuracy" stderr &&
    ! grep -q "max_order\|rtol" stderr && ok "V rising under exact: no IDA advice" || fail "V rising under exact: $(cat stderr)"
else
  ok "force_filter_bandwidth=1e8 under exact: exit $rc, V did not rise"
fi

# ---------------------------------------------------------------- 5. starts that cannot be made
# Refused up front (exit 2) they must name their key; what reaches the solver (exit 3) must be
# told as it is: no controller hint without a nonlinear controller, no raw IDA tstop message.
start_case() {  # NAME KEY FRAGMENT-IF-EXIT-3 ARGS...
  local name=$1 key=$2 fragment=$3
  shift 3
  "$flexsim" run "$@" -o st.csv -q >stdout 2>stderr
  local rc=$?
  if [[ ($rc -eq 3 && "$(cat stderr)" == *"$fragment"*) || ($rc -eq 2 && "$(cat stderr)" == *"$key"*) ]] &&
    ! grep -q "controller continuous\|tstop\|behind current t" stderr; then
    ok "$name: exit $rc, $(head -1 stderr | cut -c1-160)"
  else
    fail "$name: exit $rc: $(cat stderr)"
  fi
}
start_case "a table motion whose first interval is 1e-300 s" motor.motion "the prescribed motion table of 2 points" \
  "$rotation" "${small[@]}" --set solver.t_end=0.01 \
  --set "motor.motion={type: table, times: [0, 1e-300], values: [0, 0.01]}"
start_case "a table motion to 1e300 rad" motor.motion "IDA cannot take a first step: the rates it starts from are too large" \
  "$rotation" "${small[@]}" --set solver.t_end=0.01 --set "motor.motion={type: table, times: [0, 0.1], values: [0, 1e300]}"
start_case "Rayleigh alpha = 1e16 under IDA" damping.rayleigh.alpha "IDA cannot take a first step" "$pds" \
  --set solver.t_end=0.01 --set damping.rayleigh.alpha=1e16 --set solver.method=ida
start_case "Rayleigh alpha = 1e16 under IDA, 8 elements" damping.rayleigh.alpha "although the closed loop is linear" \
  "$pds" "${small[@]}" --set solver.t_end=0.01 --set damping.rayleigh.alpha=1e16 --set solver.method=ida

# ---------------------------------------------------------------- 6. a locked hub's equilibrium
cat >locked.yaml <<'EOF'
model: arm
arm: {length: 0.85, mass_per_length: 0.307, bending_stiffness: 5.43}
motor: {inertia: 0.137, drive: locked}
controller: {type: none}
discretization: {elements: 4}
solver: {t_end: 0.01}
EOF
for method in exact ida; do
  "$flexsim" run locked.yaml -o locked.csv -q --set initial.state=equilibrium --set solver.method=$method 2>stderr &&
    ok "a locked motor without motion starts at its equilibrium ($method)" || fail "locked equilibrium ($method): $(cat stderr)"
done
# A PD loop on the motor with the slider locked: its equilibrium holds f = f_d from t = 0.
cat >locked_pd.yaml <<'EOF'
model: arm
arm: {length: 0.85, mass_per_length: 0.307, bending_stiffness: 5.43}
slider: {mass: 1.0, drive: locked}
motor: {inertia: 0.137}
controller: {type: pd, kp: 1.0, kd: 0.5}
contact: {desired_force: 2.0}
discretization: {elements: 4}
solver: {t_end: 0.05}
EOF
"$flexsim" run locked_pd.yaml -o lpd.csv -q --set initial.state=equilibrium 2>stderr &&
  /usr/bin/python3 - lpd.csv <<'PY' && ok "slider locked, PD motor: equilibrium start holds f = 2 N" || fail "locked PD: $(cat stderr)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert all(abs(float(r["contact_force"]) - 2.0) < 1e-9 for r in rows), [r["contact_force"] for r in rows[:3]]
PY
# A prescribed motion still has none, and the message says that is the reason.
"$flexsim" run "$rotation" -o pr.csv --set initial.state=equilibrium 2>stderr
[[ $? -eq 2 ]] && grep -q "prescribed motion has no equilibrium" stderr && ok "a prescribed motion: no equilibrium (exit 2)" ||
  fail "prescribed motion equilibrium: $(cat stderr)"

# ---------------------------------------------------------------- 7. equilibrium without closed forms
# model: arm has no closed forms of its own: flexsim equilibrium prints the FE closed loop's static
# state. Morita's PDS arm written as model: arm must have Morita's closed-form θ_d, (16)-(18).
"$flexsim" equilibrium "$root/data/arm/morita_pds_step.yaml" >stdout 2>stderr &&
  arm=$(awk '$1 == "theta_d" { print $3 }' stdout) &&
  paper=$("$flexsim" equilibrium "$pds" | awk '$1 == "theta_d" { print $3 }') &&
  awk -v a="$arm" -v p="$paper" 'BEGIN { d = a - p; if (d < 0) d = -d; exit !(a != "" && d <= 1e-12 * p) }' &&
  ok "equilibrium of model: arm: the FE static state, theta_d $arm as the paper's closed form $paper" ||
  fail "equilibrium of model: arm: $(cat stdout stderr)"
"$flexsim" equilibrium "$root/data/arm/endo_step.yaml" --format json >eq.json 2>stderr &&
  /usr/bin/python3 -c "import json, sys; d = json.load(open('eq.json')); sys.exit(abs(d['fe']['contact_force_d'] - 100) > 1e-9)" &&
  ok "equilibrium --format json of model: arm: fe.contact_force_d = f_d" || fail "equilibrium json of model: arm: $(cat eq.json stderr)"
"$flexsim" equilibrium "$rotation" >stdout 2>stderr
[[ $? -eq 2 ]] && grep -q "a loop driven by a prescribed motion has no static state" stderr &&
  ok "equilibrium of a prescribed motion: exit 2" || fail "equilibrium of a prescribed motion: $(cat stderr)"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
