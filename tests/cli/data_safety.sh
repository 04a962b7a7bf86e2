#!/usr/bin/env bash
# Data safety of the flexsim CLI (issue 7): outputs never destroy a user's files, failures and
# interruptions keep the complete rows, the time grid is exact, YAML is strict, runs are
# bounded, messages are safe to print. Every check runs in a fresh temporary directory.
# Usage: data_safety.sh FLEXSIM ROOT
source "$(dirname "$0")/harness.sh"
pds="$root/data/morita2002/pds_step.yaml"
short=(--set solver.t_end=0.01 --set discretization.elements=2 --set discretization.modes=all)

# A fresh directory with a copy of the config as c.yaml; `saved` keeps its bytes to compare.
fresh() {
  dir="$work/case$((passes + failures))"
  mkdir -p "$dir" && cd "$dir" || exit 1
  cp "$pds" c.yaml && cp "$pds" saved.yaml
}
# run EXPECTED_RC FRAGMENT CMD...: the exit code, and a fragment of stderr.
expect() {
  local rc=$1 fragment=$2 name=$3
  shift 3
  "$@" >stdout 2>stderr
  local got=$?
  if [[ $got -ne $rc ]]; then fail "$name: exit $got, expected $rc: $(head -c 400 stderr)"; return 1; fi
  if [[ "$(cat stderr)" != *"$fragment"* ]]; then fail "$name: message lacks '$fragment': $(head -c 400 stderr)"; return 1; fi
  return 0
}
untouched() { cmp -s c.yaml saved.yaml; }
# The temporary files flexsim would leave: hidden ".<name>.XXXXXX.tmp".
temps() { ls -a | grep -E '^\..+\.[A-Za-z0-9]{6}\.tmp$'; }
# Every line of a CSV has as many fields as its header and the file ends with a newline.
complete_rows() {
  [[ -s "$1" && "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" == '\n' ]] || return 1
  awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$1"
}
# Every row's t is exactly k·Δt (Δt = $2), as Python parses both.
grid_exact() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
dt = float(sys.argv[2])
t = rows[0].index("t")
for k, r in enumerate(rows[1:]):
    assert float(r[t]) == k * dt, (k, r[t], k * dt)
PY
}

# ---------------------------------------------------------------- 1. outputs
fresh
expect 2 "'c.yaml' is the input 'c.yaml'" "-o CONFIG" "$flexsim" run c.yaml -o c.yaml "${short[@]}" &&
  untouched && [[ -z "$(temps)" && ! -e c.partial.csv ]] && ok "-o the config itself: refused, config untouched" ||
  fail "-o the config itself"

fresh
cp c.yaml x.csv && cp c.yaml x.saved
expect 2 "the default trace name (<config stem>.csv): 'x.csv' is the input 'x.csv'" "config x.csv" \
  "$flexsim" run x.csv "${short[@]}" && cmp -s x.csv x.saved && [[ -z "$(temps)" ]] &&
  ok "a config named x.csv run without -o: refused, untouched" || fail "config named x.csv"

fresh
printf '  file: c.yaml\n' >>c.yaml && cp c.yaml saved.yaml
expect 2 "c.yaml:$(wc -l <c.yaml):9: output.file: 'c.yaml' is the input" "output.file = config" "$flexsim" run c.yaml "${short[@]}" &&
  untouched && ok "output.file naming the config: refused with its line" || fail "output.file naming the config"

fresh
ln c.yaml hard.csv
expect 2 "is the input 'c.yaml'" "hard link" "$flexsim" run c.yaml -o hard.csv "${short[@]}" && untouched &&
  ok "-o a hard link of the config (same inode): refused" || fail "-o hard link of the config"

fresh
ln -s c.yaml link.csv
expect 2 "'link.csv' (-> 'c.yaml') is the input" "symlink to config" "$flexsim" run c.yaml -o link.csv "${short[@]}" &&
  untouched && [[ -L link.csv ]] && ok "-o a symlink to the config: refused" || fail "-o symlink to the config"

fresh
mkdir -p real sub && echo "old trace" >real/trace.csv && ln -s ../real/trace.csv sub/link.csv
if "$flexsim" run c.yaml -q -o sub/link.csv "${short[@]}" 2>stderr && [[ -L sub/link.csv ]] &&
  [[ "$(head -c 2 real/trace.csv)" == "t," ]] && complete_rows real/trace.csv && [[ -z "$(cd real && temps)" ]]; then
  ok "-o a (relative) symlink: written through to its target, the link kept"
