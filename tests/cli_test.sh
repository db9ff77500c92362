#!/usr/bin/env bash
# The onb command line as a user runs it: good input, every kind of malformed
# input (exit 2, one line naming file and line, no output file), bad flags.
# Usage: cli_test.sh <path to onb> <tests/data>
set -u
onb=$1
data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
passed=0
failed=0

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

# expect_error <name> <expected exit> <stderr pattern> -- <args...>
expect_error() {
    local name=$1 code=$2 pattern=$3
    shift 4
    rm -f out.txt
    "$onb" "$@" >stdout.txt 2>stderr.txt
    local rc=$?
    local lines
    lines=$(wc -l <stderr.txt)
    if [ "$rc" -ne "$code" ]; then bad "$name: exit $rc, expected $code ($(cat stderr.txt))"; return; fi
    if ! grep -q -- "$pattern" stderr.txt; then bad "$name: stderr '$(cat stderr.txt)' lacks '$pattern'"; return; fi
    if [ "$lines" -ne 1 ]; then bad "$name: $lines lines on stderr, expected one"; return; fi
    if [ -e out.txt ] || ls ./*.onb-partial >/dev/null 2>&1; then bad "$name: left an output file"; return; fi
    ok
}

# A good file: one line out per vector, six numbers each.
if "$onb" frames --method branchless --input "$data/good.txt" --output out.txt 2>stderr.txt; then
    n=$(wc -l <out.txt)
    fields=$(awk '{ if (NF != 6) bad = 1 } END { print bad ? "no" : "yes" }' out.txt)
    # +x: s = 1, a = -1, b = 1 * 0 * -1 = -0, b1 = (1 - 1, -0, -1), b2 = (-0, 1, -0).
    plus_x=$(sed -n 3p out.txt)
    if [ "$n" -eq 5 ] && [ "$fields" = yes ] && [ "$plus_x" = "0 -0 -1 -0 1 -0" ]; then ok; else bad "good file: $n lines, fields $fields, +x '$plus_x'"; fi
else
    bad "good file: exit $? ($(cat stderr.txt))"
fi

# Every method runs on the good file.
for m in branchless revised frisvad hughes-moller frisvad-max stark continuous; do
    if "$onb" frames --method "$m" --input "$data/good.txt" --output "out-$m.txt" 2>/dev/null && [ "$(wc -l <"out-$m.txt")" -eq 5 ]; then ok; else bad "method $m"; fi
done

# Malformed inputs.
printf '1 0 0\n1 2\n' >two.txt
printf '1 0 0\n1 2 3 4\n' >four.txt
printf '0 0 1\n\n# c\n1e999 0 0\n' >overflow.txt
printf '1 0 x\n' >word.txt
printf '1,0,0\n' >commas.txt
printf '' >empty.txt
printf '# nothing\n\n# here\n' >comments.txt
printf '1 0 0\n\0\0\0\n' >binary.bin
expect_error "two numbers" 2 "two.txt:2: expected three numbers, found 2" -- frames --input two.txt --output out.txt
expect_error "four numbers" 2 "four.txt:2: more than three numbers" -- frames --input four.txt --output out.txt
expect_error "overflow" 2 "overflow.txt:4: number '1e999' does not fit in float32" -- frames --input overflow.txt --output out.txt
expect_error "word" 2 "word.txt:1: 'x' is not a number" -- frames --input word.txt --output out.txt
expect_error "commas" 2 "commas.txt:1:" -- frames --input commas.txt --output out.txt
expect_error "binary" 2 "binary.bin:2: binary data" -- frames --input binary.bin --output out.txt
expect_error "missing file" 2 "nope.txt: cannot open" -- frames --input nope.txt --output out.txt
expect_error "directory" 2 "is a directory" -- frames --input "$work" --output out.txt
expect_error "unknown method" 2 "unknown method 'fast'" -- frames --method fast --input "$data/good.txt" --output out.txt
expect_error "unwritable output" 2 "cannot write output" -- frames --input "$data/good.txt" --output /nonexistent/dir/out.txt
expect_error "bad flag" 2 "--bogus" -- frames --bogus --input "$data/good.txt" --output out.txt
expect_error "no subcommand" 2 "subcommand" --
expect_error "bad count" 2 "--count" -- check --count 0
expect_error "missing device" 3 "no Vulkan device 7" -- check --device 7 --count 10
expect_error "unknown device name" 3 "no Vulkan device matches 'geforce-9999'" -- check --device geforce-9999 --count 10

# Empty and comment-only files are valid: no vectors, an empty output.
for f in empty.txt comments.txt; do
    if "$onb" frames --input "$f" --output out.txt 2>/dev/null && [ -f out.txt ] && [ ! -s out.txt ]; then ok; else bad "$f"; fi
done

# --help succeeds and names the subcommands.
if "$onb" --help | grep -q "check" && "$onb" frames --help | grep -q -- "--method"; then ok; else bad "--help"; fi

# devices lists lavapipe; check names it and agrees.
if "$onb" devices | grep -q "llvmpipe"; then ok; else bad "devices"; fi
if "$onb" check --count 5000 >check.txt 2>&1 && grep -q "llvmpipe" check.txt && grep -q "all .* agree" check.txt; then ok; else bad "check: $(tail -3 check.txt)"; fi

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
