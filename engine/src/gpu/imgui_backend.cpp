// The Dear ImGui Vulkan backend: init with a descriptor pool and the window's pass, fonts, shutdown.
#include "gpu/imgui_backend.hpp"

#include <algorithm>

#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include "gpu/staging_ring.hpp"
#include "ossa/core/log.hpp"

namespace ossa::gpu {
namespace {
void checkImGuiVk(VkResult r) {
  if (r != VK_SUCCESS) log::error("imgui vulkan backend: " + vkResultName(r));
}
}  // namespace

Status ImGuiBackend::init(Device& dev, WindowTarget& window) {
  if (!window.renderPass()) return makeError(Errc::invalid_argument, "initImGui needs a window");
  dev_ = &dev;
  window_ = &window;
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
  VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  ci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  ci.maxSets = 16;
  ci.poolSizeCount = 1;
  ci.pPoolSizes = &size;
  VkDescriptorPool pool;
  OSSA_VK(vkCreateDescriptorPool(dev.get(), &ci, nullptr, &pool), "vkCreateDescriptorPool (imgui)");
  pool_ = Owned<VkDescriptorPool>(dev.get(), pool);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = dev.instance();
  info.PhysicalDevice = dev.physical();
  info.Device = dev.get();
  info.QueueFamily = dev.queueFamily();
  info.Queue = dev.queue();
  info.DescriptorPool = pool;
  info.MinImageCount = 2;
  info.ImageCount = std::max<std::uint32_t>(window.imageCount(), 2);
  info.MSAASamples = window.samples();  // the window pass's
  info.CheckVkResultFn = checkImGuiVk;
  if (!ImGui_ImplVulkan_Init(&info, window.renderPass())) return makeError(Errc::vulkan, "ImGui_ImplVulkan_Init failed");
  active_ = true;
  window.imgui_active = true;
  auto cmd = dev.uploads().commands();
  if (!cmd) return cmd.error();
  ImGui_ImplVulkan_CreateFontsTexture(*cmd);
  OSSA_TRY(dev.uploads().finish());  // the font's staging buffer goes next
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return {};
}

void ImGuiBackend::newFrame() const {
  if (active_) ImGui_ImplVulkan_NewFrame();
}

void ImGuiBackend::shutdown() {
  if (!active_) return;
  dev_->waitIdle();
  ImGui_ImplVulkan_Shutdown();
  active_ = false;
  window_->imgui_active = false;
  pool_.reset();
}

}  // namespace ossa::gpu
