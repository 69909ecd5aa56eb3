#pragma once
// SPIR-V embedded at build time from shaders/ (cmake/OssaShaders.cmake). The pipeline
// cache's own shaders are declared here; a pass with its own shaders declares them in its
// file with OSSA_DECLARE_SPV and hands them to PipelineCache::addProgram with OSSA_SHADER.
#include <cstddef>
#include <cstdint>

namespace ossa::gpu {
/// One embedded shader's SPIR-V.
struct ShaderCode {
  const std::uint32_t* words = nullptr;
  std::size_t bytes = 0;
};
}  // namespace ossa::gpu

#define OSSA_DECLARE_SPV(sym)              \
  extern const std::uint32_t sym[];        \
  extern const std::size_t sym##_size;
OSSA_DECLARE_SPV(ossa_spv_skinned_vert)
OSSA_DECLARE_SPV(ossa_spv_static_vert)
OSSA_DECLARE_SPV(ossa_spv_lit_frag)
OSSA_DECLARE_SPV(ossa_spv_shadow_cutout_frag)
/// The ShaderCode of shaders/<file>.<stage> as `file_stage` (background_vert).
#define OSSA_SHADER(file_stage) (::ossa::gpu::ShaderCode{ossa_spv_##file_stage, ossa_spv_##file_stage##_size})
