// onb_method.hlsl — the HLSL kernels' method switch, twin of onb_method.glsl:
// METHOD is a specialization constant (constant_id 1) holding an ONB_METHOD_*
// id, so the driver folds the switch away when it builds each pipeline. Not
// part of the public include.
#ifndef ONB_METHOD_HLSL
#define ONB_METHOD_HLSL

[[vk::constant_id(1)]] const int METHOD = ONB_METHOD_BRANCHLESS;

void onb_method(float3 n, out float3 b1, out float3 b2)
{
    switch (METHOD) {
    case ONB_METHOD_REVISED: onb_revised(n, b1, b2); break;
    case ONB_METHOD_FRISVAD: onb_frisvad(n, b1, b2); break;
    case ONB_METHOD_HUGHES_MOLLER: onb_hughes_moller(n, b1, b2); break;
    case ONB_METHOD_FRISVAD_MAX: onb_frisvad_max(n, b1, b2); break;
    case ONB_METHOD_STARK: onb_stark(n, b1, b2); break;
    case ONB_METHOD_CONTINUOUS: onb_continuous(n, b1, b2); break;
    case ONB_METHOD_BRANCHLESS_EXACT: onb_branchless_exact(n, b1, b2); break;
    default: onb_branchless(n, b1, b2); break;
    }
}

#endif // ONB_METHOD_HLSL
