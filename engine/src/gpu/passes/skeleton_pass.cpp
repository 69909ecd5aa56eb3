// SkeletonPass: the skeleton overlay (FrameDesc::lines), over the meshes, without depth test.
#include <cstring>

#include "gpu/pass.hpp"
#include "gpu/shaders.hpp"

OSSA_DECLARE_SPV(ossa_spv_line_vert)
OSSA_DECLARE_SPV(ossa_spv_line_frag)

namespace ossa::gpu {
namespace {

class SkeletonPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("skeleton");
    b.reads(kFrameLines);
    lines_ = b.createsBuffer({sizeof(LineVertex), 256, "lines",
                              [](const FrameDesc& f, const FrameExtras&) { return static_cast<std::uint32_t>(f.lines.size()); },
                              [](const FrameBufferView& v, const FrameDesc& f) {
                                if (!f.lines.empty()) std::memcpy(v.data, f.lines.data(), f.lines.size_bytes());
                              }},
                             VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const ShaderCode vs = OSSA_SHADER(line_vert), fs = OSSA_SHADER(line_frag);
    auto key = b.pipelines().addProgram({"skeleton", &vs, &fs, VertexSource::lines, VK_PRIMITIVE_TOPOLOGY_LINE_LIST, false});
    if (!key) return key.error();
    key_ = *key;
    return {};
  }

  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return ctx.frame->lines.empty() ? Status{} : cache.require(*ctx.pipelines, key_);
  }

  void record(const PassContext& ctx) const override {
    if (ctx.frame->lines.empty()) return;
    bindProgram(ctx, key_);
    const VkDeviceSize zero = 0;
    const VkBuffer lb = ctx.slot->buffer(lines_).buffer.buffer.get();
    vkCmdBindVertexBuffers(ctx.cmd, 0, 1, &lb, &zero);
    vkCmdDraw(ctx.cmd, static_cast<std::uint32_t>(ctx.frame->lines.size()), 1, 0, 0);
  }

 private:
  PipelineKey key_;
  FrameBufferHandle lines_;  ///< FrameDesc::lines, each frame
};

}  // namespace

std::unique_ptr<Pass> makeSkeletonPass() { return std::make_unique<SkeletonPass>(); }

}  // namespace ossa::gpu
