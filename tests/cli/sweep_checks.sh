#!/usr/bin/env bash
# flexsim sweep: a deterministic plan; every task's metrics those of a single run; the same
# table from one process, two, and two shards merged; an interrupted sweep resumed gives the
# same bytes; refused tasks are rows; random draws reproduce; bad sweep files are refused by
# file, line and key. Usage: sweep_checks.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
cd "$work" || exit 1
gain_grid 3 "final_contact_force, force_error, overshoot, settling_time, peak_torque, spectral_abscissa, exit" >grid.yaml

# 1. The plan: ids in the order of nested loops, the same bytes every time.
"$flexsim" sweep plan grid.yaml -o plan1.csv >/dev/null && "$flexsim" sweep plan grid.yaml >plan2.csv &&
  cmp -s plan1.csv plan2.csv && [[ $(rows plan1.csv) -eq 9 ]] && head -3 plan1.csv | tail -2 | cut -d, -f1-3 |
  tr '\n' ' ' | grep -q "^1,5,0 2,5,2 " && ok "the plan: 9 tasks, nested loops, deterministic" || fail "plan: $(head -4 plan1.csv)"

# 2. One process, two, and two shards merged: the same table.
"$flexsim" sweep run grid.yaml -o one.csv --jobs 1 >/dev/null 2>stderr || fail "sweep --jobs 1: $(cat stderr)"
"$flexsim" sweep run grid.yaml -o two.csv --jobs 2 >/dev/null 2>stderr || fail "sweep --jobs 2: $(cat stderr)"
"$flexsim" sweep run grid.yaml -o s1.csv --shard 1/2 >/dev/null && "$flexsim" sweep run grid.yaml -o s2.csv --shard 2/2 >/dev/null &&
  "$flexsim" sweep merge s2.csv s1.csv -o merged.csv >/dev/null || fail "shards and merge"
cmp -s one.csv two.csv && cmp -s one.csv merged.csv && [[ $(rows one.csv) -eq 9 ]] &&
  ok "--jobs 1, --jobs 2 and --shard 1/2 + 2/2 + merge: the same bytes" || fail "tables differ: $(diff one.csv two.csv | head -5)"

# 3. Every task's metrics are a single run's (`flexsim run --set … --format json`), to the last
#    bit; a refused task (K_s = -3: 1 + K_s <= 0) is a row with exit 2 and flexsim's message.
/usr/bin/python3 - "$flexsim" "$pds" one.csv <<'PY' && ok "metrics equal single runs'; refused tasks are rows" || fail "metrics against single runs"
import csv, json, subprocess, sys
flexsim, pds, table = sys.argv[1:]
rows = list(csv.DictReader(open(table)))
assert [int(r["id"]) for r in rows] == list(range(1, 10))
for r in rows:
    sets = ["--set", "solver.t_end=0.3", "--set", f"controller.kp={r['controller.kp']}", "--set", f"controller.ks={r['controller.ks']}"]
    p = subprocess.run([flexsim, "run", pds, "-o", "single.csv", "--format", "json", *sets], capture_output=True, text=True)
    if r["controller.ks"] == "-3":
        assert p.returncode == 2 and r["exit"] == "2", (p.returncode, r)
        assert "flexsim: " + r["message"] in p.stderr, (r["message"], p.stderr)
        assert r["final_contact_force"] == "" and r["spectral_abscissa"] == ""
        continue
    assert p.returncode == 0 and r["exit"] == "0" and r["message"] == "", (p.stderr, r)
    j = json.loads(p.stdout)
    for metric, key in [("final_contact_force", "final_force"), ("force_error", "force_error"), ("overshoot", "overshoot")]:
        assert float(r[metric]) == j[key], (metric, r[metric], j[key])
    assert (r["settling_time"] == "") == (j["settling_time"] is None)
    torque = [float(x["tau"]) for x in csv.DictReader(open("single.csv"))]
    assert float(r["peak_torque"]) == max(abs(t) for t in torque)
    s = subprocess.run([flexsim, "spectrum", pds, "--format", "json", *sets], capture_output=True, text=True, check=True)
    assert float(r["spectral_abscissa"]) == json.loads(s.stdout)["spectral_abscissa"]
PY

