#!/usr/bin/env bash
# Inputs beyond what double precision resolves: refused with exit 2 naming their keys (never
# an internal error, never a wrong answer with exit 0), and the output-only force instrument
# never touching the arm's motion. Usage: numeric_range.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
pass() { passes=$((passes + 1)); }
morita=$root/data/morita2002/pds_step.yaml
arm=$root/data/arm/morita_pds_step.yaml
endo=$root/data/arm/endo_step.yaml
# Endo's arm with EI and kappa G A given directly (so that the shear stiffness is one key).
sed -e 's/^  youngs_modulus:.*/  bending_stiffness: 724500/' -e '/^  second_moment_of_area:/d' \
  -e 's/^  shear_modulus:.*/  shear_stiffness: 21477747/' -e '/^  area:/d' -e '/^  shear_coefficient:/d' \
  "$endo" >"$work/endo_direct.yaml"

# expect_refusal VERB CONFIG "KEY;KEY..." SET...: exit 2, the message naming every KEY (as
# "--set key" or "file:line:"), no internal error, nothing written.
expect_refusal() {
  local verb=$1 cfg=$2 keys=$3
  shift 3
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  local out=()
  [[ $verb == run ]] && out=(-o "$work/out.csv" -q)
  (cd "$work" && timeout 60 "$flexsim" "$verb" "$cfg" "${sets[@]}" "${out[@]}" >"$work/stdout" 2>"$work/stderr")
  local rc=$? msg
  msg=$(cat "$work/stderr")
  if [[ $rc -ne 2 ]]; then fail "$verb $* : exit $rc, expected 2: $msg"; return; fi
  local key
  while read -r -d ';' key; do
    [[ "$msg" == *"$key"* ]] || { fail "$verb $* : the message does not name $key: $msg"; return; }
  done <<<"$keys;"
  [[ "$msg" != *"internal error"* ]] || { fail "$verb $*: $msg"; return; }
  if ls "$work"/out*.csv >/dev/null 2>&1; then fail "$verb $*: an output file was written"; rm -f "$work"/out*.csv; return; fi
  pass
  echo "ok   $verb $* -> $msg"
}

