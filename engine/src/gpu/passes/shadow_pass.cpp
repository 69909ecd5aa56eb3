// ShadowPass: every DrawItem's depth as the key light sees it, into the shadow
// map (its own attachment, before the target's render pass). Only when
// FrameDesc::shadows is on; ScenePass, BlendPass and GroundPass then sample it
// with PCF. Opaque draws are depth only; mask and blended draws alpha-test their
// texels (shadow_cutout.frag), so a cutout's transparent texels cast no shadow.
// Everything about shadows outside the shaders and the pipeline key is here and
// in shadow_map.*: the map itself, its set-0 binding, its transitions (declared:
// createsImage, and the readers' reads) and the shadow fields of FrameUniforms.
#include "gpu/pass.hpp"
#include "gpu/shadow_map.hpp"

namespace ossa::gpu {
namespace {

constexpr std::uint32_t kShadowMapBinding = 4;  ///< set 0 (common.glsl's shadow_map)
constexpr float kShadowBias = 0.0015f;          ///< shadow.glsl's depth bias, in light clip space

class ShadowPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("shadow");
    b.drawsInto(PassAttachments::own);
    b.reads(kFrameDraws);
    b.reads(kFramePalettes);
    OSSA_TRY(map_.create(b.device(), b.pipelines()));
    // Written as the depth attachment; the readers' reads("shadow_map") sample it in the fragment shader.
    b.createsImage("shadow_map", map_.image(), {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1}, ImageUse::depth_attachment);
    b.bindsImage(kShadowMapBinding, VK_SHADER_STAGE_FRAGMENT_BIT, [this] {
      return VkDescriptorImageInfo{map_.sampler(), map_.view(), layoutOf(ImageUse::sampled)};
    });
    return {};
  }

  bool active(const FrameDesc& frame) const override { return frame.shadows; }

  void writeUniforms(const FrameDesc& frame, FrameUniforms& u) const override {
    u.shadow_view_proj = frame.shadow_view_proj;
    u.shadow_params = vec4(frame.shadows ? 1.0f : 0.0f, kShadowBias, 1.0f / float(kShadowMapSize), 0.0f);
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->shadows ? prepareMeshDraws(ctx, cache, map_.pipelines(), pick) : Status{};
  }

  void record(const PassContext& ctx) const override {  // when active(): FrameDesc::shadows
    begin(ctx);
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ctx.cache->layout(), 0, 1, &ctx.slot->set0, 0,
                            nullptr);
    recordMeshDraws(ctx, map_.pipelines(), pick, true);  // each draw's depth-only level (DrawItem::shadow_lod)
    vkCmdEndRenderPass(ctx.cmd);
  }

 private:
  static bool pick(const FrameDesc&, const DrawItem& d, PipelineKey& key) {
    if (!(d.visibility & kVisibleShadow)) return false;
    key = meshKey(d.skinned, d.palette_layout, false, d.shading.alpha_mode, false);  // the set makes it depth-only
    return true;
  }

  void begin(const PassContext& ctx) const {
    VkClearValue clear;
    clear.depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = map_.pass();
    rp.framebuffer = map_.framebuffer();
    rp.renderArea = {{0, 0}, {kShadowMapSize, kShadowMapSize}};
    rp.clearValueCount = 1;
    rp.pClearValues = &clear;
    vkCmdBeginRenderPass(ctx.cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport vp{0.0f, 0.0f, float(kShadowMapSize), float(kShadowMapSize), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {kShadowMapSize, kShadowMapSize}};
    vkCmdSetViewport(ctx.cmd, 0, 1, &vp);
    vkCmdSetScissor(ctx.cmd, 0, 1, &scissor);
  }

  ShadowMap map_;  ///< the depth image, its render pass, framebuffer, compare sampler and pipelines
};

}  // namespace

std::unique_ptr<Pass> makeShadowPass() { return std::make_unique<ShadowPass>(); }

}  // namespace ossa::gpu
