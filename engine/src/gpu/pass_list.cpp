// The frame's ordered pass list. Adding a pass: write passes/<name>_pass.cpp
// (a Pass subclass and its make function), declare the make function here and
// put it in kFramePasses where it belongs in the order. docs/rendering.md.
#include "gpu/pass.hpp"

#include <algorithm>

namespace ossa::gpu {

std::unique_ptr<Pass> makeShadowPass();     // passes/shadow_pass.cpp
std::unique_ptr<Pass> makeBackgroundPass(); // passes/background_pass.cpp
std::unique_ptr<Pass> makeGroundPass();     // passes/ground_pass.cpp
std::unique_ptr<Pass> makeScenePass();      // passes/scene_pass.cpp
std::unique_ptr<Pass> makeBlendPass();      // passes/blend_pass.cpp
std::unique_ptr<Pass> makeSkeletonPass();   // passes/skeleton_pass.cpp
std::unique_ptr<Pass> makeImGuiPass();      // passes/imgui_pass.cpp
std::unique_ptr<Pass> makeWriteBackPass();  // passes/write_back_pass.cpp

void pushDrawIndex(const PassContext& ctx, std::uint32_t index) {
  const DrawConstants pc{index};
  vkCmdPushConstants(ctx.cmd, ctx.cache->layout(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(pc), &pc);
}

void bindProgram(const PassContext& ctx, PipelineKey key) {
  vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.pipelines->get(key));
  pushDrawIndex(ctx, 0);
}

void recordDraw(const PassContext& ctx, std::uint32_t index, bool depth_only) {
  const DrawItem& d = ctx.frame->draws[index];
  pushDrawIndex(ctx, index);
  const GpuMesh& mesh = *ctx.meshes->find(d.mesh);  // checked by FrameSlots::upload
  vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.cache->layout(), 2, 1, &mesh.morph_set, 0, nullptr);
  const VkDeviceSize zero = 0;
  const VkBuffer vb = mesh.vertices.buffer.get();
  vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(ctx.cmd, mesh.indices.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
  const IndexRange& level = mesh.level(depth_only ? d.shadow_lod : d.lod);  // the level of detail the renderer chose
  vkCmdDrawIndexed(ctx.cmd, level.count, d.instance_count, level.first, 0, 0);
}

Status prepareMeshDraws(const PassContext& ctx, PipelineCache& cache, const PipelineSet& set, PickKey pick) {
  PipelineKey key, last;
  bool any = false;
  for (const DrawItem& d : ctx.frame->draws) {
    if (!pick(*ctx.frame, d, key) || (any && key == last)) continue;
    OSSA_TRY(cache.require(set, key));
    last = key;
    any = true;
  }
  return {};
}

Status MeshDrawPass::setup(PassBuilder& b) {
  b.name(name_);
  b.reads(kFrameDraws);
  b.reads(kFramePalettes);
  b.reads("shadow_map");
  return {};
}

void recordMeshDraws(const PassContext& ctx, const PipelineSet& set, PickKey pick, bool depth_only) {
  const VkPipelineLayout layout = ctx.cache->layout();
  VkPipeline bound = VK_NULL_HANDLE;
  PipelineKey key, last;
  VkPipeline p = VK_NULL_HANDLE;
  for (std::size_t i = 0; i < ctx.frame->draws.size(); ++i) {
    const DrawItem& d = ctx.frame->draws[i];
    if (!pick(*ctx.frame, d, key)) continue;
    if (p == VK_NULL_HANDLE || !(key == last)) p = set.get(key);  // a find; prepare() built it
    last = key;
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

namespace {

/// True when `resource` is one of the frame data every frame has.
bool isFrameData(const std::string& resource) {
  return std::ranges::find(kFrameData, resource) != std::end(kFrameData);
}

/// True when `pass` creates or writes `resource`.
bool makes(const PassDecl& pass, const std::string& resource) {
  return std::ranges::find(pass.creates, resource) != pass.creates.end() ||
         std::ranges::find(pass.writes, resource) != pass.writes.end();
}

}  // namespace

Status checkPassOrder(std::span<const PassDecl> passes) {
  for (std::size_t i = 0; i < passes.size(); ++i) {
    for (const std::string& r : passes[i].reads) {
      if (isFrameData(r)) continue;
      const auto made_before = std::any_of(passes.begin(), passes.begin() + std::ptrdiff_t(i),
                                           [&](const PassDecl& p) { return makes(p, r); });
      if (made_before) continue;
      const auto later = std::find_if(passes.begin() + std::ptrdiff_t(i), passes.end(),
                                      [&](const PassDecl& p) { return makes(p, r); });
      const std::string what = "pass '" + passes[i].name + "' reads '" + r + "'";
      if (later == passes.end()) return makeError(Errc::invalid_argument, what + ", which no pass creates or writes");
      return makeError(Errc::invalid_argument, what + " before pass '" + later->name + "' makes it");
    }
  }
  return {};
}

Result<PassList> setupPasses(std::vector<std::unique_ptr<Pass>> passes, PassBuilder& b) {
  for (const auto& p : passes) {
    b.next();
    OSSA_TRY(p->setup(b));
  }
  PassList list{std::move(passes), b.take(), {}};
  OSSA_TRY(checkPassOrder(list.decls));
  auto transitions = deriveTransitions(list.decls);
  if (!transitions) return transitions.error();
  list.transitions = std::move(*transitions);
  return list;
}

void PassBuilder::reads(const char* resource, VkPipelineStageFlags stages) {
  PassDecl& d = current();
  d.read_stages.resize(d.reads.size(), VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  d.reads.emplace_back(resource);
  d.read_stages.push_back(stages);
}

void PassBuilder::createsImage(const char* name, VkImage image, const VkImageSubresourceRange& range, ImageUse written_as) {
  creates(name);
  current().images.push_back({name, image, range, written_as});
}

void PassBuilder::bindsImage(std::uint32_t binding, VkShaderStageFlags stages, std::function<VkDescriptorImageInfo()> image) {
  Set0Binding b{binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, stages, declarer(), {}, std::move(image)};
  frame_.bindings.push_back(std::move(b));
}

FrameBufferHandle PassBuilder::createsBuffer(FrameBufferDesc desc, VkBufferUsageFlags usage) {
  const FrameBufferHandle h{static_cast<std::uint32_t>(frame_.buffers.size())};
  frame_.buffers.push_back({std::move(desc), usage, declarer()});
  return h;
}

FrameBufferHandle PassBuilder::bindsBuffer(std::uint32_t binding, VkDescriptorType type, VkShaderStageFlags stages,
                                           FrameBufferDesc desc) {
  const VkBufferUsageFlags usage =
      type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  const FrameBufferHandle h = createsBuffer(std::move(desc), usage);
  frame_.bindings.push_back({binding, type, stages, declarer(), h, {}});
  return h;
}

}  // namespace ossa::gpu
