#!/usr/bin/env bash
# `import onb;` from the installed package (share/onb/slang): a small Slang
# kernel that takes onb_frame, onb_continuous, the method id constants and
# onb_pack_tangent_frame compiles with slangc -fp-mode precise, validates,
# has no Fma and NoContraction on every float operation; without
# -fp-mode precise, Slang drops every NoContraction (the trap the docs name).
# Usage: slang_import_test.sh <prefix> <slangc> <spirv-val> <spirv-dis>
set -u
prefix=$1 slangc=$2 val=$3 dis=$4
here=$(realpath "$(dirname "${BASH_SOURCE[0]}")")
source "$here/lib.sh"
lib_init slang_import
cat >consumer.slang <<'SLANG'
import onb;
[[vk::binding(0, 0)]] RWStructuredBuffer<float> io;
[shader("compute")]
[numthreads(1, 1, 1)]
void main()
{
    float3 n = float3(io[0], io[1], io[2]);
    float3x3 frame = onb_frame(n);
    float3 b1, b2;
    onb_continuous(n, b1, b2);
    float3 world = onb_to_world(frame, b1);
    io[3] = world.x + b2.y + float(onb_id_continuous);
    io[4] = asfloat(onb_pack_tangent_frame(n, b1, 1.0));
}
SLANG
compile() { # OUT [FLAGS...]
    local out=$1
    shift
    "$slangc" consumer.slang -target spirv -entry main -stage compute -O0 "$@" -I "$prefix/share/onb/slang" -o "$out" \
        2>stderr.txt
}
if compile precise.spv -fp-mode precise && "$val" --target-env vulkan1.2 precise.spv; then ok; else
    bad "import onb; from $prefix/share/onb/slang: $(head -3 stderr.txt)"; fi
counts() { # SPV: "<fma> <uncontracted> <float ops>"
    "$dis" --raw-id "$1" | /usr/bin/python3 -c '
import sys
sys.path.insert(0, sys.argv[1])
import spirv_expressions as s
m = s.Module(sys.stdin.read())
ops = sum(op in s.FLOAT_ARITH for _, op, _ in m.ins)
print(m.fma, len(m.uncontracted), ops)' "$here"
}
read -r fma uncontracted ops < <(counts precise.spv)
echo "slang_import: -fp-mode precise: $ops float operations, $uncontracted without NoContraction, $fma Fma"
[ "$ops" -gt 20 ] && [ "$uncontracted" -eq 0 ] && [ "$fma" -eq 0 ] && ok ||
    bad "-fp-mode precise: $uncontracted of $ops float operations without NoContraction, $fma Fma"
compile loose.spv || bad "without -fp-mode precise: $(head -3 stderr.txt)"
read -r fma uncontracted ops < <(counts loose.spv)
echo "slang_import: default fp-mode: $uncontracted of $ops float operations without NoContraction"
[ "$uncontracted" -eq "$ops" ] && ok ||
    bad "the default fp-mode kept NoContraction on $((ops - uncontracted)) of $ops: update docs/api.md's warning"
lib_summary
