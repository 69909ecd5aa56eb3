// WriteBackPass: skinned.vert with WRITE_BACK over every vertex of draw 0, as
// points with rasterization discarded; the skinned positions land in the
// slot's write-back buffer (Gpu::skinOnGpu, `ossa pose --gpu`).
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class WriteBackPass final : public Pass {
 public:
  PassInfo info() const override {
    return {"write_back", PassAttachments::target, kInputDraws | kInputPalettes, kInputWriteBack};
  }

  void record(const PassContext& ctx) const override {
    if (ctx.frame->draws.empty()) return;
    const VkPipelineLayout layout = ctx.cache->layout();
    vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                      ctx.pipelines->get(PipelineKind::write_back, ctx.frame->draws[0].palette_layout));
    const VkDescriptorSet material = ctx.textures->madeMaterialSet(ctx.frame->draws[0]);  // FrameSlots::upload made it
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &material, 0, nullptr);
    const DrawConstants pc{0};
    vkCmdPushConstants(ctx.cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(pc), &pc);
    const GpuMesh& mesh = *ctx.meshes->find(ctx.frame->draws[0].mesh);
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 2, 1, &mesh.morph_set, 0, nullptr);
    const VkDeviceSize zero = 0;
    const VkBuffer vb = mesh.vertices.buffer.get();
    vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &vb, &zero);
    vkCmdDraw(ctx.cmd, mesh.vertex_count, 1, 0, 0);
  }
};

}  // namespace

std::unique_ptr<Pass> makeWriteBackPass() { return std::make_unique<WriteBackPass>(); }

}  // namespace ossa::gpu
