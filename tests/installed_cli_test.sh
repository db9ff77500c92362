#!/usr/bin/env bash
# The installed onb as a user runs it: from another working directory,
# --help succeeds, a bad flag exits 2 with one line on stderr, and check runs
# the kernels the binary carries.
# Usage: installed_cli_test.sh <prefix>
set -u
onb=$1/bin/onb
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failed=0
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

if "$onb" --help >help.txt 2>stderr.txt; then
    grep -q "check" help.txt || bad "--help does not name the check subcommand"
else
    bad "--help exited $? ($(cat stderr.txt))"
fi

# expect_usage_error <args...>: exit 2 and one line on stderr.
expect_usage_error() {
    "$onb" "$@" >stdout.txt 2>stderr.txt
    local rc=$?
    [ "$rc" -eq 2 ] || bad "onb $*: exit $rc, expected 2"
    [ "$(wc -l <stderr.txt)" -eq 1 ] || bad "onb $*: $(wc -l <stderr.txt) lines on stderr, expected one"
}
expect_usage_error --bogus
expect_usage_error check --bogus
grep -q -- "--bogus" stderr.txt || bad "check --bogus: stderr '$(cat stderr.txt)' does not name the flag"

if "$onb" check --count 2000 >check.txt 2>&1; then
    grep -q "all .* agree" check.txt || bad "check: $(tail -3 check.txt)"
else
    bad "check exited $? ($(tail -3 check.txt))"
fi

echo "installed cli: $failed failed"
[ "$failed" -eq 0 ]
