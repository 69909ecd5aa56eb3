// BackgroundPass: the environment's level 0 behind everything (FrameDesc::environment_background):
// one full-screen triangle (background.vert/.frag), no depth test or write, before the meshes draw over it.
#include "gpu/pass.hpp"
#include "gpu/shaders.hpp"

OSSA_DECLARE_SPV(ossa_spv_background_vert)
OSSA_DECLARE_SPV(ossa_spv_background_frag)

namespace ossa::gpu {
namespace {

class BackgroundPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("background");
    const ShaderCode vs = OSSA_SHADER(background_vert), fs = OSSA_SHADER(background_frag);
    auto key = b.pipelines().addProgram({"background", &vs, &fs, VertexSource::none, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
                                         false});
    if (!key) return key.error();
    key_ = *key;
    return {};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->environment_background ? cache.require(*ctx.pipelines, key_) : Status{};
  }

  void record(const PassContext& ctx) const override {
    if (!ctx.frame->environment_background) return;
    bindProgram(ctx, key_);
    vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
  }

 private:
  PipelineKey key_;
};

}  // namespace

std::unique_ptr<Pass> makeBackgroundPass() { return std::make_unique<BackgroundPass>(); }

}  // namespace ossa::gpu
