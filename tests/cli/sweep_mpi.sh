#!/usr/bin/env bash
# flexsim sweep run under mpirun (Open MPI): the same table as one process, from 1, 2 and 3
# ranks (more ranks than cores: --oversubscribe); --jobs refused there; rank 0's refusals once.
# Run as root in CI, which Open MPI allows only when asked (OMPI_ALLOW_RUN_AS_ROOT*).
# Usage: sweep_mpi.sh FLEXSIM ROOT MPIEXEC
source "$(dirname "$0")/lib.sh"
mpiexec=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$work" || exit 1
gain_grid 4 "final_contact_force, overshoot, spectral_abscissa, exit" >grid.yaml
"$flexsim" sweep run grid.yaml -o one.csv --jobs 1 >/dev/null || fail "one process"
for n in 1 2 3; do
  if "$mpiexec" --bind-to none -n $n "$flexsim" sweep run grid.yaml -o "mpi$n.csv" >out 2>&1 && cmp -s one.csv "mpi$n.csv"; then
    grep -q "$n MPI ranks" out && ok "mpirun -n $n: the same table as one process" || fail "mpirun -n $n: $(cat out)"
  else
    fail "mpirun -n $n: $(head -c 600 out); $(diff one.csv "mpi$n.csv" | head -4)"
  fi
done
[[ $(grep -c "^sweep " out) -eq 1 ]] && ok "only rank 0 reports" || fail "reports: $(cat out)"
"$mpiexec" -n 2 "$flexsim" sweep run grid.yaml -o jobs.csv --jobs 2 >out 2>&1
[[ $? -ne 0 ]] && grep -q "under mpirun each rank is one worker" out && ok "--jobs under mpirun is refused" || fail "--jobs: $(cat out)"
"$mpiexec" -n 2 "$flexsim" sweep run grid.yaml -o mpi2.csv >out 2>&1
[[ $? -ne 0 && $(grep -c "holds the task results of an earlier sweep" out) -eq 1 ]] && cmp -s one.csv mpi2.csv &&
  ok "a second run without --resume: refused once, by rank 0; the results kept" || fail "rerun: $(cat out)"
"$mpiexec" -n 2 "$flexsim" sweep run grid.yaml -o mpi2.csv --resume >out 2>&1 && grep -q "0 run now" out &&
  cmp -s one.csv mpi2.csv && ok "--resume under mpirun" || fail "resume: $(cat out)"
finish