# 3b. A task whose run fails (IDA allowed one step between rows) is a row with exit 3 and the
#     single run's message; the sweep itself succeeds.
cat >fails.yaml <<YAML
base: $pds
set: {solver.t_end: 0.05, solver.method: ida}
grid:
  solver.max_steps: [1, 100000]
metrics: [final_contact_force, exit]
YAML
if "$flexsim" sweep run fails.yaml -o fails.csv >/dev/null 2>stderr; then
  "$flexsim" run "$pds" --set solver.t_end=0.05 --set solver.method=ida --set solver.max_steps=1 -o f.csv -q 2>single
  single_code=$?
  /usr/bin/python3 - fails.csv single "$single_code" <<'PY' && ok "a failed task: exit 3, the run's message; the others run" || fail "failed task row: $(cat fails.csv)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
single = open(sys.argv[2]).read()
assert int(sys.argv[3]) == 3, sys.argv[3]
assert rows[0]["exit"] == "3" and rows[0]["final_contact_force"] == "", rows[0]
assert rows[0]["message"].startswith("solver failure at t = ") and "flexsim: " + rows[0]["message"] in single, (rows[0], single)
assert rows[1]["exit"] == "0" and rows[1]["final_contact_force"] != "", rows[1]
PY
else
  fail "a sweep with a failing task: $(cat stderr)"
fi

# 4. Again without --resume is refused (the earlier results are kept); with it nothing reruns.
expect 2 "--resume continues it" "a second run over earlier results" "$flexsim" sweep run grid.yaml -o one.csv &&
  cmp -s one.csv two.csv && ok "a second run without --resume is refused, the results kept"
"$flexsim" sweep run grid.yaml -o one.csv --resume >out 2>&1 && grep -q "0 run now" out && cmp -s one.csv two.csv &&
  ok "--resume on a finished sweep runs nothing, writes the same table" || fail "resume finished: $(cat out)"

# 5. Interrupted (SIGINT) mid-sweep, then resumed: the same bytes as an uninterrupted sweep.
cat >slow.yaml <<YAML
base: $pds
set: {solver.t_end: 1.0, solver.method: ida}
grid:
  controller.kp: [10, 15, 20, 25, 30, 35, 40, 45]
