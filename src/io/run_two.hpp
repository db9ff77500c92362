// run_two.hpp — two pieces of work at once, one on a second thread, with
// the worker's exception carried back to the caller (a std::thread whose
// function throws ends the process through std::terminate: a bad_alloc in a
// worker would skip the clean "out of memory" error).
#pragma once

#include <exception>
#include <thread>

namespace onb::io {

// Runs `second` on a new thread and `first` on this one, waits for both,
// then rethrows the first's exception if it threw, else the second's: the
// caller sees the error of the earlier half of its input, as if run in
// order. Throws std::system_error when no thread can be started.
template <class First, class Second>
void run_two(First&& first, Second&& second)
{
    std::exception_ptr second_error;
    std::thread worker([&second, &second_error] {
        try {
            second();
        } catch (...) {
            second_error = std::current_exception();
        }
    });
    std::exception_ptr first_error;
    try {
        first();
    } catch (...) {
        first_error = std::current_exception();
    }
    worker.join();
    if (first_error) std::rethrow_exception(first_error);
    if (second_error) std::rethrow_exception(second_error);
}

} // namespace onb::io
