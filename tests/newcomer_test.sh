#!/usr/bin/env bash
# What a newcomer hit (issue 26), as a user runs it: an output that is an
# input refused for every command that reads and writes files (exit 2, every
# file untouched); errors that name the typo (a misspelt command or flag, not
# the required flag it hides); counts in 1e5 and 2^k notation for every count
# flag; a UTF-8 byte order mark skipped and CRLF giving the same bytes out;
# --layout 64 suggested for a too-wide word; `bench` saying on stderr that
# the CPU benchmarks are missing.
# Usage: newcomer_test.sh <path to onb>
set -u
onb=$1
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init newcomer

# unchanged <name> <file> <copy>: the file still has its bytes.
unchanged() {
    if cmp -s "$2" "$3"; then ok; else bad "$1: $2 was changed"; fi
}

# --- An output that is an input.
printf '0 0 1\n1 0 0\n' >vectors.txt
cp vectors.txt vectors.orig
expect_error "frames onto its input" 2 "--output vectors.txt: same file as --input vectors.txt" -- \
    frames --input vectors.txt --output vectors.txt
unchanged "frames onto its input" vectors.txt vectors.orig
expect_error "frames onto ./input" 2 "same file as --input vectors.txt" -- frames --input vectors.txt --output ./vectors.txt
ln vectors.txt hard.txt
expect_error "frames onto a hard link of its input" 2 "same file as --input vectors.txt" -- \
    frames --input vectors.txt --output hard.txt
ln -s vectors.txt soft.txt
expect_error "frames onto a symlink to its input" 2 "same file as --input soft.txt" -- \
    frames --input soft.txt --output vectors.txt
unchanged "frames, links" vectors.txt vectors.orig
mkdir sub
cp vectors.txt sub/x.onb-partial
expect_error "frames whose temporary file is its input" 2 "--output sub/x: same file as --input sub/x.onb-partial" -- \
    frames --input sub/x.onb-partial --output sub/x
unchanged "frames, temporary file" sub/x.onb-partial vectors.orig
expect_error "frames onto its input from another folder" 2 "same file as --input vectors.txt" -- \
    frames --input vectors.txt --output sub/../vectors.txt
unchanged "frames, sub/.." vectors.txt vectors.orig
# float32 (2, 3) .npy: (0, 0, 1), (1, 0, 0).
{
    printf '\x93NUMPY\x01\x00\x76\x00'
    printf "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }%58s\n" ''
    printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00'
} >vectors.npy
cp vectors.npy vectors.npy.orig
if "$onb" frames --input vectors.npy --output frames.npy 2>stderr.txt; then ok; else bad "the .npy input is not valid: $(cat stderr.txt)"; fi
expect_error "frames .npy onto its input" 2 "--output vectors.npy: same file as --input vectors.npy" -- \
    frames --input vectors.npy --output vectors.npy
expect_error "frames --format npy onto its input" 2 "same file as --input vectors.npy" -- \
    frames --format npy --input vectors.npy --output "$work/vectors.npy"
unchanged "frames .npy" vectors.npy vectors.npy.orig
# A different file is fine, even beside the input.
if "$onb" frames --input vectors.txt --output frames.txt 2>stderr.txt && [ "$(wc -l <frames.txt)" -eq 2 ]; then ok; else bad "frames to another file: $(cat stderr.txt)"; fi

printf '0 0 1 1 0 0 1\n1 0 0 0 0 1 -1\n' >tangents.txt
cp tangents.txt tangents.orig
expect_error "pack onto its input" 2 "--output tangents.txt: same file as --input tangents.txt" -- \
    pack --input tangents.txt --output tangents.txt
unchanged "pack onto its input" tangents.txt tangents.orig
if "$onb" pack --input tangents.txt --output words.txt 2>stderr.txt; then ok; else bad "pack: $(cat stderr.txt)"; fi
cp words.txt words.orig
expect_error "unpack onto its input" 2 "--output words.txt: same file as --input words.txt" -- \
    unpack --input words.txt --output words.txt
ln -s words.txt words-link.txt
expect_error "unpack --layout 64 onto a link to its input" 2 "same file as --input words.txt" -- \
    unpack --layout 64 --input words.txt --output words-link.txt
unchanged "unpack onto its input" words.txt words.orig

# Two outputs that are one file: refused before the device work.
expect_error "bad-inputs, one file twice" 2 "--markdown r.txt: same file as --json r.txt" -- \
    bad-inputs --json r.txt --markdown r.txt
