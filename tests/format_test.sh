#!/usr/bin/env bash
# The C++ is formatted as .clang-format says (clang-format 14, Debian's
# clang-format): `clang-format --dry-run -Werror` over every tracked .cpp and
# .hpp of src/, tests/ and tools/. A file that drifts fails it; so must a
# planted one (a copy of a source with its indentation broken), or the check
# proves nothing.
# Usage: format_test.sh <clang-format> <repository root>
set -u
clang_format=$1 root=$2
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init format
cd "$root" || exit 1
mapfile -t files < <(git ls-files 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'tools/*.cpp' 'tools/*.hpp')
if [ "${#files[@]}" -lt 50 ]; then bad "only ${#files[@]} C++ files found under src/, tests/, tools/"; fi
if "$clang_format" --style=file --dry-run -Werror "${files[@]}" 2>"$work/format.txt"; then ok; else
    bad "not formatted ($(grep -c 'error:' "$work/format.txt") places; run: clang-format -i on them): $(head -3 "$work/format.txt")"
fi
cd "$work" || exit 1
cp "$root/.clang-format" .
sed 's/^    /  /' "$root/src/onb/onb.hpp" >planted.hpp
if "$clang_format" --style=file --dry-run -Werror planted.hpp 2>/dev/null; then bad "a planted misformat passed"; else ok; fi
cd "$root" && lib_summary
