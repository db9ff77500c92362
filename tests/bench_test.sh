#!/usr/bin/env bash
# `onb bench --quick` runs and writes valid JSON with positive times (no
# figure is checked against a target: benchmarks are not timed tests), names
# its machine and the clock of each section; physically impossible figures
# planted into that JSON fail `onb bench --check` with one line naming them
# (exit 4) and the unplanted JSON passes; --no-alu skips the ALU section and
# nothing else; an unwritable --json path is one
# line on stderr, exit 2, no file; the speed chart renders from the JSON.
# Usage: bench_test.sh run <onb> <work dir>     (writes <work dir>/results/bench-quick.json)
#        bench_test.sh chart <source dir> <work dir>
set -u
mode=$1
py=/usr/bin/python3
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

if [ "$mode" = run ]; then
onb=$2
work=$3
rm -rf "$work" && mkdir -p "$work/results" || exit 1
lib_init bench_quick "$work"

# The bench's refusal of its ALU nets and of nothing else: every reason it
# gives names an alu. figure (the hint it puts after the last of them, which
# other reasons may follow, aside).
alu_refusal() { # <log>
    "$py" - "$1" <<'PY'
import re, sys
m = re.search(r"physically impossible figures, not reported: (.*)$", open(sys.argv[1]).read(), re.M)
why = re.sub(r" \(on a quieter machine [^)]*\)", "", m.group(1)).split("; ") if m else []
sys.exit(0 if why and all(r.startswith("alu.") for r in why) else 1)
PY
}
alu=1
if [ "${ONB_SANITIZED:-0}" = 1 ]; then
    # Under ASan (ONB_SANITIZED=1) lavapipe's ALU timing is noise: its
    # allocator's quarantine hands lavapipe fresh pages, and the null kernel's
    # rounds spread from 0.38 to 28 ns/frame (0.33-0.51 without ASan;
    # quarantine_size_mb=0 steadies it, but that blinds ASan to use-after-free).
    # So one run runs every section under ASan, and a refusal of the ALU nets
    # alone (exit 4) is taken as that noise, not retried; any other failure is
    # one. The JSON is then checked from a --no-alu run. (--quick's sizes: at
    # --count 4096 --reps 1 the wall clock's streaming nets can come out
    # negative under ASan on a loaded machine, a refusal of its own.)
    "$onb" bench --quick --json "$work/results/bench-quick.json" >"$work/log.txt" 2>&1
    rc=$?
    if [ "$rc" -eq 4 ] && alu_refusal "$work/log.txt"; then
        echo "sanitized build: the ALU nets were refused (ASan's quarantine, docs/reliability.md): $(tail -c 300 "$work/log.txt")"
        [ -e "$work/results/bench-quick.json" ] && bad "the refused run wrote its JSON" || ok
        "$onb" bench --quick --no-alu --json "$work/results/bench-quick.json" >"$work/log.txt" 2>&1
        rc=$? alu=0
    fi
else
    # The bench refuses figures no machine can produce; on a machine loaded
    # far beyond its cores a quick run's ALU nets can be noise enough for that
    # (1 run in 6 at load 10 on 2 cores), which is the guard working, not a
    # bug: such a refusal is retried, twice at most. Any other failure is not.
    for attempt in 1 2 3; do
        "$onb" bench --quick --json "$work/results/bench-quick.json" >"$work/log.txt" 2>&1
        rc=$?
        [ "$rc" -eq 4 ] || break
        echo "attempt $attempt refused its figures (machine too busy?): $(tail -1 "$work/log.txt")"
    done
fi
if [ "$rc" -eq 0 ]; then
    "$py" - "$work/results/bench-quick.json" "$alu" <<'PY' && ok || bad "JSON structure (above)"
import json, math, re, sys
j = json.load(open(sys.argv[1]))
alu_ran = sys.argv[2] == "1"  # else a --no-alu run (above): no ALU figures to look at
if not alu_ran and j.get("alu") != {"skipped": "--no-alu"}:
    print("alu = %r in a --no-alu run" % j.get("alu")); sys.exit(1)
