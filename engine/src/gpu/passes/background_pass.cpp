// BackgroundPass: the environment's level 0 behind everything (FrameDesc::environment_background):
// one full-screen triangle, no depth test or write, before the meshes draw over it.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class BackgroundPass final : public Pass {
 public:
  PassInfo info() const override { return {"background", PassAttachments::target, 0, 0}; }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return !ctx.frame->environment_background ? Status{} : cache.require(*ctx.pipelines, programKey(Program::background));
  }

  void record(const PassContext& ctx) const override {
    if (!ctx.frame->environment_background) return;
    vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.pipelines->get(programKey(Program::background)));
    const DrawConstants pc{0};
    vkCmdPushConstants(ctx.cmd, ctx.cache->layout(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
  }
};

}  // namespace

std::unique_ptr<Pass> makeBackgroundPass() { return std::make_unique<BackgroundPass>(); }

}  // namespace ossa::gpu
