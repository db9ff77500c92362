// Loads and unloads a library the way the Vulkan loader does with a driver
// (tests/sanitizer/world_test.sh). Usage: unload_probe <library>
#include <dlfcn.h>

#include <cstdio>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: unload_probe LIBRARY\n");
        return 2;
    }
    void* library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        std::fprintf(stderr, "unload_probe: %s\n", dlerror());
        return 2;
    }
    auto present = reinterpret_cast<int (*)()>(dlsym(library, "onb_held_block_present"));
    if (!present || !present()) {
        std::fprintf(stderr, "unload_probe: the library holds no block\n");
        return 2;
    }
    dlclose(library);
    return 0;
}