expect_error "disc, one file twice" 2 "--grid ./r.txt: same file as --json r.txt" -- disc --json r.txt --grid ./r.txt
expect_error "seams, one file twice" 2 "--map r.txt: same file as --json r.txt" -- seams --json r.txt --map r.txt
if [ -e r.txt ]; then bad "a refused run wrote r.txt"; else ok; fi

# --- Errors that name what the user typed.
expect_error "misspelt command" 2 "unknown command 'frame' (did you mean 'frames'?)" -- \
    frame --input vectors.txt --output out.txt
expect_error "unknown command, nothing near" 2 "unknown command 'xyzzy' (see 'onb --help')" -- xyzzy
expect_error "misspelt flag beside a missing required one" 2 "unknown option --inpt (did you mean '--input'?)" -- \
    frames --inpt vectors.txt --output out.txt
expect_error "misspelt flag with its value" 2 "unknown option --counts (did you mean '--count'?)" -- check --counts 10
expect_error "misspelt flag with =" 2 "unknown option --seeds (did you mean '--seed'?)" -- check --seeds=3
expect_error "unknown flag, nothing near" 2 "unknown option --zzzzzz (see 'onb check --help')" -- check --zzzzzz
expect_error "unknown flag before any command" 2 "unknown option --bogus" -- --bogus
if [ -e out.txt ]; then bad "a refused run wrote out.txt"; else ok; fi

# --- Every count flag takes 1e5 and 2^k. A usage error found after parsing
# shows that the count itself was accepted.
expect_error "check --count 1e2" 2 "--language: unknown language" -- check --count 1e2 --language x
expect_error "check --count 2^10" 2 "--language: unknown language" -- check --count 2^10 --language x
expect_error "bad-inputs --unit-count 1e3" 2 "--method: unknown method" -- bad-inputs --unit-count 1e3 --method x
expect_error "disc --side 1e2 --figure2-points 2e3" 2 "--method: unknown method" -- \
    disc --side 1e2 --figure2-points 2e3 --method x
expect_error "seams --width 7.2e2 --height 3.61e2" 2 "--method: unknown method" -- \
    seams --width 7.2e2 --height 3.61e2 --method x
expect_error "pack-accuracy --samples 1e3 --stride 2^16" 2 "--layout: 'x' is not a layout" -- \
    pack-accuracy --samples 1e3 --stride 2^16 --layout x
expect_error "render --size 1.28e2" 2 "--method: unknown method" -- render --size 1.28e2 --out r --method x
expect_error "bench --count 2^16 --reps 1e0" 2 "cannot write output" -- bench --count 2^16 --reps 1e0 --json /nonexistent/b.json
# Still refused: not whole, out of range, not a number.
expect_error "check --count 1.5" 2 "--count" -- check --count 1.5
expect_error "check --count 1e-3" 2 "--count" -- check --count 1e-3
expect_error "check --count 2e30" 2 "--count" -- check --count 2e30
expect_error "check --count 3^4" 2 "--count" -- check --count 3^4
expect_error "check --count 2^31" 2 "--count" -- check --count 2^31
expect_error "check --count 1e" 2 "--count" -- check --count 1e
# And the count is the number: the same run as with its digits.
"$onb" check --language glsl --count 1e2 >e.txt 2>&1
"$onb" check --language glsl --count 100 >digits.txt 2>&1
if [ -s e.txt ] && cmp -s e.txt digits.txt; then ok; else bad "check --count 1e2 differs from --count 100: $(diff e.txt digits.txt | head -5)"; fi

# A flag that takes a name takes only its names: CLI11's CheckedTransformer
# alone would also take the values they map to (--language 1 for hlsl).
expect_error "frames --language 1" 2 "--language: unknown language '1' (known: glsl, hlsl, slang)" --absent out.txt -- \
    frames --language 1 --input vectors.txt --output out.txt
expect_error "unpack --layout 0" 2 "--layout: '0' is not a layout (32 or 64)" --absent out.txt -- \
    unpack --layout 0 --input words.txt --output out.txt

# --- Text inputs from other editors.
printf '\xef\xbb\xbf0 0 1\n1 0 0\n' >bom.txt
if "$onb" frames --input bom.txt --output bom-out.txt 2>stderr.txt && cmp -s bom-out.txt frames.txt; then ok; else
    bad "UTF-8 BOM: $(cat stderr.txt)"
