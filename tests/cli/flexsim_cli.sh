#!/usr/bin/env bash
# End-to-end checks of the flexsim CLI: exit codes, messages, outputs. Usage: flexsim_cli.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
pass() { passes=$((passes + 1)); }

# 1. Every bad config: exit 2, a message naming file, line and key, and no output file.
while IFS='|' read -r file key fragment; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  cfg="$root/tests/config/bad/$file"
  "$flexsim" run "$cfg" -o "$work/out.csv" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  msg=$(cat "$work/stderr")
  if [[ $rc -ne 2 ]]; then fail "$file: exit $rc, expected 2 ($msg)"; continue; fi
  [[ "$msg" == *"$cfg"* ]] || { fail "$file: message does not name the file: $msg"; continue; }
  if [[ -n "$key" ]]; then
    [[ "$msg" =~ $cfg:[0-9]+:[0-9]+: ]] || { fail "$file: message has no line:column: $msg"; continue; }
    [[ "$msg" == *"$key"* ]] || { fail "$file: message does not name '$key': $msg"; continue; }
  fi
  [[ "$msg" == *"$fragment"* ]] || { fail "$file: message lacks '$fragment': $msg"; continue; }
  if ls "$work"/out.csv* >/dev/null 2>&1; then fail "$file: an output file was written"; continue; fi
  "$flexsim" validate "$cfg" >/dev/null 2>&1
  [[ $? -eq 2 ]] || { fail "$file: validate did not exit 2"; continue; }
  pass
  echo "ok   $file -> $msg"
done <"$root/tests/config/bad/expected.txt"

# 2. A bad --set: exit 2, names the override.
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set discretization.elements=-3 -o "$work/out.csv" 2>"$work/stderr"
[[ $? -eq 2 && "$(cat "$work/stderr")" == *"--set discretization.elements"* && ! -e "$work/out.csv" ]] && pass || fail "bad --set: $(cat "$work/stderr")"
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.rtoll=1e-3 -o "$work/out.csv" 2>"$work/stderr"
[[ $? -eq 2 && "$(cat "$work/stderr")" == *"did you mean 'rtol'"* ]] && pass || fail "unknown --set key: $(cat "$work/stderr")"

