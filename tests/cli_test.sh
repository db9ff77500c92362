#!/usr/bin/env bash
# The onb command line as a user runs it: good input, every kind of malformed
# input (exit 2, one line naming file and line, no output file), bad flags.
# Usage: cli_test.sh <path to onb> <tests/data> [<dir of a stub libvulkan.so>]
set -u
onb=$1
data=$2
stub_loader=${3:-}
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init cli

# Checks made, by class (docs/reliability.md quotes the summary line): each
# class_is credits the checks since the last one to the class then current.
declare -A tried
class=other
counted=0
class_is() {
    local done=$((passed + failed))
    tried[$class]=$((${tried[$class]:-0} + done - counted))
    counted=$done
    class=$1
}

# Peak resident memory of one onb run, in KiB (GNU time), with $feed on stdin.
# Under ASan its quarantine holds freed memory (256 MB by default) and would
# count as growth: these runs go without it.
peak_kib() {
    bash -c "$feed" | ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0 \
        /usr/bin/time -f %M -o rss.txt "$onb" "$@" >/dev/null 2>&1
    tail -1 rss.txt
}

class_is good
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

# The HLSL kernel gives the GLSL kernel's output, byte for byte, for every method.
for m in branchless revised frisvad hughes-moller frisvad-max stark continuous; do
    if "$onb" frames --language hlsl --method "$m" --input "$data/good.txt" --output "hlsl-$m.txt" 2>/dev/null &&
        cmp -s "hlsl-$m.txt" "out-$m.txt"; then ok; else bad "frames --language hlsl --method $m differs from glsl"; fi
done

# Malformed inputs.
class_is file
printf '1 0 0\n1 2\n' >two.txt
printf '1 0 0\n1 2 3 4\n' >four.txt
printf '0 0 1\n\n# c\n1e999 0 0\n' >overflow.txt
printf '0 0 1\n1e-50 -3.5e38 0\n' >overflow2.txt
printf '1 0 x\n' >word.txt
printf '1,0,0\n' >commas.txt
printf '0x1p3 0 0\n' >hex.txt
printf '1 0 0\r\n0 1 0\r\n1 -- 0\r\n' >crlf.txt
printf '' >empty.txt
printf '# nothing\n\n# here\n' >comments.txt
printf '\n\n\n' >blank.txt
printf '1 0 0\n\0\0\0\n' >binary.bin
printf '1 0 0\n0 1 \0\n' >nul.txt
printf '1 0 0\n%s\n' "$(head -c 5000 /dev/zero | tr '\0' 7)" >long.txt
printf '1 0 0\n# %s\n' "$(head -c 5000 /dev/zero | tr '\0' c)" >longcomment.txt
printf '0 0 1\n0 1 0 # fine\n1 0' >noeol.txt
expect_error "two numbers" 2 "two.txt:2: expected three numbers, found 2" --absent out.txt -- frames --input two.txt --output out.txt
expect_error "four numbers" 2 "four.txt:2: more than three numbers" --absent out.txt -- frames --input four.txt --output out.txt
expect_error "overflow" 2 "overflow.txt:4: number '1e999' does not fit in float32" --absent out.txt -- frames --input overflow.txt --output out.txt
expect_error "negative overflow" 2 "overflow2.txt:2: number '-3.5e38' does not fit in float32" --absent out.txt -- frames --input overflow2.txt --output out.txt
expect_error "word" 2 "word.txt:1: 'x' is not a number" --absent out.txt -- frames --input word.txt --output out.txt
expect_error "commas" 2 "commas.txt:1: '1,0,0' is not a number" --absent out.txt -- frames --input commas.txt --output out.txt
expect_error "hex float" 2 "hex.txt:1: '0x1p3' is not a number" --absent out.txt -- frames --input hex.txt --output out.txt
expect_error "crlf, bad third line" 2 "crlf.txt:3: '--' is not a number" --absent out.txt -- frames --input crlf.txt --output out.txt
expect_error "empty file" 2 "empty.txt: empty file, no vectors" --absent out.txt -- frames --input empty.txt --output out.txt
expect_error "only comments" 2 "comments.txt:3: no vectors, only comments and blank lines" --absent out.txt -- frames --input comments.txt --output out.txt
expect_error "only blank lines" 2 "blank.txt:3: no vectors" --absent out.txt -- frames --input blank.txt --output out.txt
expect_error "binary" 2 "binary.bin:2: binary data" --absent out.txt -- frames --input binary.bin --output out.txt
expect_error "nul in a line" 2 "nul.txt:2: binary data" --absent out.txt -- frames --input nul.txt --output out.txt
expect_error "long line" 2 "long.txt:2: line longer than 4096 bytes" --absent out.txt -- frames --input long.txt --output out.txt
expect_error "long comment" 2 "longcomment.txt:2: line longer than 4096 bytes" --absent out.txt -- frames --input longcomment.txt --output out.txt
expect_error "last line without newline" 2 "noeol.txt:3: expected three numbers, found 2" --absent out.txt -- frames --input noeol.txt --output out.txt
expect_error "missing file" 2 "nope.txt: cannot open for reading (No such file or directory)" --absent out.txt -- frames --input nope.txt --output out.txt
expect_error "empty file name" 2 "'': empty file name" --absent out.txt -- frames --input '' --output out.txt
expect_error "directory" 2 "is a directory" --absent out.txt -- frames --input "$work" --output out.txt
expect_error "file name with a newline" 2 'no\nsuch.txt: cannot open' --absent out.txt -- frames --input $'no\nsuch.txt' --output out.txt
# A bad line after the first chunk (2^20 vectors) was computed and written:
# still one line, exit 2 and no output, not a partial file.
{ yes '0.6 0.8 0' | head -n 1100000; echo '1 2'; } >late.txt
expect_error "bad line after the first chunk" 2 "late.txt:1100001: expected three numbers, found 2" --absent out.txt -- frames --input late.txt --output out.txt
# Streams: a 300 MB line through a pipe fails after 4 KiB, in bounded memory.
expect_error "300 MB line on a pipe" 2 "/dev/stdin:1: line longer than 4096 bytes" --absent out.txt -- frames --input /dev/stdin --output out.txt \
    < <(head -c 300000000 /dev/zero | tr '\0' ' ')
