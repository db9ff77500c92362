// exact_seed_body.glsl — onb_frames.comp with the exact forms' seed planted:
// ONB_EXACT_SEED returns the device's quotient moved ONB_SEED_ULPS floats
// (its bits plus ONB_SEED_ULPS: away from zero for a positive count). Every
// such float from -2 to +2 is within the 2.5 ULP a conforming division may
// return, so onb check must still find every exact form's frames exact
// (exact_seed_test.sh). ONB_SEED_FLIP instead returns the quotient with its
// sign flipped, which no conforming driver returns: the control, which must
// fail. The includer defines one of them and includes this file.
float onb_planted_seed(float p, float q);
#define ONB_EXACT_SEED(p, q) onb_planted_seed(p, q)
#define ONB_FAULTY(i) false
#include "wrong_frames_body.glsl"

float onb_planted_seed(float p, float q)
{
    float s = p / q;
#ifdef ONB_SEED_FLIP
    return -s;
#else
    return uintBitsToFloat(uint(int(floatBitsToUint(s)) + ONB_SEED_ULPS));
#endif
}
