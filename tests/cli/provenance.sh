#!/usr/bin/env bash
# What a trace says of itself and how two traces compare: the sidecar <trace>.json beside every
# CSV that run and reference write (version, config, --set, method, units, summary), none for
# a stream; flexsim compare (same times, interpolated, error estimates, --tolerance, bad
# files); the analysis verbs' JSON is strict JSON.
# Usage: provenance.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
# json FILE EXPR: a Python expression of the parsed object j (strict: no NaN or Infinity).
json() {
  /usr/bin/python3 - "$@" <<'PY'
import csv, json, sys
def bad(token): raise ValueError("not JSON: " + token)
def load(path): return json.load(open(path, encoding="utf-8"), parse_constant=bad)
j = load(sys.argv[1])
header = lambda path: next(csv.reader(open(path)))
args = sys.argv[3:]
sys.exit(0 if eval("(" + sys.argv[2] + ")") else 1)
PY
}
version=$("$flexsim" --version | awk '{print $2}')

# ---------------------------------------------------------------- 1. run's sidecars
fresh
if "$flexsim" run c.yaml -q -o run.csv "${short[@]}" --set output.field.stations=3 >stdout 2>stderr &&
  "$flexsim" run c.yaml --format json -o again.csv "${short[@]}" --set output.field.stations=3 >summary.json 2>>stderr &&
  json run.csv.json 'j["flexsim"]["version"] == args[0] and j["verb"] == "run"
    and j["config"]["path"] == "c.yaml" and j["config"]["text"] == open("c.yaml").read()
    and j["sets"] == ["solver.t_end=0.01", "discretization.elements=2", "discretization.modes=all", "output.field.stations=3"]
    and [c["name"] for c in j["columns"]] == header("run.csv")
    and j["columns"][0] == {"name": "t", "unit": "s"}
    and {"name": "contact_force", "unit": "N"} in j["columns"]
    and j["method"] == j["summary"]["method"] == "exact"
    and j["summary"]["trace"] == "run.csv" and j["summary"]["rows"] == 11' "$version" &&
  json summary.json 'set(j) == set(load(args[0])["summary"])' again.csv.json &&
  json run_field.csv.json 'j["trace"] == "run.csv" and [c["name"] for c in j["columns"]] == header("run_field.csv")
    and j["columns"][1] == {"name": "x", "unit": "m"} and "summary" not in j' &&
  [[ -z "$(temps)" ]]; then
  ok "run: the trace's and the field file's sidecars say version, config, --set, method, units, summary"
else
  fail "run's sidecars: $(cat stderr; cat run.csv.json 2>&1 | head -c 600)"
fi

fresh
if "$flexsim" run c.yaml -q -o /dev/stdout "${short[@]}" >streamed.csv 2>stderr && complete_rows streamed.csv &&
  [[ "$(ls)" == "$(printf 'c.yaml\nsaved.yaml\nstderr\nstreamed.csv')" ]]; then
  ok "run -o /dev/stdout: a stream has no sidecar, and nothing else is written"
else
  fail "a streamed trace: $(ls; cat stderr)"
fi

fresh
mkdir run.csv.json
expect 2 "run.csv.json" "the sidecar's name is a directory" "$flexsim" run c.yaml -q -o run.csv "${short[@]}" &&
  [[ ! -e run.csv ]] && untouched && ok "a sidecar that cannot be written is refused before the run (exit 2, no trace)"

# A run that fails keeps its partial rows and writes no sidecar: the old trace and its sidecar stay.
fresh
"$flexsim" run c.yaml -q -o run.csv "${short[@]}" 2>stderr
cp run.csv.json old.json
expect 3 "solver failure" "IDA's failure" "$flexsim" run c.yaml -q -o run.csv "${short[@]}" --set solver.method=ida \
  --set solver.max_steps=2 &&
  cmp -s run.csv.json old.json && ls run.partial.csv >/dev/null 2>&1 && [[ ! -e run.partial.csv.json ]] &&
  ok "a failed run leaves the earlier trace and its sidecar as they were"

# ---------------------------------------------------------------- 2. reference's sidecar
fresh
if "$flexsim" reference c.yaml -q -o ref.csv --set solver.t_end=0.05 --set discretization.elements=4 \
  --set discretization.modes=all 2>stderr &&
  json ref.csv.json 'j["verb"] == "reference" and [c["name"] for c in j["columns"]] == header("ref.csv")
    and {"name": "theta_error", "unit": "rad"} in j["columns"] and j["summary"]["poles"]["counted"] > 0
    and j["summary"]["rows"] == 51 and "theta" in j["summary"]["columns"]'; then
  ok "reference: its sidecar names the columns' units and the series' poles"
else
  fail "reference's sidecar: $(cat stderr)"
fi

# ---------------------------------------------------------------- 3. compare
fresh
"$flexsim" run c.yaml -q -o exact.csv --set solver.t_end=0.05 --set discretization.elements=4 --set discretization.modes=all
"$flexsim" run c.yaml -q -o ida.csv --set solver.t_end=0.05 --set discretization.elements=4 --set discretization.modes=all \
  --set solver.method=ida
"$flexsim" run c.yaml -q -o coarse.csv --set solver.t_end=0.05 --set discretization.elements=4 \
  --set discretization.modes=all --set output.interval=0.002
