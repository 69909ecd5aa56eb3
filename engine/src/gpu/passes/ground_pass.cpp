// GroundPass: the ground square of FrameDesc::ground (w > 0), lit and shadowed.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class GroundPass final : public Pass {
 public:
  PassInfo info() const override { return {"ground", PassAttachments::target, kInputShadowMap, 0}; }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->ground.w <= 0.0f ? Status{} : cache.require(*ctx.pipelines, programKey(Program::ground));
  }

  void record(const PassContext& ctx) const override {
    if (ctx.frame->ground.w <= 0.0f) return;
    vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.pipelines->get(programKey(Program::ground)));
    const DrawConstants pc{0};
    vkCmdPushConstants(ctx.cmd, ctx.cache->layout(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    vkCmdDraw(ctx.cmd, 6, 1, 0, 0);
  }
};

}  // namespace

std::unique_ptr<Pass> makeGroundPass() { return std::make_unique<GroundPass>(); }

}  // namespace ossa::gpu