else
  fail "write through a symlink: $(cat stderr); $(ls -la sub real)"
fi

fresh
mkdir out && touch out/keep
for o in out out/ . ..; do  # a 1000 s run: refused at once, not after the run
  expect 2 "directory" "-o $o" timeout 60 "$flexsim" run c.yaml -o "$o" --set solver.t_end=1000 --set solver.method=ida &&
    [[ "$(ls -a out | tr '\n' ' ')" == ". .. keep " && -z "$(temps)" ]] && ok "-o $o: refused before the run" ||
    fail "-o $o: $(ls -a out)"
done

fresh
expect 2 "-o: the trace path is empty" "-o ''" "$flexsim" run c.yaml -o "" "${short[@]}" && ok "-o '': refused" ||
  fail "-o ''"
expect 2 "--set output.file" "--set output.file=" "$flexsim" run c.yaml --set output.file= "${short[@]}" &&
  ok "--set output.file= (empty): refused, naming --set" || fail "--set output.file="

fresh
expect 2 "No such file or directory" "missing dir" "$flexsim" run c.yaml -o nowhere/x.csv "${short[@]}" &&
  [[ ! -e nowhere ]] && ok "-o in a missing directory: refused with the reason" || fail "-o in a missing directory"

fresh
if mknod dev c 1 3 2>/dev/null; then
  expect 2 "'dev' is a character device" "char device" "$flexsim" run c.yaml -o dev "${short[@]}" && [[ -c dev ]] &&
    [[ -z "$(temps)" ]] && ok "-o a character device (mknod): refused, the node kept" || fail "-o char device"
  mkfifo fifo && expect 2 "'fifo' is a FIFO" "fifo" "$flexsim" run c.yaml -o fifo "${short[@]}" && [[ -p fifo ]] &&
    ok "-o a FIFO: refused" || fail "-o FIFO"
  mkdir -p p && mknod p/t.partial.csv c 1 3 &&
    expect 2 "the partial trace must be a regular file" "partial is a device" "$flexsim" run c.yaml -o p/t.csv "${short[@]}" &&
    [[ -c p/t.partial.csv ]] && ok "a device at the partial-trace name: refused up front" || fail "partial device"
else
  echo "skip character device checks: mknod is not permitted here"
fi
expect 2 "'/dev/null' is a character device" "/dev/null" "$flexsim" run c.yaml -o /dev/null "${short[@]}" &&
  [[ -c /dev/null ]] && ok "-o /dev/null: refused, still a device" || fail "-o /dev/null"

# A write error (the file-size limit, EFBIG, as a full disk gives ENOSPC): exit 3 with the
# reason, the old file untouched, the complete rows written kept, no temporary file left.
fresh
echo "old results" >big.csv && echo "user's own" >big.csv.tmp
(
  trap '' XFSZ
  ulimit -f 200
  exec "$flexsim" run c.yaml -q -o big.csv --set solver.t_end=3 --set discretization.elements=2 --set discretization.modes=all
) >stdout 2>stderr
rc=$?
if [[ $rc -eq 3 && "$(cat stderr)" == *"'big.csv': writing the trace failed: File too large"* &&
      "$(cat big.csv)" == "old results" && "$(cat big.csv.tmp)" == "user's own" && -z "$(temps)" ]] &&
  complete_rows big.partial.csv && grid_exact big.partial.csv 0.001; then
  ok "write error: exit 3 with the reason, old file untouched, $(($(wc -l <big.partial.csv) - 1)) complete rows kept"
else
  fail "write error: exit $rc, $(cat stderr); $(ls -a)"
fi

# A full disk (ENOSPC) on a small tmpfs, where mounting one is permitted.
fresh
mkdir disk
if mount -t tmpfs -o size=256k tmpfs disk 2>/dev/null; then
  echo "old results" >disk/full.csv
  "$flexsim" run c.yaml -q -o disk/full.csv --set solver.t_end=3 --set discretization.elements=2 --set discretization.modes=all >stdout 2>stderr
  rc=$?
  if [[ $rc -eq 3 && "$(cat stderr)" == *"'disk/full.csv': writing the trace failed: No space left on device"* &&
        "$(cat disk/full.csv)" == "old results" && -z "$(cd disk && temps)" ]] && complete_rows disk/full.partial.csv &&
    grid_exact disk/full.partial.csv 0.001; then
    ok "disk full: exit 3 with the reason, old file untouched, $(($(wc -l <disk/full.partial.csv) - 1)) complete rows kept"
  else
    fail "disk full: exit $rc, $(cat stderr); $(ls -a disk)"
  fi
  umount disk
