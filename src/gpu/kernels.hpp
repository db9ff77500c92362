// kernels.hpp — one typed entry per shader in shaders/kernels/ that a study
// dispatches or draws: its storage buffers and push constants are C++ types
// here, written once beside the shader's names, so that a study cannot give
// a kernel the wrong number of buffers or push words (it does not compile).
// The frames and packed-tangent kernels have their own runners
// (frames_kernel.hpp, tangent_runner.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "gpu/device.hpp"
#include "gpu/graphics.hpp"

namespace onb::gpu {

// Exactly N storage buffers, for bindings 0..N-1 of set 0 in order.
template <std::size_t N>
struct Buffers {
    template <class... B>
    requires(sizeof...(B) == N && (std::is_convertible_v<B, Buffer*> && ...)) Buffers(B... buffers)
        : list{static_cast<Buffer*>(buffers)...}
    {
    }
    std::vector<Buffer*> list;
};

// A shader's push-constant block as the words Dispatch and Draw take.
template <class Push>
std::vector<std::uint32_t> push_words(const Push& push)
{
    static_assert(std::is_trivially_copyable_v<Push> && sizeof(Push) % 4 == 0);
    std::vector<std::uint32_t> words(sizeof(Push) / 4);
    std::memcpy(words.data(), &push, sizeof(Push));
    return words;
}

// A compute kernel over N storage buffers with push constants Push.
template <std::size_t N, class Push>
class TypedKernel {
public:
    Dispatch dispatch(Buffers<N> buffers, const Push& push, std::uint32_t groups) const
    {
        return {kernel_.get(), std::move(buffers.list), push_words(push), groups};
    }
    // split_dispatches() for a 1-D kernel whose Push starts with `first`,
    // the dispatch's first invocation; the other members are `tail`'s.
    std::vector<Dispatch> split(Buffers<N> buffers, std::size_t invocations, std::uint32_t local_size,
                                std::uint32_t max_groups, const Push& tail) const
    {
        static_assert(offsetof(Push, first) == 0);
        const auto words = push_words(tail);
        return split_dispatches(*kernel_, buffers.list, invocations, local_size, max_groups,
                                {words.begin() + 1, words.end()});
    }

protected:
    TypedKernel(Device& device, std::span<const std::uint32_t> spirv, std::span<const SpecConstant> constants)
        : kernel_(device.make_kernel(spirv, N, sizeof(Push), constants))
    {
    }

private:
    std::unique_ptr<Kernel> kernel_;
};

// A graphics pipeline over N storage buffers (both stages) with push
// constants Push, on one Offscreen target.
template <std::size_t N, class Push>
class TypedPipeline {
public:
    Draw draw(Buffers<N> buffers, const Push& push, std::uint32_t vertex_count) const
    {
        return {pipeline_.get(), std::move(buffers.list), push_words(push), vertex_count};
    }

protected:
    // `spec`'s buffer_count and push_bytes are set here.
    TypedPipeline(Offscreen& target, GraphicsPipelineSpec spec)
    {
        spec.buffer_count = N;
        spec.push_bytes = sizeof(Push);
        pipeline_ = target.make_pipeline(spec);
    }

private:
    std::unique_ptr<GraphicsPipeline> pipeline_;
};

// onb_accuracy.comp: Table 1's errors, every method of a mask per sample.
struct AccuracyPush {
    std::uint32_t seed;
    std::uint32_t base_lo, base_hi; // 64-bit index of the dispatch's first sample
    std::uint32_t count;            // samples in the dispatch
    std::uint32_t partial_base;     // its first invocation slot
    std::uint32_t dump_base;        // its first dump point
};
struct AccuracyKernel : TypedKernel<2, AccuracyPush> { // partials, dumps
    AccuracyKernel(Device& device, std::span<const SpecConstant> constants);
};

// onb_stab_arith.comp: the arithmetic of stability.md on pairs of floats.
struct StabArithPush {
    std::uint32_t count; // pairs
};
struct StabArithKernel : TypedKernel<2, StabArithPush> { // pairs in, results out
    StabArithKernel(Device& device, std::span<const SpecConstant> constants);
};

// onb_bench_alu.comp: a method's arithmetic alone; `contracted`: built from
// onb.glsl with ONB_ALLOW_CONTRACTION (onb_bench_alu_contracted.comp).
struct BenchAluPush {
    std::uint32_t seed;
};
struct BenchAluKernel : TypedKernel<1, BenchAluPush> { // sums
    BenchAluKernel(Device& device, std::span<const SpecConstant> constants, bool contracted = false);
};

// onb_bench_stream.comp: normals in, frames out, in one of its layouts.
struct BenchStreamPush {
    std::uint32_t first; // the dispatch's first invocation
    std::uint32_t count; // elements in the buffers
};
struct BenchStreamKernel : TypedKernel<2, BenchStreamPush> { // src, dst
    BenchStreamKernel(Device& device, std::span<const SpecConstant> constants);
};

// onb_bench_bda.comp: bench_stream's packed4 through buffer addresses.
struct BenchBdaPush {
    std::uint32_t first;                          // the dispatch's first invocation
    std::uint32_t count;                          // elements in the buffers
    std::uint32_t src_lo, src_hi, dst_lo, dst_hi; // Buffer::device_address()es
};
struct BenchBdaKernel : TypedKernel<0, BenchBdaPush> {
    BenchBdaKernel(Device& device, std::span<const SpecConstant> constants);
};

// onb_bench_tangent.comp: packed tangent frames decoded to TBNs.
struct BenchTangentPush {
    std::uint32_t first; // the dispatch's first vertex
    std::uint32_t count; // vertices in the buffers
};
struct BenchTangentKernel : TypedKernel<3, BenchTangentPush> { // words, floats, out
    BenchTangentKernel(Device& device, std::span<const SpecConstant> constants);
};

// onb_render.vert + onb_render.frag: `onb render`'s sphere.
// The View block of onb_render_view.glsl.
struct RenderPush {
    float right[4];   // xyz: world direction of image +x; w: the sphere's radius in NDC
    float up[4];      // xyz: world direction of image up
    float forward[4]; // xyz: the camera's viewing direction
    float light[4];   // xyz: unit direction towards the light; w: its irradiance
    std::uint32_t width;
};
struct RenderPipeline : TypedPipeline<4, RenderPush> { // records, counts, words, decoded
    RenderPipeline(Offscreen& target, std::span<const SpecConstant> constants);
};

// onb_fullscreen.vert + onb_render_bench.frag: the bench's fragment pass.
struct RenderBenchPush {
    float inv_size[2]; // 1 / width, 1 / height
};
struct RenderBenchPipeline : TypedPipeline<0, RenderBenchPush> {
    RenderBenchPipeline(Offscreen& target, std::span<const SpecConstant> constants);
};

} // namespace onb::gpu
