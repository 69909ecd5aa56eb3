#pragma once
// Device: the Vulkan instance (with the validation messenger and, for a
// window, its surface), the chosen physical device, the graphics queue, the
// command pool and device memory allocation. Everything else in the GPU layer
// is created from a Device and destroyed before it.
//
// Also here: what the validation layer said (ValidationStats), the counters
// the tests read (GpuCounters) and the failure injection of the test hooks
// (ossa/gpu/gpu_testing.hpp), because they all count device operations.
#include <cstdint>
#include <mutex>
#include <string>

#include "gpu/vk.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

/// Test hooks (gpu_testing.hpp): how many more operations succeed before one fails; -1 = never.
struct FaultInjection {
  std::int64_t allocations = -1;  ///< vkAllocateMemory calls
  std::int64_t submits = -1;      ///< frame submissions (fail as VK_ERROR_DEVICE_LOST)
  std::int64_t swapchains = -1;   ///< swapchain creations (fail as VK_ERROR_SURFACE_LOST_KHR)
  /// Counts one operation down: true when this one must fail.
  static bool fire(std::int64_t& remaining) {
    if (remaining == 0) return true;
    if (remaining > 0) --remaining;
    return false;
  }
};

/// One block of device memory; frees itself and keeps the in-use byte count.
class Memory {
 public:
  Memory() = default;
  Memory(VkDevice device, VkDeviceMemory memory, VkDeviceSize size, std::uint64_t* in_use);
  Memory(Memory&& o) noexcept;
  Memory& operator=(Memory&& o) noexcept;
  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;
  ~Memory() { reset(); }
  void reset();
  VkDeviceMemory get() const { return memory_.get(); }

 private:
  Owned<VkDeviceMemory> memory_;
  VkDeviceSize size_ = 0;
  std::uint64_t* in_use_ = nullptr;  ///< the Device's counter (outlives every Memory)
};

class Device {
 public:
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device();

  /// Instance, messenger, surface (when options.window), physical device, queue, command pool.
  /// After a failure the Device is partly built and must be destroyed.
  Status create(const GpuOptions& options);

  VkInstance instance() const { return inst_.instance; }
  VkSurfaceKHR surface() const { return inst_.surface; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice get() const { return dev_.device; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queueFamily() const { return queue_family_; }
  VkCommandPool commandPool() const { return cmd_pool_.get(); }
  const VkPhysicalDeviceProperties& properties() const { return props_; }
  bool vertexStores() const { return vertex_stores_; }  ///< vertexPipelineStoresAndAtomics (GPU read-back)

  /// Allocates memory of a type with `flags` (after the injection hook).
  Result<Memory> allocate(VkMemoryRequirements req, VkMemoryPropertyFlags flags, const std::string& debug_name);
  /// Records and submits `cmd` built by beginOneShot(), waits for the queue, frees it.
  Result<VkCommandBuffer> beginOneShot();
  Status endOneShot(VkCommandBuffer cmd);
  void waitIdle() const;

  /// Debug name (VK_EXT_debug_utils) for a capture or a validation message.
  void name(VkObjectType type, std::uint64_t handle, const std::string& n) const;
  template <class T>
  void name(VkObjectType type, T handle, const std::string& n) const {
    name(type, reinterpret_cast<std::uint64_t>(handle), n);
  }

  ValidationStats stats() const;
  void onValidationMessage(bool error, const char* message);

  GpuCounters counters;       ///< read by Gpu::counters()
  FaultInjection faults;      ///< set by the test hooks

 private:
  Status createInstance(const GpuOptions& options);
  Status pickPhysical(const GpuOptions& options);
  Status createLogical();
  Result<std::uint32_t> memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const;

  // Declared first, destroyed last.
  InstanceOwner inst_;
  DeviceOwner dev_;
  Owned<VkCommandPool> cmd_pool_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props_{};
  VkPhysicalDeviceMemoryProperties mem_props_{};
  std::uint32_t queue_family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  bool validation_ = false;
  bool debug_utils_ = false;
  bool vertex_stores_ = false;
  PFN_vkSetDebugUtilsObjectNameEXT set_name_ = nullptr;
  mutable std::mutex stats_mutex_;
  ValidationStats stats_;
};

}  // namespace ossa::gpu
