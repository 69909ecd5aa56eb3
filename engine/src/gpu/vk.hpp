#pragma once
// Internal to engine/src/gpu: the one place that includes Vulkan.
// Move-only RAII owners for Vulkan objects (vkDestroy* lives only in the
// destroy traits below), error conversion and debug naming.
#include <vulkan/vulkan.h>

#include <string>
#include <utility>

#include "ossa/core/result.hpp"

namespace ossa::gpu {

std::string vkResultName(VkResult r);

inline Error vkError(VkResult r, const std::string& what) {
  Error e;
  e.code = r == VK_ERROR_DEVICE_LOST ? Errc::device_lost
         : (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) ? Errc::out_of_memory
                                                                                     : Errc::vulkan;
  e.message = what + " failed: " + vkResultName(r);
  e.vk_result = static_cast<int>(r);
  return e;
}

#define OSSA_VK(call, what)                                   \
  do {                                                        \
    VkResult ossa_vk_r_ = (call);                             \
    if (ossa_vk_r_ != VK_SUCCESS) return ::ossa::gpu::vkError(ossa_vk_r_, what); \
  } while (0)

template <class T>
struct DestroyTraits;

#define OSSA_DEVICE_OBJECT(Type, fn)                                              \
  template <>                                                                     \
  struct DestroyTraits<Type> {                                                    \
    static void destroy(VkDevice d, Type h) { fn(d, h, nullptr); }                \
  }
OSSA_DEVICE_OBJECT(VkBuffer, vkDestroyBuffer);
OSSA_DEVICE_OBJECT(VkImage, vkDestroyImage);
OSSA_DEVICE_OBJECT(VkImageView, vkDestroyImageView);
OSSA_DEVICE_OBJECT(VkDeviceMemory, vkFreeMemory);
OSSA_DEVICE_OBJECT(VkSampler, vkDestroySampler);
OSSA_DEVICE_OBJECT(VkRenderPass, vkDestroyRenderPass);
OSSA_DEVICE_OBJECT(VkFramebuffer, vkDestroyFramebuffer);
OSSA_DEVICE_OBJECT(VkPipeline, vkDestroyPipeline);
OSSA_DEVICE_OBJECT(VkPipelineLayout, vkDestroyPipelineLayout);
OSSA_DEVICE_OBJECT(VkDescriptorSetLayout, vkDestroyDescriptorSetLayout);
OSSA_DEVICE_OBJECT(VkDescriptorPool, vkDestroyDescriptorPool);
OSSA_DEVICE_OBJECT(VkShaderModule, vkDestroyShaderModule);
OSSA_DEVICE_OBJECT(VkCommandPool, vkDestroyCommandPool);
OSSA_DEVICE_OBJECT(VkFence, vkDestroyFence);
OSSA_DEVICE_OBJECT(VkSemaphore, vkDestroySemaphore);
OSSA_DEVICE_OBJECT(VkSwapchainKHR, vkDestroySwapchainKHR);
#undef OSSA_DEVICE_OBJECT

/// Owns one device-level Vulkan object.
template <class T>
class Owned {
 public:
  Owned() = default;
  Owned(VkDevice device, T handle) : device_(device), handle_(handle) {}
  Owned(Owned&& o) noexcept : device_(o.device_), handle_(std::exchange(o.handle_, VK_NULL_HANDLE)) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      reset();
      device_ = o.device_;
      handle_ = std::exchange(o.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { reset(); }
  void reset() {
    if (handle_ != VK_NULL_HANDLE) DestroyTraits<T>::destroy(device_, handle_);
    handle_ = VK_NULL_HANDLE;
  }
  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_ = VK_NULL_HANDLE;
};

/// Owns the instance (and its debug messenger), destroyed last.
class InstanceOwner {
 public:
  InstanceOwner() = default;
  InstanceOwner(const InstanceOwner&) = delete;
  InstanceOwner& operator=(const InstanceOwner&) = delete;
  ~InstanceOwner();
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
};

/// Owns the logical device, destroyed after every Owned<> that uses it.
class DeviceOwner {
 public:
  DeviceOwner() = default;
  DeviceOwner(const DeviceOwner&) = delete;
  DeviceOwner& operator=(const DeviceOwner&) = delete;
  ~DeviceOwner();
  VkDevice device = VK_NULL_HANDLE;
};

}  // namespace ossa::gpu
