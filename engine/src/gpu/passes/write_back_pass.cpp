// WriteBackPass: skinned.vert with WRITE_BACK over every vertex of draw 0, as
// points with rasterization discarded; the skinned positions land in the
// slot's write-back buffer (Gpu::skinOnGpu, `ossa pose --gpu`).
#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class WriteBackPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("write_back");
    b.reads(kFrameDraws);
    b.reads(kFramePalettes);
    b.writes(kWriteBackOutput);  // the slot's output buffer, read back by skinOnGpu
    b.bindsBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT,
                  {sizeof(vec4), 1, kWriteBackOutput,
                   [](const FrameDesc&, const FrameExtras& e) { return e.output_vertices; }, {}});
    return {};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->draws.empty() ? Status{} : cache.require(*ctx.pipelines, key(*ctx.frame));
  }

  void record(const PassContext& ctx) const override {
    if (ctx.frame->draws.empty()) return;
    const VkPipeline pipeline = ctx.pipelines->get(key(*ctx.frame));
    if (pipeline == VK_NULL_HANDLE) return;  // no vertexStores: skinOnGpu refuses before this
    const VkPipelineLayout layout = ctx.cache->layout();
    vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    const VkDescriptorSet material = ctx.textures->madeMaterialSet(ctx.frame->draws[0]);  // FrameSlots::upload made it
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &material, 0, nullptr);
    pushDrawIndex(ctx, 0);
    const GpuMesh& mesh = *ctx.meshes->find(ctx.frame->draws[0].mesh);
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 2, 1, &mesh.morph_set, 0, nullptr);
    const VkDeviceSize zero = 0;
    const VkBuffer vb = mesh.vertices.buffer.get();
    vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &vb, &zero);
    vkCmdDraw(ctx.cmd, mesh.vertex_count, 1, 0, 0);
  }

 private:
  static PipelineKey key(const FrameDesc& frame) {
    PipelineKey k = programKey(Program::write_back, VertexSource::skinned);
    k.skinning = frame.draws[0].palette_layout;
    return k;
  }
};

}  // namespace

std::unique_ptr<Pass> makeWriteBackPass() { return std::make_unique<WriteBackPass>(); }

}  // namespace ossa::gpu
