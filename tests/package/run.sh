#!/usr/bin/env bash
# Configures, builds and runs tests/package (a project of a user's own) against flexarm's package.
# Usage: run.sh BUILD_DIR SRC_DIR WHERE CONSUMER
#   WHERE     install: cmake --install into a fresh prefix, flexarm_DIR in the prefix (never the
#             build tree); build-tree: flexarm_DIR is BUILD_DIR itself, nothing installed
#   CONSUMER  core: no component, and yaml-cpp made unfindable (CMAKE_DISABLE_FIND_PACKAGE);
#             config: COMPONENTS config; unknown: COMPONENTS no_such_component, which must fail
#             to configure with a message naming it
set -euo pipefail
build=$(cd "$1" && pwd)
src=$2
where=$3
consumer=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case $where in
  install)
    cmake --install "$build" --prefix "$work/prefix" >/dev/null
    test -f "$work/prefix/include/flexarm/flexarm.hpp"
    test -f "$work/prefix/include/flexarm/version.hpp"
    package_dir=$work/prefix/lib/cmake/flexarm ;;
  build-tree) package_dir=$build ;;
  *) echo "run.sh: WHERE is install or build-tree, not $where" >&2; exit 2 ;;
esac
args=(-S "$src/tests/package" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -Dflexarm_DIR="$package_dir")
case $consumer in
  core) args+=(-DCONSUMER=core -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON) ;;
  config) args+=(-DCONSUMER=config) ;;
  unknown)
    if cmake "${args[@]}" -DCONSUMER=no_such_component >"$work/log" 2>&1; then
      echo "run.sh: find_package(flexarm COMPONENTS no_such_component) succeeded" >&2; exit 1
    fi
    message=$(tr -s '[:space:]' ' ' <"$work/log")  # CMake wraps the package's message
    [[ $message == *"no_such_component: no such component"* ]] || { cat "$work/log" >&2; exit 1; }
    message=${message#*Reason given by package: }
    echo "refused: ${message%% -- Configuring incomplete*}"
    exit 0 ;;
  *) echo "run.sh: CONSUMER is core, config or unknown, not $consumer" >&2; exit 2 ;;
esac
cmake "${args[@]}" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
