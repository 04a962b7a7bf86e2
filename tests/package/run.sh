#!/usr/bin/env bash
# Installs the built flexarm into a fresh prefix and builds and runs tests/package against it
# (flexarm_DIR points into the prefix, never at the build tree). Usage: run.sh BUILD_DIR SRC_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/include/flexarm/flexarm.hpp"
test -f "$work/prefix/include/flexarm/version.hpp"
cmake -S "$src/tests/package" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -Dflexarm_DIR="$work/prefix/lib/cmake/flexarm" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
