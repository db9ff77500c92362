// libFuzzer target: the `onb` flag parser. The input is argv, split at NUL
// bytes; the app is the one main() builds (src/cli/app.cpp, every subcommand), so
// parsing runs exactly as for a user, but no subcommand runs and no device is
// opened. A parse either succeeds or throws CLI::ParseError (help, version
// and errors alike), whose message is then made as onb makes it; anything
// else escaping is a crash the fuzzer reports.
#include <cstdint>
#include <string>
#include <vector>

#include "cli/app.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::vector<std::string> args{"onb"};
    std::string arg;
    for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
        if (data[i] == 0) {
            args.push_back(arg);
            arg.clear();
        } else {
            arg += char(data[i]);
        }
    }
    if (!arg.empty() && args.size() < 64) args.push_back(arg);
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());

    auto app = onb::cli::build_app();
    try {
        app.app->parse(int(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        (void)onb::cli::parse_error_message(app, e); // the typo search over what was left unparsed
    }
    // --method values go through method_from after parsing: give it every
    // argument too.
    for (const auto& a : args) {
        try {
            onb::cli::method_from("--method", a);
        } catch (const onb::cli::UsageError&) {
        }
    }
    return 0;
}
