#!/usr/bin/env bash
# Every public header compiles on its own (it includes what it uses).
# Usage: compile_alone.sh CXX SRC BUILD "EIGEN_INCLUDE_DIRS" (CMake's list, ;-separated)
set -uo pipefail
cxx=$1
src=$2
build=$3
includes=()
IFS=';' read -ra dirs <<<"${4:-}"
for d in "${dirs[@]}"; do [[ -n $d ]] && includes+=("-I$d"); done
cd "$src/include"
status=0
for h in $(find flexarm -name '*.hpp' | sort); do
  if ! echo "#include <$h>" | "$cxx" -std=c++17 -fsyntax-only -x c++ -I"$src/include" -I"$build/include" \
       "${includes[@]}" - 2>"$build/header_check.err"; then
    echo "FAIL: $h does not compile alone:"; head -5 "$build/header_check.err"; status=1
  else
    echo "ok   $h"
  fi
done
exit $status
