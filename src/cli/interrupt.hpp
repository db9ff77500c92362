// interrupt.hpp — a signal as a request to stop, for a command that must
// clean up more than a temporary file: onb accuracy stops between batches,
// onb render removes the images it wrote. A signal the process was started
// with ignored (a background job of a script, nohup) stays ignored.
#pragma once

#include <atomic>
#include <csignal>
#include <initializer_list>
#include <vector>

#include "io/output.hpp"

namespace onb::cli {

namespace detail {
inline std::atomic<bool> stop_requested{false};
inline std::atomic<int> stop_signal{0};

extern "C" inline void record_stop(int sig)
{
    stop_signal.store(sig);
    stop_requested.store(true);
}
} // namespace detail

// While alive, the given signals set flag() instead of ending the process;
// the handlers before it come back when it ends.
class StopRequest {
public:
    explicit StopRequest(std::initializer_list<int> signals)
    {
        // First the output cleanup handlers, so that a later AtomicOutput
        // does not replace these.
        io::install_output_cleanup_handlers();
        for (int sig : signals) {
            void (*previous)(int) = std::signal(sig, detail::record_stop);
            if (previous == SIG_IGN) std::signal(sig, SIG_IGN);
            saved_.push_back({sig, previous});
        }
    }
    StopRequest(const StopRequest&) = delete;
    StopRequest& operator=(const StopRequest&) = delete;
    ~StopRequest()
    {
        for (const auto& s : saved_) std::signal(s.sig, s.previous);
    }

    const std::atomic<bool>* flag() const { return &detail::stop_requested; }
    bool requested() const { return detail::stop_requested.load(); }
    // 128 + the signal, as a shell reports a process the signal ended.
    int exit_code() const { return 128 + detail::stop_signal.load(); }

private:
    struct Saved {
        int sig;
        void (*previous)(int);
    };
    std::vector<Saved> saved_;
};

} // namespace onb::cli
