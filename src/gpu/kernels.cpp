// kernels.cpp — each typed kernel with its SPIR-V (kernels.hpp).
#include "gpu/kernels.hpp"

#include "gpu/spirv.hpp"

namespace onb::gpu {

using Constants = std::span<const SpecConstant>;

AccuracyKernel::AccuracyKernel(Device& d, Constants c) : TypedKernel(d, spirv::onb_accuracy_comp, c) {}
StabArithKernel::StabArithKernel(Device& d, Constants c) : TypedKernel(d, spirv::onb_stab_arith_comp, c) {}
BenchAluKernel::BenchAluKernel(Device& d, Constants c, bool contracted)
    : TypedKernel(d, contracted ? spirv::onb_bench_alu_contracted_comp : spirv::onb_bench_alu_comp, c)
{
}
BenchStreamKernel::BenchStreamKernel(Device& d, Constants c) : TypedKernel(d, spirv::onb_bench_stream_comp, c) {}
BenchBdaKernel::BenchBdaKernel(Device& d, Constants c) : TypedKernel(d, spirv::onb_bench_bda_comp, c) {}
BenchTangentKernel::BenchTangentKernel(Device& d, Constants c) : TypedKernel(d, spirv::onb_bench_tangent_comp, c) {}

namespace {
GraphicsPipelineSpec spec(std::span<const std::uint32_t> vertex, std::span<const std::uint32_t> fragment,
                          std::span<const SpecConstant> constants, bool cull_back)
{
    GraphicsPipelineSpec s;
    s.vertex = vertex;
    s.fragment = fragment;
    s.constants = constants;
    s.cull_back = cull_back;
    return s;
}
} // namespace

RenderPipeline::RenderPipeline(Offscreen& target, std::span<const SpecConstant> constants)
    : TypedPipeline(target, spec(spirv::onb_render_vert, spirv::onb_render_frag, constants, true))
{
}

// Full-screen triangle: both sides.
RenderBenchPipeline::RenderBenchPipeline(Offscreen& target, std::span<const SpecConstant> constants)
    : TypedPipeline(target, spec(spirv::onb_fullscreen_vert, spirv::onb_render_bench_frag, constants, false))
{
}

} // namespace onb::gpu
