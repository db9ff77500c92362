#include "gpu/tangent_runner.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "gpu/frames_kernel.hpp"
#include "gpu/spirv.hpp"

namespace onb::gpu {

TangentRunner::TangentRunner(Device& device, std::uint32_t local_size, std::size_t max_chunk)
    : device_(device), local_size_(local_size), max_chunk_(std::max<std::size_t>(max_chunk, 1))
{
}

const Kernel& TangentRunner::kernel(Kind kind, Method reference, int layout_bits)
{
    auto& k = kernels_[{kind, reference, layout_bits}];
    if (!k) {
        const SpecConstant constants[] = {
            {0, local_size_}, {1, std::uint32_t(reference)}, {2, std::uint32_t(layout_bits)}};
        switch (kind) {
        case Kind::pack: k = device_.make_kernel(spirv::onb_pack_comp, 2, 3 * 4, constants); break;
        case Kind::unpack: k = device_.make_kernel(spirv::onb_unpack_comp, 2, 3 * 4, constants); break;
        case Kind::unpack_all:
            k = device_.make_kernel(spirv::onb_unpack_all_comp, 1, 4 * 4, std::span(constants, 2));
            break;
        }
    }
    return *k;
}

std::vector<std::uint32_t> TangentRunner::run(Kind kind, Method reference, int layout_bits, const void* in,
                                              std::size_t in_bytes, std::size_t count, std::size_t out_words,
                                              bool check_unwritten)
{
    const std::size_t total = out_words * count + 2 * guard_words;
    auto input = device_.make_buffer(std::max<std::size_t>(in_bytes, 4));
    auto output = device_.make_buffer(total * 4);
    input->write(in, in_bytes);
    std::vector<std::uint32_t> host(total, poison_word);
    output->write(host.data(), total * 4);
    const auto dispatches =
        split_dispatches(kernel(kind, reference, layout_bits), {input.get(), output.get()}, count, local_size_,
                         device_.info().max_group_count_x, {std::uint32_t(count), std::uint32_t(guard_words)});
    device_.run(dispatches);
    output->read(host.data(), total * 4);
    for (std::size_t w = 0; w < guard_words; ++w)
        if (host[w] != poison_word || host[total - 1 - w] != poison_word)
            throw Error("device wrote outside its output range on '" + device_.info().name + "'");
    // A packed word may equal the poison pattern, so only float outputs
    // (never that signalling NaN) are checked for unwritten elements.
    if (check_unwritten)
        for (std::size_t w = guard_words; w < total - guard_words; ++w)
            if (host[w] == poison_word)
                throw Error("device left output element " + std::to_string((w - guard_words) / out_words) +
                            " unwritten on '" + device_.info().name + "'");
    return std::vector<std::uint32_t>(host.begin() + guard_words, host.end() - guard_words);
}

std::vector<std::uint64_t> TangentRunner::pack(Method reference, int layout_bits, std::span<const TangentFrame> frames)
{
    static_assert(sizeof(TangentFrame) == 7 * sizeof(float));
    const std::size_t per = layout_bits == 64 ? 2 : 1;
    std::vector<std::uint64_t> out;
    out.reserve(frames.size());
    for (std::size_t done = 0; done < frames.size();) {
        const std::size_t count = std::min(max_chunk_, frames.size() - done);
        const auto words = run(Kind::pack, reference, layout_bits, frames.data() + done, count * sizeof(TangentFrame),
                               count, per, false);
        for (std::size_t i = 0; i < count; ++i)
            out.push_back(per == 2 ? words[2 * i] | std::uint64_t(words[2 * i + 1]) << 32 : words[i]);
        done += count;
    }
    return out;
}

std::vector<TangentFrame> TangentRunner::unpack(Method reference, int layout_bits, std::span<const std::uint64_t> words)
{
    const std::size_t per = layout_bits == 64 ? 2 : 1;
    std::vector<TangentFrame> out(words.size());
    std::vector<std::uint32_t> in;
    for (std::size_t done = 0; done < words.size();) {
        const std::size_t count = std::min(max_chunk_, words.size() - done);
        in.clear();
        for (std::size_t i = 0; i < count; ++i) {
            in.push_back(std::uint32_t(words[done + i]));
            if (per == 2) in.push_back(std::uint32_t(words[done + i] >> 32));
        }
        const auto floats = run(Kind::unpack, reference, layout_bits, in.data(), in.size() * 4, count, 7, true);
        std::memcpy(out.data() + done, floats.data(), count * sizeof(TangentFrame));
        done += count;
    }
    return out;
}

UnpackAllResult TangentRunner::unpack_all(Method reference, std::uint32_t base, std::uint32_t stride,
                                          std::uint64_t count)
{
    UnpackAllResult r;
    auto result = device_.make_buffer(3 * 4);
    const Kernel& k = kernel(Kind::unpack_all, reference, 32);
    // At most 2^28 words a submission, so the 32-bit counters cannot
    // overflow and each submission stays short.
    const std::uint64_t step = std::uint64_t(1) << 28;
    for (std::uint64_t done = 0; done < count; done += step) {
        std::uint32_t got[3] = {0, 0, 0};
        result->write(got, sizeof got);
        const std::uint32_t n = std::uint32_t(std::min(step, count - done));
        const std::uint32_t first_word = std::uint32_t(base + std::uint32_t(done) * stride);
        device_.run(split_dispatches(k, {result.get()}, n, local_size_, device_.info().max_group_count_x,
                                     {n, first_word, stride}));
        result->read(got, sizeof got);
        float deviation;
        std::memcpy(&deviation, &got[0], 4);
        r.largest_deviation = std::max(r.largest_deviation, deviation);
        r.nonfinite += got[1];
        r.bad_handedness += got[2];
    }
    r.words = count;
    return r;
}

} // namespace onb::gpu