rm -f late.txt

class_is output
expect_error "output in a missing directory" 2 "cannot write output" --absent out.txt -- frames --input "$data/good.txt" --output /nonexistent/dir/out.txt
expect_error "output under a file" 2 "good.txt/out.txt: cannot write output (Not a directory)" --absent out.txt -- frames --input "$data/good.txt" --output "$data/good.txt/out.txt"
expect_error "output is a directory" 2 "is a directory, cannot write output there" --absent out.txt -- frames --input "$data/good.txt" --output "$work"
expect_error "output on a read-only file system" 2 "/proc/onb-out.txt: cannot write output" --absent out.txt -- frames --input "$data/good.txt" --output /proc/onb-out.txt
expect_error "empty output name" 2 "cannot write output" --absent out.txt -- frames --input "$data/good.txt" --output ''

class_is flag
expect_error "unknown method" 2 "--method: unknown method 'fast'" --absent out.txt -- frames --method fast --input "$data/good.txt" --output out.txt
expect_error "unknown language" 2 "--language: unknown language 'cg' (known: glsl, hlsl, slang)" --absent out.txt -- frames --language cg --input "$data/good.txt" --output out.txt
expect_error "frames language all" 2 "--language: unknown language 'all' (known: glsl, hlsl, slang)" --absent out.txt -- frames --language all --input "$data/good.txt" --output out.txt
expect_error "check language" 2 "--language: unknown language 'HLSL' (known: glsl, hlsl, slang, all)" --absent out.txt -- check --language HLSL --count 10
expect_error "empty method" 2 "--method: unknown method ''" --absent out.txt -- frames --method '' --input "$data/good.txt" --output out.txt
expect_error "bad flag" 2 "--bogus" --absent out.txt -- frames --bogus --input "$data/good.txt" --output out.txt
expect_error "missing --input" 2 "--input is required" --absent out.txt -- frames --output out.txt
expect_error "missing --output" 2 "--output is required" --absent out.txt -- frames --input "$data/good.txt"
expect_error "--input twice" 2 "--input" --absent out.txt -- frames --input "$data/good.txt" --input "$data/good.txt" --output out.txt
expect_error "stray argument" 2 "not expected: extra" --absent out.txt -- check extra
expect_error "no subcommand" 2 "subcommand" --absent out.txt --
expect_error "unknown subcommand" 2 "unknown command 'bogus'" --absent out.txt -- bogus
expect_error "count 0" 2 "--count" --absent out.txt -- check --count 0
expect_error "count -1" 2 "--count" --absent out.txt -- check --count -1
expect_error "count 1e-3" 2 "--count" --absent out.txt -- check --count 1e-3
expect_error "count abc" 2 "--count" --absent out.txt -- check --count abc
expect_error "count 2^30 + 1" 2 "--count" --absent out.txt -- check --count 1073741825
expect_error "count beyond 64 bits" 2 "--count" --absent out.txt -- check --count 99999999999999999999999
expect_error "count without value" 2 "--count" --absent out.txt -- check --count
expect_error "seed -1" 2 "--seed" --absent out.txt -- check --seed -1 --count 10
expect_error "seed 2^32" 2 "--seed" --absent out.txt -- check --seed 4294967296 --count 10
expect_error "seed abc" 2 "--seed" --absent out.txt -- check --seed abc --count 10
expect_error "value with control characters" 2 'seed = a\nb\x01' --absent out.txt -- check --seed $'a\nb\x01' --count 10

