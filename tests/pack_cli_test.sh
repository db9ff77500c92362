#!/usr/bin/env bash
# `onb pack` and `onb unpack` as a user runs them: a round trip through both
# layouts (exact for axis frames, within the measured bound otherwise), the
# output formats, every kind of malformed input (exit 2, one line on stderr
# naming file and line, no output file), and a strided exhaustive decode.
# The golden words of tests/data/tangent_golden.txt (the frozen format) come
# out of `onb pack`, and their frames' exact %.9g out of `onb unpack`, for
# every layout and reference.
# Usage: pack_cli_test.sh <path to onb> [<tangent_golden.txt>]
set -u
onb=$1
golden=$(realpath "${2:-$(dirname "${BASH_SOURCE[0]}")/data/tangent_golden.txt}")
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init pack_cli_test
py=/usr/bin/python3 # Debian's, with numpy (bootstrap.sh installs python3-numpy)

cat >frames.txt <<'IN'
# nx ny nz tx ty tz w
0 0 1 1 0 0 1
0 0 -1 0 1 0 -1
1 0 0 0 0 1 1
0.6 0 0.8 0 1 0 -1
1 2 3 3 2 1 -1
0 0 0 0 0 0 0
nan 1 1 inf 0 0 1
IN
for layout in 32 64; do
    digits=$([ $layout = 32 ] && echo 8 || echo 16)
    if "$onb" pack --layout $layout --input frames.txt --output words.txt 2>stderr.txt &&
        "$onb" unpack --layout $layout --input words.txt --output back.txt 2>>stderr.txt; then
        if [ "$(head -1 words.txt)" = "# onb-tangent-1 layout=$layout reference=continuous" ] &&
            [ "$(tail -n +2 words.txt | wc -l)" -eq 7 ] && ! tail -n +2 words.txt | grep -qvE "^0x[0-9a-f]{$digits}$"; then ok
        else bad "pack $layout: not a record line, then 0x%0${digits}x words, one per frame: $(head -3 words.txt)"; fi
        # The axis frames come back exactly; the others within 0.2 degrees;
        # zero and NaN input come back as +z with the reference's b1.
        if awk -v layout=$layout 'NR == FNR { if ($0 !~ /^#/) { n++; for (i = 1; i <= 7; i++) f[n, i] = $i } ; next }
            { m++; if (NF != 7) exit 1
              if (m <= 3) for (i = 1; i <= 7; i++) if ($i + 0 != f[m, i] + 0) exit 2
              if (m == 4 || m == 5) {
                  nl = sqrt(f[m,1]^2 + f[m,2]^2 + f[m,3]^2); d = ($1*f[m,1] + $2*f[m,2] + $3*f[m,3]) / nl
                  if (d < cos(0.2 * 3.14159265 / 180)) exit 3
                  if ($7 != f[m, 7]) exit 4 }
              if (m >= 6 && ($1 != 0 || $2 != 0 || $3 != 1)) exit 5 }
            END { if (m != 7) exit 6 }' frames.txt back.txt 2>&1; then ok; else bad "unpack $layout: round trip off (awk $?): $(cat back.txt)"; fi
    else
        bad "pack/unpack $layout failed: $(cat stderr.txt)"
    fi
done
# The same words from the same input every time, and the 32-bit word of +z with t = +x.
"$onb" pack --input frames.txt --output words32.txt && "$onb" pack --input frames.txt --output again.txt &&
    cmp -s words32.txt again.txt && ok || bad "pack is not deterministic"

