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
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init "glslc ($("$glslc" --version | head -1)), one check per shader"
for shader in "$@"; do
    out=$work/$(basename "$shader").spv
    if ! "$glslc" --target-env="$env" -I"$include" "$shader" -o "$out"; then
        bad "glslc rejected $shader"
    elif ! "$spirv_val" --target-env "$env" "$out"; then
        bad "spirv-val rejected glslc's module for $shader"
    else
        ok
    fi
done
lib_summary
