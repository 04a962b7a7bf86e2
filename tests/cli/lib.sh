# Helpers of the CLI safety scripts (sourced): each check runs in a fresh temporary directory.
# Expects $1 = FLEXSIM, $2 = ROOT; defines flexsim, root, work, pds, short and the functions below.
set -u
flexsim=$(realpath "$1")
root=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { passes=$((passes + 1)); echo "ok   $*"; }
pds="$root/data/morita2002/pds_step.yaml"
short=(--set solver.t_end=0.01 --set discretization.elements=2 --set discretization.modes=all)

# A fresh directory with a copy of the config as c.yaml; `saved` keeps its bytes to compare.
fresh() {
  dir="$work/case$((passes + failures))"
  mkdir -p "$dir" && cd "$dir" || exit 1
  cp "$pds" c.yaml && cp "$pds" saved.yaml
}
# expect EXPECTED_RC FRAGMENT NAME CMD...: the exit code, and a fragment of stderr.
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
# Rows of a CSV besides its header.
rows() { echo $(($(wc -l <"$1") - 1)); }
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
# Waits until a temporary file exists in this directory, i.e. the output is open (up to 120 s:
# a loaded machine or a sanitizer build is slow to get there).
wait_for_temps() { for _ in $(seq 2400); do [[ -n "$(temps)" ]] && return 0; sleep 0.05; done; return 1; }
# The summary line of a script.
finish() {
  echo "$passes passed, $failures failed"
  [[ $failures -eq 0 ]]
}
# A sweep file over K_p (COUNT log-spaced from 5 to 80) and K_s in {0, 2, -3} (-3: refused) on the
# PDS step over 0.3 s: gain_grid COUNT METRICS > file.
gain_grid() {
  cat <<YAML
base: $pds
set: {solver.t_end: 0.3}
grid:
  controller.kp: {from: 5, to: 80, count: $1, scale: log}
  controller.ks: [0, 2, -3]
metrics: [$2]
YAML
}
