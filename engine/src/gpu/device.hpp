#pragma once
// Device: the Vulkan instance (with the validation messenger and, for a
// window, its surface), the chosen physical device, the graphics queue, the
// command pool, device memory (MemoryPool) and the upload batches
// (StagingRing). Everything else in the GPU layer is created from a Device and
// destroyed before it.
//
// Also here: what the validation layer said (ValidationStats), the counters
// the tests read (GpuCounters) and the failure injection of the test hooks
// (ossa/gpu/gpu_testing.hpp), because they all count device operations.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "gpu/memory_pool.hpp"
#include "gpu/vk.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

class StagingRing;

/// Test hooks (gpu_testing.hpp): how many more operations succeed before one fails; -1 = never.
struct FaultInjection {
  std::int64_t allocations = -1;  ///< memory requests (Device::allocate: every buffer and image)
  std::int64_t submits = -1;      ///< frame submissions (fail as VK_ERROR_DEVICE_LOST)
  std::int64_t swapchains = -1;   ///< swapchain creations (fail as VK_ERROR_SURFACE_LOST_KHR)
  /// Counts one operation down: true when this one must fail.
  static bool fire(std::int64_t& remaining) {
    if (remaining == 0) return true;
    if (remaining > 0) --remaining;
    return false;
  }
};

class Device {
 public:
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device();

  /// Instance, messenger, surface (when options.window), physical device, queue, command pool,
  /// memory pool, staging ring. After a failure the Device is partly built and must be destroyed.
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

  /// Memory of a type with `flags` for a buffer (`linear`) or an optimal-tiling image, from the
  /// pool (after the injection hook).
  Result<Memory> allocate(VkMemoryRequirements req, VkMemoryPropertyFlags flags, bool linear,
                          const std::string& debug_name);
  /// The upload batches: resource creation records its copies there; every queue submission
  /// of the GPU layer flushes them first.
  StagingRing& uploads() { return *staging_; }
  /// Submits the recorded uploads and waits until the device is idle.
  void waitIdle();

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
  MemoryPool memory_;                     ///< after the device, before anything allocated from it
  std::unique_ptr<StagingRing> staging_;  ///< its buffer comes from memory_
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