methods = ["branchless", "revised", "frisvad", "hughes-moller", "frisvad-max", "stark", "continuous"]
errors = []
def positive(where, v):
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        errors.append("%s = %r, expected a positive number" % (where, v))
if not isinstance(j.get("device"), str) or not j["device"]:
    errors.append("device: %r" % j.get("device"))
for m in ["copy"] + methods:
    for k in ("ns_per_frame", "min", "max", "gb_per_s"):
        positive("streaming.%s.%s" % (m, k), j.get("streaming", {}).get(m, {}).get(k))
    s = j.get("streaming", {}).get(m, {})
    if s and not s["min"] <= s["ns_per_frame"] <= s["max"]:
        errors.append("streaming.%s: median outside [min, max]" % m)
for m in methods if alu_ran else []:
    v = j.get("alu", {}).get(m, {}).get("net_ns_per_frame")
    if not isinstance(v, (int, float)) or not math.isfinite(v):  # a net cost may be ~0 or below in noise
        errors.append("alu.%s.net_ns_per_frame = %r" % (m, v))
    positive("alu.%s.ns_per_frame" % m, j.get("alu", {}).get(m, {}).get("ns_per_frame"))
alu = j.get("alu", {})
if alu_ran:
    positive("alu.rounds", alu.get("rounds"))
for pair in ("continuous/branchless", "branchless/frisvad") if alu_ran else ():
    b = alu.get("net_ratio_by_block", {}).get(pair, {})
    if not b.get("blocks", 0) >= 1 or not all(isinstance(b.get(k), (int, float)) for k in ("median", "min", "max")):
        errors.append("alu.net_ratio_by_block[%s] = %r" % (pair, b))
    elif not b["min"] <= b["median"] <= b["max"]:
        errors.append("alu.net_ratio_by_block[%s]: median outside [min, max]" % pair)
ml = j.get("max_local_size", 0)
if not (isinstance(ml, int) and ml >= 128):
    errors.append("max_local_size = %r, Vulkan promises >= 128" % ml)
elif any(row.get("local_size", 0) > ml for row in j.get("layouts", [])):
    errors.append("layouts: a local size above max_local_size %d" % ml)
verified = j.get("verified", {})
if not any(k.endswith("/branchless") for k in verified):
    errors.append("verified: no branchless check")
for k, v in verified.items():
    if v.get("checked", 0) <= 0 or v.get("differing") != 0:
        errors.append("verified[%s] = %r: the kernel's frames differ from the reference" % (k, v))
# The buffer-device-address row (issue 13): lavapipe has the feature, so it
# must be timed and verified there; elsewhere it may say it is unsupported.
bda = j.get("streaming_bda", {})
if "llvmpipe" in j.get("device", "") and bda.get("supported") is not True:
    errors.append("streaming_bda.supported = %r on lavapipe" % bda.get("supported"))
if bda.get("supported"):
    for m in ("copy", "branchless", "packed4_copy", "packed4_branchless"):
        positive("streaming_bda.%s.ns_per_frame" % m, bda.get(m, {}).get("ns_per_frame"))
    positive("streaming_bda.copy_vs_memcpy_all_threads", bda.get("copy_vs_memcpy_all_threads"))
    for m in ("copy", "branchless"):
        if not any(k.startswith("bda/") and k.endswith("/" + m) for k in verified):
            errors.append("verified: no bda/%s check" % m)
positive("scene_ms", j.get("scene_ms"))
positive("memcpy.all_threads.gb_per_s", j.get("memcpy", {}).get("all_threads", {}).get("gb_per_s"))
if len(j.get("layouts", [])) < 8:
    errors.append("layouts: %d rows" % len(j.get("layouts", [])))
cpu = j.get("cpu", {})
builds = [k for k, v in cpu.items() if isinstance(v, dict) and "threads" in v]
if not builds:
    errors.append("cpu: no build ran (%r)" % cpu)
for b in builds:
    for m in methods:
        positive("cpu[%s].threads.1.%s" % (b, m), cpu[b]["threads"].get("1", {}).get(m, {}).get("ns_per_frame"))
