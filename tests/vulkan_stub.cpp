// A stand-in libvulkan.so with no Vulkan entry points: cli_test.sh puts it
// first on LD_LIBRARY_PATH to check that `onb` reports a broken loader in one
// line (exit 3) instead of crashing.
extern "C" {
int onb_not_a_vulkan_loader = 1;
}
