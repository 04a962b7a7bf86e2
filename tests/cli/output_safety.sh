#!/usr/bin/env bash
# Nothing a user has is lost: outputs that name a descriptor are streamed (never renamed over
# what the descriptor points to), an earlier partial trace is never replaced, every signal that
# would end flexsim keeps the rows of every verb that writes (or ends it at once when there are
# none), a file-size limit and a closed pipe are write failures, derived names fit, messages
# echo names escaped. Usage: output_safety.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
long_ida=(--set solver.t_end=1000 --set solver.method=ida)
# A run that writes well over a pipe's buffer (3001 rows of about 300 bytes).
rows3=(--set solver.t_end=3 --set discretization.elements=2 --set discretization.modes=all)

# ---------------------------------------------------------------- 1. descriptors are streams
fresh
"$flexsim" run c.yaml -q -o plain.csv "${short[@]}"
printf 'line1\nline2\n' >log.txt
"$flexsim" run c.yaml -q -o /dev/stdout "${short[@]}" >>log.txt 2>stderr
rc=$?
if [[ $rc -eq 0 && "$(head -2 log.txt)" == $'line1\nline2' ]] && tail -n +3 log.txt | cmp -s - plain.csv &&
  [[ -z "$(temps)" && ! -e stdout.partial.csv ]]; then
  ok "-o /dev/stdout >> log.txt: appended after the earlier lines, the same bytes as a file"
else
  fail "-o /dev/stdout >> log.txt: exit $rc, $(cat stderr); $(head -3 log.txt)"
fi

fresh
"$flexsim" run c.yaml -q -o plain.csv "${short[@]}"
for path in /dev/stderr /dev/fd/2 /proc/self/fd/2; do
  echo "errors so far" >errs.log
  "$flexsim" run c.yaml -q -o $path "${short[@]}" 2>>errs.log
  rc=$?
  [[ $rc -eq 0 && "$(head -1 errs.log)" == "errors so far" ]] && tail -n +2 errs.log | cmp -s - plain.csv &&
    ok "-o $path 2>> errs.log: appended" || fail "-o $path 2>> errs.log: exit $rc; $(head -c 300 errs.log)"
done
echo "kept" >three.log
"$flexsim" run c.yaml -q -o /dev/fd/3 "${short[@]}" 3>>three.log 2>stderr
[[ $? -eq 0 && "$(head -1 three.log)" == kept ]] && tail -n +2 three.log | cmp -s - plain.csv &&
  ok "-o /dev/fd/3 3>> three.log: appended" || fail "-o /dev/fd/3: $(cat stderr)"
ln -s /dev/stdout out.csv
echo "kept" >four.log
"$flexsim" run c.yaml -q -o out.csv "${short[@]}" >>four.log 2>stderr
[[ $? -eq 0 && -L out.csv && "$(head -1 four.log)" == kept ]] && tail -n +2 four.log | cmp -s - plain.csv &&
  ok "-o a symlink to /dev/stdout: a stream too, the link kept" || fail "-o link to /dev/stdout: $(cat stderr)"

# Without -q the summary goes to stderr, not into the stream (nor to a replaced inode).
fresh
echo "line1" >log.txt
"$flexsim" run c.yaml -o /dev/stdout "${short[@]}" >>log.txt 2>stderr
rc=$?
tail -n +2 log.txt >trace.csv
[[ $rc -eq 0 && "$(cat stderr)" == *"flexsim run c.yaml"* && "$(head -c 2 trace.csv)" == t, ]] && complete_rows trace.csv &&
  ok "-o /dev/stdout without -q: the summary on stderr, the stream pure CSV" || fail "summary with a stream: $(head -c 300 stderr)"

