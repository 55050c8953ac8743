#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The format check of the test command: every C++ file under include/, examples/ and tests/ is
# as Debian's clang-format 14 formats it with .clang-format. With --fix, formats them instead.
#   tests/format.sh [--fix]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fmt=$(command -v clang-format-14 || true)
[ -n "$fmt" ] || { echo "format.sh: needs clang-format-14 (Debian package clang-format-14; cmake/install-deps.sh test installs it)" >&2; exit 2; }
mapfile -t files < <(cd "$root" && find include examples tests -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort)
cd "$root"
if [[ "${1:-}" == "--fix" ]]; then
  "$fmt" -i "${files[@]}"
  exit 0
fi
if ! "$fmt" --dry-run --Werror "${files[@]}" 2>/tmp/hifes-format.$$; then
  head -n 40 /tmp/hifes-format.$$ >&2
  rm -f /tmp/hifes-format.$$
  echo "format.sh: the files above are not formatted; run tests/format.sh --fix" >&2
  exit 1
fi
rm -f /tmp/hifes-format.$$
echo "format.sh: ${#files[@]} files formatted as clang-format 14 does" >&2