class_is device
expect_error "missing device" 3 "no Vulkan device 7" --absent out.txt -- check --device 7 --count 10
expect_error "device index beyond 32 bits" 3 "no Vulkan device 99999999999" --absent out.txt -- check --device 99999999999 --count 10
expect_error "unknown device name" 3 "no Vulkan device matches 'geforce-9999'" --absent out.txt -- check --device geforce-9999 --count 10
expect_error "unknown device for frames" 3 "no Vulkan device matches 'nope'" --absent out.txt -- frames --device nope --input "$data/good.txt" --output out.txt
for sub in devices "check --count 10" "frames --input $data/good.txt --output out.txt"; do
    # shellcheck disable=SC2086 # $sub is words on purpose
    VK_DRIVER_FILES=/nonexistent.json expect_error "no driver: $sub" 3 "no Vulkan driver" --absent out.txt -- $sub
done
# The drivers' everyday names select them, in any case (issue 26: lavapipe
# calls itself llvmpipe, and `--device lavapipe` was refused), and
# `onb devices` shows each one's name for --device.
"$onb" devices >devices.txt 2>&1
names="lavapipe LavaPipe LLVMPIPE llvmpipe"
if grep -q "SwiftShader" devices.txt; then
    names+=" swiftshader SwiftShader"
    if grep -q "SwiftShader.*(--device swiftshader)" devices.txt; then ok; else bad "devices: no swiftshader alias"; fi
else
    echo "cli: SwiftShader not installed (Debian chromium-common): its names not tried"
fi
if grep -q "llvmpipe.*(--device lavapipe)" devices.txt; then ok; else bad "devices: no lavapipe alias"; fi
for name in $names; do
    want=llvmpipe
    case "$name" in [sS][wW]*) want=SwiftShader ;; esac
    if "$onb" accuracy --device "$name" --samples 1000 --method branchless >alias.txt 2>&1 && grep -q "$want" alias.txt; then
        ok
    else
        bad "--device $name: $(tail -1 alias.txt)"
    fi
done
if [ -n "$stub_loader" ]; then
    # A libvulkan without vkGetInstanceProcAddr first on the library path.
    LD_LIBRARY_PATH=$stub_loader expect_error "stub loader" 3 "no Vulkan loader" --absent out.txt -- devices
fi

