#!/usr/bin/env bash
# Exit status 1 (the device disagrees) from the real `onb` process, not from
# print_verdict() called by a gtest: `onb check` with a kernel that computes
# one frame one ulp off (tests/wrong_frames.comp, handed to the driver by
# the stand-in loader tests/fault_loader.cpp), and `onb check --validation`
# with a validation message (the layer's best-practices checks turned on,
# which warn about onb's small allocations). Each beside its control: the
# same run with the real kernel through the same loader, and without the
# extra checks, exits 0. And a kernel one ulp off only in hughes-moller and
# stark (tests/wrong_rsqrt_frames.comp): on lavapipe and SwiftShader every
# method must give the reference's bits, so exactly those rows fail.
# Usage: exit_status_test.sh <onb> <dir of the fault loader's libvulkan.so>
#        <real libvulkan.so.1> <wrong_frames.comp.spv> <onb_frames.comp.spv>
#        <wrong_rsqrt_frames.comp.spv>
set -u
onb=$1 loader_dir=$2 real=$3 wrong=$4 right=$5 wrong_rsqrt=$6
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init exit_status_test
out=$work/out.txt
expect() { # <name> <exit> <stdout pattern> -- <env and command...>
    local name=$1 code=$2 pattern=$3
    shift 4
    env "$@" >"$out" 2>&1
    local rc=$?
    if [ "$rc" -ne "$code" ]; then bad "$name: exit $rc, expected $code"; tail -5 "$out"; return; fi
    if ! grep -q -- "$pattern" "$out"; then bad "$name: no '$pattern'"; tail -5 "$out"; return; fi
    ok
}
check="$onb check --count 1000 --language glsl"
fault_env=(LD_LIBRARY_PATH="$loader_dir" ONB_REAL_VULKAN="$real")
expect "wrong kernel" 1 "rows disagree with the reference" -- "${fault_env[@]}" ONB_FAULT_SPIRV="$wrong" $check
grep -q " beyond bound$" "$out" && ok || bad "wrong kernel: no row beyond bound"
expect "inversesqrt methods one ulp off" 1 "rows disagree with the reference" -- "${fault_env[@]}" \
    ONB_FAULT_SPIRV="$wrong_rsqrt" $check
failing=$(awk '/ beyond bound$/ { print $2 }' "$out" | sort -u | tr '\n' ' ')
if [ "$failing" = "hughes-moller stark " ]; then ok; else bad "inversesqrt plant: rows beyond bound of '$failing', expected hughes-moller and stark"; fi
expect "real kernel through the same loader" 0 "agree with the reference" -- "${fault_env[@]}" ONB_FAULT_SPIRV="$right" $check
# In sanitizer builds the validation layer's own leak (tests/lsan.supp) cannot
# be matched once the loader has unloaded it, so these two runs skip leak
# checking; the gtests check leaks with the layer kept mapped.
no_leaks="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
expect "validation message" 1 "validation layer: [1-9][0-9]* messages" -- "$no_leaks" \
    VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT $check --validation
expect "validation, no message" 0 "agree with the reference" -- "$no_leaks" $check --validation
lib_summary
