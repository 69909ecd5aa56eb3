#pragma once
// Internal state of ossa::gpu::Gpu. Member order is destruction order in
// reverse: the instance first, then the device, then everything created from it.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gpu/vk.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {

inline constexpr int kFramesInFlight = 2;

struct Buffer {
  Owned<VkBuffer> buffer;
  Owned<VkDeviceMemory> memory;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  ///< persistent mapping for host-visible buffers
};

struct Image {
  Owned<VkImage> image;
  Owned<VkDeviceMemory> memory;
  Owned<VkImageView> view;
  VkFormat format = VK_FORMAT_UNDEFINED;
  std::uint32_t width = 0, height = 0;
};

struct GpuMesh {
  Buffer vertices;
  Buffer indices;
  std::uint32_t vertex_count = 0;
  std::uint32_t index_count = 0;
};

struct GpuTexture {
  Image image;
  VkDescriptorSet set = VK_NULL_HANDLE;  ///< set 1, freed with the pool
};

/// Pipelines built against one render pass (offscreen and swapchain passes differ in format).
struct PipelineSet {
  VkRenderPass pass = VK_NULL_HANDLE;
  Owned<VkPipeline> skinned[2];  ///< [0] cull back, [1] no culling
  Owned<VkPipeline> statics[2];
  Owned<VkPipeline> lines;
};

/// Per frame in flight: command buffer, fence, the joint-palette storage buffer.
struct FrameSlot {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  Owned<VkFence> fence;
  Owned<VkSemaphore> image_acquired;
  Owned<VkSemaphore> render_done;
  Buffer palette;                 ///< host-visible std430 mat4[]; grown by doubling
  std::uint32_t palette_capacity = 0;
  Buffer lines;                   ///< host-visible LineVertex[]
  std::uint32_t line_capacity = 0;
  VkDescriptorSet set0 = VK_NULL_HANDLE;
  bool submitted = false;
};

struct OffscreenTarget {
  Image color;
  Image depth;
  Owned<VkFramebuffer> framebuffer;
  Buffer readback;
  int width = 0, height = 0;
};

struct Swapchain {
  Owned<VkSwapchainKHR> swapchain;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{0, 0};
  std::vector<VkImage> images;
  std::vector<Owned<VkImageView>> views;
  std::vector<Owned<VkFramebuffer>> framebuffers;
  Image depth;
  Buffer readback;       ///< last frame copy for screenshots
  bool has_frame = false;
};

struct Gpu::Impl {
  // Declared first, destroyed last.
  InstanceOwner inst;
  DeviceOwner dev;

  GpuOptions options;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props{};
  VkPhysicalDeviceMemoryProperties mem_props{};
  std::uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  bool validation = false;
  bool debug_utils = false;
  bool vertex_stores = false;

  PFN_vkSetDebugUtilsObjectNameEXT set_name = nullptr;

  mutable std::mutex stats_mutex;
  ValidationStats stats;
  GpuCounters counters;
  std::int64_t allocations_before_failure = -1;  ///< injectAllocationFailure(); -1 = off
  std::int64_t submits_before_device_lost = -1;  ///< injectDeviceLost(); -1 = off
  std::int64_t swapchains_before_failure = -1;   ///< injectSwapchainFailure(); -1 = off
  /// Counts down an injection: true when this call must fail.
  static bool injected(std::int64_t& remaining) {
    if (remaining == 0) return true;
    if (remaining > 0) --remaining;
    return false;
  }

  Owned<VkCommandPool> cmd_pool;
  Owned<VkDescriptorPool> desc_pool;
  Owned<VkDescriptorSetLayout> set0_layout;  ///< palette + write-back output
  Owned<VkDescriptorSetLayout> set1_layout;  ///< albedo texture
  Owned<VkPipelineLayout> pipeline_layout;
  Owned<VkPipelineLayout> line_layout;
  Owned<VkSampler> sampler;
  Owned<VkShaderModule> skinned_vs, static_vs, lit_fs, line_vs, line_fs;
  Owned<VkRenderPass> offscreen_pass;
  Owned<VkRenderPass> window_pass;
  Owned<VkPipeline> writeback;     ///< skinned.vert with WRITE_BACK, points, rasterizer discard
  PipelineSet offscreen_pipes;
  PipelineSet window_pipes;

  Buffer dummy_output;  ///< binding 1 when not writing back
  std::vector<std::unique_ptr<GpuMesh>> meshes;        ///< handle id - 1
  std::vector<std::unique_ptr<GpuTexture>> textures;   ///< handle id - 1; [0] is white
  std::array<FrameSlot, kFramesInFlight> frames;
  std::uint32_t frame_index = 0;
  OffscreenTarget offscreen;
  Swapchain swap;
  bool imgui = false;
  Owned<VkDescriptorPool> imgui_pool;

  ~Impl();

  // context.cpp
  Status createInstance();
  Status pickDevice();
  Status createDevice();
  void name(VkObjectType type, std::uint64_t handle, const std::string& n);
  template <class T>
  void name(VkObjectType type, T handle, const std::string& n) {
    name(type, reinterpret_cast<std::uint64_t>(handle), n);
  }

  // resources.cpp
  Result<std::uint32_t> memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const;
  Status allocate(VkMemoryRequirements req, VkMemoryPropertyFlags flags, Owned<VkDeviceMemory>& out,
                  const std::string& debug_name);
  Result<Buffer> createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible,
                              const std::string& debug_name);
  Result<Image> createImage(std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                            VkImageAspectFlags aspect, const std::string& debug_name);
  Status uploadToBuffer(Buffer& dst, const void* data, VkDeviceSize size);
  Status uploadToImage(Image& dst, const void* rgba, VkDeviceSize size);
  Result<VkCommandBuffer> beginOneShot();
  Status endOneShot(VkCommandBuffer cmd);
  Status createFrameSlots();
  Status ensurePalette(FrameSlot& slot, std::uint32_t mat4_count);
  Status ensureLines(FrameSlot& slot, std::uint32_t vertex_count);
  Result<TextureHandle> addTexture(const std::uint8_t* rgba, std::uint32_t w, std::uint32_t h,
                                   const std::string& debug_name);

  // pipelines.cpp
  Status createLayouts();
  Result<Owned<VkRenderPass>> createRenderPass(VkFormat color, VkImageLayout final_layout, const char* debug_name);
  Status createPipelines(PipelineSet& set, VkRenderPass pass, const char* tag);
  Status createWritebackPipeline();

  // frame.cpp
  Status ensureOffscreen(int w, int h);
  /// Resets and begins `cmd`, then begins `pass` clearing to `clear` and depth 1.
  Status beginScenePass(VkCommandBuffer cmd, VkRenderPass pass, VkFramebuffer framebuffer, VkExtent2D extent,
                        vec4 clear);
  Status recordScene(VkCommandBuffer cmd, FrameSlot& slot, const PipelineSet& pipes, const FrameDesc& frame,
                     VkExtent2D extent);
  Status uploadFrameData(FrameSlot& slot, const FrameDesc& frame);
  Status waitSlot(FrameSlot& slot);

  // window.cpp
  Status createSwapchain();
};

}  // namespace ossa::gpu
