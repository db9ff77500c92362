// commands.hpp — how each subcommand joins the command line. A subcommand
// lives in its own cmd_*.cpp, registers its flags here and runs after
// parsing; main.cpp maps the errors to exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "onb/method.hpp"

namespace onb::cli {

// Exit codes: 0 fine, 1 the device disagreed with the reference (a check
// failed), 2 a user error (flag, file), 3 the device or driver failed,
// 4 the bench refused its figures as physically impossible, 130 interrupted.
inline constexpr int exit_mismatch = 1;
inline constexpr int exit_usage = 2;
inline constexpr int exit_device = 3;
inline constexpr int exit_refused = 4;
inline constexpr int exit_interrupted = 130;

// A user error not caught by CLI11 (an unknown method, an unwritable path).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What a registered subcommand runs once the flags are parsed.
using Action = std::function<int()>;

// Adds `--device` to a subcommand.
void add_device_option(CLI::App* sub, std::string& selector);
// A transform for every count flag: "1e5", "2.5e3" and "2^20" become the
// whole number they write (as `accuracy --samples` takes them); anything else
// is left to the flag's own conversion and range check.
CLI::Validator count_notation();
// Parses a method name or throws UsageError naming the flag.
Method method_from(const std::string& flag, const std::string& s);
// "branchless, revised, ...": every name of onb::method_table, in id order.
std::string method_names();

// A parse error already of the form "--flag: what (the choices)", which
// needs no "see --help" hint: an enum flag's unknown value (add_choice).
bool is_choice_error(const std::string& what);
std::string choice_error(const std::string& message); // records and returns it

// Adds `flag`, whose value is one of `choices` (the names, each with the
// value it sets): CLI11 checks it with IsMember and maps it with
// CheckedTransformer while parsing, so a bad value fails before any work,
// with the one line "FLAG: " + unknown(typed). The help shows the flag as
// TEXT and the current value's name as its default (unless show_default is
// false: a flag whose absence means something else).
template <class T>
CLI::Option* add_choice(CLI::App* sub, const std::string& flag, T& value,
                        const std::vector<std::pair<std::string, T>>& choices,
                        std::function<std::string(const std::string&)> unknown, const std::string& help,
                        bool show_default = true)
{
    std::vector<std::string> names;
    std::string current;
    for (const auto& [n, v] : choices) {
        names.push_back(n);
        if (v == value) current = n;
    }
    const CLI::Validator member = CLI::IsMember(names); // as Validators: IsMember's copy is ambiguous
    const CLI::Validator to_value = CLI::CheckedTransformer(choices);
    auto check = [member, to_value, unknown](std::string& s) -> std::string {
        std::string probe = s; // IsMember may rewrite its argument
        if (!member(probe).empty()) return choice_error(unknown(s));
        return to_value(s); // the name becomes its value, which CLI11 then converts
    };
    CLI::Option* o = sub->add_option(flag, value, help)->type_name("TEXT")->transform(CLI::Validator(check, ""));
    if (show_default) o->default_str(current);
    return o;
}

// Registrations (one per cmd_*.cpp).
// cmd_frames.cpp
Action register_devices(CLI::App& app);
Action register_frames(CLI::App& app);
Action register_check(CLI::App& app);
// cmd_stability.cpp
Action register_disc(CLI::App& app);
Action register_seams(CLI::App& app);
Action register_bad_inputs(CLI::App& app);
// cmd_accuracy.cpp, cmd_bench.cpp
Action register_accuracy(CLI::App& app);
Action register_bench(CLI::App& app);
// cmd_pack.cpp
Action register_pack(CLI::App& app);
Action register_unpack(CLI::App& app);
Action register_pack_accuracy(CLI::App& app);
// cmd_render.cpp
Action register_render(CLI::App& app);
// cmd_methods.cpp
Action register_methods(CLI::App& app);

} // namespace onb::cli
