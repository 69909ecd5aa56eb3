// The recorder core's declarations: the set-0 data every pass list shares (FrameRecorder::declare).
#include <cmath>
#include <cstring>

#include "gpu/draw_data.hpp"
#include "gpu/frame_recorder.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {
namespace {

constexpr VkShaderStageFlags kVertex = VK_SHADER_STAGE_VERTEX_BIT;
constexpr VkShaderStageFlags kFragment = VK_SHADER_STAGE_FRAGMENT_BIT;
constexpr VkShaderStageFlags kBoth = kVertex | kFragment;

/// The frame's FrameUniforms, without the passes' fields (Pass::writeUniforms adds them).
void writeUniforms(void* mapped, const FrameDesc& frame, const EnvironmentImages& env) {
  FrameUniforms u{};
  u.view_proj = frame.proj * frame.view;
  u.inv_view_proj = glm::inverse(u.view_proj);
  u.light_dir_env = vec4(frame.light_dir, frame.environment_intensity);
  u.light_color = vec4(frame.light_color, 0.0f);
  u.ground = frame.ground;
  u.ground_color = frame.ground_color;
  u.ground_normal = vec4(frame.ground_normal, 0.0f);
  u.eye = vec4(vec3(glm::inverse(frame.view)[3]), env.lastLevel());
  u.output_params = vec4(std::exp2(frame.exposure), float(static_cast<int>(frame.tonemap)),
                         frame.environment_background ? 1.0f : 0.0f, 0.0f);
  for (int i = 0; i < kShCoefficients; ++i) u.irradiance_sh[i] = vec4(env.irradianceSh()[i], 0.0f);
  std::memcpy(mapped, &u, sizeof(u));
}

/// Per draw: (offset of its weights in this buffer, weights per instance); then every weight.
void writeMorphs(void* mapped, const FrameDesc& frame) {
  auto* words = static_cast<std::uint32_t*>(mapped);
  const auto header = static_cast<std::uint32_t>(2 * frame.draws.size());
  for (std::size_t i = 0; i < frame.draws.size(); ++i) {
    words[2 * i] = header + frame.draws[i].morph_offset;
    words[2 * i + 1] = frame.draws[i].morph_stride;
  }
  if (!frame.morph_weights.empty()) std::memcpy(words + header, frame.morph_weights.data(), frame.morph_weights.size_bytes());
}

std::uint32_t drawCount(const FrameDesc& f, const FrameExtras&) { return static_cast<std::uint32_t>(f.draws.size()); }

}  // namespace

void FrameRecorder::declare(PassBuilder& b, const EnvironmentImages& env) {
  GpuCounters& counters = dev_.counters;
  b.bindsBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kVertex,
                {sizeof(mat4), 256, "joint_palette",
                 [](const FrameDesc& f, const FrameExtras&) { return static_cast<std::uint32_t>(f.palettes.size()); },
                 [&counters](const FrameBufferView& v, const FrameDesc& f) {
                   if (!f.palettes.empty()) std::memcpy(v.data, f.palettes.data(), f.palettes.size_bytes());
                   counters.palette_bytes_uploaded += f.palettes.size_bytes();
                   counters.palette_capacity = v.capacity;
                 }});
  uniforms_ = b.bindsBuffer(2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kBoth,
                            {sizeof(FrameUniforms), 1, "uniforms", {},
                             [&env](const FrameBufferView& v, const FrameDesc& f) { writeUniforms(v.data, f, env); }});
  b.bindsBuffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBoth,
                {sizeof(DrawData), 64, "draws", drawCount, [](const FrameBufferView& v, const FrameDesc& f) {
                   auto* table = static_cast<DrawData*>(v.data);
                   for (std::size_t i = 0; i < f.draws.size(); ++i) table[i] = drawDataOf(f.draws[i]);
                 }});
  b.bindsBuffer(5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kVertex,
                {sizeof(std::uint32_t), 256, "morph_weights",
                 [](const FrameDesc& f, const FrameExtras&) {
                   return static_cast<std::uint32_t>(2 * f.draws.size() + f.morph_weights.size());
                 },
                 [](const FrameBufferView& v, const FrameDesc& f) { writeMorphs(v.data, f); }});
  // The environment's light (EnvironmentImages: replaced by Gpu::setEnvironment, then set 0 is written again).
  b.bindsImage(6, kFragment, [&env] { return env.specular(); });
  b.bindsImage(7, kFragment, [&env] { return env.dfg(); });
}

}  // namespace ossa::gpu