tan = j.get("tangent", {})
positive("tangent.vertices", tan.get("vertices"))
for k in ("null", "float"):
    for f in ("ns_per_frame", "min", "max", "gb_per_s"):
        positive("tangent.%s.%s" % (k, f), tan.get(k, {}).get(f))
for m in methods:
    row = tan.get("packed", {}).get(m, {})
    for f in ("ns_per_frame", "min", "max", "gb_per_s", "float_over_packed"):
        positive("tangent.packed.%s.%s" % (m, f), row.get(f))
    v = row.get("net_ns_per_vertex")  # a net cost may be ~0 or below in noise
    if not isinstance(v, (int, float)) or not math.isfinite(v):
        errors.append("tangent.packed.%s.net_ns_per_vertex = %r" % (m, v))
tv = tan.get("verified", {})
for k in ["float"] + methods:
    v = tv.get(k, {})
    if v.get("checked", 0) <= 0 or v.get("differing") != 0:
        errors.append("tangent.verified[%s] = %r: the TBNs differ from the C++ twin" % (k, v))
# The machine goes with the figures (issue 19).
mach = j.get("machine", {})
for k in ("cpu_model", "isa", "slug", "lp_num_threads"):
    if not isinstance(mach.get(k), str) or not mach[k]:
        errors.append("machine.%s = %r" % (k, mach.get(k)))
positive("machine.cores", mach.get("cores"))
if "llvmpipe" in j.get("device", ""):
    for k in ("mesa", "llvm"):
        if not isinstance(mach.get(k), str) or not mach[k][:1].isdigit():
            errors.append("machine.%s = %r on lavapipe" % (k, mach.get(k)))
    if mach.get("lavapipe_vector_bits") not in (128, 256, 512):
        errors.append("machine.lavapipe_vector_bits = %r" % mach.get("lavapipe_vector_bits"))
flags = open("/proc/cpuinfo").read()
# Family and model numbers by their whole key ("model" is not "model name").
for key, field in (("cpu_family", "cpu family"), ("cpu_model_number", "model")):
    m = re.search(r"^%s\s*:\s*(\d+)" % field, flags, re.M)
    if m and mach.get(key) != int(m.group(1)):
        errors.append("machine.%s = %r, /proc/cpuinfo says %s" % (key, mach.get(key), m.group(1)))
want = "AVX-512" if " avx512f" in flags else "AVX2" if " avx2" in flags else None
if want and mach.get("isa") != want:
    errors.append("machine.isa = %r, /proc/cpuinfo says %s" % (mach.get("isa"), want))
# Every section says which clock timed it, and a timestamp clock only where
# the timestamps covered the wall time.
clocks = j.get("clocks", {})
for s in ("layouts", "streaming", "scene", "tangent") + (("alu",) if alu_ran else ()):
    if clocks.get(s) not in ("timestamps", "wall"):
        errors.append("clocks.%s = %r" % (s, clocks.get(s)))
for s in ("streaming", "scene", "tangent") + (("alu",) if alu_ran else ()):
    c = j.get(s, {}).get("clock", {})
    cov = c.get("timestamp_coverage", {})
    if c.get("used") == "timestamps" and not (cov.get("median", 0) >= 0.9 and cov.get("kernel_min", 0) >= 0.9):
        errors.append("%s timed by timestamps that covered %r of the wall time" % (s, cov))
    if c.get("used") == "wall" and "submission_overhead_ns" not in c:
        errors.append("%s timed by the wall clock without its overhead" % s)
# The guard's own figures: the null kernel's operation count, every net's
# block medians positive (else the bench must have failed).
if alu_ran and not alu.get("null_flops_per_frame", 0) > 0:
    errors.append("alu.null_flops_per_frame = %r" % alu.get("null_flops_per_frame"))
