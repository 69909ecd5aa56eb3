#include "gpu/draw_data.hpp"

namespace ossa::gpu {

DrawData drawDataOf(const DrawItem& d) {
  const Shading& m = d.shading;
  const MaterialMaps& maps = d.maps;
  DrawData out{d.base_color, d.palette_offset, d.joint_count, 0u, d.texture ? 1u : 0u,
               vec4(glm::clamp(m.f0, 0.0f, 1.0f), glm::clamp(m.roughness, 0.0f, 1.0f)), vec4(m.emission, m.alpha_cutoff),
               static_cast<std::uint32_t>(m.alpha_mode), m.unlit ? 1u : 0u, d.emission_texture ? 1u : 0u,
               glm::clamp(m.metallic, 0.0f, 1.0f)};
  out.maps = (maps.metallic_roughness ? kMapMetallicRoughness : 0u) | (maps.normal ? kMapNormal : 0u) |
             (maps.occlusion ? kMapOcclusion : 0u);
  out.uv_sets = 0;
  out.normal_scale = maps.normal_scale;
  out.occlusion_strength = glm::clamp(maps.occlusion_strength, 0.0f, 1.0f);
  for (std::size_t slot = 0; slot < kMaterialSlots; ++slot) {
    const TextureMapping& uv = maps.uv[slot];
    if (uv.tex_coord == 1) out.uv_sets |= 1u << slot;
    const mat3 t = uv.transform.matrix();  // column-major: row r is (t[0][r], t[1][r], t[2][r])
    for (int r = 0; r < 2; ++r) out.uv_transform[2 * slot + std::size_t(r)] = vec4(t[0][r], t[1][r], t[2][r], 0.0f);
  }
  return out;
}

}  // namespace ossa::gpu
