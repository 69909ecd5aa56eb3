// ScenePass: every DrawItem of the frame, lit and textured, into the target.
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ScenePass final : public Pass {
 public:
  PassInfo info() const override {
    return {"scene", PassAttachments::target, kInputDraws | kInputPalettes | kInputShadowMap, 0};
  }

  void record(const PassContext& ctx) const override {
    const bool cull = ctx.frame->cull_back_faces, shadows = ctx.frame->shadows;
    const PipelineKind skinned = meshPipeline(true, cull, shadows);
    const PipelineKind statics = meshPipeline(false, cull, shadows);
    const VkPipelineLayout layout = ctx.cache->layout();
    VkPipeline bound = VK_NULL_HANDLE;
    for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
      const DrawItem& d = ctx.frame->draws[i];
      const VkPipeline p = ctx.pipelines->get(d.skinned ? skinned : statics);
      if (p != bound) {
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        bound = p;
      }
      const GpuTexture& tex = *ctx.textures->find(d.texture);  // checked by FrameSlots::upload
      vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &tex.set, 0, nullptr);
      const DrawConstants pc{static_cast<std::uint32_t>(i)};
      vkCmdPushConstants(ctx.cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(pc),
                         &pc);
      const GpuMesh& mesh = *ctx.meshes->find(d.mesh);
      const VkDeviceSize zero = 0;
      const VkBuffer vb = mesh.vertices.buffer.get();
      vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &vb, &zero);
      vkCmdBindIndexBuffer(ctx.cmd, mesh.indices.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(ctx.cmd, mesh.index_count, d.instance_count, 0, 0, 0);
    }
  }
};

}  // namespace

std::unique_ptr<Pass> makeScenePass() { return std::make_unique<ScenePass>(); }

}  // namespace ossa::gpu