if "$flexsim" compare exact.csv exact.csv --format json >same.json &&
  json same.json 'j["alignment"] == "same times" and j["compared_rows"] == 51
    and all(c["max_difference"] == 0 for c in j["columns"].values()) and j["only_in_a"] == []'; then
  ok "compare: a trace with itself differs by exactly 0 in every column"
else
  fail "compare a trace with itself: $(cat same.json)"
fi
# IDA at rtol 1e-6 against the exact propagation: differences of order 1e-6 relative, not 0.
"$flexsim" compare exact.csv ida.csv --tolerance 1e-12 >strict.txt
rc_strict=$?
"$flexsim" compare exact.csv ida.csv --tolerance 0.05 --absolute 1e-12 --format json >loose.json
rc_loose=$?
if [[ $rc_strict -eq 4 ]] && grep -q "BEYOND --tolerance" strict.txt && grep -q "tolerance         NOT met" strict.txt &&
  [[ $rc_loose -eq 0 ]] && json loose.json 'j["within_tolerance"] and 0 < j["columns"]["theta"]["relative"] < 1e-3'; then
  ok "compare --tolerance: exit 4 beyond it (named), 0 within it"
else
  fail "compare --tolerance: exit $rc_strict / $rc_loose: $(cat strict.txt loose.json)"
fi
# Every second row of the fine trace is a row of the coarse one: the two differ there by the
# propagation's round-off only (the same loop propagated over 2 ms and over 1 ms steps).
if "$flexsim" compare coarse.csv exact.csv --format json >interp.json &&
  json interp.json 'j["alignment"] == "interpolated" and j["compared_rows"] == 26
    and all(c["max_difference"] <= 1e-12 * c["scale"] + 1e-15 for c in j["columns"].values())'; then
  ok "compare: another time grid is interpolated (to round-off where the times coincide)"
else
  fail "compare on two grids: $(cat interp.json)"
fi
"$flexsim" reference c.yaml -q -o ref.csv --set solver.t_end=0.05 --set discretization.elements=4 --set discretization.modes=all
if "$flexsim" compare exact.csv ref.csv >vsref.txt && grep -q "within the error estimate" vsref.txt &&
  grep -qE "^  theta +.* (yes|NO: )" vsref.txt; then
  ok "compare a run with its reference: each column is judged against the reference's error estimate"
else
  fail "compare with a reference: $(cat vsref.txt)"
fi
printf 't,a\n0,1\n0.1,x\n' >bad.csv
expect 2 "bad.csv:3: column 'a': 'x' is not a number" "a bad value" "$flexsim" compare bad.csv exact.csv &&
  expect 2 "nothing.csv: cannot read it" "a missing file" "$flexsim" compare nothing.csv exact.csv &&
  printf 't,theta\n5,1\n6,1\n' >late.csv &&
  expect 2 "do not overlap" "spans apart" "$flexsim" compare late.csv exact.csv &&
  printf 't,a\n0,1\n1,2\n1,3\n0.5,1\n' >back.csv &&
  expect 2 "t does not increase" "t decreasing" "$flexsim" compare back.csv exact.csv &&
  ok "compare: a bad value, a missing file, spans apart, t decreasing: exit 2 naming the file (and line)"

# ---------------------------------------------------------------- 4. the analysis verbs' JSON
fresh
if "$flexsim" modes c.yaml --format json --count 3 --exact >modes.json 2>stderr &&
  json modes.json 'len(j["omega"]) == 3 and len(j["fe_omega"]) == 3 and j["held"] == ["motor"]' &&
  "$flexsim" spectrum c.yaml --format json --count 4 "${short[@]}" >spectrum.json 2>>stderr &&
  json spectrum.json 'len(j["eigenvalues"]) == 4 and all(len(e) == 2 for e in j["eigenvalues"])
    and len(j["damping_ratio"]) == 4 and len(j["errors"]) == 4' &&
  "$flexsim" equilibrium c.yaml --format json >eq.json 2>>stderr && json eq.json '"fe" in j and len(j["fe"]) > 0'; then
  ok "modes, spectrum and equilibrium --format json are strict JSON with their keys"
else
  fail "the analysis verbs' JSON: $(cat stderr modes.json spectrum.json eq.json | head -c 800)"
fi
# spectrum labels each pole, gives its share of the force's step response and a settling
# bound; a modal arm's poles beyond the modes its basis lacks are "truncation".
if "$flexsim" spectrum c.yaml --format json >modal.json 2>stderr &&
  json modal.json 'j["sources"].count("instrument") == 1 and j["response"]["reading"] == "contact_force"
    and abs(j["response"]["final"] - 2) < 1e-9 and j["settling_estimate"]["time"] > 0 and j["truncation_frequency"] > 0
    and all(s == "truncation" for s, e in zip(j["sources"], j["eigenvalues"]) if e[1] >= j["truncation_frequency"])
    and "truncation" in j["sources"] and len(j["response"]["amplitudes"]) == len(j["eigenvalues"])' &&
  "$flexsim" spectrum c.yaml "${short[@]}" --format json >full.json 2>>stderr &&
  json full.json 'j["truncation_frequency"] is None and "truncation" not in j["sources"]'; then
  ok "spectrum: poles labelled (arm, instrument, truncation), their force amplitudes and a settling bound"
else
  fail "spectrum's labels: $(cat stderr modal.json | head -c 800)"
fi
finish
