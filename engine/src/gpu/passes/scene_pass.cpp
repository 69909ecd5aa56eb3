// ScenePass: every opaque or cutout DrawItem of the frame, lit and textured, into the target; the
// items at FrameDesc::lod_shading_level or coarser with Program::lit_lod.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

bool pickOpaque(const FrameDesc& frame, const DrawItem& d, PipelineKey& key) {
  if (d.shading.alpha_mode == AlphaMode::blend) return false;  // the blend pass's, after every opaque draw
  if (!(d.visibility & kVisibleCamera)) return false;
  const bool cull = frame.cull_back_faces && !d.shading.double_sided;
  key = meshKey(d.skinned, d.palette_layout, cull, d.shading.alpha_mode, frame.shadows);
  if (d.lod >= frame.lod_shading_level) key.program = Program::lit_lod;
  return true;
}

}  // namespace

std::unique_ptr<Pass> makeScenePass() { return std::make_unique<MeshDrawPass>("scene", pickOpaque); }

}  // namespace ossa::gpu
