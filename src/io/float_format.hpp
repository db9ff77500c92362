// float_format.hpp — "%.9g" of floats, printf's bytes written without printf:
// the text files `onb frames` and `onb unpack` write (io/text.hpp reads them).
#pragma once

#include <cstddef>
#include <string>

namespace onb::io {

// "%.9g" of v (printf's bytes, without printf: exact integer rounding for
// 2^-33 <= |v| < 2^24, snprintf elsewhere); writes at most 16 bytes, returns
// the end. Round-trips float32 exactly.
char* format_float(char* out, float v);

// "%.9g" of each component, space separated: round-trips float32 exactly.
std::string format_floats(const float* values, std::size_t count);

// Appends `rows` lines of `width` floats each (format_float, space
// separated), formatted on two threads when there are many.
void format_rows(const float* values, std::size_t rows, std::size_t width, std::string& out);

} // namespace onb::io
