#!/usr/bin/env bash
# Installs the Debian packages flexarm needs; does nothing for those already present.
#   install-deps.sh          build, run and test, the Python module (pybind11, NumPy, pytest),
#                            flexsim sweep's MPI engine (Open MPI), and clang-format
#                            (scripts/check-format.sh)
#   install-deps.sh --fuzz   also clang, its runtimes and OpenMP (SUNDIALS needs it), for scripts/fuzz.sh (CI)
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libsundials-dev libsuitesparse-dev catch2
          libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libbenchmark-dev libspectra-dev python3-matplotlib python3-scipy
          python3-hypothesis python3-yaml clang-format
          python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest libopenmpi-dev openmpi-bin)
[[ "${1:-}" == "--fuzz" ]] && packages+=(clang libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
