// onb_method.glsl — the kernels' method switch: METHOD is a specialization
// constant (constant_id 1) holding an ONB_METHOD_* id, so the driver folds the
// switch away when it builds each pipeline. Not part of the public include.
#ifndef ONB_METHOD_GLSL
#define ONB_METHOD_GLSL

layout(constant_id = 1) const int METHOD = ONB_METHOD_BRANCHLESS;

// The method with ONB_METHOD_* id `id`; a constant id folds the switch away.
void onb_method_id(int id, vec3 n, out vec3 b1, out vec3 b2)
{
    switch (id) {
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

void onb_method(vec3 n, out vec3 b1, out vec3 b2)
{
    onb_method_id(METHOD, n, b1, b2);
}

#endif // ONB_METHOD_GLSL
