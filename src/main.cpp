// main.cpp — the `onb` command line: registers the subcommands (cmd_*.cpp),
// parses, runs the chosen one and maps its errors to one line and an exit code.
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "device.hpp"
#include "vectors.hpp"

namespace onb::cli {

void add_device_option(CLI::App* sub, std::string& selector)
{
    sub->add_option("--device", selector, "device index or name substring (default: lavapipe; see 'onb devices')");
}

Method method_from(const std::string& flag, const std::string& s)
{
    if (auto m = parse_method(s)) return *m;
    std::string known;
    for (auto m : all_methods) known += (known.empty() ? "" : ", ") + std::string(name(m));
    throw UsageError(flag + ": unknown method '" + s + "' (known: " + known + ")");
}

} // namespace onb::cli

int main(int argc, char** argv)
{
    using namespace onb::cli;
    CLI::App app{"onb: orthonormal bases from one unit vector, on a Vulkan device, checked against a CPU reference"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(ONB_VERSION));
    const std::vector<Action> actions = {
        register_devices(app),
        register_frames(app),
        register_check(app),
        register_bench(app),
    };

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "onb: %s (see 'onb --help')\n", e.what());
        return exit_usage;
    }

    try {
        for (const auto& action : actions)
            if (const int rc = action(); rc >= 0) return rc;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_usage;
    } catch (const onb::InputError& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_usage;
    } catch (const onb::gpu::Error& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_device;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "onb: out of memory\n");
        return exit_device;
    }
    return exit_usage;
}
