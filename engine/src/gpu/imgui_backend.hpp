#pragma once
// The Dear ImGui Vulkan backend for a window target: its descriptor pool,
// font upload, shutdown. The overlay itself is drawn by ImGuiPass.
#include "gpu/device.hpp"
#include "gpu/window_target.hpp"

namespace ossa::gpu {

class ImGuiBackend {
 public:
  ImGuiBackend() = default;
  ImGuiBackend(const ImGuiBackend&) = delete;
  ImGuiBackend& operator=(const ImGuiBackend&) = delete;
  ~ImGuiBackend() { shutdown(); }
  /// Initializes the backend against the window's render pass (an ImGui context must exist).
  Status init(Device& dev, WindowTarget& window);
  void shutdown();
  void newFrame() const;
  bool active() const { return active_; }

 private:
  Device* dev_ = nullptr;
  WindowTarget* window_ = nullptr;
  Owned<VkDescriptorPool> pool_;
  bool active_ = false;
};

}  // namespace ossa::gpu
