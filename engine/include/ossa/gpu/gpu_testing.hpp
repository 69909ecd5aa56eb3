#pragma once
// Test hooks for the GPU layer's error paths: make device operations fail on
// purpose, as an exhausted or lost device would. Not part of the Gpu API a
// renderer uses; tests and the `ossa` program's $OSSA_INJECT_FAILURE use them.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu::testing {

/// After `n` more successful device memory requests (one per buffer or image,
/// whether a new memory block or a range of one serves it), every further one
/// fails with VK_ERROR_OUT_OF_DEVICE_MEMORY. A negative n turns it off.
void injectAllocationFailure(Gpu& gpu, std::int64_t n);
/// After `n` more successful frame submissions, submitting fails as if the
/// device were lost (Errc::device_lost, VK_ERROR_DEVICE_LOST).
void injectDeviceLost(Gpu& gpu, std::int64_t n);
/// After `n` more successful swapchain creations, creating the swapchain fails
/// (VK_ERROR_SURFACE_LOST_KHR), as on a lost window surface.
void injectSwapchainFailure(Gpu& gpu, std::int64_t n);
/// Graphics pipelines built so far, for every render pass (each key's on its first use, or with
/// GpuOptions::eager_pipelines the common keys when a render pass is made).
std::uint64_t pipelineBuilds(Gpu& gpu);
/// Mip levels of a texture's image (0 for an unknown handle): the chain made at upload.
std::uint32_t textureMipLevels(Gpu& gpu, TextureHandle texture);
/// One binding of set 0's layout, in Vulkan's numbers (VkDescriptorType, VkShaderStageFlags).
struct FrameSetBinding {
  std::uint32_t binding = 0;
  std::uint32_t descriptor_type = 0;
  std::uint32_t stages = 0;
};
/// Set 0's layout as the pipeline layout was made with it: derived from what the recorder
/// core and the passes of both pass lists declared.
std::vector<FrameSetBinding> frameSetBindings(Gpu& gpu);
/// One image layout change the recorder makes around a pass of the frame's pass list, in
/// Vulkan's numbers (VkImageLayout, VkPipelineStageFlags), derived from the declarations.
struct PassTransitionInfo {
  std::string pass;
  bool after = false;  ///< recorded after the pass (else before it)
  std::uint32_t from = 0, to = 0;
  std::uint32_t src_stages = 0, dst_stages = 0;
};
std::vector<PassTransitionInfo> frameTransitions(Gpu& gpu);
/// Applies an injection written as "allocation:N", "device_lost:N" or "swapchain:N".
Status injectFailure(Gpu& gpu, std::string_view spec);

}  // namespace ossa::gpu::testing
