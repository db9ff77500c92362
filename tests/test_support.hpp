// test_support.hpp — what the device tests share: one device for the whole
// test binary (lavapipe, or ONB_TEST_DEVICE), with the validation layer on
// when ONB_TEST_VALIDATION=1, and gtest names for methods and generators.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "gpu/device.hpp"
#include "gpu/graphics.hpp"

namespace onb::test {

inline gpu::Device& device()
{
    static std::unique_ptr<gpu::Device> d = [] {
        const char* sel = std::getenv("ONB_TEST_DEVICE");
        const char* val = std::getenv("ONB_TEST_VALIDATION");
        return gpu::Device::open(gpu::DeviceOptions{sel ? sel : "", val && *val == '1', {}, gpu::Offscreen::needs});
    }();
    return *d;
}

// A gtest parameter name from a method's or generator's name:
// "hughes-moller" -> "hughes_moller" (gtest names take no '-').
struct NameParam {
    template <class ParamInfo>
    std::string operator()(const ParamInfo& info) const
    {
        std::string s(name(info.param));
        for (char& c : s)
            if (c == '-') c = '_';
        return s;
    }
};

} // namespace onb::test
