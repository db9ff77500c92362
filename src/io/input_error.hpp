// input_error.hpp — the error of a malformed input file (text, .npy): one
// line naming the file (and line), which `onb` prints with exit code 2.
#pragma once

#include <stdexcept>

namespace onb::io {

// A malformed input: the message names the file and line.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace onb::io
