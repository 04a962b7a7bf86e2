#!/usr/bin/env bash
# scripts/plot_trace.py on the traces of every kind of model: panels from the columns present
# (none empty: a model: arm trace has its hub torque tau_m), several traces overlaid, and a clear
# message, not a traceback, for an empty --equilibrium file. Exit 77 (skipped) without matplotlib.
# Usage: plot_trace.sh FLEXSIM ROOT PYTHON3
source "$(dirname "$0")/lib.sh"
python=$3
cd "$work" || exit 1
if ! "$python" -c "import matplotlib" 2>/dev/null; then
  echo "skipped: $python has no matplotlib (Debian's python3-matplotlib)"
  exit 77
fi
plot=("$python" "$root/scripts/plot_trace.py")
# CONFIG PANELS...: the panels (with their columns) the plot must list for CONFIG's trace.
expect_panels() {
  local config=$1 name
  name=$(basename "$config" .yaml)
  shift
  "$flexsim" run "$root/data/$config" --set solver.t_end=0.2 -q -o "$name.csv" 2>stderr ||
    { fail "$config: the run failed: $(cat stderr)"; return; }
  "${plot[@]}" "$name.csv" -o "$name.png" >stdout 2>stderr || { fail "$config: plot exit $?: $(cat stderr)"; return; }
  [[ -s "$name.png" ]] || { fail "$config: no PNG"; return; }
  grep -q "Traceback\|No artists" stderr && { fail "$config: $(cat stderr)"; return; }
  local panel
  for panel in "$@"; do
    grep -qF "$panel" stdout || { fail "$config: no panel '$panel': $(cat stdout)"; return; }
  done
  ok "$config: $(grep -o '; ' stdout | wc -l | awk '{print $1 + 1}') panels"
}
expect_panels morita2002/pds_step.yaml "hub commands (tau, tau_disturbance)" "tip torsion φ(L) [rad] (phi_tip)"
expect_panels endo/step.yaml "slider position s [m] (s)" "hub commands (tau_m, F_s"
expect_panels arm/morita_pds_step.yaml "hub commands (tau_m" "contact force f [N] (contact_force"
expect_panels arm/endo_step.yaml "slider position s [m] (s)" "root loads (root_shear"
expect_panels arm/morita_prescribed_rotation.yaml "motor angle θ [rad] (theta)"
grep -q "hub commands ()" stdout && fail "an empty panel listed"

# Two traces overlaid, each labelled; the desired values from flexsim equilibrium.
"$flexsim" run "$pds" --set solver.t_end=0.2 --set controller.kp=40 -q -o other.csv
"$flexsim" equilibrium "$pds" --format json >eq.json
if "${plot[@]}" pds_step.csv other.csv --label paper kp40 --equilibrium eq.json -o both.png >stdout 2>stderr &&
  [[ -s both.png ]]; then ok "two traces overlaid"; else fail "overlay: $(cat stderr)"; fi
expect 2 "--label: 1 names for 2 traces" "--label count" "${plot[@]}" pds_step.csv other.csv --label one
# An empty --equilibrium file (a redirect that failed): a message, exit 2, no traceback.
: >empty.json
"${plot[@]}" pds_step.csv --equilibrium empty.json -o e.png >stdout 2>stderr
rc=$?
[[ $rc -eq 2 && "$(cat stderr)" == *"--equilibrium empty.json: empty; write it with"* && "$(cat stderr)" != *Traceback* &&
   ! -e e.png ]] && ok "empty --equilibrium: a message" || fail "empty --equilibrium: exit $rc: $(cat stderr)"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
