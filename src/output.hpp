// output.hpp — output files that appear whole or not at all.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "commands.hpp"

namespace onb::cli {

// Writes to `path` through a temporary file beside it, renamed over `path`
// when complete, so a failure leaves no partial output.
class AtomicOutput {
public:
    explicit AtomicOutput(std::string path) : path_(std::move(path)), tmp_(path_ + ".onb-partial")
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path_, ec))
            throw UsageError(path_ + ": is a directory, cannot write output there");
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
        if (!out_) throw UsageError(path_ + ": cannot write output (" + std::strerror(errno) + ")");
    }
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    ~AtomicOutput()
    {
        if (!committed_) {
            out_.close();
            std::remove(tmp_.c_str());
        }
    }
    std::ostream& stream() { return out_; }
    void commit()
    {
        out_.close();
        if (!out_ || std::rename(tmp_.c_str(), path_.c_str()) != 0)
            throw UsageError(path_ + ": cannot write output (" + std::strerror(errno) + ")");
        committed_ = true;
    }

private:
    std::string path_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
};

} // namespace onb::cli
