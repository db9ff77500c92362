// output.hpp — output files that appear whole or not at all.
#pragma once

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace onb::io {

// An output that cannot be written (a directory, no permission, a full disk):
// the message names the file.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {
// Temporary files not yet renamed into place. A signal that ends the process
// (Ctrl-C in a command without its own handler, kill, a closed terminal)
// runs no destructors, so its handler removes them, then dies of the signal.
inline constexpr int max_pending = 8;
inline char pending_path[max_pending][4096];
inline volatile std::sig_atomic_t pending_used[max_pending];

inline void remove_pending_and_die(int sig)
{
    for (int i = 0; i < max_pending; ++i)
        if (pending_used[i]) ::unlink(pending_path[i]); // async-signal-safe
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

// Installed once, and not over a signal the caller chose to ignore (nohup).
inline void install_cleanup_handlers()
{
    static const bool installed = [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP})
            if (std::signal(sig, remove_pending_and_die) == SIG_IGN) std::signal(sig, SIG_IGN);
        return true;
    }();
    (void)installed;
}

// The slot now holding `path`, or -1 when all are taken or it is too long
// (then only the destructor cleans up).
inline int register_pending(const std::string& path)
{
    install_cleanup_handlers();
    if (path.size() >= sizeof pending_path[0]) return -1;
    for (int i = 0; i < max_pending; ++i)
        if (!pending_used[i]) {
            std::memcpy(pending_path[i], path.c_str(), path.size() + 1);
            pending_used[i] = 1;
            return i;
        }
    return -1;
}

inline void release_pending(int slot)
{
    if (slot >= 0) pending_used[slot] = 0;
}
} // namespace detail

// Installs the signal handlers (SIGINT, SIGTERM, SIGHUP) that remove
// AtomicOutput's temporary files when a signal ends the process. Each
// AtomicOutput installs them itself; a command that sets its own SIGINT
// handler calls this first, so that a later AtomicOutput does not replace it.
inline void install_output_cleanup_handlers()
{
    detail::install_cleanup_handlers();
}

// Writes to `path` through a temporary file beside it, renamed over `path`
// when complete, so a failure leaves no partial output.
class AtomicOutput {
public:
    explicit AtomicOutput(std::string path) : path_(std::move(path)), tmp_(path_ + ".onb-partial")
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path_, ec))
            throw OutputError(path_ + ": is a directory, cannot write output there");
        // The rename in commit() would replace a file the user may not write,
        // as `cp` would not: refuse it, with the reason writing it would give.
        if (::access(path_.c_str(), F_OK) == 0 && ::access(path_.c_str(), W_OK) != 0) fail(errno);
        slot_ = detail::register_pending(tmp_);
        errno = 0;
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
        if (!out_) {
            const int err = errno; // before anything else can change it
            detail::release_pending(slot_);
            fail(err);
        }
    }
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    ~AtomicOutput()
    {
        if (!committed_) {
            out_.close();
            std::remove(tmp_.c_str());
        }
        detail::release_pending(slot_);
    }
    std::ostream& stream() { return out_; }
    void commit()
    {
        // A stream keeps no errno of a write that failed earlier, and errno
        // now could be anyone's: such a failure is said as such.
        const bool written = bool(out_);
        errno = 0;
        out_.close();
        if (!written) fail(0, "a write to " + tmp_ + " failed");
        if (!out_) fail(errno, "closing " + tmp_ + " failed");
        if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail(errno);
        committed_ = true;
    }

private:
    [[noreturn]] void fail(int err, const std::string& what = "") const
    {
        std::string why = what;
        if (err != 0) why += (why.empty() ? "" : ": ") + std::string(std::strerror(err));
        throw OutputError(path_ + ": cannot write output (" + (why.empty() ? "reason unknown" : why) + ")");
    }

    std::string path_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
    int slot_ = -1;
};

// A file named on the command line, with the flag that named it.
struct NamedPath {
    std::string flag, path;
};

namespace detail {
inline bool same_file(const std::string& a, const std::string& b)
{
    struct stat sa {
    }, sb{};
    if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    // Not both there yet (two new outputs): the same path once normalised.
    std::error_code ea, eb;
    const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ea), ea);
    const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, eb), eb);
    return !ea && !eb && ca == cb;
}
} // namespace detail

// Throws OutputError, before anything is opened for writing, when an output
// is an input (by device and inode: a hard link, a symlink or "./x" is caught
// too), when its temporary file would be, or when two outputs are one file.
// Empty paths (flags not given) are skipped.
inline void refuse_overwrite(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs)
{
    for (std::size_t o = 0; o < outputs.size(); ++o) {
        const NamedPath& out = outputs[o];
        if (out.path.empty()) continue;
        for (const NamedPath& in : inputs)
            if (!in.path.empty() &&
                (detail::same_file(out.path, in.path) || detail::same_file(out.path + ".onb-partial", in.path)))
                throw OutputError(out.flag + " " + out.path + ": same file as " + in.flag + " " + in.path +
                                  " (refusing to overwrite an input)");
        for (std::size_t p = 0; p < o; ++p)
            if (!outputs[p].path.empty() && detail::same_file(out.path, outputs[p].path))
                throw OutputError(out.flag + " " + out.path + ": same file as " + outputs[p].flag + " " +
                                  outputs[p].path + " (refusing to write one file twice)");
    }
}

} // namespace onb::io
