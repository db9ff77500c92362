// libFuzzer target: the `onb` flag parser. The input is argv, split at NUL
// bytes; the app is the one main() builds (src/cli/app.cpp, every subcommand), so
// parsing runs exactly as for a user, but no subcommand runs and no device is
// opened. A parse either succeeds or throws CLI::ParseError (help, version
// and errors alike), whose message is then made as onb makes it; anything
// else escaping is a crash the fuzzer reports.
//
// One app per process, parsed again for each input: building it (CLI11's
// objects for every flag of 12 subcommands) was 80-90% of an execution,
// 222-477 executions per second. CLI11's parse() clears the previous
// results first; that nothing else carries over is checked, not assumed:
// every `fresh_every`th input is also parsed by a freshly built app, and the
// two outcomes (error type and text, onb's error line, the unparsed
// arguments, every subcommand's and option's count and results) must be the
// same, else the target aborts and prints the inputs since the last check.
// What the reused app holds after a parse is cleared before the input ends,
// and the history lives in a buffer allocated once: libFuzzer runs a leak
// check (milliseconds) after every input that mallocs more than it frees.
// (The variables the flags write keep earlier inputs' values where a later
// input leaves a flag out; nothing here reads them, no subcommand runs.)
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <typeinfo>
#include <vector>

#include "cli/app.hpp"

namespace {

constexpr unsigned fresh_every = 64;

std::vector<std::string> split_args(const std::uint8_t* data, std::size_t size)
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
    return args;
}

// What a parse left in `app`, with its subcommands: counts and results.
void describe(const CLI::App& app, std::string& out)
{
    out += "[" + app.get_name() + " " + std::to_string(app.count()) + "]";
    for (const CLI::Option* o : app.get_options()) {
        out += " " + o->get_name() + "=" + std::to_string(o->count());
        for (const auto& r : o->results()) out += "\x1f" + r;
    }
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) describe(*sub, out);
}

// Parses `args` with `app` as onb does; returns the outcome, described in
// full when `full` (else only the error line, which is always made).
std::string parse(onb::cli::App& app, const std::vector<std::string>& args, bool full)
{
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::string outcome = "parsed";
    try {
        app.app->parse(int(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        // The typo search over what was left unparsed.
        const std::string line = onb::cli::parse_error_message(app, e);
        if (full) outcome = std::string(typeid(e).name()) + ": " + e.what() + "\nonb: " + line;
    }
    if (!full) return outcome;
    outcome += "\nremaining:";
    for (const auto& r : app.app->remaining(true)) outcome += "\x1f" + r;
    outcome += "\n";
    describe(*app.app, outcome);
    return outcome;
}

std::string printable(const std::vector<std::string>& args)
{
    std::string s;
    for (const auto& a : args) {
        s += " '";
        for (const unsigned char c : a) {
            char buf[8];
            std::snprintf(buf, sizeof buf, c < 0x20 || c >= 0x7f || c == '\'' ? "\\x%02x" : "%c", c);
            s += buf;
        }
        s += "'";
    }
    return s;
}

void print_history(const std::string& history)
{
    for (std::size_t at = 0; at + sizeof(std::size_t) <= history.size();) {
        std::size_t size;
        std::memcpy(&size, history.data() + at, sizeof size);
        at += sizeof size;
        const auto* data = reinterpret_cast<const std::uint8_t*>(history.data() + at);
        std::fprintf(stderr, "input:%s\n", printable(split_args(data, size)).c_str());
        at += size;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static onb::cli::App reused = onb::cli::build_app();
    // The reused app's inputs since the last check, as far as they fit: raw,
    // each after its size (formatted only if a check fails).
    static std::string history = [] {
        std::string h;
        h.reserve(std::size_t(1) << 20);
        return h;
    }();
    static unsigned count = 0;

    const auto args = split_args(data, size);
    const auto record = [&] {
        if (history.size() + sizeof size + size > history.capacity()) return;
        history.append(reinterpret_cast<const char*>(&size), sizeof size);
        history.append(reinterpret_cast<const char*>(data), size);
    };
    record();
    if (count++ % fresh_every != 0) {
        parse(reused, args, false);
    } else {
        const std::string got = parse(reused, args, true);
        auto fresh = onb::cli::build_app();
        const std::string want = parse(fresh, args, true);
        if (got != want) {
            std::fprintf(stderr,
                         "fuzz_cli: the reused app parsed differently from a fresh one\nreused: %s\nfresh: %s\n"
                         "the inputs since the check before (the last is this one):\n",
                         got.c_str(), want.c_str());
            print_history(history);
            std::abort();
        }
        history.clear(); // the next check's history starts with this input
        record();
    }
    reused.app->clear();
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
