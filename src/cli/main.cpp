// main.cpp — the `onb` command line: builds the app (app.cpp registers the
// subcommands of cmd_*.cpp), parses, runs the chosen one; app.cpp maps its
// errors to one line and an exit code.
#include "cli/app.hpp"

int main(int argc, char** argv)
{
    auto app = onb::cli::build_app();
    if (const int rc = onb::cli::parse(app, argc, argv); rc >= 0) return rc;
    return onb::cli::run(app);
}
