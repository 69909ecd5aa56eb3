#pragma once
// SPIR-V embedded at build time from shaders/ (cmake/OssaShaders.cmake).
#include <cstddef>
#include <cstdint>

#define OSSA_DECLARE_SPV(sym)              \
  extern const std::uint32_t sym[];        \
  extern const std::size_t sym##_size;
OSSA_DECLARE_SPV(ossa_spv_skinned_vert)
OSSA_DECLARE_SPV(ossa_spv_static_vert)
OSSA_DECLARE_SPV(ossa_spv_lit_frag)
OSSA_DECLARE_SPV(ossa_spv_line_vert)
OSSA_DECLARE_SPV(ossa_spv_line_frag)
OSSA_DECLARE_SPV(ossa_spv_ground_vert)
OSSA_DECLARE_SPV(ossa_spv_ground_frag)
OSSA_DECLARE_SPV(ossa_spv_shadow_cutout_frag)
OSSA_DECLARE_SPV(ossa_spv_background_vert)
OSSA_DECLARE_SPV(ossa_spv_background_frag)
#undef OSSA_DECLARE_SPV
