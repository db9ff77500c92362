#!/usr/bin/env bash
# onb.glsl under shaderc's glslc, as the build compiles it under
# glslangValidator: every given shader compiles with `glslc -I<onb.glsl's folder>`
# and the module passes spirv-val.
# Usage: glslc_test.sh <glslc> <spirv-val> <target env> <onb.glsl folder> <shader>...
# Exit 77 (skipped) when glslc is not installed.
set -u
glslc=$1 spirv_val=$2 env=$3 include=$4
shift 4
if [ ! -x "$glslc" ]; then
    echo "SKIP: glslc not found (Debian package glslc)"
    exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
for shader in "$@"; do
    out=$work/$(basename "$shader").spv
    if ! "$glslc" --target-env="$env" -I"$include" "$shader" -o "$out"; then
        echo "FAIL: glslc rejected $shader"
        failed=$((failed + 1))
    elif ! "$spirv_val" --target-env "$env" "$out"; then
        echo "FAIL: spirv-val rejected glslc's module for $shader"
        failed=$((failed + 1))
    fi
done
echo "glslc ($("$glslc" --version | head -1)): $# shaders, $failed failed"
[ "$failed" -eq 0 ]
