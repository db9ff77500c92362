#!/usr/bin/env bash
# The installed onb as a user runs it: from another working directory,
# --help succeeds, a bad flag exits 2 with one line on stderr, and check runs
# the kernels the binary carries.
# Usage: installed_cli_test.sh <prefix>
set -u
onb=$1/bin/onb
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init "installed cli"

if "$onb" --help >help.txt 2>stderr.txt; then
    if grep -q "check" help.txt; then ok; else bad "--help does not name the check subcommand"; fi
else
    bad "--help exited $? ($(cat stderr.txt))"
fi

expect_error "--bogus" 2 "" -- --bogus
expect_error "check --bogus" 2 "--bogus" -- check --bogus

if "$onb" check --count 2000 >check.txt 2>&1; then
    if grep -q "all .* agree" check.txt; then ok; else bad "check: $(tail -3 check.txt)"; fi
else
    bad "check exited $? ($(tail -3 check.txt))"
fi

lib_summary