for m in methods if alu_ran else []:
    blocks = alu.get(m, {}).get("net_by_block")
    if not (isinstance(blocks, list) and blocks and all(b > 0 for b in blocks)):
        errors.append("alu.%s.net_by_block = %r (printed although not all positive)" % (m, blocks))
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
PY
    # Planted impossible figures: each must fail the check, naming itself.
    plant() { # name, python statement on j, text the message must hold
        "$py" - "$work/results/bench-quick.json" "$work/planted-$1.json" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(j, open(sys.argv[2], "w"))
PY
        "$onb" bench --check "$work/planted-$1.json" >"$work/planted.out" 2>"$work/planted.err"
        rc=$?
        if [ "$rc" -ne 4 ] || [ "$(wc -l <"$work/planted.err")" -ne 1 ] || ! grep -q "$3" "$work/planted.err" ||
            [ -s "$work/planted.out" ]; then
            bad "planted $1: exit $rc, stderr '$(cat "$work/planted.err")', stdout '$(cat "$work/planted.out")'"
        else
            ok
        fi
    }
    if [ "$alu" = 1 ]; then
        plant null-fast 'j["alu"]["null"]["ns_per_frame"] = 0.003' "alu.null.ns_per_frame"
        plant net-sign 'j["alu"]["frisvad"]["net_by_block"] = [0.2, -0.1]' "alu.frisvad"
    fi
    plant over-one 'j["timestamp_coverage"]["max"] = 1.3' "timestamp_coverage.max"
    [ "$alu" = 1 ] && plant net-hint 'j["alu"]["stark"]["net_by_block"] = [-0.2, 0.1]' "no-alu skips the section"
    # The table on stdout (issue 33): the machine line, then one row per
    # method whose streaming figure is the JSON's, as printed (%.3g).
    "$py" - "$work/results/bench-quick.json" "$work/log.txt" <<'PY' && ok || bad "the printed table (above)"
import json, sys
j = json.load(open(sys.argv[1]))
log = open(sys.argv[2]).read().splitlines()
head = [l for l in log if l.startswith("onb bench on ") and "normals" in l]
rows = {l.split()[0]: l.split() for l in log if l.split() and l.split()[0] in j["streaming"]}
missing = [m for m in j["streaming"] if isinstance(j["streaming"][m], dict) and "ns_per_frame" in j["streaming"][m]
           and m != "copy" and (m not in rows or rows[m][1] != "%.3g" % j["streaming"][m]["ns_per_frame"])]
if not head or missing:
    print("table: machine line %r, rows missing or not the JSON's: %s" % (head[:1], missing)); sys.exit(1)
PY
    "$onb" bench --check "$work/results/bench-quick.json" >"$work/check.out" 2>&1 && ok ||
        bad "the unplanted JSON fails --check: $(cat "$work/check.out")"
    "$onb" bench --check "$work/no-such.json" >/dev/null 2>"$work/err.txt"
    rc=$?
    if [ "$rc" -ne 2 ] || [ "$(wc -l <"$work/err.txt")" -ne 1 ]; then bad "--check of a missing file: exit $rc"; else ok; fi
else
    bad "onb bench --quick failed: $(tail -3 "$work/log.txt")"
fi

# --no-alu (for a device whose methods cost less than its noise): the section
# says it was skipped, no ALU figure or ratio is written, --check passes it,
# and the other sections are still guarded.
# (At --quick's sizes under ASan: there, with another test beside it, a
# --count 4096 --reps 1 run's wall-clock streaming nets can come out negative.)
small=(--count 4096 --reps 1)
[ "${ONB_SANITIZED:-0}" = 1 ] && small=()
"$onb" bench --quick --no-cpu --no-alu "${small[@]}" --json "$work/no-alu.json" >"$work/no-alu.log" 2>&1
rc=$?
if [ "$rc" -ne 0 ]; then
    bad "bench --no-alu: exit $rc: $(tail -1 "$work/no-alu.log")"
else
    "$py" - "$work/no-alu.json" <<'PY' && ok || bad "bench --no-alu JSON (above)"
import json, sys
j = json.load(open(sys.argv[1]))
errors = []
if j.get("alu") != {"skipped": "--no-alu"}:
    errors.append("alu = %r" % j.get("alu"))
