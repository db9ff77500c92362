# lib.sh — what the shell tests share. Source it, then:
#   lib_init NAME [DIR]  a fresh folder $work (removed on exit), cd'ed into;
#                        counters for ok/bad; NAME starts the summary line.
#                        With DIR, $work is DIR (made if missing, kept on
#                        exit: a folder that a later test reads)
#   ok                   one check passed
#   bad MESSAGE          one check failed: "FAIL: MESSAGE"
#   expect_error NAME CODE PATTERN [--absent FILE] -- ARGS...
#                        runs "$onb" ARGS: exit CODE, one line on stderr that
#                        contains PATTERN (a fixed string), nothing on stdout,
#                        no temporary file (*.onb-partial) left, and FILE (if
#                        given, removed before the run) not there; stdin is
#                        the caller's; stdout.txt and stderr.txt stay for
#                        further checks
#   lib_summary          "NAME: P passed, F failed"; its status is 0 when none failed
# The script sets $onb before calling expect_error.

lib_init() {
    lib_name=$1
    passed=0
    failed=0
    if [ -n "${2:-}" ]; then
        work=$2
        mkdir -p "$work" || exit 1
    else
        work=$(mktemp -d)
        trap 'rm -rf "$work"' EXIT
    fi
    cd "$work" || exit 1
}

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

expect_error() {
    local name=$1 code=$2 pattern=$3 absent=""
    shift 3
    if [ "${1:-}" = "--absent" ]; then
        absent=$2
        shift 2
    fi
    if [ "${1:-}" != "--" ]; then bad "$name: expect_error needs -- before the arguments"; return; fi
    shift
    if [ -n "$absent" ]; then rm -f "$absent"; fi
    "$onb" "$@" >stdout.txt 2>stderr.txt
    local rc=$?
    if [ "$rc" -ne "$code" ]; then bad "$name: exit $rc, expected $code ($(head -c 300 stderr.txt))"; return; fi
    if ! grep -qF -- "$pattern" stderr.txt; then bad "$name: stderr '$(head -c 300 stderr.txt)' lacks '$pattern'"; return; fi
    if [ "$(wc -l <stderr.txt)" -ne 1 ]; then bad "$name: $(wc -l <stderr.txt) lines on stderr, expected one"; return; fi
    if [ -s stdout.txt ]; then bad "$name: wrote to stdout"; return; fi
    if ls ./*.onb-partial >/dev/null 2>&1; then bad "$name: left a temporary file"; return; fi
    if [ -n "$absent" ] && [ -e "$absent" ]; then bad "$name: left an output file ($absent)"; return; fi
    ok
}

lib_summary() {
    echo "$lib_name: $passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}
