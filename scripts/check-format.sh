#!/usr/bin/env bash
# Checks the tracked C++ sources and headers against .clang-format without changing them.
#   check-format.sh [FILE...]   default: every tracked *.cpp, *.hpp and *.h
# Exit 0: all formatted; 1: lists the files that need formatting (clang-format -i FILE formats
# one); 2: no clang-format, or no such file. The style's options are clang-format 14's (Debian 12's package,
# which scripts/install-deps.sh installs); set CLANG_FORMAT to run another binary.
set -euo pipefail
clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" >/dev/null; then
  echo "check-format.sh: $clang_format not found (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
version=$("$clang_format" --version)
[[ $version =~ version\ 14\. ]] || echo "check-format.sh: note: .clang-format is written for clang-format 14; this is $version" >&2
if (($#)); then
  files=("$@")
else
  cd "$(dirname "$0")/.."
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h')
fi
for f in "${files[@]}"; do
  [[ -f $f ]] || { echo "check-format.sh: $f: no such file" >&2; exit 2; }
done
unformatted=()
for f in "${files[@]}"; do
  "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if ((${#unformatted[@]})); then
  echo "check-format.sh: ${#unformatted[@]} of ${#files[@]} files need formatting (clang-format -i FILE):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "check-format.sh: ${#files[@]} checked, all formatted"