# 3. A short run writes a complete trace with the documented columns, rows at kΔt.
(cd "$work" && "$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.t_end=0.05 \
  --set discretization.elements=4 --set discretization.modes=all >"$work/summary")
if [[ $? -eq 0 && -f "$work/pds_step.csv" ]]; then
  header=$(head -1 "$work/pds_step.csv")
  for col in t theta theta_dot tau contact_force root_moment w_tip phi_tip constraint_residual lyapunov; do
    [[ ",$header," == *",$col,"* ]] || fail "trace lacks column $col"
  done
  rows=$(($(wc -l <"$work/pds_step.csv") - 1))
  [[ $rows -eq 51 ]] && pass || fail "expected 51 rows, got $rows"
  grep -q "settling time" "$work/summary" && pass || fail "summary lacks the settling time"
else
  fail "default short run failed: $(cat "$work/summary")"
fi

# 4. Deterministic: the same run twice gives the same bytes.
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.t_end=0.05 --set discretization.elements=4 --set discretization.modes=all -q -o "$work/again.csv"
cmp -s "$work/pds_step.csv" "$work/again.csv" && pass || fail "two identical runs differ"

# 5. A solver failure: exit 3, the time and the reason, the partial trace kept, no final file.
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.method=ida --set solver.max_steps=20 --set solver.t_end=0.5 \
  -o "$work/fail.csv" 2>"$work/stderr"
rc=$?
if [[ $rc -eq 3 && -f "$work/fail.partial.csv" && ! -e "$work/fail.csv" && "$(cat "$work/stderr")" == *"t = "* ]]; then
  pass
else
  fail "solver failure: exit $rc, $(cat "$work/stderr")"
fi

# 5b. A tolerance below what IDA can keep (rtol = 1e-30, atol = 1e-30 failed at the first step
#     with "too much accuracy requested"): refused up front, exit 2 naming the key; an
#     existing trace is kept and no partial is written.
echo "previous results" >"$work/keep.csv"
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.method=ida --set solver.rtol=1e-30 --set solver.atol=1e-30 \
  -o "$work/keep.csv" 2>"$work/stderr"
rc=$?
if [[ $rc -eq 2 && "$(cat "$work/keep.csv")" == "previous results" && ! -e "$work/keep.partial.csv" &&
      "$(cat "$work/stderr")" == *"--set solver.rtol: must be in [1e-14, 1)"* ]]; then
  pass
else
  fail "rtol=1e-30: exit $rc, $(cat "$work/stderr")"
fi
echo "ok   rtol=1e-30 -> $(cat "$work/stderr" | head -1)"

# 5c. A numerically unstable integration (BDF3, loose tolerances: V grew to 1e20 J with exit 0
#     before the guard) stops with exit 3, says why, and keeps the rows before it.
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.method=ida --set solver.max_order=3 \
  --set solver.rtol=1e-4 --set solver.atol=1e-6 --set solver.t_end=2 -o "$work/unstable.csv" 2>"$work/stderr"
rc=$?
if [[ $rc -eq 3 && "$(cat "$work/stderr")" == *"lyapunov rose by"* && "$(cat "$work/stderr")" == *"max_order=2"* &&
      -f "$work/unstable.partial.csv" && ! -e "$work/unstable.csv" ]]; then
  pass
else
  fail "unstable BDF3 run: exit $rc, $(cat "$work/stderr")"
fi
echo "ok   BDF3 guard -> $(head -1 "$work/stderr")"

# 5d. solver.method: exact and auto name themselves in the summary; exact with the example's
#     non-linear law is not possible from a config, so its refusal is tested in tests/exact.test.cpp.
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.t_end=0.05 -o "$work/auto.csv" >"$work/summary"
grep -q "method            exact (auto: PDS is linear" "$work/summary" && pass || fail "auto summary: $(cat "$work/summary")"
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.t_end=0.05 --set solver.method=ida -o "$work/ida.csv" >"$work/summary"
grep -q "method            ida (solver.method: ida)" "$work/summary" && pass || fail "ida summary: $(cat "$work/summary")"

# 6. equilibrium --format json has the documented keys, closed form and FE.
"$flexsim" equilibrium "$root/data/morita2002/pds_step.yaml" --format json >"$work/eq.json"
/usr/bin/python3 - "$work/eq.json" <<'PY' && pass || fail "equilibrium json"
import json, sys
d = json.load(open(sys.argv[1]))
keys = ["theta_d", "root_moment_d", "torsion_moment_d", "w_tip_d", "phi_tip_d", "contact_force_d"]
for k in keys:
    assert k in d and k in d["fe"], k
    assert abs(d[k] - d["fe"][k]) <= 1e-10 * max(abs(d[k]), 1e-12), (k, d[k], d["fe"][k])
PY

# 7. Every shipped config starts and runs (a short horizon at its own element count).
for cfg in "$root"/data/*/*.yaml; do
  [[ $cfg == */sweeps/* ]] && continue  # sweep files (flexsim sweep), not configs
  if "$flexsim" validate "$cfg" >/dev/null && "$flexsim" run "$cfg" --set solver.t_end=0.02 -q -o "$work/shipped.csv" 2>"$work/stderr"; then
    pass
  else
    fail "shipped config $cfg: $(cat "$work/stderr")"
  fi
done

# 8. Field output (output.field): a second CSV t,x,<quantities>, checked like the trace.
endo="$root/data/endo/step.yaml"
"$flexsim" run "$endo" --set solver.t_end=0.5 -q -o "$work/e.csv" 2>"$work/stderr"
if [[ $? -eq 0 && -f "$work/e_field.csv" ]]; then pass; else fail "endo field run: $(cat "$work/stderr")"; fi
/usr/bin/python3 - "$work/e.csv" "$work/e_field.csv" <<'PY' && pass || fail "field file content"
import csv, sys
trace = list(csv.DictReader(open(sys.argv[1])))
rows = list(csv.reader(open(sys.argv[2])))
assert rows[0] == ["t", "x", "w", "rotation"], rows[0]
body = [[float(v) for v in r] for r in rows[1:]]
assert len(body) == 51 * 21, len(body)               # t = 0, 0.01, ..., 0.5 at 21 stations
assert [r[1] for r in body[:21]] == [i / 20 for i in range(21)], [r[1] for r in body[:21]]
last = body[-1]                                       # x = l at t = 0.5: the trace's w_tip
tip = [r for r in trace if float(r["t"]) == last[0]][0]
assert abs(last[2] - float(tip["w_tip"])) <= 1e-12 * abs(float(tip["w_tip"])), (last, tip["w_tip"])
assert abs(last[3] - float(tip["rotation_tip"])) <= 1e-12 * abs(float(tip["rotation_tip"]))
assert all(r[2] == 0 and r[3] == 0 for r in body if r[1] == 0)   # clamped root
PY
"$flexsim" run "$root/data/morita2002/pds_step.yaml" --set solver.t_end=0.01 --set output.field.stations=3 -q -o "$work/m.csv"
[[ "$(head -1 "$work/m_field.csv")" == "t,x,w,torsion" ]] && pass || fail "morita field header: $(head -1 "$work/m_field.csv")"
for bad in "output.field.file=$work/e2.csv|the trace's" "output.field.stations=[0, 1.5]|off the arm" \
           "output.field.interval=0.0015|whole multiple" "output.field.stations=1|output.field.stations" \
           "output.field.file=$endo|output.field.file"; do
  set_arg=${bad%%|*}; want=${bad#*|}
  rm -f "$work/e2.csv" "$work/e2_field.csv"
  "$flexsim" run "$endo" --set "$set_arg" -q -o "$work/e2.csv" 2>"$work/stderr"
  if [[ $? -eq 2 && "$(cat "$work/stderr")" == *"$want"* && ! -e "$work/e2.csv" && ! -e "$work/e2_field.csv" ]]; then pass
  else fail "bad field --set $set_arg: $(cat "$work/stderr")"; fi
done
# A failed run keeps the field rows so far beside the partial trace and leaves an old field file alone.
echo "old field" >"$work/f_field.csv"
"$flexsim" run "$root/data/endo/step_E105.yaml" --set sensors.cancellation=strain_gauge -q -o "$work/f.csv" 2>"$work/stderr"
if [[ $? -eq 3 && -f "$work/f_field.partial.csv" && "$(cat "$work/f_field.csv")" == "old field" ]]; then pass
else fail "failed run with field: $(cat "$work/stderr")"; fi

# A driven loop has no equilibrium to start from: exit 2 naming the key, nothing written.
"$flexsim" run "$root/data/endo/prescribed_rotation.yaml" --set initial.state=equilibrium -q -o "$work/pe.csv" 2>"$work/stderr"
[[ $? -eq 2 && "$(cat "$work/stderr")" == *"initial.state"* && ! -e "$work/pe.csv" ]] && pass || fail "prescribed + equilibrium: $(cat "$work/stderr")"
# The prescribed rotation runs exactly (its cosine ramp has a linear generator).
"$flexsim" run "$root/data/endo/prescribed_rotation.yaml" --set solver.t_end=0.1 -o "$work/pr.csv" >"$work/summary" 2>"$work/stderr"
grep -q "method *exact" "$work/summary" && head -1 "$work/pr.csv" | grep -q "hub_torque_reaction" && pass || fail "prescribed rotation: $(cat "$work/stderr")"

# 10. modes and spectrum: JSON with the documented keys, shapes CSV with the output safety.
"$flexsim" modes "$root/data/endo/step.yaml" --count 5 --exact --format json >"$work/modes.json"
/usr/bin/python3 - "$work/modes.json" <<'PY' && pass || fail "modes json"
import json, sys
d = json.load(open(sys.argv[1]))
w, fe = d["omega"], d["fe_omega"]
assert len(w) == 5 and len(fe) == 5 and all(a < b for a, b in zip(w, w[1:])), w
assert all(f >= e for f, e in zip(fe, w)), (fe, w)  # consistent FE frequencies lie above the exact ones
assert abs(w[0] - 5803.978) < 0.01 and d["hub"] == "locked", d
PY
# Every arm has exact frequencies: model arm's copy of Morita's arm has the preset's, Morita's
# Timoshenko variant its own (below the Euler-Bernoulli ones: shear flexibility lowers them).
"$flexsim" modes "$root/data/arm/morita_pds_step.yaml" --count 3 --exact --format json >"$work/arm_modes.json" &&
  "$flexsim" modes "$root/data/morita2002/pds_step.yaml" --count 3 --exact --format json >"$work/eb_modes.json" &&
  "$flexsim" modes "$root/data/morita2002/pds_step.yaml" --count 3 --exact --format json \
    --set discretization.beam=timoshenko --set arm.shear_stiffness=500 >"$work/t_modes.json"
/usr/bin/python3 - "$work/arm_modes.json" "$work/eb_modes.json" "$work/t_modes.json" <<'PY' && pass || fail "modes --exact on model arm and on Morita's Timoshenko arm"
import json, sys
arm, eb, t = (json.load(open(p)) for p in sys.argv[1:])
assert arm["omega"] == eb["omega"] and abs(eb["omega"][0] - 13.8541258) < 1e-6, (arm, eb)
assert all(a < b for a, b in zip(t["omega"], eb["omega"])), (t, eb)
assert all(f >= e for f, e in zip(t["fe_omega"], t["omega"])), t
PY
"$flexsim" modes "$root/data/morita2002/pds_step.yaml" --count 3 --stations 5 --shapes "$work/shapes.csv" >/dev/null &&
  [[ "$(head -1 "$work/shapes.csv")" == "mode,omega,x,w,torsion" && $(($(wc -l <"$work/shapes.csv") - 1)) -eq 15 ]] &&
  pass || fail "modes --shapes"
cp "$root/data/morita2002/pds_step.yaml" "$work/cfg.yaml"
"$flexsim" modes "$work/cfg.yaml" --shapes "$work/cfg.yaml" >/dev/null 2>"$work/stderr"
[[ $? -eq 2 ]] && cmp -s "$work/cfg.yaml" "$root/data/morita2002/pds_step.yaml" && pass || fail "modes --shapes onto the config: $(cat "$work/stderr")"
"$flexsim" spectrum "$root/data/morita2002/pd_step.yaml" --count 4 --format json >"$work/spec.json"
/usr/bin/python3 - "$work/spec.json" <<'PY' && pass || fail "spectrum json"
import json, sys
d = json.load(open(sys.argv[1]))
e = d["eigenvalues"]
assert len(e) == 4 and all(len(p) == 2 and p[1] >= 0 for p in e), e
assert all(abs(a[1]) <= abs(b[1]) for a, b in zip(e, e[1:])), e
assert d["spectral_abscissa"] >= max(p[0] for p in e) and "damping_ratio" in d, d
PY
for cfg in "$root"/data/*/*.yaml; do
  [[ $cfg == */sweeps/* ]] && continue  # sweep files (flexsim sweep), not configs
  "$flexsim" modes "$cfg" --count 3 >/dev/null 2>"$work/stderr" && "$flexsim" spectrum "$cfg" --count 3 >/dev/null 2>>"$work/stderr" &&
    pass || fail "modes/spectrum on $cfg: $(cat "$work/stderr")"
done

# 11. reference and spectrum --exact: the continuum's columns with error estimates, on every shipped
# config; bad input exit 2 with nothing written; the config is never the output.
"$flexsim" reference "$root/data/endo/step.yaml" --frequency 6e4 --set solver.t_end=0.5 -q -o "$work/ref.csv"
if [[ $? -eq 0 && -f "$work/ref.csv" ]]; then
  /usr/bin/python3 - "$work/ref.csv" <<'PY' && pass || fail "reference trace"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
for c in ("t", "s", "theta", "contact_force", "contact_force_filtered", "F_s", "s_error", "contact_force_error"):
    assert c in h, c
assert "constraint_residual" not in h
assert len(rows) == 502, len(rows)
last = dict(zip(h, map(float, rows[-1])))
assert abs(last["t"] - 0.5) < 1e-15 and 0.0 < last["s_error"] < 1e-12, last
PY
else
  fail "reference on endo/step.yaml"
fi
"$flexsim" reference "$root/data/endo/prescribed_rotation.yaml" --set damping.rayleigh.alpha=1 -o "$work/bad.csv" 2>"$work/stderr"
[[ $? -eq 2 && "$(cat "$work/stderr")" == *"mass-proportional"* && ! -e "$work/bad.csv" ]] && pass ||
  fail "reference of an arm with mass-proportional damping: $(cat "$work/stderr")"
cp "$root/data/endo/step.yaml" "$work/mine.yaml"
"$flexsim" reference "$work/mine.yaml" -o "$work/mine.yaml" 2>"$work/stderr"
[[ $? -eq 2 ]] && cmp -s "$root/data/endo/step.yaml" "$work/mine.yaml" && pass || fail "reference onto its own config: $(cat "$work/stderr")"
"$flexsim" spectrum "$root/data/endo/step.yaml" --exact --frequency 3e4 --format json >"$work/exact.json"
/usr/bin/python3 - "$work/exact.json" <<'PY' && pass || fail "spectrum --exact json"
import json, sys
d = json.load(open(sys.argv[1]))
e = d["eigenvalues"]
assert d["exact"] is True and d["counted"] == 6, d
assert all(len(p) == 2 and p[1] >= 0 for p in e) and all(a[1] <= b[1] for a, b in zip(e, e[1:])), e
assert abs(e[-1][1] - 28975.53) < 0.01 and d["spectral_abscissa"] == max(p[0] for p in e), d
PY
for cfg in "$root"/data/*/*.yaml; do
  [[ $cfg == */sweeps/* ]] && continue  # sweep files (flexsim sweep), not configs
  if grep -q "type: unilateral" "$cfg"; then  # the continuum holds the tip on the surface: refused, naming the key
    "$flexsim" reference "$cfg" --frequency 6000 --set solver.t_end=0.2 -q -o "$work/each.csv" 2>"$work/stderr"
    [[ $? -eq 2 && "$(cat "$work/stderr")" == *"contact.type: unilateral"* ]] && pass ||
      fail "reference on the unilateral $cfg: $(cat "$work/stderr")"
    continue
  fi
  if grep -qE "sample_period:|desired_force: \{" "$cfg"; then  # the continuum's law is continuous, its target constant
    rm -f "$work/each.csv"
    "$flexsim" reference "$cfg" --frequency 6000 --set solver.t_end=0.2 -q -o "$work/each.csv" 2>"$work/stderr"
    [[ $? -eq 2 && "$(cat "$work/stderr")" == *"the continuum reference is the continuous law's"* && ! -e "$work/each.csv" ]] &&
      pass || fail "reference on the sampled or tracking $cfg: $(cat "$work/stderr")"
    continue
  fi
  "$flexsim" reference "$cfg" --frequency 6000 --set solver.t_end=0.2 -q -o "$work/each.csv" 2>"$work/stderr" &&
    pass || fail "reference on $cfg: $(cat "$work/stderr")"
done

# 8b. An arm from its section and material: validate shows what it derived (hand values:
# rho A = 2700 x 0.02 x 0.002 = 0.108 kg/m, EI = 70e9 x 0.02 x 0.002^3/12 = 0.933333 N m^2), and the
# run matches the same arm given by those constants.
strip="$root/data/arm/aluminium_strip.yaml"
"$flexsim" validate "$strip" >"$work/validate" 2>&1
grep -q "arm.mass_per_length = 0.108 kg/m" "$work/validate" && grep -q "arm.bending_stiffness = 0.933333 N m^2" "$work/validate" &&
  grep -q "nu = 0.346154" "$work/validate" && grep -q "arm.torsional_stiffness = 1.29927 N m^2 .*not used: torsion is off" "$work/validate" &&
  pass || fail "validate of the section form: $(cat "$work/validate")"
sed -e '/^  section:/,/^  shear_modulus:/d' -e 's/^  length: 0.5 .*/&\n  mass_per_length: 0.108\n  bending_stiffness: 0.93333333333333335/' \
  "$strip" >"$work/direct.yaml"
(cd "$work" && "$flexsim" run "$strip" -q --set solver.t_end=0.3 && "$flexsim" run direct.yaml -q --set solver.t_end=0.3 &&
  "$flexsim" compare aluminium_strip.csv direct.csv --tolerance 1e-6 --absolute 1e-12 >/dev/null) && pass ||
  fail "the section form differs from the same arm by its constants"
"$flexsim" validate "$strip" --set arm.torsion=true --set arm.section.rectangle.thickness=0.004 >"$work/validate" 2>&1
grep -q "arm.bending_stiffness = 7.46667 N m^2" "$work/validate" && ! grep -q "not used: torsion" "$work/validate" &&
  pass || fail "validate with torsion and --set on the section: $(cat "$work/validate")"

# 9. Version, help, a bad command line.
"$flexsim" --version | grep -q "flexsim [0-9]" && pass || fail "--version"
"$flexsim" run --help | grep -q -- "--set" && pass || fail "run --help"
"$flexsim" frobnicate >/dev/null 2>&1
[[ $? -eq 2 ]] && pass || fail "unknown verb should exit 2"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
