// onb_random.glsl — the GLSL twin of src/vectors/random.hpp (operation for operation):
// counter-based unit vectors for the accuracy kernel. Needs shaderFloat64 for
// the double generator. Not part of the public include.
#ifndef ONB_RANDOM_GLSL
#define ONB_RANDOM_GLSL

#define ONB_GENERATOR_DOUBLE 0
#define ONB_GENERATOR_FLOAT_ANGLES 1
#define ONB_GENERATOR_GAUSSIAN 2

uvec4 onb_pcg4d(uvec4 v)
{
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

uvec4 onb_draw(uint seed, uint index_lo, uint index_hi, uint k, uint salt)
{
    return onb_pcg4d(uvec4(index_lo, seed, k, salt ^ index_hi));
}

// The shifted words are below 2^31, so they convert as signed ints: exact,
// and one vector instruction on CPUs without unsigned conversions (AVX2),
// where lavapipe would otherwise convert lane by lane.
float onb_unit_float(uint w)
{
    return float(int(w >> 8u)) * 5.96046448e-08;
}

// Two candidate points per hash, so one draw is enough 95% of the time.
dvec3 onb_uniform_direction(uint seed, uint index_lo, uint index_hi)
{
    for (uint k = 0u;; ++k) {
        uvec4 r = onb_draw(seed, index_lo, index_hi, k, 0x6f6e62u);
        dvec4 c = dvec4(ivec4(r >> 1u)) * (1.0LF / 1073741824.0LF) - 1.0LF; // [-1, 1) on a 2^-30 grid
        double s1 = c.x * c.x + c.y * c.y;
        double s2 = c.z * c.z + c.w * c.w;
        bool first = s1 < 1.0LF && s1 > 0.0LF;
        bool second = s2 < 1.0LF && s2 > 0.0LF;
        if (first || second) {
            double u = first ? c.x : c.z, v = first ? c.y : c.w, s = first ? s1 : s2;
            double f = 2.0LF * sqrt(1.0LF - s);
            return dvec3(u * f, v * f, 1.0LF - 2.0LF * s);
        }
    }
}

vec2 onb_cos_sin_turns(float t)
{
    float q = floor(4.0 * t + 0.5);
    float f = 4.0 * t - q;
    float a = f * 1.57079632679;
    float a2 = a * a;
    float s = a * (1.0 + a2 * (-0.166666667 + a2 * (0.00833333333 + a2 * (-0.000198412698 + a2 * 2.75573192e-6))));
    float c = 1.0 + a2 * (-0.5 + a2 * (0.0416666667 + a2 * (-0.00138888889 + a2 * 2.48015873e-5)));
    int quadrant = int(q) & 3;
    if (quadrant == 0) return vec2(c, s);
    if (quadrant == 1) return vec2(-s, c);
    if (quadrant == 2) return vec2(-c, -s);
    return vec2(s, -c);
}

float onb_log_unit(float x)
{
    int e;
    float m = frexp(x, e);
    if (m < 0.707106781) {
        m = 2.0 * m;
        e = e - 1;
    }
    float s = (m - 1.0) / (m + 1.0);
    float s2 = s * s;
    float p = 2.0 * s * (1.0 + s2 * (0.333333333 + s2 * (0.2 + s2 * (0.142857143 + s2 * 0.111111111))));
    return float(e) * 0.693147181 + p;
}

vec3 onb_generate(int generator, uint seed, uint index_lo, uint index_hi)
{
    if (generator == ONB_GENERATOR_FLOAT_ANGLES) {
        uvec4 r = onb_draw(seed, index_lo, index_hi, 0u, 0x616e67u);
        float z = 1.0 - 2.0 * onb_unit_float(r.x);
        float rho = sqrt(max(0.0, 1.0 - z * z));
        vec2 cs = onb_cos_sin_turns(onb_unit_float(r.y));
        return vec3(rho * cs.x, rho * cs.y, z);
    }
    if (generator == ONB_GENERATOR_GAUSSIAN) {
        uvec4 r = onb_draw(seed, index_lo, index_hi, 0u, 0x676175u);
        float rho1 = sqrt(-2.0 * onb_log_unit(onb_unit_float(r.x) + 5.96046448e-08));
        float rho2 = sqrt(-2.0 * onb_log_unit(onb_unit_float(r.z) + 5.96046448e-08));
        vec2 cs1 = onb_cos_sin_turns(onb_unit_float(r.y));
        vec2 cs2 = onb_cos_sin_turns(onb_unit_float(r.w));
        vec3 v = vec3(rho1 * cs1.x, rho1 * cs1.y, rho2 * cs2.x);
        float d = v.x * v.x + v.y * v.y + v.z * v.z;
        if (!(d > 0.0)) return vec3(0.0, 0.0, 1.0);
        return v * (1.0 / sqrt(d));
    }
    return vec3(onb_uniform_direction(seed, index_lo, index_hi));
}

#endif // ONB_RANDOM_GLSL