# Memory stays bounded whatever the input's size: 2.2 million vectors (3
# chunks of 2^20) through a pipe peak no higher than 1.1 million (2 chunks);
# reading the input whole would add 1.1e6 * 36 bytes = 38 MiB of host arrays
# alone, more than the 16 MiB allowed.
class_is stream
feed="yes '0.6 0.8 0' | head -n 1100000"
small=$(peak_kib frames --input /dev/stdin --output out.txt)
feed="yes '0.6 0.8 0' | head -n 2200000"
large=$(peak_kib frames --input /dev/stdin --output out.txt)
lines=$(wc -l <out.txt)
if [ "$lines" -eq 2200000 ] && [ $((large - small)) -lt 16384 ]; then ok; else bad "stream: $lines lines, peak $small KiB at 1.1M, $large KiB at 2.2M"; fi
echo "cli: peak RSS $small KiB for 1.1M vectors, $large KiB for 2.2M"
feed="head -c 300000000 /dev/zero | tr '\\0' ' '"
giant=$(peak_kib frames --input /dev/stdin --output out.txt)
feed="cat $data/good.txt"
base=$(peak_kib frames --input /dev/stdin --output out.txt)
if [ $((giant - base)) -lt 8192 ]; then ok; else bad "300 MB line: peak $giant KiB against $base KiB for good.txt"; fi
echo "cli: peak RSS $base KiB for good.txt, $giant KiB for a 300 MB line"
feed=""
rm -f out.txt

class_is good
# Good files in other shapes: CRLF, no final newline, comments.
printf '1 0 0\r\n0 1 0\r\n' >crlf-good.txt
if "$onb" frames --input crlf-good.txt --output out.txt 2>/dev/null && [ "$(wc -l <out.txt)" -eq 2 ]; then ok; else bad "crlf good"; fi
printf '0 0 1\n# c\n1 0 0' >noeol-good.txt
if "$onb" frames --input noeol-good.txt --output out.txt 2>/dev/null && [ "$(wc -l <out.txt)" -eq 2 ]; then ok; else bad "no final newline"; fi

# --help succeeds and names the subcommands.
if "$onb" --help | grep -q "check" && "$onb" frames --help | grep -q -- "--method"; then ok; else bad "--help"; fi

# devices lists lavapipe; check names the device it ran on (lavapipe, or
# SwiftShader in the swiftshader: rerun) and agrees.
expect_name=llvmpipe
[ "${ONB_DEVICE:-}" = swiftshader ] && expect_name=SwiftShader
if "$onb" devices | grep -q "llvmpipe"; then ok; else bad "devices"; fi
if "$onb" check --count 5000 >check.txt 2>&1 && grep -q "$expect_name" check.txt && grep -q "all .* agree" check.txt; then ok; else bad "check: $(tail -3 check.txt)"; fi
# Both languages by default, each row naming its language, the same rows
# for each (every method on every set), and the same figures: on lavapipe
# the two kernels give the same bits.
rows_glsl=$(grep -c '^glsl .* exact$' check.txt)
if [ "$rows_glsl" -gt 0 ] && [ "$(grep -c '^hlsl .* exact$' check.txt)" -eq "$rows_glsl" ] &&
    [ "$(grep '^glsl ' check.txt | cut -c6-)" = "$(grep '^hlsl ' check.txt | cut -c6-)" ]; then ok; else bad "check rows per language differ"; fi
if "$onb" check --language hlsl --count 5000 >check-hlsl.txt 2>&1 && ! grep -q '^glsl ' check-hlsl.txt &&
    [ "$(grep -c '^hlsl .* exact$' check-hlsl.txt)" -eq "$rows_glsl" ] && grep -q "all $rows_glsl .* agree" check-hlsl.txt; then ok; else bad "check --language hlsl: $(tail -2 check-hlsl.txt)"; fi

# Signals mid-run: tests/signal_test.sh.

class_is other
summary=""
for c in good file flag output device stream other; do [ -n "${tried[$c]:-}" ] && [ "${tried[$c]}" -gt 0 ] && summary+=" $c=${tried[$c]}"; done
echo "cli: inputs by class:$summary"
lib_summary
