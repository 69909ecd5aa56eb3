// PipelineKey: packing, normalization and debug names.
#include "gpu/pipeline_key.hpp"

#include <bit>

namespace ossa::gpu {
namespace {

// Bit positions and widths of pack().
constexpr int kVertexAt = 0, kSkinningAt = 2, kCullAt = 4, kAlphaAt = 5, kDepthOnlyAt = 7, kShadowsAt = 8,
              kProgramAt = 9, kSamplesAt = 13;

std::uint32_t field(std::uint32_t bits, int at, int width) { return (bits >> at) & ((1u << width) - 1u); }

}  // namespace

std::uint32_t PipelineKey::pack() const {
  const auto log2_samples = static_cast<std::uint32_t>(std::countr_zero(static_cast<unsigned>(samples ? samples : 1)));
  return static_cast<std::uint32_t>(vertex) << kVertexAt | static_cast<std::uint32_t>(skinning) << kSkinningAt |
         static_cast<std::uint32_t>(cull) << kCullAt | static_cast<std::uint32_t>(alpha) << kAlphaAt |
         std::uint32_t(depth_only) << kDepthOnlyAt | std::uint32_t(receive_shadows) << kShadowsAt |
         static_cast<std::uint32_t>(program) << kProgramAt | log2_samples << kSamplesAt;
}

PipelineKey PipelineKey::unpack(std::uint32_t bits) {
  PipelineKey k;
  k.vertex = static_cast<VertexSource>(field(bits, kVertexAt, 2));
  k.skinning = static_cast<PaletteLayout>(field(bits, kSkinningAt, 2));
  k.cull = static_cast<CullMode>(field(bits, kCullAt, 1));
  k.alpha = static_cast<AlphaMode>(field(bits, kAlphaAt, 2));
  k.depth_only = field(bits, kDepthOnlyAt, 1) != 0;
  k.receive_shadows = field(bits, kShadowsAt, 1) != 0;
  k.program = static_cast<Program>(field(bits, kProgramAt, 4));
  k.samples = static_cast<std::uint8_t>(1u << field(bits, kSamplesAt, 3));
  return k;
}

PipelineKey PipelineKey::normalized() const {
  PipelineKey k = *this;
  if (k.vertex != VertexSource::skinned) k.skinning = PaletteLayout::matrices;
  if (isMeshProgram(k.program)) {
    if (k.depth_only) {  // the shadow map: two-sided, and only "cutout or not" matters
      k.program = Program::lit;
      k.cull = CullMode::none;
      k.receive_shadows = false;
      if (k.alpha == AlphaMode::blend) k.alpha = AlphaMode::mask;
    } else if (k.alpha == AlphaMode::mask) {
      k.alpha = AlphaMode::opaque;  // lit.frag discards by the draw's own mode
    }
    return k;
  }
  // write_back and the added programs: their vertex source (write_back: skinned, with its method),
  // two-sided, opaque, colour passes.
  PipelineKey fixed;
  fixed.program = k.program;
  fixed.vertex = k.program == Program::write_back ? VertexSource::skinned : k.vertex;
  fixed.skinning = fixed.vertex == VertexSource::skinned ? k.skinning : PaletteLayout::matrices;
  fixed.cull = CullMode::none;
  fixed.samples = k.samples;
  return fixed;
}

std::string PipelineKey::name() const {
  constexpr const char* vertices[] = {".static", ".skinned", ".lines", ".no_vertices"};
  constexpr const char* layouts[] = {"", ".dq", ".dq_scaled", ".skinning3"};
  constexpr const char* alphas[] = {"", ".mask", ".blend", ".alpha3"};
  std::string n = depth_only ? ".depth_only" : "";
  if (program == Program::lit) n += ".lit";
  else if (program == Program::lit_lod) n += ".lit_lod";
  else if (program == Program::write_back) n += ".write_back";
  else n += ".program" + std::to_string(static_cast<int>(program));
  n += std::string(vertices[static_cast<int>(vertex) % 4]) + layouts[static_cast<int>(skinning) % 4];
  if (cull == CullMode::none && isMeshProgram(program) && !depth_only) n += ".two_sided";
  n += alphas[static_cast<int>(alpha) % 4];
  if (receive_shadows) n += ".shadowed";
  if (samples > 1) n += ".x" + std::to_string(samples);
  return n;
}

PipelineKey meshKey(bool skinned, PaletteLayout layout, bool cull, AlphaMode alpha, bool receive_shadows) {
  PipelineKey k;
  k.vertex = skinned ? VertexSource::skinned : VertexSource::statics;
  k.skinning = layout;
  k.cull = cull ? CullMode::back : CullMode::none;
  k.alpha = alpha;
  k.receive_shadows = receive_shadows;
  return k;  // not normalized: the PipelineSet it is drawn with sets depth_only and samples first
}

PipelineKey programKey(Program program, VertexSource vertex) {
  PipelineKey k;
  k.program = program;
  k.vertex = vertex;
  return k.normalized();
}

}  // namespace ossa::gpu
