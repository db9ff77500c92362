// app.hpp — the `onb` command line without main(): the CLI11 app with every
// subcommand registered, and the mapping of a run's errors to one line and an
// exit code. Factored out of main.cpp so the flag fuzzer (tests/fuzz/) parses
// arbitrary argv exactly as `onb` does, without touching a device.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"

namespace onb::cli {

struct App {
    std::unique_ptr<CLI::App> app;
    // One per subcommand; each returns -1 unless its subcommand was parsed.
    std::vector<Action> actions;
};

// The app with its subcommands; parsing it runs nothing.
App build_app();

// Parses argv; returns -1 when parsed and an action should run, else the exit
// code (0 after --help or --version, exit_usage after a parse error, whose one
// line is printed to stderr).
int parse(App& app, int argc, const char* const* argv);

// The line parse() prints for a parse error (after "onb: "): the misspelt
// command or option first, where one caused the error.
std::string parse_error_message(const App& app, const CLI::ParseError& e);

// Runs the parsed subcommand, mapping its errors to one line on stderr and an
// exit code.
int run(App& app);

} // namespace onb::cli
