# Sourced by the CLI check scripts (SCRIPT FLEXSIM ROOT): $flexsim and $root from the arguments,
# a temporary $work directory removed on exit, and the ok/fail counters the scripts report.
set -u
flexsim=$(realpath "$1")
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { passes=$((passes + 1)); echo "ok   $*"; }