# Into a pipe: the rows arrive whole; a reader that goes away is a write failure (exit 3).
fresh
"$flexsim" run c.yaml -q -o plain.csv "${rows3[@]}"
"$flexsim" run c.yaml -q -o /dev/stdout "${rows3[@]}" 2>stderr | cat >piped.csv
rc=${PIPESTATUS[0]}
[[ $rc -eq 0 ]] && cmp -s piped.csv plain.csv && ok "-o /dev/stdout | cat: exit 0, the same bytes" ||
  fail "-o /dev/stdout into a pipe: exit $rc, $(cat stderr)"
"$flexsim" run c.yaml -q -o /dev/stdout "${rows3[@]}" 2>stderr | head -c 1000 >/dev/null
rc=${PIPESTATUS[0]}
[[ $rc -eq 3 && "$(cat stderr)" == *"Broken pipe"* && "$(cat stderr)" == *"went to /dev/stdout"* ]] &&
  ok "-o /dev/stdout | head: exit 3, 'Broken pipe', says where the rows went" || fail "stream to a closed pipe: exit $rc, $(cat stderr)"

# Descriptors that cannot take a trace are refused up front, naming why; nothing is touched.
fresh
echo "read only" >ro.txt
expect 2 "descriptor 3 is not open for writing" "read-only fd" "$flexsim" run c.yaml -o /dev/fd/3 "${short[@]}" 3<ro.txt &&
  [[ "$(cat ro.txt)" == "read only" ]] && ok "-o /dev/fd/3 3< file: refused (read only)" || fail "read-only descriptor"
expect 2 "names descriptor 9, which is not open" "closed fd" "$flexsim" run c.yaml -o /dev/fd/9 "${short[@]}" &&
  ok "-o /dev/fd/9 (not open): refused" || fail "closed descriptor"
expect 2 "is the input 'c.yaml'" "stream into the config" "$flexsim" run c.yaml -o /dev/fd/3 "${short[@]}" 3>>c.yaml &&
  untouched && ok "-o /dev/fd/3 3>> CONFIG: refused, the config untouched" || fail "stream into the config"
sleep 30 >other.log &
other=$!
expect 2 "is a descriptor of another process" "other process" "$flexsim" run c.yaml -o /proc/$other/fd/1 "${short[@]}" &&
  [[ ! -s other.log ]] && ok "-o /proc/PID/fd/1 of another process: refused" || fail "another process's descriptor"
kill $other
wait $other 2>/dev/null
expect 2 "is in /proc" "in /proc" "$flexsim" run c.yaml -o /proc/self/status "${short[@]}" && ok "-o /proc/self/status: refused" ||
  fail "a /proc file"
# A streamed trace has no directory for a default field file; a relative one is from here.
expect 2 "name it with output.field.file" "field beside a stream" "$flexsim" run c.yaml -q -o /dev/stdout "${short[@]}" \
  --set output.field.stations=3 && ok "a streamed trace with the default field file: refused" || fail "field beside a stream"
"$flexsim" run c.yaml -q -o /dev/stdout "${short[@]}" --set output.field.stations=3 --set output.field.file=f.csv >s.csv 2>stderr &&
  complete_rows f.csv && complete_rows s.csv && ok "a streamed trace with output.field.file=f.csv: f.csv here" ||
  fail "stream with a field file: $(cat stderr)"

# ---------------------------------------------------------------- 2. partial traces
# An earlier partial is never replaced: the rows go to the next free name, which the message gives.
fresh
printf 'rows from an earlier interrupted run\n' >keep.partial.csv
for n in 1 2; do
  expect 3 "are in keep.partial.$n.csv" "partial $n" bash -c "ulimit -f 200 && exec \"$flexsim\" run c.yaml -q -o keep.csv ${rows3[*]}" &&
    complete_rows keep.partial.$n.csv || fail "second partial $n: $(ls)"
done
[[ "$(cat keep.partial.csv)" == "rows from an earlier interrupted run" && -z "$(temps)" ]] &&
  ok "an existing keep.partial.csv kept; the new rows in keep.partial.1.csv, then .2" || fail "existing partial: $(ls -a)"
