// bench_machine.cpp — what goes with `onb bench`'s figures so a reader can
// tell a slow machine from a broken measurement (the CPU, its vector ISA,
// cores, Mesa/LLVM, lavapipe's vector width and thread count), and the guard
// that refuses physically impossible figures before they are printed.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "onb/method.hpp"
#include "study/bench_common.hpp"

namespace onb::study {

namespace {

// The first value of `key` in /proc/cpuinfo ("" where there is none). The
// whole key must match: "model" is not "model name".
std::string cpuinfo_field(const std::string& text, const std::string& key)
{
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const auto colon = line.find(':');
        if (colon == std::string::npos || line.compare(0, key.size(), key) != 0) continue;
        if (line.find_first_not_of(" \t", key.size()) != colon) continue;
        const auto v = line.find_first_not_of(" \t", colon + 1);
        return v == std::string::npos ? "" : line.substr(v);
    }
    return "";
}

// The widest vector ISA the flags name, as people say it.
std::string isa_of(const std::set<std::string>& flags)
{
    if (flags.count("avx512f")) return "AVX-512";
    if (flags.count("avx2")) return "AVX2";
    if (flags.count("avx")) return "AVX";
    if (flags.count("sse4_2")) return "SSE4.2";
    if (flags.count("sse2")) return "SSE2";
    if (flags.count("asimd")) return "NEON";
    return "unknown";
}

std::string env_or(const char* name, const char* fallback)
{
    const char* v = std::getenv(name);
    return v && *v ? v : fallback;
}

// "AMD EPYC" (family 26, model 2) + AVX-512 + 2 CPUs -> "amd-epyc-f26m2-avx-512-2cpu":
// `generation` goes in where the name has no number, as VMs often say only "AMD EPYC"
// or "Intel(R) Xeon(R) Processor" for every generation. ("AMD EPYC 7B13" + AVX2 + 2 ->
// "amd-epyc-7b13-avx2-2cpu".) Folders made before the family was recorded keep their names.
std::string slug(const std::string& model, const std::string& generation, const std::string& isa, unsigned cores)
{
    const bool numbered =
        std::any_of(model.begin(), model.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    std::string s, raw = std::regex_replace(model, std::regex(R"(\((R|TM|tm)\)|CPU|@.*)"), " ") + " " +
                         (numbered ? "" : generation + " ") + isa;
    for (char c : raw) {
        const bool word = std::isalnum(static_cast<unsigned char>(c)) != 0;
        if (word)
            s += char(std::tolower(static_cast<unsigned char>(c)));
        else if (!s.empty() && s.back() != '-')
            s += '-';
    }
    while (!s.empty() && s.back() == '-') s.pop_back();
    return s + "-" + std::to_string(cores) + "cpu";
}

} // namespace

// The 1-minute load average (/proc/loadavg; -1 where there is none): other
// work on the machine inflates every timing, and the reader should know.
double load_average()
{
    std::ifstream f("/proc/loadavg");
    double one = -1;
    f >> one;
    return one;
}

json machine_json(const gpu::DeviceInfo& info)
{
    std::ifstream f("/proc/cpuinfo");
    std::stringstream text;
    text << f.rdbuf();
    std::set<std::string> flags;
    std::istringstream fl(cpuinfo_field(text.str(), "flags") + " " + cpuinfo_field(text.str(), "Features"));
    for (std::string w; fl >> w;) flags.insert(w);
    json m;
    m["cpu_model"] = cpuinfo_field(text.str(), "model name");
    // Family and model numbers tell generations apart where the name does not.
    const std::string family = cpuinfo_field(text.str(), "cpu family"), number = cpuinfo_field(text.str(), "model");
    m["cpu_vendor"] = cpuinfo_field(text.str(), "vendor_id");
    if (!family.empty()) m["cpu_family"] = std::atoi(family.c_str());
    if (!number.empty()) m["cpu_model_number"] = std::atoi(number.c_str());
    m["isa"] = isa_of(flags);
    json present = json::array();
    for (const char* x : {"sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl"})
        if (flags.count(x)) present.push_back(x);
    m["isa_flags"] = present;
    m["cores"] = std::thread::hardware_concurrency(); // logical CPUs
    if (const std::string mhz = cpuinfo_field(text.str(), "cpu MHz"); !mhz.empty())
        m["cpu_mhz"] = std::atof(mhz.c_str());
    std::smatch g;
    if (std::regex_search(info.driver, g, std::regex(R"(Mesa ([0-9][0-9.]*))"))) m["mesa"] = g[1].str();
    if (std::regex_search(info.driver, g, std::regex(R"(LLVM ([0-9][0-9.]*))"))) m["llvm"] = g[1].str();
    if (std::regex_search(info.name, g, std::regex(R"(([0-9]+) bits\))")))
        m["lavapipe_vector_bits"] = std::stoi(g[1].str());
    m["load_average_at_start"] = load_average();
    m["lp_num_threads"] = env_or("LP_NUM_THREADS", "default (one per core)");
    m["lp_native_vector_width"] = env_or("LP_NATIVE_VECTOR_WIDTH", "default");
    m["gallium_override_cpu_caps"] = env_or("GALLIUM_OVERRIDE_CPU_CAPS", "none");
    const std::string generation = family.empty() ? "" : "f" + family + "m" + number;
    m["slug"] =
        slug(m["cpu_model"].get<std::string>(), generation, m["isa"].get<std::string>(), m["cores"].get<unsigned>());
    return m;
}

namespace {

// f32 lanes per vector register of an ISA; 16 where unknown (the widest, so
// the floor below stays a floor).
double lanes_of(const std::string& isa)
{
    if (isa == "AVX2" || isa == "AVX") return 8;
    if (isa == "SSE4.2" || isa == "SSE2" || isa == "NEON") return 4;
    return 16;
}

std::string fmt(double v)
{
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
}

} // namespace

double alu_floor_ns(const json& j)
{
    const json& m = j.at("machine");
    const double ops = j.at("alu").at("null_flops_per_frame").get<double>();
    const double cores = std::max(1.0, m.value("cores", 1.0));
    // Peak: every core retiring 4 vector float operations a cycle (two FMA
    // and two add pipes, more than any x86 core has for mul + add pairs) at
    // 5 GHz (no server CPU clocks higher).
    return ops / (cores * lanes_of(m.value("isa", "")) * 4.0 * 5.0);
}

namespace {

// The ALU section's figures: the null kernel above the CPU's peak, every
// net's block medians positive.
void implausible_alu(const json& j, std::vector<std::string>& why)
{
    const double floor = alu_floor_ns(j);
    const json& alu = j.at("alu");
    const double null_ns = alu.at("null").at("ns_per_frame").get<double>();
    const std::string clock = alu.value("clock", json::object()).value("used", "?");
    if (!(null_ns >= floor))
        why.push_back("alu.null.ns_per_frame = " + fmt(null_ns) + " ns is below what the CPU can do at its peak (" +
                      fmt(floor) + " ns for the null kernel's float operations per frame, clock: " + clock +
                      "): the timing missed the work");
    for (Method m : all_methods) {
        const std::string method(name(m));
        const json& row = alu.at(method);
        const auto blocks = row.at("net_by_block").get<std::vector<double>>();
        if (std::any_of(blocks.begin(), blocks.end(), [](double b) { return !(b > 0); })) {
            std::string list;
            for (double b : blocks) list += (list.empty() ? "" : ", ") + fmt(b);
            why.push_back("alu." + method + ": the net's block medians (" + list +
                          " ns/frame) are not all positive: a method cannot cost less than the null kernel");
        }
    }
}

} // namespace

std::vector<std::string> implausible(const json& j)
{
    std::vector<std::string> why;
    const bool alu_ran = !j.at("alu").contains("skipped");
    if (alu_ran) implausible_alu(j, why);
    const std::size_t alu_count = why.size();
    const auto over = [&](const json& cov, const std::string& where) {
        if (cov.is_object() && cov.contains("max") && cov["max"].get<double>() > 1.05)
            why.push_back(where + ".max = " + fmt(cov["max"].get<double>()) +
                          ": the timestamps claim more time than the host's clock saw");
    };
    over(j.value("timestamp_coverage", json()), "timestamp_coverage");
    for (const auto& [k, v] : j.at("streaming").items())
        if (v.is_object() && v.contains("ns_per_frame") && !(v["ns_per_frame"].get<double>() > 0))
            why.push_back("streaming." + k + ".ns_per_frame = " + fmt(v["ns_per_frame"].get<double>()) + " ns");
    if (alu_count > 0)
        why[alu_count - 1] +=
            " (on a quieter machine they may resolve; where a device's methods cost less than its noise, "
            "as on SwiftShader, --no-alu skips the section: docs/drivers.md)";
    return why;
}

void refuse_implausible(const json& j)
{
    const auto why = implausible(j);
    if (why.empty()) return;
    std::string all = "onb bench: physically impossible figures, not reported: " + why[0];
    for (std::size_t i = 1; i < why.size(); ++i) all += "; " + why[i];
    throw ImplausibleFigures(all);
}

} // namespace onb::study
