// onb.slang — orthonormal bases (tangent frames) from one unit vector: the
// Slang module. `import onb;` gives the functions of onb.hlsl and
// onb_tangent.hlsl, the same names, signatures and operation order:
// onb_branchless(float3 n, out float3 b1, out float3 b2) and the other six,
// onb_frame, onb_to_world, onb_to_local, onb_pack_tangent_frame and the rest.
//
//     import onb;
//     float3x3 frame = onb_frame(n);
//
// Compile with `slangc ... -fp-mode precise` (and -I<folder of this file>).
// Slang's SPIR-V emitter drops `precise` from the source; -fp-mode precise is
// what makes it decorate every float operation NoContraction, so that no
// compiler or driver may fuse or reorder onb's arithmetic. The test
// spirv_expressions checks both: with the flag, the Slang kernel's SPIR-V
// computes the same expressions as the GLSL and HLSL kernels, no Fma, every
// float operation NoContraction; without it, none is NoContraction.
//
// `import` carries no preprocessor macros, so the ONB_METHOD_* ids are also
// constants here, each defined from its macro (ONB_TANGENT_REFERENCE is fixed
// when the module is compiled: define it with -D for another reference).
#include "onb_tangent.hlsl"

static const int onb_id_branchless = ONB_METHOD_BRANCHLESS;
static const int onb_id_revised = ONB_METHOD_REVISED;
static const int onb_id_frisvad = ONB_METHOD_FRISVAD;
static const int onb_id_hughes_moller = ONB_METHOD_HUGHES_MOLLER;
static const int onb_id_frisvad_max = ONB_METHOD_FRISVAD_MAX;
static const int onb_id_stark = ONB_METHOD_STARK;
static const int onb_id_continuous = ONB_METHOD_CONTINUOUS;
static const int onb_id_branchless_exact = ONB_METHOD_BRANCHLESS_EXACT;
static const int onb_tangent_format_version = ONB_TANGENT_FORMAT_VERSION;
static const int onb_version_major = ONB_VERSION_MAJOR;
static const int onb_version_minor = ONB_VERSION_MINOR;
static const int onb_version_patch = ONB_VERSION_PATCH;
