#include "cli/app.hpp"

#include <cstdio>
#include <new>
#include <string>

#include "gpu/device.hpp"
#include "io/output.hpp"
#include "io/text.hpp"

namespace onb::cli {

namespace {
// Errors echo what the user typed (flag values, file names, device names):
// escape control characters so every error stays one line on the terminal.
std::string one_line(const char* what)
{
    std::string s;
    for (const char* p = what; *p; ++p) {
        const auto c = static_cast<unsigned char>(*p);
        if (c == '\n') {
            s += "\\n";
        } else if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            s += buf;
        } else {
            s += char(c);
        }
    }
    return s;
}

void error_line(const char* what, const char* suffix = "")
{
    std::fprintf(stderr, "onb: %s%s\n", one_line(what).c_str(), suffix);
}
} // namespace

void add_device_option(CLI::App* sub, std::string& selector)
{
    sub->add_option("--device", selector, "lavapipe, swiftshader, a device index or a name substring (default: lavapipe; see 'onb devices')");
}

Method method_from(const std::string& flag, const std::string& s)
{
    if (auto m = parse_method(s)) return *m;
    std::string known;
    for (auto m : all_methods) known += (known.empty() ? "" : ", ") + std::string(name(m));
    throw UsageError(flag + ": unknown method '" + s + "' (known: " + known + ")");
}

App build_app()
{
    App a;
    a.app = std::make_unique<CLI::App>(
        "onb: orthonormal bases from one unit vector, on a Vulkan device, checked against a CPU reference");
    auto& app = *a.app;
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(ONB_VERSION));
    a.actions = {
        register_devices(app),
        register_frames(app),
        register_check(app),
        register_accuracy(app),
        register_disc(app),
        register_seams(app),
        register_bad_inputs(app),
        register_bench(app),
        register_pack(app),
        register_unpack(app),
        register_pack_accuracy(app),
        register_render(app),
    };
    return a;
}

int parse(App& a, int argc, const char* const* argv)
{
    try {
        a.app->parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return a.app->exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return a.app->exit(e);
    } catch (const CLI::CallForVersion& e) {
        return a.app->exit(e);
    } catch (const CLI::ParseError& e) {
        error_line(e.what(), " (see 'onb --help')");
        return exit_usage;
    }
    return -1;
}

int run(App& a)
{
    try {
        for (const auto& action : a.actions)
            if (const int rc = action(); rc >= 0) return rc;
    } catch (const UsageError& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::InputError& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::OutputError& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::gpu::Error& e) {
        error_line(e.what());
        return exit_device;
    } catch (const std::bad_alloc&) {
        error_line("out of memory");
        return exit_device;
    }
    return exit_usage;
}

} // namespace onb::cli
