// faulty_device.hpp — a decorator over the real device that injects faults:
// failed allocations and dispatches, smaller limits, a kernel with planted
// errors (tests/faulty_frames.comp) from a chosen dispatch on, and a bit
// flipped in what the host reads back. For test_faults.cpp and
// test_check.cpp.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu/device.hpp"

namespace onb::test {

// The real device (lavapipe, or ONB_TEST_DEVICE), validation on with
// ONB_TEST_VALIDATION=1; one per test binary.
inline gpu::Device& real_device()
{
    static std::unique_ptr<gpu::Device> d = [] {
        const char* sel = std::getenv("ONB_TEST_DEVICE");
        const char* val = std::getenv("ONB_TEST_VALIDATION");
        return gpu::Device::open(gpu::DeviceOptions{sel ? sel : "", val && *val == '1'});
    }();
    return *d;
}

// tests/faulty_frames.comp, compiled by the build (ONB_TEST_SPIRV names it).
inline std::vector<std::uint32_t> faulty_kernel_spirv()
{
    std::ifstream f(ONB_TEST_SPIRV, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.empty() || bytes.size() % 4) throw std::runtime_error(ONB_TEST_SPIRV ": missing or not SPIR-V");
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    return words;
}

inline gpu::Error oom(const std::string& what)
{
    gpu::Error e("injected: " + what);
    e.out_of_memory = true;
    return e;
}

// faulty_frames.comp's FAULT values.
enum Fault : std::uint32_t {
    no_fault = 0,
    skip = 1,         // element FAULT_INDEX not written
    past_end = 2,     // also writes one element past the last
    before_start = 3, // also writes the element before the first
    partial = 4,      // writes five of element FAULT_INDEX's six words
    bit_flip = 5,     // element FAULT_INDEX's b1.y one ulp off: written, finite, wrong
    zero_sign = 6,    // element FAULT_INDEX's zero components of b1 negated (+0 <-> -0)
};

class FaultyDevice final : public gpu::Device {
public:
    explicit FaultyDevice(gpu::Device& real) : real_(real), info_(real.info()) {}

    // Every make_buffer() of more bytes than this fails as out of memory.
    std::size_t oom_above = std::numeric_limits<std::size_t>::max();
    // The next this many make_buffer() / run() calls fail as out of memory.
    std::size_t oom_next_buffers = 0, oom_next_runs = 0;
    // make_buffer() fails with an error that is not out of memory.
    bool fail_buffers_hard = false;
    // With substitute_kernel, every kernel made is faulty_frames.comp with
    // this FAULT and FAULT_INDEX (counted within a buffer), for the run()
    // calls from number fault_from_run on (0: the first); earlier run()
    // calls get the real kernel.
    std::uint32_t fault = no_fault, fault_index = 0;
    bool substitute_kernel = false;
    std::size_t fault_from_run = 0;
    // After every read() of the buffer made by make_buffer() call number
    // flip_buffer (counted from 0), bit flip_bit of word flip_word of what was
    // read is flipped (when that word was read).
    std::size_t flip_buffer = std::numeric_limits<std::size_t>::max(), flip_word = 0;
    unsigned flip_bit = 0;
    // Faults injected so far (each failed call counts one).
    std::size_t injected = 0;
    // The largest buffer made; buffers made and run() calls so far.
    std::size_t largest_buffer = 0, buffers_made = 0, runs = 0;
    // Limits reported instead of the real device's.
    gpu::DeviceInfo& limits() { return info_; }

    const gpu::DeviceInfo& info() const override { return info_; }
    std::unique_ptr<gpu::Buffer> make_buffer(std::size_t bytes) override
    {
        if (fail_buffers_hard) {
            ++injected;
            throw gpu::Error("injected: device lost");
        }
        if (oom_next_buffers) {
            --oom_next_buffers, ++injected;
            throw oom("transient allocation failure");
        }
        if (bytes > oom_above) {
            ++injected;
            throw oom("allocation of " + std::to_string(bytes) + " bytes");
        }
        largest_buffer = std::max(largest_buffer, bytes);
        auto real = real_.make_buffer(bytes);
        if (buffers_made++ != flip_buffer) return real;
        return std::make_unique<FlippingBuffer>(std::move(real), *this);
    }
    std::unique_ptr<gpu::Kernel> make_kernel(std::span<const std::uint32_t> spirv, std::uint32_t buffer_count,
                                             std::uint32_t push_bytes,
                                             std::span<const gpu::SpecConstant> constants) override
    {
        auto k = real_.make_kernel(spirv, buffer_count, push_bytes, constants);
        if (substitute_kernel) {
            static const std::vector<std::uint32_t> faulty = faulty_kernel_spirv();
            std::vector<gpu::SpecConstant> c(constants.begin(), constants.end());
            c.push_back({2, fault});
            c.push_back({3, fault_index});
            faulty_[k.get()] = real_.make_kernel(faulty, buffer_count, push_bytes, c);
        }
        return k;
    }
    std::vector<double> run(std::span<const gpu::Dispatch> dispatches, bool timed) override
    {
        if (oom_next_runs) {
            --oom_next_runs, ++injected;
            throw oom("dispatch out of memory");
        }
        // The real device takes only its own kernels and buffers: unwrap the
        // flipping buffers, and put in the faulty kernels once it is time.
        const bool swap_kernels = runs++ >= fault_from_run;
        std::vector<gpu::Dispatch> real(dispatches.begin(), dispatches.end());
        for (auto& d : real) {
            if (auto it = faulty_.find(d.kernel); swap_kernels && it != faulty_.end()) d.kernel = it->second.get();
            for (auto*& b : d.buffers)
                if (auto it = flipping_.find(b); it != flipping_.end()) b = it->second;
        }
        return real_.run(real, timed);
    }
    std::uint64_t validation_messages() const override { return real_.validation_messages(); }

private:
    class FlippingBuffer final : public gpu::Buffer {
    public:
        FlippingBuffer(std::unique_ptr<gpu::Buffer> real, FaultyDevice& dev) : real_(std::move(real)), dev_(dev)
        {
            dev_.flipping_[this] = real_.get();
        }
        ~FlippingBuffer() override { dev_.flipping_.erase(this); }
        std::size_t size() const override { return real_->size(); }
        void write(const void* src, std::size_t bytes, std::size_t offset) override
        {
            real_->write(src, bytes, offset);
        }
        std::uint64_t device_address() const override { return real_->device_address(); }
        void read(void* dst, std::size_t bytes, std::size_t offset) override
        {
            real_->read(dst, bytes, offset);
            const std::size_t at = dev_.flip_word * 4;
            if (at >= offset && at + 4 <= offset + bytes) {
                std::uint32_t w;
                auto* p = static_cast<unsigned char*>(dst) + (at - offset);
                std::memcpy(&w, p, 4);
                w ^= 1u << dev_.flip_bit;
                std::memcpy(p, &w, 4);
            }
        }

    private:
        std::unique_ptr<gpu::Buffer> real_;
        FaultyDevice& dev_;
    };

    gpu::Device& real_;
    gpu::DeviceInfo info_;
    // Real kernel -> its faulty substitute; flipping buffer -> the real one.
    std::map<const gpu::Kernel*, std::unique_ptr<gpu::Kernel>> faulty_;
    std::map<gpu::Buffer*, gpu::Buffer*> flipping_;
};

} // namespace onb::test
