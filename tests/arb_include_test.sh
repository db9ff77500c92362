#!/usr/bin/env bash
# onb.glsl through GL_ARB_shading_language_include instead of
# GL_GOOGLE_include_directive, with each compiler that accepts that extension.
# Debian 12's glslang 12.0 (and its glslc) refuse it ("extension not
# supported"): a probe with a trivial include finds out, and the test is
# skipped (exit 77) when no compiler here accepts it.
# Usage: arb_include_test.sh <glslangValidator> <glslc or empty> <spirv-val> <target env> <onb.glsl folder>
set -u
glslang=$1 glslc=$2 spirv_val=$3 env=$4 include=$5
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init arb_include

mkdir probe_include
printf 'float probe_one() { return 1.0; }\n' >probe_include/probe.glsl
write_shader() { # <file> <include name> <call>
    printf '#version 450\n#extension GL_ARB_shading_language_include : require\n#include "%s"\n' "$2" >"$1"
    printf 'layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { vec4 v[]; };\n' >>"$1"
    printf 'void main() { %s }\n' "$3" >>"$1"
}
write_shader probe.comp probe.glsl "v[0].x = probe_one();"
write_shader onb_arb.comp onb.glsl "mat3 f = onb_frame(normalize(v[0].xyz)); v[1].xyz = onb_to_world(f, v[2].xyz);"

compile() { # <compiler> <include dir> <source> <output>
    case "$1" in
    *glslc*) "$1" --target-env="$env" -I"$2" "$3" -o "$4" ;;
    *) "$1" -V --target-env "$env" -I"$2" "$3" -o "$4" ;;
    esac
}

tested=0
for compiler in "$glslang" "$glslc"; do
    [ -n "$compiler" ] && [ -x "$compiler" ] || continue
    if ! compile "$compiler" probe_include probe.comp probe.spv >probe.log 2>&1; then
        echo "$(basename "$compiler") does not accept GL_ARB_shading_language_include: $(grep -m1 -i "extension" probe.log)"
        continue
    fi
    tested=$((tested + 1))
    if compile "$compiler" "$include" onb_arb.comp onb_arb.spv && "$spirv_val" --target-env "$env" onb_arb.spv; then
        echo "$(basename "$compiler"): onb.glsl compiles through GL_ARB_shading_language_include"
        ok
    else
        bad "$(basename "$compiler") accepts GL_ARB_shading_language_include but not onb.glsl through it"
    fi
done
if [ "$tested" -eq 0 ]; then
    echo "SKIP: no compiler here accepts GL_ARB_shading_language_include (Debian 12's glslang 12.0 refuses it; newer glslang accepts it)"
    exit 77
fi
lib_summary
