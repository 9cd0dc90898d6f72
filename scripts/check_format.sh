#!/usr/bin/env bash
# Fails, naming the files, when a tracked C++ file differs from what clang-format (.clang-format
# at the root) makes of it. Fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.cpp' '*.hpp' '*.h')
if ((${#bad[@]})); then
  echo "check_format: ${#bad[@]} file(s) not clang-formatted:"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: $(git ls-files '*.cpp' '*.hpp' '*.h' | wc -l) files clang-formatted"