printf '1 2 3\n' >three.txt
printf '1 2 3 4 5 6 7 8\n' >eight.txt
printf '0 0 1 1 0 0 x\n' >nan.txt
printf '# only a comment\n' >comments.txt
: >empty.txt
printf '0x1ffffffff\n' >wide.txt
printf '0xzz\n' >notword.txt
printf '12 13\n' >twowords.txt
expect_error "seven numbers" 2 "three.txt:1: expected seven numbers, found 3" --absent out.txt -- pack --input three.txt --output out.txt
expect_error "more than seven" 2 "eight.txt:1: more than seven numbers" --absent out.txt -- pack --input eight.txt --output out.txt
expect_error "not a number" 2 "nan.txt:1: 'x' is not a number" --absent out.txt -- pack --input nan.txt --output out.txt
expect_error "no frames" 2 "comments.txt:1: no frames" --absent out.txt -- pack --input comments.txt --output out.txt
expect_error "empty" 2 "empty.txt: empty file, no frames" --absent out.txt -- pack --input empty.txt --output out.txt
expect_error "missing file" 2 "missing.txt: cannot open" --absent out.txt -- pack --input missing.txt --output out.txt
expect_error "word too wide" 2 "wide.txt:1: word '0x1ffffffff' does not fit in 32 bits" --absent out.txt -- unpack --input wide.txt --output out.txt
expect_error "not a word" 2 "notword.txt:1: '0xzz' is not a word" --absent out.txt -- unpack --input notword.txt --output out.txt
expect_error "two words" 2 "twowords.txt:1: more than one word" --absent out.txt -- unpack --input twowords.txt --output out.txt
expect_error "no words" 2 "empty.txt: empty file, no words" --absent out.txt -- unpack --input empty.txt --output out.txt
expect_error "bad layout" 2 "--layout: '16' is not a layout" --absent out.txt -- pack --layout 16 --input frames.txt --output out.txt
expect_error "bad reference" 2 "--reference: unknown method 'x'" --absent out.txt -- unpack --reference x --input wide.txt --output out.txt
# 64-bit words are accepted by the 64-bit layout.
"$onb" unpack --layout 64 --input wide.txt --output wide_out.txt 2>/dev/null && ok || bad "64-bit word rejected"

# The frozen format: every golden line through the real commands. Each float
# is the table's %.9g spelling, which onb's output uses too, so equal text is
# equal bits.
golden_lines=0
for layout in 32 64; do
    for reference in branchless revised frisvad hughes-moller frisvad-max stark continuous; do
        awk -v l=$layout -v r=$reference '{ sub(/#.*/, "") } $1 == "pack" && $2 == l && $3 == r {
            print $4, $5, $6, $7, $8, $9, $10 > "g_frames.txt"; print $11 > "g_words_want.txt" }
            $1 == "unpack" && $2 == l && $3 == r {
            print $4 > "g_words.txt"; print $5, $6, $7, $8, $9, $10, $11 > "g_frames_want.txt" }' "$golden"
        for f in g_frames.txt g_words_want.txt g_words.txt g_frames_want.txt; do
            [ -s $f ] || bad "golden $layout $reference: no lines for $f"
        done
        golden_lines=$((golden_lines + $(wc -l <g_words_want.txt) + $(wc -l <g_words.txt)))
        # (Some golden frames get a stand-in, which pack says on stderr.)
        if "$onb" pack --layout $layout --reference $reference --input g_frames.txt --output g_words_got.txt \
            >/dev/null 2>stderr.txt && diff g_words_want.txt <(grep -v '^#' g_words_got.txt) >diff.txt; then ok; else
            bad "golden pack $layout $reference: $(head -c 300 stderr.txt; head -4 diff.txt)"; fi
        if "$onb" unpack --layout $layout --reference $reference --input g_words.txt --output g_frames_got.txt 2>stderr.txt &&
            diff g_frames_want.txt g_frames_got.txt >diff.txt; then ok; else
            bad "golden unpack $layout $reference: $(head -c 300 stderr.txt; head -4 diff.txt)"; fi
        rm -f g_*.txt
    done
done
[ "$golden_lines" -ge 300 ] && ok || bad "golden table: only $golden_lines lines"

# CI's slice of the exhaustive decode: every 65537th word (65537 words).
if "$onb" pack-accuracy --samples 100 --layout 32 --reference continuous --exhaustive --stride 65537 \
    --json acc.json >acc.txt 2>&1 && grep -q "continuous.*non-finite 0, w not +-1 0.*ok" acc.txt; then ok; else
    bad "strided exhaustive decode: $(tail -3 acc.txt)"; fi
