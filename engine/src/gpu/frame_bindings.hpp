#pragma once
// What the passes and the recorder core declare about the frame's data: the per-frame
// buffers every frame slot allocates (PassBuilder::bindsBuffer, createsBuffer), set 0's
// bindings (bindsBuffer, bindsImage), and the images passes make and the layouts they
// write and read them in (PassBuilder::createsImage, reads). From these the set-0 layout
// (deriveFrameSetLayout), the slots' buffers and set 0 (FrameSlots) and the image transitions
// between passes (deriveTransitions) are derived; none of them names a binding or an image.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gpu/buffers.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

/// What the recorder copies into a slot besides the FrameDesc.
struct FrameExtras {
  std::uint32_t output_vertices = 0;  ///< write-back: vec4s the output buffer must hold
};

/// A per-frame buffer's mapped memory, as its fill sees it.
struct FrameBufferView {
  void* data = nullptr;
  std::uint32_t capacity = 0;  ///< elements
};

/// A per-frame buffer: every frame slot has one, host-visible and persistently mapped, that
/// grows by doubling (after the slot's fence) to what `count` asks of the frame.
struct FrameBufferDesc {
  std::size_t element_size = 0;
  std::uint32_t initial_capacity = 1;  ///< elements, at Gpu::create
  const char* name = "";               ///< what finds it (FrameSlots::find) and its debug name ("ossa.<name>")
  /// The elements a frame needs (at least 1 is kept); empty: initial_capacity, always.
  std::function<std::uint32_t(const FrameDesc&, const FrameExtras&)> count;
  /// Copies the frame's data in, after the growth; empty: the GPU writes it.
  std::function<void(const FrameBufferView&, const FrameDesc&)> fill;
};

/// A declared per-frame buffer: its index in every slot's table (FrameSlot::buffer).
struct FrameBufferHandle {
  static constexpr std::uint32_t kNone = ~0u;
  std::uint32_t index = kNone;
  bool valid() const { return index != kNone; }
};

/// A declared per-frame buffer and who declared it.
struct FrameBufferDecl {
  FrameBufferDesc desc;
  VkBufferUsageFlags usage = 0;
  std::string pass;
};

/// One set-0 binding as it was declared: a per-frame buffer or an image.
struct Set0Binding {
  std::uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  VkShaderStageFlags stages = 0;
  std::string pass;          ///< who declared it
  FrameBufferHandle buffer;  ///< a buffer binding's buffer
  std::function<VkDescriptorImageInfo()> image;  ///< an image binding's image, read each time set 0 is written
};

/// Everything declared for the frame slots, over every pass list (they share the slots).
struct FrameDecls {
  std::vector<Set0Binding> bindings;
  std::vector<FrameBufferDecl> buffers;  ///< buffers[h.index]
};

/// Set 0's layout bindings, one per declaration, by binding number. A binding declared twice
/// is an error naming both passes (and both descriptor types).
Result<std::vector<VkDescriptorSetLayoutBinding>> deriveFrameSetLayout(std::span<const Set0Binding> bindings);

/// How a pass uses an image it writes or reads: its layout, stages and access then.
enum class ImageUse : std::uint8_t {
  depth_attachment,  ///< written as the depth attachment of the pass's own render pass
  color_attachment,  ///< written as a colour attachment of the pass's own render pass
  sampled,           ///< read through a sampler (a set-0 image binding)
};
/// The layout an image is in while used as `use`.
VkImageLayout layoutOf(ImageUse use);

/// An image a pass creates (PassBuilder::createsImage) and writes as `written_as`.
struct PassImage {
  std::string name;
  VkImage image = VK_NULL_HANDLE;
  VkImageSubresourceRange range{};
  ImageUse written_as = ImageUse::color_attachment;
};

/// A layout change a pass's declarations call for: recorded before or after the pass.
struct ImageTransition {
  VkImage image = VK_NULL_HANDLE;
  VkImageSubresourceRange range{};
  LayoutChange change{};
};

}  // namespace ossa::gpu