else
  echo "skip the full-disk check: mounting a tmpfs is not permitted here (the file-size limit above covers the path)"
fi

# Standard output that cannot be written is a failure in every verb.
fresh
for verb in "equilibrium c.yaml" "equilibrium c.yaml --format json" "validate c.yaml" "run c.yaml -o t.csv"; do
  # shellcheck disable=SC2086
  "$flexsim" $verb "${short[@]}" >/dev/full 2>stderr
  rc=$?
  [[ $rc -eq 3 && "$(cat stderr)" == *"standard output: No space left on device"* ]] && ok "$verb >/dev/full: exit 3" ||
    fail "$verb >/dev/full: exit $rc, $(cat stderr)"
done
complete_rows t.csv && ok "the trace of a run whose summary failed is complete" || fail "trace after stdout failure"

fresh
expect 2 "the static state is not finite" "json nan" "$flexsim" equilibrium c.yaml --format json \
  --set contact.desired_force=1e308 && [[ ! -s stdout ]] && ok "equilibrium json of a non-finite state: exit 2, no output" ||
  fail "equilibrium json nan: $(cat stdout)"

# Modes: a new trace gets 0666 less the umask; a replaced one keeps its mode. A user's
# <name>.tmp is never touched.
fresh
echo "user's own" >m.csv.tmp && echo "old" >kept.csv && chmod 600 kept.csv
(umask 027 && "$flexsim" run c.yaml -q -o m.csv "${short[@]}") && "$flexsim" run c.yaml -q -o kept.csv "${short[@]}"
[[ "$(stat -c %a m.csv)" == 640 && "$(stat -c %a kept.csv)" == 600 && "$(cat m.csv.tmp)" == "user's own" &&
  -z "$(temps)" ]] && ok "modes: new 0640 under umask 027, replaced keeps 0600; <name>.tmp untouched" ||
  fail "modes: $(stat -c '%n %a' m.csv kept.csv)"

# ---------------------------------------------------------------- 2. interruption
# Job control on: a background job of a script would otherwise start with SIGINT ignored
# (and flexsim leaves an ignored signal ignored).
set -m
for sig in INT TERM; do
  fresh
  echo "old results" >long.csv && echo "user's own" >long.csv.tmp
  "$flexsim" run c.yaml -q -o long.csv --set solver.t_end=1000 --set solver.method=ida 2>stderr &
  pid=$!
  for _ in $(seq 100); do [[ -n "$(temps)" ]] && break; sleep 0.1; done
  sleep 1
  kill -s "$sig" $pid
  wait $pid
  rc=$?
  want=$([[ $sig == INT ]] && echo 130 || echo 143)
  if [[ $rc -eq $want && "$(cat stderr)" == *"interrupted by SIG$sig"* && "$(cat stderr)" == *"long.partial.csv"* &&
        "$(cat long.csv)" == "old results" && "$(cat long.csv.tmp)" == "user's own" && -z "$(temps)" ]] &&
    complete_rows long.partial.csv && grid_exact long.partial.csv 0.001; then
    ok "SIG$sig: exit $rc, $(($(wc -l <long.partial.csv) - 1)) complete rows kept, no temporary file"
  else
    fail "SIG$sig: exit $rc, $(cat stderr); $(ls -a)"
  fi
done