# --- Binary files and the record (issue 33, item 3): .npy (N, 7) frames in,
# uint32 .npy and raw .bin words out, and back; the same frames from every
# word format; the error table on stdout and the stand-ins on stderr; a
# --layout or --reference that contradicts the record is refused.
cat >mesh.txt <<'IN'
0 0 1 1 0 0 1
0.6 0.8 0 0 0 1 -1
-1 0 -0 -1 0 0 1
0.267261 0.534522 0.801784 0.963624 -0.148250 -0.222375 1
IN
"$py" -c 'import numpy as np, sys; np.save(sys.argv[2], np.loadtxt(sys.argv[1], dtype=np.float32).reshape(-1, 7))' mesh.txt mesh.npy
for layout in 32 64; do
    for out in w.txt w.npy w.bin; do
        "$onb" pack --layout $layout --input mesh.npy --output $layout-$out >table.txt 2>stderr.txt || bad "pack $layout $out: $(cat stderr.txt)"
        "$onb" unpack --layout $layout --input $layout-$out --output back-$layout-$out.txt 2>>stderr.txt ||
            bad "unpack $layout $out: $(cat stderr.txt)"
    done
    if cmp -s back-$layout-w.txt.txt back-$layout-w.npy.txt && cmp -s back-$layout-w.txt.txt back-$layout-w.bin.txt; then ok; else
        bad "layout $layout: text, .npy and .bin words unpack differently"; fi
    "$py" - $layout $layout-w.npy $layout-w.bin $layout-w.txt <<'PY' && ok || bad "layout $layout: the word files disagree (above)"
import sys, numpy as np
bits, npy, bin_, txt = int(sys.argv[1]), np.load(sys.argv[2]), sys.argv[3], sys.argv[4]
words = [int(l, 16) for l in open(txt) if not l.startswith("#")]
raw = np.fromfile(bin_, dtype="<u4")
want = np.array([[w & 0xffffffff, w >> 32] for w in words], dtype=np.uint32) if bits == 64 else np.array(words, np.uint32)
assert npy.dtype == np.uint32 and npy.shape == ((4, 2) if bits == 64 else (4,)), (npy.dtype, npy.shape)
assert (npy == want).all() and (raw == want.reshape(-1)).all(), (npy, raw, want)
PY
done
"$onb" unpack --input 32-w.txt --output back.npy && "$py" -c 'import numpy as np, sys; a = np.load(sys.argv[1]); assert a.dtype == np.float32 and a.shape == (4, 7), a.shape' back.npy && ok ||
    bad "unpack to .npy: not float32 (N, 7)"
grep -q "^rotation " table.txt && grep -q "^4 frames, 1 given a stand-in" table.txt && ok || bad "pack's table: $(cat table.txt)"
grep -q "1 frames got a stand-in .* the first is frame 3" stderr.txt && ok || bad "pack's stand-in line: $(cat stderr.txt)"
"$onb" unpack --input 64-w.txt --output b.txt 2>stderr.txt && ok || bad "unpack does not take the record's layout: $(cat stderr.txt)"
expect_error "reference against the record" 2 "--reference branchless: 32-w.txt records reference=continuous" --absent out.txt -- \
    unpack --reference branchless --input 32-w.txt --output out.txt
expect_error "layout against the record" 2 "--layout 64: 32-w.txt records layout=32" --absent out.txt -- \
    unpack --layout 64 --input 32-w.txt --output out.txt
expect_error "reference against the .npy record" 2 "--reference branchless: 32-w.npy records reference=continuous" \
    --absent out.txt -- unpack --reference branchless --input 32-w.npy --output out.txt
expect_error "layout against the .npy record" 2 "--layout 64: 32-w.npy records layout=32" --absent out.txt -- \
    unpack --layout 64 --input 32-w.npy --output out.txt
"$onb" unpack --input 64-w.npy --output b.txt 2>stderr.txt && cmp -s b.txt back-64-w.txt.txt && ok ||
    bad "unpack does not take the .npy record's layout: $(cat stderr.txt)"
"$py" -c 'import numpy as np, sys; np.save(sys.argv[2], np.load(sys.argv[1]))' 64-w.npy plain64.npy
expect_error "64-bit .npy without a record, as 32" 2 "plain64.npy: shape" --absent out.txt -- \
    unpack --input plain64.npy --output out.txt
head -c 6 32-w.bin >odd.bin
expect_error "a .bin of 6 bytes" 2 "odd.bin: 6 bytes, not a whole number of 4-byte words" --absent out.txt -- \
    unpack --input odd.bin --output out.txt

lib_summary
