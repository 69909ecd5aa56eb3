// ImGuiPass: the Dear ImGui overlay (ImGui::Render() already called), last, in
// targets that allow it (the window) and when the frame asks for it.
#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

class ImGuiPass final : public Pass {
 public:
  Status setup(PassBuilder& b) override {
    b.name("imgui");
    b.reads(kFrameOverlay);
    return {};
  }

  void record(const PassContext& ctx) const override {
    if (!ctx.overlay) return;
    if (ImDrawData* dd = ImGui::GetDrawData()) ImGui_ImplVulkan_RenderDrawData(dd, ctx.cmd);
  }
};

}  // namespace

std::unique_ptr<Pass> makeImGuiPass() { return std::make_unique<ImGuiPass>(); }

}  // namespace ossa::gpu
