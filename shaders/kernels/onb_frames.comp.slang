// onb_frames.comp.slang — the Slang twin of onb_frames.comp: `import onb;`,
// then one frame per input normal, with the bindings, push constants and
// method constant (constant_id 1) of the GLSL and HLSL kernels, run by the
// same host code. Compiled by slangc -O0 -fp-mode precise (tests/CMakeLists.txt).
import onb;

[[vk::constant_id(1)]] const int METHOD = 0;

// The method with id METHOD; a constant id folds the switch away.
void onb_method(float3 n, out float3 b1, out float3 b2)
{
    switch (METHOD) {
    case onb_id_revised: onb_revised(n, b1, b2); break;
    case onb_id_frisvad: onb_frisvad(n, b1, b2); break;
    case onb_id_hughes_moller: onb_hughes_moller(n, b1, b2); break;
    case onb_id_frisvad_max: onb_frisvad_max(n, b1, b2); break;
    case onb_id_stark: onb_stark(n, b1, b2); break;
    case onb_id_continuous: onb_continuous(n, b1, b2); break;
    case onb_id_branchless_exact: onb_branchless_exact(n, b1, b2); break;
    default: onb_branchless(n, b1, b2); break;
    }
}

[[vk::binding(0, 0)]] StructuredBuffer<float> normals;
[[vk::binding(1, 0)]] RWStructuredBuffer<float> frames;

struct Range {
    uint first; // index of this dispatch's first element in the buffers
    uint count; // elements in the buffers
    uint guard; // words of guard before the first frame in frames
};
[[vk::push_constant]] ConstantBuffer<Range> range;

[shader("compute")]
[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint i = range.first + id.x;
    if (i >= range.count) return;
    float3 n = float3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    float3 b1, b2;
    onb_method(n, b1, b2);
    uint o = range.guard + 6 * i;
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    frames[o + 5] = b2.z;
}
