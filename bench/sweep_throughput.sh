#!/usr/bin/env bash
# A sweep's throughput: TASKS random (K_p, K_d) draws of Morita's PDS step (5 s, 5001 rows,
# exact), with --jobs 1 and --jobs 2 (and mpirun -n 2 where flexsim is built with Open MPI):
# tasks per second, the parallel efficiency, and the
# overhead per task beyond the task's own work (the sidecar's task_seconds: load, build, run,
# metrics), set against one `flexsim run` of the same config as a process.
#   bench/sweep_throughput.sh [FLEXSIM] [TASKS]
set -euo pipefail
here=$(dirname "$0")
flexsim=$(realpath "${1:-$here/../build/apps/flexsim/flexsim}")
tasks=${2:-1000}
config=$(realpath "$here/../data/morita2002/pds_step.yaml")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat >sweep.yaml <<YAML
base: $config
random:
  samples: $tasks
  seed: 1
  keys:
    controller.kp: {uniform: [10, 40]}
    controller.kd: {uniform: [5, 20]}
metrics: [final_contact_force, overshoot, settling_time, exit]
YAML
field() { /usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }
declare -A wall busy
for jobs in 1 2; do
  "$flexsim" sweep run sweep.yaml -o "r$jobs.csv" --jobs $jobs >/dev/null
  wall[$jobs]=$(field "r$jobs.csv.json" '["timing"]["wall_seconds"]')
  busy[$jobs]=$(field "r$jobs.csv.json" '["timing"]["task_seconds"]')
done
cmp -s r1.csv r2.csv || { echo "the tables of --jobs 1 and 2 differ" >&2; exit 1; }
mpi=""
if command -v mpirun >/dev/null && ldd "$flexsim" | grep -q libmpi; then  # flexsim built with Open MPI
  start=$(date +%s.%N)
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --bind-to none -n 2 "$flexsim" sweep run sweep.yaml \
    -o rmpi.csv >/dev/null
  process=$(echo "$(date +%s.%N) - $start" | bc)
  cmp -s r1.csv rmpi.csv || { echo "the tables of --jobs 1 and mpirun -n 2 differ" >&2; exit 1; }
  mpi=$(printf "  mpirun -n 2: %.2f s in the sweep (%.2f s with mpirun's start): %.2f of --jobs 2's time (goal <= 1.1)" \
    "$(field rmpi.csv.json '["timing"]["wall_seconds"]')" "$process" \
    "$(echo "$(field rmpi.csv.json '["timing"]["wall_seconds"]') / ${wall[2]}" | bc -l)")
fi
single=$( { /usr/bin/time -f %e "$flexsim" run "$config" -o one.csv -q; } 2>&1 )
awk -v n="$tasks" -v w1="${wall[1]}" -v w2="${wall[2]}" -v b1="${busy[1]}" -v b2="${busy[2]}" -v s="$single" \
    -v cores="$(nproc)" 'BEGIN {
  printf "%d tasks, Morita PDS step (5 s, exact), random K_p, K_d; %d cores, %s\n", n, cores, "'"$(uname -m)"'"
  printf "  --jobs 1: %.2f s, %.1f tasks/s; --jobs 2: %.2f s, %.1f tasks/s; parallel efficiency %.2f (goal >= 0.85)\n",
         w1, n / w1, w2, n / w2, w1 / (2 * w2)
  printf "  a task'"'"'s own work %.1f ms (load, build, run, metrics); overhead per task %.2f ms with --jobs 1, %.2f ms with --jobs 2 (goal < 5 ms)\n",
         1e3 * b1 / n, 1e3 * (w1 - b1) / n, 1e3 * (2 * w2 - b2) / n
  printf "  one flexsim run of the same config as a process: %.0f ms (the sweep saves its start-up and the trace)\n", 1e3 * s
}'
[[ -z $mpi ]] || echo "$mpi"