metrics: [final_contact_force, overshoot, exit]
YAML
"$flexsim" sweep run slow.yaml -o whole.csv --jobs 2 >/dev/null 2>&1 || fail "the uninterrupted slow sweep"
set -m  # job control: a background job would otherwise start with SIGINT ignored
"$flexsim" sweep run slow.yaml -o cut.csv --jobs 2 >/dev/null 2>&1 &
sweep_pid=$!
set +m
for _ in $(seq 2400); do compgen -G "cut.csv.tasks/*.row" >/dev/null && break; sleep 0.05; done
kill -INT $sweep_pid
wait $sweep_pid
code=$?
sleep 0.5  # the workers go with it (SIGTERM at their parent's death)
done_before=$(ls cut.csv.tasks/*.row 2>/dev/null | wc -l)
leftovers=$(ls -a cut.csv.tasks | grep -vc '^\.*$\|\.row$')
if [[ $code -eq 130 && ! -e cut.csv && $done_before -ge 1 && $done_before -lt 8 && $leftovers -eq 0 ]]; then
  "$flexsim" sweep run slow.yaml -o cut.csv --jobs 2 --resume >out 2>&1 && grep -q "$((8 - done_before)) run now" out &&
    cmp -s cut.csv whole.csv && ok "SIGINT after $done_before of 8 tasks, then --resume: the same bytes" ||
    fail "resumed table: $(cat out); $(diff cut.csv whole.csv | head -4)"
else
  fail "interrupted sweep: exit $code, $done_before tasks kept, $leftovers temporary files, table $(ls cut.csv 2>&1)"
fi

# 6. Random draws: a seed reproduces its tasks, another gives others; a Latin hypercube puts one
#    sample in each stratum of each key.
random() {
  cat <<YAML
base: $pds
random:
  samples: $2
  seed: $1
  latin_hypercube: $3
  keys:
    controller.kp: {uniform: [10, 30]}
    controller.kd: {loguniform: [1, 100]}
metrics: [spectral_abscissa]
YAML
}
random 7 20 false >r7.yaml && random 7 20 false >r7b.yaml && random 8 20 false >r8.yaml && random 7 10 true >lhs.yaml
"$flexsim" sweep plan r7.yaml | cut -d, -f1-3 >p7 && "$flexsim" sweep plan r7b.yaml | cut -d, -f1-3 >p7b &&
  "$flexsim" sweep plan r8.yaml | cut -d, -f1-3 >p8 && cmp -s p7 p7b && ! cmp -s p7 p8 &&
  ok "a random sweep's seed reproduces its tasks, another seed draws others" || fail "random plans"
"$flexsim" sweep plan lhs.yaml >plhs && /usr/bin/python3 - plhs <<'PY' && ok "latin hypercube: one sample per stratum" || fail "latin hypercube"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
kp = sorted(int((float(r["controller.kp"]) - 10) / 20 * 10) for r in rows)
kd = sorted(int(math.log(float(r["controller.kd"])) / math.log(100) * 10) for r in rows)
assert kp == list(range(10)) and kd == list(range(10)), (kp, kd)
PY
"$flexsim" sweep run r7.yaml -o spectral.csv >/dev/null && [[ $(rows spectral.csv) -eq 20 ]] &&
  head -1 spectral.csv | grep -qx "id,controller.kp,controller.kd,spectral_abscissa,exit,message" &&
  ok "spectral metrics alone" || fail "spectral sweep: $(head -3 spectral.csv)"

# 6b. A zip's keys step together, as one axis outside the grid's.
printf 'base: %s\nzip:\n  controller.kp: [10, 20]\n  controller.kd: {from: 5, to: 15, count: 2}\ngrid:\n  controller.ks: [0, 1]\nmetrics: [exit]\n' "$pds" >zip.yaml
"$flexsim" sweep plan zip.yaml | cut -d, -f1-4 | tr '\n' ' ' |
  grep -qx "id,controller.kp,controller.kd,controller.ks 1,10,5,0 2,10,5,1 3,20,15,0 4,20,15,1 " &&
  ok "a zip's keys step together, outside the grid" || fail "zip plan: $("$flexsim" sweep plan zip.yaml 2>&1)"
printf 'base: %s\nzip:\n  controller.kp: [10, 20]\n  controller.kd: [5]\n' "$pds" >zip_bad.yaml
expect 2 "zip_bad.yaml:4:18: zip.controller.kd: has 1 values and controller.kp 2" "a zip of unequal lists" \
  "$flexsim" sweep plan zip_bad.yaml && ok "a zip of unequal lists"

# 7. Bad sweep files: by file, line and key, before any task runs.
printf 'base: %s\ngrid:\n  controller.kp: [1, 2]\nmetric: [exit]\n' "$pds" >typo.yaml
expect 2 "typo.yaml:4:1: metric" "an unknown key" "$flexsim" sweep run typo.yaml -o t.csv && [[ ! -e t.csv && ! -e t.csv.tasks ]] &&
  ok "an unknown key: file:line:column, nothing written"
printf 'base: %s\ngrid:\n  controller.kp: []\n' "$pds" >empty.yaml
expect 2 "empty.yaml:3:18: grid.controller.kp: an empty list" "an empty list" "$flexsim" sweep plan empty.yaml && ok "an empty list of values"
printf 'base: %s\nrandom: {samples: 3, keys: {controller.kp: {uniform: [2, 1]}}}\ngrid: {controller.kd: [1]}\n' "$pds" >both.yaml
expect 2 "a sweep has either a grid (and zip) or random draws" "grid and random" "$flexsim" sweep plan both.yaml && ok "grid and random at once"
printf 'base: nowhere.yaml\ngrid: {controller.kp: [1]}\n' >nobase.yaml
expect 2 "nowhere.yaml" "a missing base" "$flexsim" sweep plan nobase.yaml && ok "a missing base config"
printf 'base: %s\ngrid: {controller.kp: [1]}\nmetrics: [overshot]\n' "$pds" >metric.yaml
expect 2 "'overshot' is not a metric" "an unknown metric" "$flexsim" sweep plan metric.yaml && ok "an unknown metric"
expect 2 "--shard 3/2" "a shard beyond n" "$flexsim" sweep run grid.yaml -o x.csv --shard 3/2 && ok "--shard 3/2"
expect 2 "is the input 'grid.yaml'" "the sweep file as results" "$flexsim" sweep run grid.yaml -o grid.yaml &&
  ok "the results never replace the sweep file"
finish
