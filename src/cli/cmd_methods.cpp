// cmd_methods.cpp — `onb methods`: onb::method_table as text, as JSON (which
// the charts read for labels, colours and order) and as the Markdown table of
// docs/api.md (which the methods_doc test keeps in step). Needs no device.
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "io/output.hpp"
#include "study/seams.hpp"

namespace onb::cli {
namespace {

nlohmann::ordered_json methods_json()
{
    auto rows = nlohmann::ordered_json::array();
    for (const MethodInfo& i : method_table)
        rows.push_back({{"id", int(i.method)},
                        {"name", i.name},
                        {"label", i.label},
                        {"colour", i.colour},
                        {"marker", i.marker},
                        {"paper_row", i.paper_row},
                        {"singularity", study::describe(i.singularity)},
                        {"tolerance_count", i.tolerance_count},
                        {"tolerance_where", i.tolerance_where}});
    return {{"methods", rows}};
}

// A table cell: "|x| = |z|" would end the cell at its first bar.
std::string cell(std::string_view s)
{
    std::string r;
    for (char c : s) r += c == '|' ? std::string("\\|") : std::string(1, c);
    return r;
}

std::string methods_markdown()
{
    std::ostringstream o;
    o << "| id | `--method` | label | singular point or seam | tolerance count: where |\n|---:|---|---|---|---|\n";
    for (const MethodInfo& i : method_table) {
        char count[32];
        std::snprintf(count, sizeof count, "%.4g", i.tolerance_count);
        o << "| " << int(i.method) << " | `" << i.name << "` | " << cell(i.label) << " | "
          << cell(study::describe(i.singularity)) << " | " << count << ": " << cell(i.tolerance_where) << " |\n";
    }
    return o.str();
}

} // namespace

std::string method_names()
{
    std::string known;
    for (const MethodInfo& i : method_table) known += (known.empty() ? "" : ", ") + std::string(i.name);
    return known;
}

Action register_methods(CLI::App& app)
{
    auto* sub = app.add_subcommand("methods", "the methods' records (onb::method_table): names, ids, labels, "
                                              "singular sets, tolerance counts");
    struct Flags {
        std::string json;
        bool markdown = false;
    };
    auto f = std::make_shared<Flags>();
    sub->add_option("--json", f->json, "write the records as JSON (what the charts read)");
    sub->add_flag("--markdown", f->markdown, "print the Markdown table of docs/api.md instead of the text");
    return [sub, f] {
        if (!*sub) return -1;
        if (!f->json.empty()) {
            io::AtomicOutput out(f->json);
            out.stream() << methods_json().dump(2) << "\n";
            out.commit();
        }
        if (f->markdown) {
            std::fputs(methods_markdown().c_str(), stdout);
            return 0;
        }
        for (const MethodInfo& i : method_table)
            std::printf("%d  %-16s %s; %s\n", int(i.method), std::string(i.name).c_str(), std::string(i.label).c_str(),
                        study::describe(i.singularity).c_str());
        return 0;
    };
}

} // namespace onb::cli
