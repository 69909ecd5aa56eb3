// BlendPass: the alpha-blended DrawItems (Shading::alpha_mode == blend), after
// every opaque one, in the order of FrameDesc::draws (SceneRenderer::build puts
// them back to front): depth test on, depth write off, straight alpha blending.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class BlendPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("blend");
    b.reads(kFrameDraws);
    b.reads(kFramePalettes);
    b.reads("shadow_map");
    return {};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return prepareMeshDraws(ctx, cache, *ctx.pipelines, pick);
  }
  void record(const PassContext& ctx) const override { recordMeshDraws(ctx, *ctx.pipelines, pick); }

 private:
  static bool pick(const FrameDesc& frame, const DrawItem& d, PipelineKey& key) {
    if (d.shading.alpha_mode != AlphaMode::blend || !(d.visibility & kVisibleCamera)) return false;
    key = meshKey(d.skinned, d.palette_layout, false, AlphaMode::blend, frame.shadows);  // two-sided
    return true;
  }
};

}  // namespace

std::unique_ptr<Pass> makeBlendPass() { return std::make_unique<BlendPass>(); }

}  // namespace ossa::gpu
