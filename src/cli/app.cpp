#include "cli/app.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

#include "gpu/device.hpp"
#include "study/bench.hpp"
#include "io/output.hpp"
#include "io/input_error.hpp"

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

std::size_t edit_distance(const std::string& a, const std::string& b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// " (did you mean 'x'?)" for the name nearest to `typed` (at most 2 edits,
// or one it starts), else "" (a guess far off misleads more than none).
std::string did_you_mean(const std::string& typed, const std::vector<std::string>& names)
{
    std::string best;
    std::size_t best_distance = 3;
    for (const auto& n : names) {
        if (n.rfind(typed, 0) == 0 && typed.size() > 2) {
            if (1 < best_distance) best = n, best_distance = 1;
            continue;
        }
        // The distance is at least the difference in length: a name that
        // cannot come nearer is not measured (a 4 KiB typo against every
        // flag was 4096 x 20 steps each).
        const std::size_t gap = typed.size() > n.size() ? typed.size() - n.size() : n.size() - typed.size();
        if (gap >= best_distance) continue;
        const std::size_t d = edit_distance(typed, n);
        if (d < best_distance) best = n, best_distance = d;
    }
    return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

bool is_option(const std::string& arg)
{
    // "-1" and "-.5" are negative numbers, not options.
    return arg.size() > 1 && arg[0] == '-' && !std::isdigit(static_cast<unsigned char>(arg[1])) && arg[1] != '.';
}

// What a parse error should name first: the command or option the user got
// wrong. CLI11 reports a missing required flag (or subcommand) before an
// unknown one, and an unknown option with its value as "not expected: 10
// --counts". Empty when nothing typed is unknown.
std::string unknown_argument(const CLI::App& app)
{
    const auto parsed = app.get_subcommands();
    const auto extras = app.remaining(true);
    if (parsed.empty() && !extras.empty() && !is_option(extras.front())) {
        std::vector<std::string> commands;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
            commands.push_back(sub->get_name());
        // A family of commands named as one: its members.
        if (extras.front() == "stability")
            return "unknown command 'stability' (the stability commands are disc, seams and bad-inputs)";
        const std::string hint = did_you_mean(extras.front(), commands);
        return "unknown command '" + extras.front() + "'" + (hint.empty() ? " (see 'onb --help')" : hint);
    }
    const CLI::App& where = parsed.empty() ? app : *parsed.front();
    for (const auto& arg : extras) {
        if (!is_option(arg)) continue;
        std::vector<std::string> flags;
        for (const CLI::Option* o : where.get_options())
            for (const auto& n : o->get_lnames()) flags.push_back("--" + n);
        const std::string name = arg.substr(0, arg.find('='));
        const std::string hint = did_you_mean(name, flags);
        const std::string help = parsed.empty() ? "'onb --help'" : "'onb " + where.get_name() + " --help'";
        return "unknown option " + name + (hint.empty() ? " (see " + help + ")" : hint);
    }
    return "";
}
} // namespace

void add_device_option(CLI::App* sub, std::string& selector)
{
    sub->add_option("--device", selector,
                    "lavapipe, swiftshader, a device index or a name substring (default: lavapipe; see 'onb devices')")
        ->check(CLI::Validator(
            [](const std::string& s) { return s.empty() ? std::string("empty; 'onb devices' lists the devices") : ""; },
            "", "non-empty"));
}

CLI::Validator count_notation()
{
    auto rewrite = [](std::string& s) -> std::string {
        if (s.find_first_of("eE^") == std::string::npos) return {};
        std::size_t used = 0;
        try {
            if (const auto caret = s.find('^'); caret != std::string::npos) {
                const unsigned long e = std::stoul(s.substr(caret + 1), &used);
                if (s.compare(0, caret, "2") == 0 && used == s.size() - caret - 1 && e < 64)
                    s = std::to_string(std::uint64_t(1) << e);
            } else if (const double d = std::stod(s, &used);
                       used == s.size() && d >= 0 && d < 0x1p64 && d == std::floor(d)) {
                s = std::to_string(std::uint64_t(d));
            }
        } catch (const std::logic_error&) { // not a number: the flag's conversion says so
        }
        return {};
    };
    return CLI::Validator(rewrite, "", "count notation");
}

Method method_from(const std::string& flag, const std::string& s)
{
    if (auto m = parse_method(s)) return *m;
    throw UsageError(flag + ": unknown method '" + s + "' (known: " + method_names() + ")");
}

namespace {
// The last enum flag's unknown value: CLI11 throws at the first failing
// validator, so the error being reported is the last one recorded. One
// string, not a list: a process that parses again and again (the flag
// fuzzer) would otherwise grow it, and scan it, without bound.
std::string& last_choice_error()
{
    static std::string error;
    return error;
}
} // namespace

std::string choice_error(const std::string& message)
{
    last_choice_error() = message;
    return message;
}

bool is_choice_error(const std::string& what)
{
    // CLI11 prefixes the flag's name: "--view: " + message.
    const std::string& m = last_choice_error();
    return !m.empty() && what.size() > m.size() + 2 && what.compare(what.size() - m.size(), m.size(), m) == 0 &&
           what.compare(what.size() - m.size() - 2, 2, ": ") == 0;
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
        register_devices(app), register_frames(app), register_check(app),         register_accuracy(app),
        register_disc(app),    register_seams(app),  register_bad_inputs(app),    register_bench(app),
        register_pack(app),    register_unpack(app), register_pack_accuracy(app), register_render(app),
        register_methods(app),
    };
    return a;
}

std::string parse_error_message(const App& a, const CLI::ParseError& e)
{
    // A missing flag or stray argument may be the consequence of a typo:
    // name the typo.
    const bool may_be_typo = dynamic_cast<const CLI::RequiredError*>(&e) || dynamic_cast<const CLI::ExtrasError*>(&e);
    if (std::string typo = may_be_typo ? unknown_argument(*a.app) : ""; !typo.empty()) return typo;
    if (dynamic_cast<const CLI::ValidationError*>(&e) && is_choice_error(e.what())) return e.what();
    return std::string(e.what()) + " (see 'onb --help')";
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
        error_line(parse_error_message(a, e).c_str());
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
    } catch (const onb::io::InputError& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::io::OutputError& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::gpu::Error& e) {
        error_line(e.what());
        return exit_device;
    } catch (const onb::study::CountTooLarge& e) {
        error_line(e.what());
        return exit_usage;
    } catch (const onb::study::ImplausibleFigures& e) {
        error_line(e.what());
        return exit_refused;
    } catch (const std::bad_alloc&) {
        error_line("out of memory");
        return exit_device;
    }
    return exit_usage;
}

} // namespace onb::cli
