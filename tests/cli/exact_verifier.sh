#!/usr/bin/env bash
# The exact verifier's refusals (`flexsim reference`, `spectrum --exact`): every one is exit 2
# before the work, names the option or the config line, and writes nothing; they recommend only
# what works (docs/theory.md §12). The numerics of the self-check are in tests/reference.test.cpp.
# Usage: exact_verifier.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
cd "$work" || exit 1
# expect RC FRAGMENT NAME CMD...: the exit code, a fragment of stderr, and no out.csv written.
expect() {
  local rc=$1 fragment=$2 name=$3
  shift 3
  rm -f out.csv
  "$@" >stdout 2>stderr
  local got=$?
  if [[ $got -ne $rc ]]; then fail "$name: exit $got, expected $rc: $(head -c 400 stderr)"; return; fi
  if [[ "$(cat stderr)" != *"$fragment"* ]]; then fail "$name: message lacks '$fragment': $(head -c 400 stderr)"; return; fi
  if [[ -e out.csv ]]; then fail "$name: wrote out.csv"; return; fi
  ok "$name"
}

# --frequency: one message for every value that is not a finite number > 0, from the command
# line (no 309-digit range, no nan run for seconds); without --exact, spectrum refuses it.
for w in 0 -1 inf nan 1e400 abc; do
  expect 2 "--frequency: must be a finite frequency > 0 in rad/s" "reference --frequency $w" \
    "$flexsim" reference "$pds" --frequency "$w" -o out.csv
  grep -q '[0-9]\{40\}' stderr && fail "reference --frequency $w: a long number in the message"
  expect 2 "--frequency: must be a finite frequency > 0 in rad/s" "spectrum --exact --frequency $w" \
    "$flexsim" spectrum "$pds" --exact --frequency "$w"
done
expect 2 "--frequency requires --exact" "spectrum --frequency without --exact" "$flexsim" spectrum "$pds" --frequency 1e3

# A frequency whose last octave holds no pole (the error estimate would be empty), and one beyond
# what the FE guesses resolve (the search would have no bound on its cost): exit 2 up front.
expect 2 "--frequency 1: no pole of the closed loop lies between W/2 and W" "reference --frequency 1" \
  "$flexsim" reference "$pds" --frequency 1 --set solver.t_end=1 -o out.csv
grep -q "give at least 13.7" stderr || fail "reference --frequency 1: no frequency that works: $(cat stderr)"
expect 2 "--frequency 1e+12: the pole search starts from the FE closed loop's eigenvalues" "spectrum --exact --frequency 1e12" \
  "$flexsim" spectrum "$pds" --exact --frequency 1e12
grep -q "give at most 1.5" stderr || fail "spectrum --exact --frequency 1e12: no frequency that works: $(cat stderr)"

# Prescribed motions: the refusal names the hub's motion and its line, and recommends the one
# motion that starts from rest.
sed 's/motion: {type: cosine_ramp, amplitude: 0.01, omega: 20}/motion: {type: sine, amplitude: 0.001, omega: 30}/' \
  "$root/data/arm/morita_prescribed_rotation.yaml" >sine.yaml
expect 2 "sine.yaml:16:11: motor.motion: the reference starts from rest, and 0.001 sin 30 t starts with g = 0, dg/dt = 0.03; a cosine_ramp" \
  "reference of a sine motion" "$flexsim" reference sine.yaml -o out.csv
expect 2 "--set motor.motion: the reference needs a motion with a linear generator that starts from rest, a cosine_ramp" \
  "reference of a table motion" "$flexsim" reference "$root/data/arm/morita_prescribed_rotation.yaml" -o out.csv \
  --set "motor.motion={type: table, times: [0, 1], values: [0, 0.01]}"
grep -q ", sine" stderr && fail "reference of a table motion recommends sine: $(cat stderr)"
expect 2 "motor.motion: a loop driven by a prescribed motion has no equilibrium" "reference of a motion from equilibrium" \
  "$flexsim" reference "$root/data/arm/morita_prescribed_rotation.yaml" --set initial.state=equilibrium -o out.csv

# A pulse on an actuator the arm lacks (no motor: no hub_torque) names its config entry.
sed -e '/^motor:/,/^  inertia/d' -e '/^contact:/,/^  k8:/d' -e '/^sensors:/,/^  cancellation/d' \
  "$root/data/arm/endo_step.yaml" >nomotor.yaml
printf 'controller:\n  type: none\ndisturbance:\n  torque_pulses:\n    - {start: 0.1, end: 0.2, torque: 1}\n' >>nomotor.yaml
expect 2 "nomotor.yaml:32:5: disturbance.torque_pulses: torque pulses act on the motor (hub_torque), and this arm has no motor" \
  "reference of a torque pulse without a motor" "$flexsim" reference nomotor.yaml -o out.csv

# A reference that fails its own check is exit 3, saying what failed, with nothing written:
# Kelvin-Voigt damping so heavy that its poles left of the rectangle (they accumulate at -1/beta)
# make the t = 0 row 43 times its error estimate off the rest state.
expect 3 "the continuum reference fails its own check: theta_dot is 1.48 rad/s at t = 0 s, where it must be 0 (the rest state)" \
  "reference with beta = 2e-2" "$flexsim" reference "$pds" --set damping.rayleigh.beta=2e-2 --set solver.t_end=0.1 -o out.csv
ls out.partial.csv >/dev/null 2>&1 && fail "reference with beta = 2e-2: a partial file"

# Slider and motor actuated with no law: a rigid-body motion (a double pole at s = 0) that a
# series of exponentials cannot carry; spectrum --exact lists the pole.
sed -e '/^contact:/,/^  k8:/d' -e '/^sensors:/,/^  cancellation/d' "$root/data/arm/endo_step.yaml" >free.yaml
printf 'controller:\n  type: none\n' >>free.yaml
expect 2 "with slider unactuated, motor unactuated the arm has a rigid-body motion (a closed-loop pole at s = 0" \
  "reference of a free-free uncontrolled arm" "$flexsim" reference free.yaml --set solver.t_end=0.1 -o out.csv

# The self-check holds the FE model's statics to what its element makes exact: the linear
# Timoshenko element's statics are off by its own discretisation error (the root moment 8e-3 on
# Endo's arm), which the loop feeds back; the continuum reference is the same for every element.
rm -f out.csv
if "$flexsim" reference "$root/data/endo/step.yaml" --set discretization.timoshenko_element=linear \
  --set solver.t_end=0.2 --frequency 6000 -q -o out.csv 2>stderr && [[ -s out.csv ]]; then
  ok "reference of an arm on linear Timoshenko elements"
else
  fail "reference of an arm on linear Timoshenko elements: $(head -c 400 stderr)"
fi

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