# A failure before a row is complete keeps no header-only file and says so (the messages go
# through a pipe: the file-size limit of 0 would stop them in a file too).
bash -c "ulimit -f 0 && exec \"$flexsim\" run c.yaml -q -o none.csv ${rows3[*]}" 2>&1 | cat >stderr
rc=${PIPESTATUS[0]}
[[ $rc -eq 3 && "$(cat stderr)" == *"no row written before the failure, so nothing is kept"* && ! -e none.partial.csv &&
  -z "$(temps)" ]] && ok "a failure before any row on disk: no partial, 'nothing is kept'" ||
  fail "failure with no rows: exit $rc, $(cat stderr); $(ls -a)"

# ---------------------------------------------------------------- 3. names
# A legal 250-byte name: its temporary and partial names are shortened to fit, not refused.
fresh
name=$(printf 'n%.0s' $(seq 246)).csv
"$flexsim" run c.yaml -q -o "$name" "${short[@]}" --set output.field.stations=3 2>stderr && complete_rows "$name" &&
  field=$(ls | grep '_field.csv$') && complete_rows "$field" && [[ ${#field} -le 255 && -z "$(temps)" ]] &&
  ok "a 250-byte -o name: written, its field file a ${#field}-byte name" || fail "250-byte name: $(cat stderr); $(ls)"
rm -f "$name" ./*_field.csv
bash -c "ulimit -f 200 && exec \"$flexsim\" run c.yaml -q -o \"$name\" ${rows3[*]}" 2>stderr
rc=$?
partial=$(ls | grep 'partial.csv$')
[[ $rc -eq 3 && ${#partial} -le 255 && -n "$partial" && -z "$(temps)" ]] && complete_rows "$partial" &&
  ok "its partial: a ${#partial}-byte name" || fail "250-byte name's partial: $(cat stderr); $(ls -a)"
# A config from a pipe has a number for a name: no default output name is made of it.
fresh
expect 2 "is a pipe or a descriptor" "config from a pipe" "$flexsim" run <(cat c.yaml) "${short[@]}" &&
  [[ -z "$(ls | grep -v -e c.yaml -e saved.yaml -e stdout -e stderr)" ]] && ok "run <(cat c.yaml): refused, nothing written" ||
  fail "default name from a pipe: $(ls)"
"$flexsim" run <(cat c.yaml) -q -o p.csv "${short[@]}" && complete_rows p.csv && ok "run <(cat c.yaml) -o p.csv: runs" ||
  fail "pipe config with -o"
# output.field.file is relative to the trace's directory, like its default.
fresh
mkdir results
"$flexsim" run c.yaml -q -o results/run1.csv "${short[@]}" --set output.field.stations=3 --set output.field.file=field.csv 2>stderr &&
  complete_rows results/field.csv && [[ ! -e field.csv ]] && ok "output.field.file=field.csv beside -o results/run1.csv" ||
  fail "field file directory: $(cat stderr); $(ls -R)"
# Messages and the summary echo a name escaped: no raw control or non-UTF-8 byte.
fresh
esc=$'e\033[31m\xff.yaml'
cp c.yaml "$esc"
"$flexsim" run "$esc" -o x.csv "${short[@]}" >stdout 2>stderr
[[ $? -eq 0 && "$(cat stdout)" == *'flexsim run e\x1b[31m\xff.yaml'* ]] && ! LC_ALL=C grep -q $'\033' stdout &&
  ! LC_ALL=C grep -aq $'\xff' stdout &&
  ok "the run summary escapes the config's name" || fail "summary escape: $(od -c stdout | head -3)"
expect 2 '\xff' "non-UTF-8 value" "$flexsim" validate c.yaml --set $'model=m\xff' && ! LC_ALL=C grep -aq $'\xff' stderr &&
  ok "a non-UTF-8 byte in a value is escaped in the message" || fail "non-UTF-8 value: $(od -c stderr | head -3)"

# ---------------------------------------------------------------- 4. signals
set -m  # job control: a background job would otherwise start with SIGINT ignored
# wait_exit PID: its exit status; under job control `wait` also returns 128 + SIGSTOP (147) when it
# sees the job stopped by kill -STOP before the SIGCONT, and the job then still runs.
wait_exit() {
  local rc
  while true; do
    wait "$1"
    rc=$?
    [[ $rc -eq 147 ]] && kill -0 "$1" 2>/dev/null && continue
    return $rc
  done
}
# Every signal that would end a run keeps its rows: the partial, exit 128 + n, no temporary
# file, an old trace and a user's <name>.tmp untouched. The runs go in parallel, each in its own
# directory; SIGPIPE (kill -PIPE) is ignored.
fresh
base=$PWD
declare -A pid
for sig in INT TERM HUP QUIT USR1 USR2 ALRM PIPE; do
  mkdir "$base/$sig" && cd "$base/$sig" && cp ../c.yaml .
  echo "old results" >s.csv && echo "user's own" >s.csv.tmp
  "$flexsim" run c.yaml -q -o s.csv "${long_ida[@]}" 2>stderr &
  pid[$sig]=$!
done
for sig in "${!pid[@]}"; do (cd "$base/$sig" && wait_for_temps); done
sleep 0.5
for sig in "${!pid[@]}"; do kill -s $sig ${pid[$sig]}; done
sleep 0.5
kill -0 ${pid[PIPE]} 2>/dev/null && ok "kill -PIPE: ignored, the run goes on" || fail "kill -PIPE ended the run"
kill -s TERM ${pid[PIPE]}
for sig in "${!pid[@]}"; do
  wait ${pid[$sig]}
  rc=$?
  cd "$base/$sig"
  want=$((128 + $(kill -l $sig))) name=SIG$sig
  [[ $sig == PIPE ]] && want=143 name=SIGTERM
  if [[ $rc -eq $want && "$(cat stderr)" == *"interrupted by $name after the row at t = "* && -z "$(temps)" &&
        "$(cat s.csv)" == "old results" && "$(cat s.csv.tmp)" == "user's own" ]] &&
    complete_rows s.partial.csv && grid_exact s.partial.csv 0.001; then
    ok "$name: exit $rc, $(rows s.partial.csv) complete rows kept, no temporary file"
  else
    fail "$name: exit $rc, $(cat stderr); $(ls -a)"
  fi
done

# A file-size limit (ulimit -f) is a write failure: exit 3 and the partial, not death by SIGXFSZ.
fresh
bash -c "ulimit -f 500 && exec \"$flexsim\" run c.yaml -q -o fs.csv ${rows3[*]}" 2>stderr
rc=$?
[[ $rc -eq 3 && "$(cat stderr)" == *"File too large"* && -z "$(temps)" ]] && complete_rows fs.partial.csv &&
  ok "ulimit -f: exit 3, $(rows fs.partial.csv) rows kept" || fail "ulimit -f: exit $rc, $(cat stderr); $(ls -a)"
# A standard output closed early is exit 3 (the trace is complete), not death by SIGPIPE.
"$flexsim" run c.yaml -o t.csv "${short[@]}" 2>stderr | true
rc=${PIPESTATUS[0]}
[[ $rc -eq 3 && "$(cat stderr)" == *"Broken pipe"* ]] && complete_rows t.csv && ok "run … | true: exit 3, the trace complete" ||
  fail "stdout closed early: exit $rc, $(cat stderr)"

# A second signal while the first waits for the next row ends the run at once. Stopped, the
# run gets SIGINT and SIGTERM together; on SIGCONT the first asks to stop, the second ends it.
fresh
echo "old results" >two.csv
"$flexsim" run c.yaml -q -o two.csv "${long_ida[@]}" 2>stderr &
p=$!
wait_for_temps
sleep 0.5
kill -STOP $p && kill -INT $p && kill -TERM $p && kill -CONT $p
wait_exit $p
rc=$?
[[ $rc -eq 143 && "$(cat stderr)" == *"stopped at once; the rows so far are not kept"* && -z "$(temps)" &&
  ! -e two.partial.csv && "$(cat two.csv)" == "old results" ]] && ok "a second signal: at once, temporary removed, old file kept" ||
  fail "second signal: exit $rc, $(cat stderr); $(ls -a)"

# reference: a signal during the pole search ends it at once; while it writes, the rows are kept.
fresh
ref=(--set solver.t_end=100)
"$flexsim" reference c.yaml -q -o r.csv "${ref[@]}" 2>stderr &
p=$!
sleep 0.3
kill -INT $p
wait $p
rc=$?
[[ $rc -eq 130 && "$(cat stderr)" == *"nothing was written"* && -z "$(temps)" && ! -e r.partial.csv && ! -e r.csv ]] &&
  ok "reference, SIGINT during the pole search: at once, nothing written" || fail "reference early SIGINT: exit $rc, $(cat stderr); $(ls -a)"
"$flexsim" reference c.yaml -q -o r.csv "${ref[@]}" 2>stderr &
p=$!
wait_for_temps
sleep 0.1
kill -TERM $p
wait $p
rc=$?
[[ $rc -eq 143 && "$(cat stderr)" == *"interrupted by SIGTERM after the row at t = "* && -z "$(temps)" && ! -e r.csv ]] &&
  complete_rows r.partial.csv && grid_exact r.partial.csv 0.001 && ok "reference, SIGTERM while writing: $(rows r.partial.csv) rows kept" ||
  fail "reference SIGTERM: exit $rc, $(cat stderr); $(ls -a)"
# A verb that writes nothing (spectrum's dense eigensolve at N = 150 takes seconds): at once too.
"$flexsim" spectrum c.yaml --set discretization.modes=all --set discretization.elements=150 >/dev/null 2>stderr &
p=$!
sleep 0.5
begin=$(date +%s.%N)
kill -INT $p
wait $p
rc=$?
took=$(awk -v a="$begin" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
[[ $rc -eq 130 && "$(cat stderr)" == *"interrupted by SIGINT: stopped at once"* ]] && awk -v t="$took" 'BEGIN { exit !(t < 3) }' &&
  ok "spectrum, SIGINT during the eigensolve: ends at once ($took s) with a message" ||
  fail "spectrum SIGINT: exit $rc after $took s, $(cat stderr)"
# modes --shapes: stopped while it writes (a long shapes file), the rows so far are kept.
"$flexsim" modes c.yaml --set discretization.modes=all --count 100 --stations 10000 --shapes big.csv >/dev/null 2>stderr &
p=$!
wait_for_temps
sleep 0.05
kill -STOP $p && kill -HUP $p && kill -CONT $p
wait_exit $p
rc=$?
[[ $rc -eq 129 && "$(cat stderr)" == *"interrupted by SIGHUP after the row at mode "* && -z "$(temps)" && ! -e big.csv ]] &&
  complete_rows big.partial.csv && ok "modes --shapes, SIGHUP while writing: $(rows big.partial.csv) rows kept" ||
  fail "modes --shapes SIGHUP: exit $rc, $(cat stderr); $(ls -a)"
set +m

# ---------------------------------------------------------------- 5. reference rows
# Streamed as computed and bounded like a run; the default name from output.file's stem.
fresh
expect 2 "output.max_rows = 10" "reference max_rows" "$flexsim" reference c.yaml --set output.max_rows=10 "${short[@]}" &&
  [[ -z "$(ls -a | grep -i reference)" ]] && ok "reference: bounded by output.max_rows" || fail "reference max_rows"
"$flexsim" reference c.yaml --set output.file=.csv --set solver.t_end=0.05 >stdout 2>stderr &&
  complete_rows .csv_reference.csv && [[ $(rows .csv_reference.csv) -eq 51 && "$(cat stdout)" == *"(51 rows)"* ]] &&
  ok "reference with output.file=.csv: .csv_reference.csv, 51 rows" || fail "reference default name: $(cat stderr); $(ls -a)"

finish
