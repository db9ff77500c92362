// bench_table.cpp — the table `onb bench` prints from its own JSON: the
// figures a reader wants without opening the file.
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "study/bench.hpp"
#include "onb/method.hpp"

namespace onb::study {

namespace {

using nlohmann::json;

// The number at `key` of `j`, or NaN where the section was skipped or failed.
double number(const json& j, const char* key)
{
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

std::string cell(double v, const char* format = "%.3g")
{
    if (v != v) return "-";
    char s[32];
    std::snprintf(s, sizeof s, format, v);
    return s;
}

std::string machine_line(const json& j)
{
    const json& m = j.value("machine", json::object());
    char s[256];
    std::snprintf(s, sizeof s, "%s (family %d, model %d), %s, %d CPUs", m.value("cpu_model", "?").c_str(),
                  m.value("cpu_family", 0), m.value("cpu_model_number", 0), m.value("isa", "?").c_str(),
                  m.value("cores", 0));
    return s;
}

} // namespace

void print_bench_table(std::ostream& out, const json& j)
{
    out << "onb bench on " << j.value("device", "?") << "; " << machine_line(j) << "; " << j.value("n", 0)
        << " normals, " << j.value("reps", 0) << " repetitions (medians, ns per frame)\n";
    const json& streaming = j.value("streaming", json::object());
    const json& alu = j.value("alu", json::object());
    const json& cpu = j.value("cpu", json::object());
    const double copy = number(streaming.value("copy", json::object()), "ns_per_frame");
    const char* compilers[] = {"g++ scalar", "g++ vec", "clang scalar", "clang vec"};
    char line[256];
    std::snprintf(line, sizeof line, "%-16s %10s %8s %9s %11s %8s %13s %10s\n", "method", "streaming", "x copy",
                  "ALU net", compilers[0], compilers[1], compilers[2], compilers[3]);
    out << line;
    std::snprintf(line, sizeof line, "%-16s %10s %8s\n", "copy kernel", cell(copy).c_str(), "1");
    out << line;
    for (Method m : all_methods) {
        const std::string key(name(m));
        const double s = number(streaming.value(key, json::object()), "ns_per_frame");
        std::string c[4];
        for (int k = 0; k < 4; ++k) {
            const json& one =
                cpu.value(compilers[k], json::object()).value("threads", json::object()).value("1", json::object());
            c[k] = cell(number(one.value(key, json::object()), "ns_per_frame"));
        }
        std::snprintf(line, sizeof line, "%-16s %10s %8s %9s %11s %8s %13s %10s\n", key.c_str(), cell(s).c_str(),
                      cell(s / copy, "%.2f").c_str(),
                      cell(number(alu.value(key, json::object()), "net_ns_per_frame")).c_str(), c[0].c_str(),
                      c[1].c_str(), c[2].c_str(), c[3].c_str());
        out << line;
    }
    out << "streaming: through storage buffers, x copy against the copy kernel (1 = memory-bound); ALU net: over the "
           "null kernel; CPU columns: one thread, '-' where not built or skipped\n";
}

} // namespace onb::study
