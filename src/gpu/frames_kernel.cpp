// frames_kernel.cpp — the frames kernel over a list of normals (frames_kernel.hpp).
#include "gpu/frames_kernel.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "gpu/spirv.hpp"

namespace onb::gpu {

std::uint32_t spirv_local_size_x(std::span<const std::uint32_t> spirv)
{
    constexpr std::uint32_t magic = 0x07230203u, op_execution_mode = 16, mode_local_size = 17;
    if (spirv.size() < 5 || spirv[0] != magic) return 0;
    // Instructions follow the 5-word header: word 0 is (word count << 16) | opcode.
    for (std::size_t i = 5; i < spirv.size();) {
        const std::uint32_t words = spirv[i] >> 16, opcode = spirv[i] & 0xffffu;
        if (words == 0 || words > spirv.size() - i) break;
        // OpExecutionMode <entry> LocalSize <x> <y> <z>
        if (opcode == op_execution_mode && words >= 4 && spirv[i + 2] == mode_local_size) return spirv[i + 3];
        i += words;
    }
    return 0;
}

bool built(Language l)
{
#ifdef ONB_HAVE_SLANG
    (void)l;
    return true;
#else
    return l != Language::slang;
#endif
}

namespace {

std::span<const std::uint32_t> frames_spirv(Language language, bool rte)
{
    if (language == Language::glsl) return rte ? spirv::onb_frames_rte_comp : spirv::onb_frames_comp;
    if (language == Language::hlsl) return spirv::onb_frames_comp_hlsl;
#ifdef ONB_HAVE_SLANG
    return spirv::onb_frames_comp_slang;
#else
    throw Error("this onb was built without slangc, so it has no Slang kernel (tools/bootstrap.sh test pins "
                "slangtorch's slangc in .venv; reconfigure after it)");
#endif
}

} // namespace

FramesKernel::FramesKernel(Device& device, FramesLimits limits, Language language)
    : device_(device), limits_(limits), language_(language),
      rte_(language == Language::glsl && device.info().rounding_rte_float32), spirv_(frames_spirv(language, rte_)),
      // HLSL and Slang cannot make [numthreads] a specialization constant:
      // take the module's own size, so the dispatches cover exactly the elements.
      local_size_(language == Language::glsl ? limits.local_size : spirv_local_size_x(spirv_))
{
    if (local_size_ == 0) throw Error("the " + std::string(name(language)) + " frames kernel has no workgroup size");
}

const Kernel& FramesKernel::kernel(Method method)
{
    auto& k = kernels_[method];
    if (!k) {
        // Constant 0 (the workgroup size) is not in the HLSL module; Vulkan
        // ignores a map entry for an id a module does not have.
        const SpecConstant constants[] = {{0, local_size_}, {1, std::uint32_t(method)}};
        k = device_.make_kernel(spirv_, 2, 3 * sizeof(std::uint32_t), constants);
    }
    return *k;
}

Frames FramesKernel::compute(Method method, const Normals& normals)
{
    Frames out;
    compute(method, normals, out);
    return out;
}

void FramesKernel::compute(Method method, const Normals& normals, Frames& out)
{
    stats_ = {};
    out.resize(normals.size());
    const auto& info = device_.info();
    // Elements per buffer: bounded by the storage-buffer range and allocation
    // size of the output (the larger buffer), and by the caller's limit.
    // The output holds 6 words a frame plus 2 * guard_words words of guard.
    const std::uint64_t max_words =
        std::min<std::uint64_t>(info.max_storage_buffer_range, info.max_allocation_size) / sizeof(float);
    std::size_t chunk = max_words > 2 * guard_words ? std::size_t((max_words - 2 * guard_words) / 6) : 1;
    if (limits_.max_chunk) chunk = std::min(chunk, limits_.max_chunk);
    chunk = std::max<std::size_t>(chunk, 1);
    std::size_t done = 0;
    while (done < normals.size()) {
        const std::size_t count = std::min(chunk, normals.size() - done);
        try {
            compute_chunk(method, normals.data() + done, count, out.data() + done);
        } catch (const Error& e) {
            // Out of memory: retry the same range with buffers half the size.
            if (!e.out_of_memory || chunk == 1) throw;
            chunk /= 2;
            stats_.allocation_retries++;
            continue;
        }
        done += count;
        stats_.chunks++;
    }
}

// Buffers for `count` elements, kept between chunks and calls: allocating
// (and the kernel zeroing fresh pages) cost more than the frames themselves.
void FramesKernel::reserve(std::size_t count)
{
    if (count <= capacity_) return;
    in_.reset();
    frames_.reset();
    capacity_ = 0;
    in_ = device_.make_buffer(count * sizeof(glm::vec3));
    frames_ = device_.make_buffer((6 * count + 2 * guard_words) * sizeof(float));
    poison_.assign(6 * count + 2 * guard_words, poison_word);
    capacity_ = count;
}

void FramesKernel::compute_chunk(Method method, const glm::vec3* normals, std::size_t count, Basis<float>* out)
{
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    static_assert(sizeof(Basis<float>) == 6 * sizeof(float));
    const std::size_t out_words = 6 * count + 2 * guard_words;
    reserve(count);
    in_->write(normals, count * sizeof(glm::vec3));
    frames_->write(poison_.data(), out_words * 4);

    const std::uint32_t local = local_size_;
    std::uint32_t max_groups = device_.info().max_group_count_x;
    if (limits_.max_groups) max_groups = std::min(max_groups, limits_.max_groups);
    const auto dispatches = split_dispatches(kernel(method), {in_.get(), frames_.get()}, count, local, max_groups,
                                             {std::uint32_t(count), std::uint32_t(guard_words)});
    device_.run(dispatches);
    stats_.dispatches += dispatches.size();
    // The frames straight into `out`, the guards beside them.
    std::uint32_t before[guard_words], after[guard_words];
    frames_->read(before, sizeof before, 0);
    frames_->read(out, count * 6 * sizeof(float), guard_words * 4);
    frames_->read(after, sizeof after, (guard_words + 6 * count) * 4);

    auto where = [&](std::size_t word) { return std::to_string(word); };
    // Guard words are counted from the output's edge (0 is the adjacent one)
    // and the side is named, so a report says which way the write strayed.
    for (std::size_t w = 0; w < guard_words; ++w)
        for (const bool is_after : {false, true})
            if ((is_after ? after[w] : before[guard_words - 1 - w]) != poison_word)
                throw Error("device wrote outside its output range (guard word " + where(w) +
                            (is_after ? " after" : " before") + " it changed) on '" + device_.info().name + "'");
    const auto* words = reinterpret_cast<const std::uint32_t*>(out);
    for (std::size_t w = 0; w < 6 * count; ++w)
        if (words[w] == poison_word)
            throw Error("device left output element " + where(w / 6) + " of " + where(count) + " unwritten on '" +
                        device_.info().name + "'");
}

} // namespace onb::gpu
