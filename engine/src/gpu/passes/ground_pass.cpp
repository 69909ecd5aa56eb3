// GroundPass: the ground square of FrameDesc::ground (w > 0), lit and shadowed.
#include "gpu/pass.hpp"
#include "gpu/shaders.hpp"

OSSA_DECLARE_SPV(ossa_spv_ground_vert)
OSSA_DECLARE_SPV(ossa_spv_ground_frag)

namespace ossa::gpu {
namespace {

class GroundPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("ground");
    b.reads("shadow_map");
    const ShaderCode vs = OSSA_SHADER(ground_vert), fs = OSSA_SHADER(ground_frag);
    auto key = b.pipelines().addProgram({"ground", &vs, &fs, VertexSource::none, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, true});
    if (!key) return key.error();
    key_ = *key;
    return {};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->ground.w <= 0.0f ? Status{} : cache.require(*ctx.pipelines, key_);
  }

  void record(const PassContext& ctx) const override {
    if (ctx.frame->ground.w <= 0.0f) return;
    bindProgram(ctx, key_);
    vkCmdDraw(ctx.cmd, 6, 1, 0, 0);
  }

 private:
  PipelineKey key_;
};

}  // namespace

std::unique_ptr<Pass> makeGroundPass() { return std::make_unique<GroundPass>(); }

}  // namespace ossa::gpu
