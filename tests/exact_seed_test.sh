#!/usr/bin/env bash
# The exact forms give the reference's bits whatever quotient a conforming
# driver returns: the real `onb check --method branchless-exact`, with the
# kernel handed to the driver by the stand-in loader (tests/fault_loader.cpp)
# compiled with ONB_EXACT_SEED planted (tests/exact_seed_body.glsl), once
# per seed from 2 floats below the correctly rounded quotient to 2 above
# (every float within 2.5 ULP), must find every row exact. The control, a
# seed with its sign flipped, must fail: the plant reaches the kernel. On a
# device that supports shaderRoundingModeRTEFloat32 (lavapipe; not
# SwiftShader, which ONB_DEVICE names), the same plants again with the kernel
# declaring RoundingModeRTE, run under the validation layer. And the real
# kernel: onb check names whether it declares RoundingModeRTE.
# Usage: exact_seed_test.sh <onb> <dir of the fault loader's libvulkan.so>
#        <real libvulkan.so.1> <folder of exact_seed_*.comp.spv> [--device D]
set -u
onb=$1 loader_dir=$2 real=$3 spv=$4
shift 4
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init exact_seed_test
out=$work/out.txt
fault_env=(LD_LIBRARY_PATH="$loader_dir" ONB_REAL_VULKAN="$real")
check=("$onb" check --count 20000 --language glsl --method branchless-exact "$@")
plants="m2 m1 0 p1 p2"
[ "${ONB_DEVICE:-}" = swiftshader ] || plants="$plants rte_m2 rte_m1 rte_0 rte_p1 rte_p2"
for k in $plants; do
    extra=() leaks=()
    # The validation layer's own leak cannot be matched once the loader has
    # unloaded it (as in exit_status_test.sh): no leak check for those runs.
    case $k in rte_*) extra=(--validation) leaks=("ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0") ;; esac
    env "${fault_env[@]}" "${leaks[@]}" ONB_FAULT_SPIRV="$spv/exact_seed_$k.comp.spv" "${check[@]}" "${extra[@]}" >"$out" 2>&1
    rc=$?
    rows=$(grep -c "^ *glsl  *branchless-exact .* exact$" "$out")
    if [ "$rc" -eq 0 ] && [ "$rows" -ge 6 ] && ! grep -q "beyond bound\|within bound" "$out"; then
        ok
    else
        bad "seed $k: exit $rc, $rows exact rows"
        tail -12 "$out"
    fi
done
env "${fault_env[@]}" ONB_FAULT_SPIRV="$spv/exact_seed_flip.comp.spv" "${check[@]}" >"$out" 2>&1
rc=$?
if [ "$rc" -eq 1 ] && grep -q "beyond bound" "$out"; then ok; else bad "flipped seed: exit $rc, expected 1"; tail -5 "$out"; fi
# The real kernel: onb check says whether it declares RoundingModeRTE, as the device allows.
"${check[@]}" >"$out" 2>&1
want="declares RoundingModeRTE"
[ "${ONB_DEVICE:-}" = swiftshader ] && want="cannot declare RoundingModeRTE here"
if grep -q "^exact forms: 0 ULP on every device; the GLSL kernel $want" "$out"; then ok; else
    bad "onb check does not say '$want'"
    head -4 "$out"
fi
lib_summary
