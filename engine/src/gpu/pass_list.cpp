// The frame's ordered pass list. Adding a pass: write passes/<name>_pass.cpp
// (a Pass subclass and its make function), declare the make function here and
// put it in kFramePasses where it belongs in the order. docs/rendering.md.
#include "gpu/pass.hpp"

namespace ossa::gpu {

std::unique_ptr<Pass> makeShadowPass();     // passes/shadow_pass.cpp
std::unique_ptr<Pass> makeBackgroundPass(); // passes/background_pass.cpp
std::unique_ptr<Pass> makeGroundPass();     // passes/ground_pass.cpp
std::unique_ptr<Pass> makeScenePass();      // passes/scene_pass.cpp
std::unique_ptr<Pass> makeBlendPass();      // passes/blend_pass.cpp
std::unique_ptr<Pass> makeSkeletonPass();   // passes/skeleton_pass.cpp
std::unique_ptr<Pass> makeImGuiPass();      // passes/imgui_pass.cpp
std::unique_ptr<Pass> makeWriteBackPass();  // passes/write_back_pass.cpp

void recordDraw(const PassContext& ctx, std::uint32_t index, bool depth_only) {
  const DrawItem& d = ctx.frame->draws[index];
  const DrawConstants pc{index};
  vkCmdPushConstants(ctx.cmd, ctx.cache->layout(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(pc), &pc);
  const GpuMesh& mesh = *ctx.meshes->find(d.mesh);  // checked by FrameSlots::upload
  vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.cache->layout(), 2, 1, &mesh.morph_set, 0, nullptr);
  const VkDeviceSize zero = 0;
  const VkBuffer vb = mesh.vertices.buffer.get();
  vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(ctx.cmd, mesh.indices.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
  const IndexRange& level = mesh.level(depth_only ? d.shadow_lod : d.lod);  // the level of detail the renderer chose
  vkCmdDrawIndexed(ctx.cmd, level.count, d.instance_count, level.first, 0, 0);
}

void recordMeshDraws(const PassContext& ctx, PickPipeline pick, bool depth_only) {
  const VkPipelineLayout layout = ctx.cache->layout();
  VkPipeline bound = VK_NULL_HANDLE;
  for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
    const DrawItem& d = ctx.frame->draws[i];
    const VkPipeline p = pick(ctx, d);
    if (p == VK_NULL_HANDLE) continue;
    if (p != bound) {
      vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
      bound = p;
    }
    // Set 1: the draw's material textures (made by FrameSlots::upload's check).
    const VkDescriptorSet material = ctx.textures->madeMaterialSet(d);
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &material, 0, nullptr);
    recordDraw(ctx, static_cast<std::uint32_t>(i), depth_only);
  }
}

namespace {

using MakePass = std::unique_ptr<Pass> (*)();

/// Recorded front to back (passes that own their attachments before the target's render pass).
constexpr MakePass kFramePasses[] = {
    makeShadowPass,    // the key light's depth (own attachment; FrameDesc::shadows)
    makeBackgroundPass,  // the environment behind everything (FrameDesc::environment_background), first
    makeScenePass,     // the opaque and cutout meshes
    makeGroundPass,    // the ground square (FrameDesc::ground), after them: the depth test drops what they hide
    makeBlendPass,     // the blended meshes, back to front, over them
    makeSkeletonPass,  // the skeleton lines, over the meshes
    makeImGuiPass,     // the overlay, last
};

}  // namespace

std::vector<std::unique_ptr<Pass>> makeFramePasses() {
  std::vector<std::unique_ptr<Pass>> passes;
  for (MakePass make : kFramePasses) passes.push_back(make());
  return passes;
}

std::vector<std::unique_ptr<Pass>> makeWriteBackPasses() {
  std::vector<std::unique_ptr<Pass>> passes;
  passes.push_back(makeWriteBackPass());
  return passes;
}

Status checkPassOrder(PassList passes) {
  std::uint32_t written_by_any = 0;
  for (const auto& p : passes) written_by_any |= p->info().writes;
  std::uint32_t written = 0;
  for (const auto& p : passes) {
    const PassInfo i = p->info();
    const std::uint32_t missing = i.reads & written_by_any & ~written;
    if (missing) return makeError(Errc::invalid_argument, std::string("pass '") + i.name + "' reads an input that a later pass writes");
    written |= i.writes;
  }
  return {};
}

}  // namespace ossa::gpu