# A second signal while a row is long in coming (exact propagation's set-up at N = 250 takes
# seconds) ends the run at once: no temporary file, no partial trace, the old file kept.
fresh
echo "old results" >slow.csv
"$flexsim" run c.yaml -q -o slow.csv --set solver.method=exact --set discretization.elements=250 --set discretization.modes=all 2>stderr &
pid=$!
for _ in $(seq 100); do [[ -n "$(temps)" ]] && break; sleep 0.1; done
sleep 0.3
begin=$(date +%s.%N)
kill -s INT $pid && sleep 0.3 && kill -s INT $pid
wait $pid
rc=$?
took=$(awk -v a="$begin" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
if [[ $rc -eq 130 && "$(cat stderr)" == *"stopping at the next output row"* && -z "$(temps)" && ! -e slow.partial.csv &&
      "$(cat slow.csv)" == "old results" ]] && awk -v t="$took" 'BEGIN { exit !(t < 3) }'; then
  ok "a second SIGINT: ends the run at once ($took s), temporary file removed, old file kept"
else
  fail "second SIGINT: exit $rc after $took s, $(cat stderr); $(ls -a)"
fi

# A background job that starts with SIGINT ignored keeps ignoring it (and SIGTERM works).
fresh
set +m
"$flexsim" run c.yaml -q -o ign.csv --set solver.t_end=1000 --set solver.method=ida 2>stderr &
pid=$!
sleep 1
kill -s INT $pid
sleep 0.5
if kill -0 $pid 2>/dev/null; then
  kill -s TERM $pid
  wait $pid
  rc=$?
  [[ $rc -eq 143 && -f ign.partial.csv ]] && ok "an inherited SIG_IGN for SIGINT is respected" ||
    fail "inherited SIG_IGN: exit $rc"
else
  wait $pid
  fail "a background job with SIGINT ignored was stopped by SIGINT"
fi

# ---------------------------------------------------------------- 3. the time grid
fresh
for method in exact ida; do
  for t_end in 0.049999999999 4.999999999999; do
    if "$flexsim" run c.yaml -q -o grid.csv --set solver.method=$method --set discretization.elements=2 --set discretization.modes=all \
      --set solver.t_end=$t_end 2>stderr && grid_exact grid.csv 0.001; then
      ok "$method: t_end = $t_end runs, every t is kΔt ($(($(wc -l <grid.csv) - 1)) rows)"
    else
      fail "$method: t_end = $t_end, just below a row: $(cat stderr)"
    fi
  done
  # 1e-12 and 5e-13 off the row t = 0.01: the old loop crashed, or stamped the row 0.0099999999995.
  for start in 0.009999999999 0.0099999999995 0.0100000000005 0.010000000001; do
    if "$flexsim" run c.yaml -q -o grid.csv --set solver.method=$method --set discretization.elements=2 --set discretization.modes=all \
      --set solver.t_end=0.03 --set "disturbance.torque_pulses=[{start: $start, end: 0.02, torque: 1}]" 2>stderr &&
      grid_exact grid.csv 0.001 &&
      /usr/bin/python3 - grid.csv <<'PY'; then
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
d = rows[0].index("tau_disturbance")
# The row at 0.01 lies within rounding of the jump: the left limit (off); 0.011 is on.
assert float(rows[11][d]) == 0.0 and float(rows[12][d]) == 1.0, (rows[11][d], rows[12][d])
PY
      ok "$method: a pulse at $start (rounding off a row): runs, t = kΔt, the row there is the left limit"
    else
      fail "$method: pulse at $start: $(cat stderr)"
    fi
  done
done

# ---------------------------------------------------------------- 4. YAML, --set
fresh
cp "$root/tests/config/alias.yaml" alias.yaml  # kp: &gain 20, kd: *gain; pulses [&pulse {...}, *pulse]
# Each edit through an alias changes its own key only: the other place keeps a valid value,
# so the error names the key edited (before, both changed and the first was named).
expect 2 "--set controller.kd: must be > 0" "alias kd" "$flexsim" validate alias.yaml --set controller.kd=0 &&
  ok "--set through a scalar alias edits that key only" || fail "--set through a scalar alias"
expect 2 "--set disturbance.torque_pulses[1].end: must be greater than start" "alias pulse" \
  "$flexsim" validate alias.yaml --set "disturbance.torque_pulses[1].end=0.5" &&
  ok "--set through a list-item alias edits that item only" || fail "--set through a list alias"
"$flexsim" validate alias.yaml --set controller.kp=30 >/dev/null 2>stderr && ok "--set on an anchored key" ||
  fail "--set on an anchored key: $(cat stderr)"
expect 2 "--set solver.t_end=: no value" "empty --set" "$flexsim" run alias.yaml --set solver.t_end= -o x.csv &&
  [[ ! -e x.csv ]] && ok "--set key= (empty): refused" || fail "--set key="
expect 2 "flexsim: --set controller: controller.a: unknown key" "--set section" \
  "$flexsim" validate alias.yaml --set "controller={a: 1}" && ok "an error inside a --set value names the --set" ||
  fail "--set value error"
expect 2 "--set discretization.elements: '020'" "--set octal" "$flexsim" validate alias.yaml \
  --set discretization.elements=020 && ok "--set elements=020: refused (not octal)" || fail "--set octal"

# ---------------------------------------------------------------- 5. limits
fresh
start=$(date +%s)
for verb in validate run; do
  expect 2 "of memory" "N = 1e6 $verb" "$flexsim" $verb c.yaml --set discretization.elements=1000000 --set discretization.modes=all &&
    [[ ! -e c.csv && -z "$(temps)" ]] && ok "$verb N = 1e6: refused with the estimate: $(cut -c1-150 stderr)" ||
    fail "$verb N = 1e6"
done
# Not a speed claim (benchmarks make those): a guard that the refusal comes before the work,
# which would take over 8 GB and many minutes; generous for a loaded machine or a sanitizer build.
(($(date +%s) - start < 300)) && ok "the N = 1e6 refusals come before the work" || fail "N = 1e6 refusals took over 300 s"
# A lower limit (ulimit -v) is this machine's limit too. AddressSanitizer reserves terabytes of
# address space for its shadow memory, so a limited address space cannot start it at all
# (scripts/test-sanitizers.sh sets ASAN_OPTIONS): there the case is skipped.
if [[ -n "${ASAN_OPTIONS:-}" ]]; then
  echo "skip ulimit -v: AddressSanitizer cannot run in a limited address space"
else
  expect 2 "more than this machine allows" "ulimit" bash -c "ulimit -v 400000 && exec \"$flexsim\" validate c.yaml \
    --set discretization.elements=300 --set discretization.modes=all --set solver.method=exact" &&
    ok "ulimit -v: the exact N = 300 run is refused" || fail "ulimit -v"
fi
expect 2 "more than output.max_rows = 10" "max_rows" "$flexsim" run c.yaml --set output.max_rows=10 "${short[@]}" -o r.csv &&
  [[ ! -e r.csv ]] && ok "output.max_rows refuses a longer trace" || fail "max_rows"
"$flexsim" run c.yaml -q --set output.max_rows=11 "${short[@]}" -o r.csv && [[ $(wc -l <r.csv) -eq 12 ]] &&
  ok "output.max_rows = rows: runs" || fail "max_rows = rows"
"$flexsim" validate c.yaml >stdout && grep -q "5001 rows" stdout && grep -q "of memory" stdout &&
  ok "validate reports rows and memory: $(tail -1 stdout)" || fail "validate report: $(cat stdout)"

# ---------------------------------------------------------------- 6. messages
fresh
expect 2 "nothing.yaml: cannot open the config file: No such file or directory" "missing config" \
  "$flexsim" run nothing.yaml && ok "a missing config: the reason" || fail "missing config"
mkdir cfgdir
expect 2 "cfgdir: is a directory, not a config file" "dir config" "$flexsim" validate cfgdir &&
  ok "a directory as config" || fail "directory as config"
printf '\r\r\r' >cr.yaml
expect 2 "cr.yaml:1: a line ends with a bare CR" "CR-only" "$flexsim" validate cr.yaml && ok "a CR-only file" ||
  fail "CR-only file"
printf 'model: morita2002\ncontr\001oller\033[31m: 1\n' >ctl.yaml
expect 2 'contr\x01oller\x1b[31m: unknown key' "control chars" "$flexsim" validate ctl.yaml &&
  ! grep -q $'\001' stderr && ok "control characters in a key are escaped" || fail "control characters: $(od -c stderr | head)"
{
  printf 'model: "'
  head -c 100000 /dev/zero | tr '\0' 'x'
  printf '"\n'
} >long.yaml
expect 2 "… (100000 bytes)" "long value" "$flexsim" validate long.yaml && (($(wc -c <stderr) < 600)) &&
  ok "a 100 kB value is cut in the message ($(wc -c <stderr) bytes)" || fail "long value: $(wc -c <stderr) bytes"
head -c 5000000 /dev/zero | tr '\0' '#' >huge.yaml
expect 2 "larger than 4 MiB" "huge config" "$flexsim" validate huge.yaml && ok "a 5 MB config: refused" || fail "huge config"
"$flexsim" validate <(cat c.yaml) >/dev/null 2>stderr && ok "a config from a pipe (process substitution)" ||
  fail "config from a pipe: $(cat stderr)"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
