#!/usr/bin/env bash
# docs/wgsl.md's rule for a shader that starts with a WGSL directive: the
# directives first, then shaders/onb.wgsl, then the rest. With `enable f16;`
# and with `diagnostic(off, derivative_uniformity);`, that order compiles in
# naga (wgpu from .venv, tools/wgsl/validate.py) and onb.wgsl first does not.
# Usage: wgsl_directives_test.sh <repo>. Exit 77 without the venv (2 with
# ONB_WGSL_REQUIRED=1).
set -u
repo=$1
python=$repo/.venv/bin/python
if ! "$python" -c 'import wgpu' 2>/dev/null; then
    echo "SKIP: $python with wgpu: missing (tools/bootstrap.sh test makes .venv)"
    [ "${ONB_WGSL_REQUIRED:-0}" = 1 ] && exit 2
    exit 77
fi
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init wgsl_directives
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$work}
f16_body='@compute @workgroup_size(1) fn main() { let h: f16 = 0.5h; let f = onb_frame(vec3f(0.0, 0.0, f32(h) * 2.0)); _ = f; }'
diag_body='@fragment fn fs(@location(0) n: vec3f) -> @location(0) vec4f { return vec4f(onb_frame(normalize(n))[0], dpdx(n.x)); }'
compose() { # NAME DIRECTIVE BODY: NAME-first.wgsl (directive first) and NAME-late.wgsl (onb.wgsl first)
    { echo "$2"; cat "$repo/shaders/onb.wgsl"; echo "$3"; } >"$1-first.wgsl"
    { cat "$repo/shaders/onb.wgsl"; echo "$2"; echo "$3"; } >"$1-late.wgsl"
}
compose f16 'enable f16;' "$f16_body"
compose diagnostic 'diagnostic(off, derivative_uniformity);' "$diag_body"
for name in f16 diagnostic; do
    if "$python" "$repo/tools/wgsl/validate.py" "$name-first.wgsl" >out.txt 2>&1; then ok; else
        bad "$name: directive, onb.wgsl, shader does not compile: $(head -c 300 out.txt)"
    fi
    if "$python" "$repo/tools/wgsl/validate.py" "$name-late.wgsl" >out.txt 2>&1; then
        bad "$name: onb.wgsl before the directive compiled (the docs' rule would be needless)"
    elif grep -q "global directive" out.txt; then ok; else bad "$name: failed otherwise: $(head -c 300 out.txt)"; fi
done
lib_summary
