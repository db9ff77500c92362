#!/usr/bin/env bash
# onb check for the WGSL include: runs shaders/onb.wgsl and onb_tangent.wgsl
# in one WebGPU implementation over `onb check`'s sets and `onb bad-inputs`'
# classes, plus the packed tangent frames, and compares every result with the
# C++ reference (tools/wgsl/onb_wgsl.cpp prints the rows).
#
#   tools/wgsl-check.sh wgpu     [options]   # wgpu-py (naga) on lavapipe (or --adapter swiftshader)
#   tools/wgsl-check.sh chromium [options]   # headless Chromium (Dawn, Tint) on SwiftShader
# Options:
#   --build DIR    the build folder with onb_wgsl (default: build)
#   --count N      uniform directions in the random set (default 65536)
#   --rule R       exact (default): bit-exact wherever `onb check` asks it on
#                  lavapipe; bound: the Vulkan precision rules
#   --denormals D  either (default, WGSL's rule): each component as the reference
#                  computes it or as it computes it with every denormal flushed;
#                  preserve: as the reference only
#   --adapter S    wgpu: the Vulkan adapter whose name contains S (default llvmpipe;
#                  swiftshader adds Chromium's SwiftShader driver to the loader's list)
#   --keep DIR     write the inputs and results into DIR and keep them
# Exit: 0 all rows agree, 1 a row disagrees, 2 usage or harness error,
# 77 the implementation is missing (.venv with wgpu, or chromium) unless
# ONB_WGSL_REQUIRED=1, then 2.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() {
    echo "usage: $0 wgpu|chromium [--build DIR] [--count N] [--rule exact|bound] [--denormals either|preserve]" \
         "[--adapter S] [--keep DIR]" >&2
    exit 2
}
[ $# -ge 1 ] || usage
impl=$1; shift
case "$impl" in wgpu | chromium) ;; *) echo "$0: unknown implementation '$impl' (known: wgpu, chromium)" >&2; exit 2 ;; esac
build=build count=65536 rule=exact denormals=either adapter=llvmpipe keep=""
while [ $# -gt 0 ]; do
    [ $# -ge 2 ] || usage
    case "$1" in
    --build) build=$2 ;; --count) count=$2 ;; --rule) rule=$2 ;; --denormals) denormals=$2 ;;
    --adapter) adapter=$2 ;; --keep) keep=$2 ;;
    *) echo "$0: unknown option '$1'" >&2; exit 2 ;;
    esac
    shift 2
done
missing() {
    echo "$0: $1" >&2
    [ "${ONB_WGSL_REQUIRED:-0}" = 1 ] && exit 2
    exit 77
}
tool=$build/onb_wgsl
[ -x "$tool" ] || { echo "$0: $tool: not built (cmake --build $build --target onb_wgsl)" >&2; exit 2; }
python=$root/.venv/bin/python
if [ "$impl" = wgpu ]; then
    "$python" -c 'import wgpu' 2>/dev/null || missing "$python with wgpu: missing (tools/bootstrap.sh test makes .venv)"
    # SwiftShader's Vulkan driver comes with Chromium, outside the loader's
    # list: add it unless the caller chose the drivers.
    icd=/usr/lib/chromium/vk_swiftshader_icd.json
    if [[ ${adapter,,} == *swiftshader* && -z ${VK_DRIVER_FILES:-}${VK_ICD_FILENAMES:-}${VK_ADD_DRIVER_FILES:-} ]]; then
        [ -f "$icd" ] || missing "$icd: missing (Debian package chromium-common)"
        export VK_ADD_DRIVER_FILES=$icd
    fi
else
    command -v chromium >/dev/null || missing "chromium: not installed (Debian package chromium)"
    python=/usr/bin/python3
fi
if [ -n "$keep" ]; then
    mkdir -p "$keep"; dir=$keep
else
    dir=$(mktemp -d "${TMPDIR:-/tmp}/onb-wgsl.XXXXXX")
    trap 'rm -rf "$dir"' EXIT
fi
# wgpu warns on stderr without it.
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$dir}
"$tool" export "$dir" --count "$count" >/dev/null
if [ "$impl" = wgpu ]; then
    "$python" "$root/tools/wgsl/wgpu_run.py" "$dir" --adapter "$adapter" || exit 2
    label="wgpu $("$python" -c 'import wgpu; print(wgpu.__version__)') (naga)"
else
    "$python" "$root/tools/wgsl/chromium_run.py" "$dir" || exit 2
    label="Chromium (Dawn, Tint)"
fi
exec "$tool" verify "$dir" --implementation "$label" --rule "$rule" --denormals "$denormals"
