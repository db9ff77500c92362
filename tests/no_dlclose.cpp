// Preloaded into the device tests of sanitizer builds only (tests/CMakeLists.txt):
// dlclose does nothing, so the layers and drivers the Vulkan loader unloads at
// vkDestroyInstance stay mapped until exit. LeakSanitizer then scans their
// globals; after a real unload it reports everything they still point to as
// leaked, from "<unknown module>", which no suppression can name.
extern "C" int dlclose(void*)
{
    return 0;
}
