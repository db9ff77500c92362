// A stand-in for a Vulkan driver in tests/sanitizer/world_test.sh: at load it
// allocates 128 bytes and keeps them only in a global, as Mesa's
// util_cpu_detect() does with util_cpu_caps.L3_affinity_mask on AMD Zen
// (docs/reliability.md). Built without sanitizers, like the real drivers.
#include <cstdlib>

namespace {
void* held_block = nullptr;

__attribute__((constructor)) void hold_a_block()
{
    held_block = std::realloc(held_block, 128);
}
} // namespace

extern "C" int onb_held_block_present()
{
    return held_block != nullptr;
}