fi
printf '\xef\xbb\xbf' >bom-only.txt
expect_error "a BOM and nothing else" 2 "bom-only.txt: empty file, no vectors" -- frames --input bom-only.txt --output out.txt
printf '\xef\xbb\xbf0 0 1 1 0 0 1\n' >bom-tangents.txt
if "$onb" pack --input bom-tangents.txt --output bom-words.txt 2>stderr.txt && [ "$(head -1 bom-words.txt)" = "$(head -1 words.txt)" ]; then ok; else
    bad "UTF-8 BOM in pack: $(cat stderr.txt)"
fi
# A BOM later in the file is still an error, named by its line.
printf '0 0 1\n\xef\xbb\xbf1 0 0\n' >bom2.txt
expect_error "a BOM inside" 2 "bom2.txt:2:" -- frames --input bom2.txt --output out.txt
printf '0 0 1\r\n1 0 0\r\n' >crlf.txt
if "$onb" frames --input crlf.txt --output crlf-out.txt 2>stderr.txt && cmp -s crlf-out.txt frames.txt; then ok; else
    bad "CRLF: output differs from LF's ($(cat stderr.txt))"
fi

# --- A 64-bit word given to the 32-bit layout.
printf '0x0000000100000000\n' >wide.txt
printf '0x10000000000000000\n' >wider.txt
expect_error "too wide for 32 bits" 2 "does not fit in 32 bits (64-bit words: --layout 64)" -- \
    unpack --input wide.txt --output out.txt
expect_error "too wide for 64 bits: no hint" 2 "does not fit in 64 bits" -- \
    unpack --layout 64 --input wider.txt --output out.txt
if grep -q -- "--layout 64" stderr.txt; then bad "64-bit layout suggests itself"; else ok; fi

# --- Messages that pointed nowhere (issue 33, item 8).
printf '0xe5523e5b\n' >word.txt
expect_error "pack given words" 2 "(a packed word: 'onb unpack' reads those)" -- pack --input word.txt --output out.txt
expect_error "empty --device" 2 "--device: empty; 'onb devices' lists the devices" -- check --device ''
expect_error "stability as a command" 2 "the stability commands are disc, seams and bad-inputs" -- stability
"$onb" devices >devices.txt 2>&1
if grep -q ' $' devices.txt; then bad "devices: a line ends in a space ('$(grep ' $' devices.txt | head -1)')"; else ok; fi

# --- Non-unit input: frames as given, exit 0, one warning with the count and
# the first (issue 33, item 7); unit input, no word.
printf '0 0 1\n3 4 0\n0.6 0.8 0\n0 0 -2\n' >nonunit.txt
if "$onb" frames --input nonunit.txt --output nonunit-out.txt 2>stderr.txt && [ "$(wc -l <nonunit-out.txt)" -eq 4 ] &&
    [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q "2 of 4 vectors are not unit length .* the first is vector 2" stderr.txt; then
    ok
else bad "non-unit input: $(cat stderr.txt)"; fi
printf '0 0 1\n0.6 0.8 0\n' >unit.txt
if "$onb" frames --input unit.txt --output unit-out.txt 2>stderr.txt && [ ! -s stderr.txt ]; then ok; else
    bad "unit input warned: $(cat stderr.txt)"
fi

# --- bench without the CPU benchmarks says so on stderr (an installed onb
# has no build folder); the JSON says "not built". --no-alu: the ALU section
# is bench_quick's to check, and under ASan it was most of this run's time
# (45 s of a 65-s `bench --quick`, -O0). A run this small may still be refused by the bench's guard (exit 4);
# the message must come either way, and the JSON whenever the run is not
# refused.
"$onb" bench --quick --no-alu --count 4096 --reps 1 --cpubench "$work/none" --json bench.json >/dev/null 2>stderr.txt
rc=$?
if ! grep -q "4 of 4 CPU benchmarks not built in $work/none .*--target cpubench" stderr.txt; then
    bad "bench without cpubench: stderr '$(grep -i cpu stderr.txt | head -3)'"
elif [ "$rc" -eq 0 ]; then
    if grep -q '"not built: ' bench.json; then ok; else bad "bench without cpubench: the JSON does not say 'not built'"; fi
elif [ "$rc" -eq 4 ] && grep -q "physically impossible" stderr.txt && [ ! -e bench.json ]; then
    ok
else
    bad "bench without cpubench: exit $rc ($(tail -1 stderr.txt))"
fi

lib_summary