if any("alu" in k for k in j.get("ratios", {})) or "alu" in j.get("clocks", {}):
    errors.append("ALU ratios or clock written: %r %r" % (j.get("ratios"), j.get("clocks")))
if not j.get("streaming", {}).get("branchless", {}).get("ns_per_frame", 0) > 0:
    errors.append("no streaming figures")
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
PY
    "$onb" bench --check "$work/no-alu.json" >"$work/check.out" 2>&1 && ok || bad "--check of the --no-alu JSON: $(cat "$work/check.out")"
    "$py" -c 'import json,sys; j=json.load(open(sys.argv[1])); j["streaming"]["copy"]["ns_per_frame"]=0; json.dump(j,open(sys.argv[2],"w"))' \
        "$work/no-alu.json" "$work/no-alu-planted.json"
    "$onb" bench --check "$work/no-alu-planted.json" >/dev/null 2>"$work/err.txt"
    [ $? -eq 4 ] && grep -q "streaming.copy.ns_per_frame" "$work/err.txt" && ok ||
        bad "--check of a --no-alu JSON with a zero streaming time: $(cat "$work/err.txt")"
fi

# Output errors: one line, exit 2, nothing left behind.
"$onb" bench --quick --no-cpu --json "$work/no/such/dir/b.json" >/dev/null 2>"$work/err.txt"
rc=$?
if [ "$rc" -ne 2 ] || [ "$(wc -l <"$work/err.txt")" -ne 1 ] || ls "$work/no" >/dev/null 2>&1; then
    bad "unwritable --json: exit $rc, stderr '$(cat "$work/err.txt")'"
else
    ok
fi

fi

# The chart module, standalone, from the quick JSON and an accuracy fixture.
if [ "$mode" = chart ]; then
    src=$2
    work=$3
    lib_init bench_chart "$work"
    rm -rf "$work/charts" "$work/results/accuracy-fixture.json"
    [ -f "$work/results/bench-quick.json" ] && ok || bad "no bench JSON from the bench_quick test"
    cp "$src/tests/data/accuracy-fixture.json" "$work/results/accuracy-fixture.json"
    if "$py" "$src/tools/onbcharts/speed.py" "$work/results" "$work/charts" >"$work/chart.txt" 2>&1; then
        for f in speed_accuracy.png speed_table.md; do
            [ -s "$work/charts/$f" ] && ok || bad "chart: $f missing or empty"
            grep -qx "$work/charts/$f" "$work/chart.txt" && ok || bad "chart: render() did not return $f"
        done
        grep -q "| branchless |" "$work/charts/speed_table.md" && ok || bad "table lacks a branchless row"
        grep -q "^Machine: .* CPUs" "$work/charts/speed_table.md" && ok || bad "table does not name its machine"
        grep -q "Clock: " "$work/charts/speed_table.md" && ok || bad "table does not name its clock"
        "$py" -c "import sys; sys.exit(open(sys.argv[1],'rb').read(8) != b'\x89PNG\r\n\x1a\n')" \
            "$work/charts/speed_accuracy.png" && ok || bad "chart is not a PNG"
    else
        bad "speed.py failed: $(tail -3 "$work/chart.txt")"
    fi
    # A bench JSON of any name, given as a file, is read; a folder without
    # bench*.json is an error that says what it looked for.
    mkdir -p "$work/other" "$work/empty"
    cp "$work/results/bench-quick.json" "$work/other/b.json"
    if "$py" "$src/tools/onbcharts/speed.py" "$work/other/b.json" "$work/charts-b" >"$work/chart.txt" 2>&1 &&
        [ -s "$work/charts-b/speed_table.md" ]; then ok; else bad "speed.py FILE: $(tail -3 "$work/chart.txt")"; fi
    if "$py" "$src/tools/onbcharts/speed.py" "$work/other" "$work/charts-none" >"$work/chart.txt" 2>&1; then
        bad "speed.py on a folder with only b.json exited 0"
    elif grep -q "no bench\*.json in $work/other" "$work/chart.txt"; then ok; else bad "speed.py: $(cat "$work/chart.txt")"; fi
fi

lib_summary
