#!/usr/bin/env bash
# A contact that opens, end to end: the trace's columns, the events file and the summary; a
# chattering run stops with its rows and events kept; what cannot run is refused before any
# output. Usage: contact_checks.sh FLEXSIM ROOT
source "$(dirname "$0")/lib.sh"
approach="$root/data/morita2002/pds_approach.yaml"

# 1. The trace gains gap and contact, an events file lies beside it, the summary counts.
cd "$work" || exit 1
if "$flexsim" run "$approach" --set solver.t_end=0.2 -q -o a.csv 2>stderr; then
  /usr/bin/python3 - a.csv a_events.csv a.csv.json <<'PY' && ok "trace, events and sidecar of a unilateral run" || fail "unilateral outputs"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert "gap" in rows[0] and "contact" in rows[0], rows[0].keys()
assert abs(float(rows[0]["gap"]) - 5e-3) < 1e-15 and rows[0]["contact"] == "0", rows[0]
assert all(float(r["contact_force"]) >= -1e-9 for r in rows)
assert all(float(r["contact_force"]) == 0.0 for r in rows if r["contact"] == "0")
events = list(csv.reader(open(sys.argv[2])))
assert events[0] == ["t", "event", "normal_velocity_before", "normal_velocity_after", "impulse", "contact"], events[0]
assert events[1][1] == "impact" and float(events[1][4]) > 0 and events[1][5] == "1", events[1]
assert all(e[1] in ("impact", "capture", "close", "release") for e in events[1:])
c = json.load(open(sys.argv[3]))["summary"]["contact"]
assert c["type"] == "unilateral" and c["impacts"] == sum(e[1] in ("impact", "capture") for e in events[1:]), c
assert c["releases"] == sum(e[1] == "release" for e in events[1:]) and c["events_file"] == "a_events.csv", c
PY
else
  fail "unilateral run: $(cat stderr)"
fi
"$flexsim" run "$approach" --set solver.t_end=0.2 >summary 2>&1 && grep -q "contact           unilateral: .* impacts" summary &&
  grep -q "events            pds_approach_events.csv" summary && ok "the text summary's contact lines" || fail "text summary: $(cat summary)"

# 2. More switches than solver.max_events: exit 3 naming the chattering and the capture
#    velocity; the rows and the events so far kept as partials.
mkdir "$work/chatter" && cd "$work/chatter" || exit 1
if expect 3 "chatters" "max_events" "$flexsim" run "$approach" --set solver.max_events=3 -q -o c.csv; then
  grep -q "contact.capture_velocity" stderr && [[ -f c.partial.csv && -f c_events.partial.csv && ! -e c.csv ]] &&
    [[ $(rows c_events.partial.csv) -eq 4 ]] && complete_rows c.partial.csv && ok "max_events: exit 3, partials kept" ||
    fail "max_events partials: $(ls) $(cat stderr)"
fi

# 3. A trace streamed to stdout has no events file; the run still counts them.
mkdir "$work/stream" && cd "$work/stream" || exit 1
"$flexsim" run "$approach" --set solver.t_end=0.15 -q -o /dev/stdout >stream.csv 2>stderr &&
  [[ $(ls | grep -c events) -eq 0 ]] && head -1 stream.csv | grep -q ",gap,contact$" && ok "streamed trace, no events file" ||
  fail "streamed unilateral run: $(cat stderr)"

# 4. Refused before any output: a gap where no hub is free; exact with a prescribed motion;
#    the continuum reference of a unilateral contact. auto runs IDA where exact cannot.
mkdir "$work/refuse" && cd "$work/refuse" || exit 1
rotation="$root/data/arm/morita_prescribed_rotation.yaml"
expect 2 "neither free" "gap without a free hub" "$flexsim" run "$rotation" --set contact.type=unilateral \
  --set initial.gap=1e-3 -o r.csv && [[ -z "$(ls ./*.csv 2>/dev/null)" ]] && ok "gap without a free hub: exit 2, nothing written"
expect 2 "exact cannot run a unilateral contact with a prescribed motion" "exact with a motion" "$flexsim" run "$rotation" \
  --set contact.type=unilateral --set solver.method=exact -o r.csv && [[ -z "$(ls ./*.csv 2>/dev/null)" ]] &&
  ok "exact with a prescribed motion: exit 2, nothing written"
"$flexsim" run "$rotation" --set contact.type=unilateral --set solver.t_end=0.05 -o r.csv >summary 2>&1 &&
  grep -q "method            ida (auto: a unilateral contact's switches are found on the closed loop's modes" summary &&
  ok "auto runs IDA under a prescribed motion" || fail "auto with a motion: $(cat summary)"
expect 2 "the continuum reference holds the tip on the surface" "reference" "$flexsim" reference "$approach" -o ref.csv &&
  [[ ! -e ref.csv ]] && ok "reference of a unilateral contact refused"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