# 1. Scales too far apart for double precision: each refused by validate (and so by run and
#    spectrum) before any work, naming the keys of the ratio.
while IFS='|' read -r cfg keys set; do
  [[ -z "$cfg" || "$cfg" == \#* ]] && continue
  eval "cfg=$cfg"
  expect_refusal validate "$cfg" "$keys" "$set"
done <<'EOF'
$arm|--set arm.bending_stiffness|arm.bending_stiffness=1e-30
$arm|--set arm.torsional_stiffness|arm.torsional_stiffness=1e-30
$arm|--set arm.bending_stiffness|arm.bending_stiffness=1e-300
$arm|--set arm.bending_stiffness|arm.bending_stiffness=1e-320
$arm|--set arm.torsional_stiffness|arm.torsional_stiffness=1e-300
$arm|--set arm.mass_per_length|arm.mass_per_length=1e300
$arm|--set arm.torsional_inertia_per_length|arm.torsional_inertia_per_length=1e300
$arm|--set tip_body.mass|tip_body.mass=1e30
$arm|--set tip_body.inertia_x|tip_body.inertia_x=1e30
$arm|--set tip_body.com_offset|tip_body.com_offset=1e30
$arm|--set tip_body.com_offset|tip_body.com_offset=1e300
$arm|--set tip_body.contact_offset|tip_body.contact_offset=1e30
$arm|--set tip_body.contact_offset|tip_body.contact_offset=1e300
$arm|--set controller.kd|controller.kd=1e300
$morita|--set damping.rayleigh.alpha|damping.rayleigh.alpha=1e20
$morita|--set damping.rayleigh.alpha|damping.rayleigh.alpha=1e300
$endo|--set arm.rotary_inertia_per_length|arm.rotary_inertia_per_length=1e300
$work/endo_direct.yaml|--set arm.shear_stiffness|arm.shear_stiffness=1e-10
EOF
# The keys the ratio does not override are named with their line in the file.
expect_refusal validate "$arm" "--set arm.torsional_stiffness;$arm:9:" arm.torsional_stiffness=7.61e10
# The verbs that reported wrong numbers or failed inside: refused alike.
expect_refusal run "$morita" "--set damping.rayleigh.alpha" damping.rayleigh.alpha=1e20 solver.t_end=1
expect_refusal spectrum "$morita" "--set damping.rayleigh.alpha" damping.rayleigh.alpha=1e20
expect_refusal spectrum "$arm" "--set arm.bending_stiffness" arm.bending_stiffness=1e-30
expect_refusal spectrum "$arm" "--set arm.torsional_stiffness" arm.torsional_stiffness=1e-30
expect_refusal spectrum "$arm" "--set controller.kd" controller.kd=1e300
expect_refusal run "$arm" "--set arm.bending_stiffness" arm.bending_stiffness=1e-30 solver.t_end=0.01
expect_refusal run "$endo" "--set arm.rotary_inertia_per_length" arm.rotary_inertia_per_length=1e300 solver.t_end=0.01

# Inside the range: a tip body 0.9e8 times the beam's mass (shift-invert Lanczos fails on
# that mass matrix; the modal basis falls back to the dense solver) runs, its tip held on the
# surface (constraint_residual at round-off).
if "$flexsim" run "$arm" --set tip_body.mass=2.3e7 --set tip_body.com_offset=0 --set solver.t_end=0.01 -q \
  -o "$work/heavy.csv" 2>"$work/stderr"; then
  c=$(head -1 "$work/heavy.csv" | tr ',' '\n' | grep -n '^constraint_residual$' | cut -d: -f1)
  worst=$(awk -F, -v c="$c" 'NR > 1 { d = $c; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }' "$work/heavy.csv")
  awk -v m="$worst" 'BEGIN { exit !(m < 1e-12) }' && pass || fail "heavy tip: constraint residual $worst"
else
  fail "heavy tip (in range): $(cat "$work/stderr")"
fi

# 2. The force instrument reads the arm and never moves it: any bandwidth leaves every
#    mechanical column bit for bit, and a fast one follows the contact force.
for bw in 200 1e8 1e300; do
  "$flexsim" run "$arm" --set sensors.force_filter_bandwidth=$bw --set solver.t_end=0.05 -q -o "$work/bw_$bw.csv" ||
    fail "bandwidth $bw: exit $?"
done
mechanics() { cut -d, -f1-6,8- "$1"; }  # all but contact_force_filtered (column 7)
for bw in 1e8 1e300; do
  cmp -s <(mechanics "$work/bw_200.csv") <(mechanics "$work/bw_$bw.csv") && pass ||
    fail "bandwidth $bw changed the arm's motion: $(diff <(mechanics "$work/bw_200.csv") <(mechanics "$work/bw_$bw.csv") | head -3)"
  # At ω = 1e8 rad/s the lag √2 ḟ/ω is below 1e-5 N (|ḟ| < 300 N/s here).
  worst=$(awk -F, 'NR > 2 { d = $7 - $6; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }' "$work/bw_$bw.csv")
  awk -v m="$worst" 'BEGIN { exit !(m < 1e-5) }' && pass || fail "bandwidth $bw: the filtered force is $worst N off the force"
done
"$flexsim" spectrum "$arm" --set sensors.force_filter_bandwidth=1e300 --count 2 >"$work/stdout" 2>"$work/stderr" && pass ||
  fail "spectrum at bandwidth 1e300: $(cat "$work/stderr")"

# 3. Round-off of exact propagation over t_end: validate says how much; beyond 1e-7, auto
#    runs IDA and exact is refused naming solver.method.
"$flexsim" validate "$morita" >"$work/stdout" 2>&1
grep -q "round-off over t_end about" "$work/stdout" && pass || fail "validate gives no round-off estimate: $(cat "$work/stdout")"
"$flexsim" validate "$morita" --set damping.rayleigh.alpha=5e8 --set solver.t_end=1 >"$work/stdout" 2>&1
grep -q "run: ida; round-off over t_end about .*IDA instead" "$work/stdout" && pass ||
  fail "auto does not fall back to IDA: $(cat "$work/stdout")"
expect_refusal run "$morita" "--set solver.method" damping.rayleigh.alpha=5e8 solver.t_end=1 solver.method=exact

# 4. A static state whose held value is lost in its loads' round-off is refused, not printed as 0.
"$flexsim" equilibrium "$root/data/endo/step.yaml" --format json --set contact.desired_force=1e308 >"$work/stdout" 2>"$work/stderr"
rc=$?
if [[ $rc -eq 0 ]]; then
  grep -A20 '"fe"' "$work/stdout" | grep -q '"s_d": 0.1' && pass || fail "equilibrium f_d = 1e308: $(cat "$work/stdout")"
else
  [[ $rc -eq 2 && "$(cat "$work/stderr")" == *"contact.desired_force"* ]] && pass ||
    fail "equilibrium f_d = 1e308: exit $rc: $(cat "$work/stderr")"
fi

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
