#!/usr/bin/env bash
# lavapipe told to be another CPU (GALLIUM_OVERRIDE_CPU_CAPS=CAPS: sse4.1 is
# 128 bits, no AVX, no FMA; avx has no AVX2 and no FMA): the commands whose
# output its JIT computes must still give the reference's bits for every
# method. ctest runs the device gtests under the same caps beside this.
# Usage: cpu_variant_test.sh <onb> CAPS
set -u
onb=$1 caps=$2
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init "cpu_variant ($caps)"
export GALLIUM_OVERRIDE_CPU_CAPS=$caps
"$onb" devices >devices.txt 2>&1 || bad "onb devices: $(cat devices.txt)"
case "$caps" in sse4.1) bits=128 ;; *) bits=256 ;; esac
if grep -q "llvmpipe (LLVM [0-9.]*, $bits bits)" devices.txt; then ok; else
    bad "lavapipe does not act as $caps: $(grep llvmpipe devices.txt)"
fi
for args in "check --count 100000" "disc --side 128" "seams --width 144 --height 73" "bad-inputs --unit-count 65536"; do
    # shellcheck disable=SC2086 # the flags split on purpose
    if "$onb" $args --device lavapipe >out.txt 2>err.txt; then ok; else
        bad "onb $args under $caps: exit $? ($(grep -m3 -E 'FAIL|differ|error' out.txt err.txt))"
    fi
done
lib_summary
