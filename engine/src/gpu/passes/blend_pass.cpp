// BlendPass: the alpha-blended DrawItems (Shading::alpha_mode == blend), after
// every opaque one, in the order of FrameDesc::draws (SceneRenderer::build puts
// them back to front): depth test on, depth write off, straight alpha blending.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

bool pickBlended(const FrameDesc& frame, const DrawItem& d, PipelineKey& key) {
  if (d.shading.alpha_mode != AlphaMode::blend || !(d.visibility & kVisibleCamera)) return false;
  key = meshKey(d.skinned, d.palette_layout, false, AlphaMode::blend, frame.shadows);  // two-sided
  return true;
}

}  // namespace

std::unique_ptr<Pass> makeBlendPass() { return std::make_unique<MeshDrawPass>("blend", pickBlended); }

}  // namespace ossa::gpu
