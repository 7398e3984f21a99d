#!/usr/bin/env bash
# Checks (default) or applies (--fix) the house format (.clang-format) on
# every C++ source of the repository. Exit 0: formatted; 1: some file differs
# (the check prints clang-format's diagnostics with file and line); 2:
# clang-format-14 missing (scripts/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
formatter=clang-format-14
if ! command -v "$formatter" >/dev/null; then
  echo "check-format: $formatter not found (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
# The tracked sources in a git checkout (not build trees or scratch files);
# every source below the code folders otherwise (an exported tree).
files=()
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  while IFS= read -r f; do files+=("$f"); done < <(git ls-files -- src include apps tests bench fuzz | grep -E '\.(cpp|h)$' | sort)
else
  while IFS= read -r f; do files+=("$f"); done < <(find src include apps tests bench fuzz -type f \( -name '*.cpp' -o -name '*.h' \) | sort)
fi
if [[ ${#files[@]} -eq 0 ]]; then
  echo "check-format: no C++ sources found below $(pwd)" >&2
  exit 1
fi
if [[ "${1:-}" == "--fix" ]]; then
  "$formatter" -i "${files[@]}"
  exit 0
fi
if ! "$formatter" --dry-run -Werror "${files[@]}"; then
  echo "check-format: files above differ from .clang-format; run 'make format'" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
