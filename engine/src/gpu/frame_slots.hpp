#pragma once
// Frame slots: what each frame in flight owns — its command buffer, fence and
// semaphores, and the host-visible buffers the frame's data is copied into
// (joint palettes, the per-draw table, the per-frame uniforms, skeleton line
// vertices, the write-back output), all bound in its set-0 descriptor set.
// Buffers grow by doubling, only after the slot's fence has signalled; a
// failed growth keeps the old buffer and returns the error.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "gpu/buffers.hpp"
#include "gpu/environment_images.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resource_tables.hpp"

namespace ossa::gpu {

inline constexpr int kFramesInFlight = 2;

/// A host-visible, persistently mapped array that grows by doubling.
struct GrowableBuffer {
  Buffer buffer;
  std::uint32_t capacity = 0;  ///< elements
};

struct FrameSlot {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  Owned<VkFence> fence;
  Owned<VkSemaphore> image_acquired;  ///< window: the swapchain image may be written
  Owned<VkSemaphore> render_done;     ///< window: the image may be presented
  GrowableBuffer palette;             ///< binding 0: std430 mat4[]
  GrowableBuffer output;              ///< binding 1: write-back vec4[] (skinOnGpu)
  Buffer uniforms;                    ///< binding 2: FrameUniforms
  GrowableBuffer draws;               ///< binding 3: std430 DrawData[]
  GrowableBuffer lines;               ///< vertex buffer of LineVertex
  GrowableBuffer morph;               ///< binding 5: std430 uint[]: per draw (weights offset, stride), then the weights
  VkDescriptorSet set0 = VK_NULL_HANDLE;
  bool submitted = false;             ///< the fence will signal
  std::uint32_t index = 0;
};

/// An image a pass made, bound at `binding` of every slot's set 0 (PassBuilder::bindsImage).
struct SlotImageBinding {
  std::uint32_t binding = 0;
  VkDescriptorImageInfo image{};
};

/// What the recorder copies into a slot besides the FrameDesc.
struct FrameExtras {
  std::uint32_t output_vertices = 0;  ///< write-back: vec4s the output buffer must hold
};

class FrameSlots {
 public:
  /// Slots whose set 0 binds the passes' `images` (at most kMaxImageBindings) and `environment` at bindings 6 and 7.
  Status create(Device& dev, PipelineCache& pipes, std::span<const SlotImageBinding> images,
                const EnvironmentImages& environment);
  static constexpr std::size_t kMaxImageBindings = 8;
  /// Writes every slot's set 0 again (after the environment's images changed; no frame in flight).
  void rewriteSets();
  /// The slot the next frame records into.
  FrameSlot& current() { return slots_[next_]; }
  void advance() { next_ = (next_ + 1) % kFramesInFlight; }
  /// Waits for the slot's last submission.
  Status wait(FrameSlot& slot);
  /// The slot's FrameUniforms, in its mapped buffer: upload() writes them, then the passes add theirs.
  static FrameUniforms& uniforms(FrameSlot& slot) { return *static_cast<FrameUniforms*>(slot.uniforms.mapped); }
  /// Checks the frame against the tables and copies it into `slot` (grows buffers as needed).
  Status upload(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, const MeshTable& meshes,
                const TextureTable& textures);

 private:
  Status createSlot(FrameSlot& s, std::uint32_t i);
  Status grow(GrowableBuffer& b, std::uint32_t count, std::size_t element, VkBufferUsageFlags usage,
              const char* debug_name, bool& grown);
  Status growAll(FrameSlot& slot, std::uint32_t palettes, std::uint32_t draws, std::uint32_t outputs,
                 std::uint32_t lines, std::uint32_t morph_words, bool& grown);
  static void writeMorphs(FrameSlot& slot, const FrameDesc& frame);
  void writeUniforms(FrameSlot& slot, const FrameDesc& frame) const;
  void writeSet(const FrameSlot& s);
  static Status check(const FrameDesc& frame, const MeshTable& meshes, const TextureTable& textures);

  Device* dev_ = nullptr;
  PipelineCache* pipes_ = nullptr;
  std::vector<SlotImageBinding> images_;
  const EnvironmentImages* environment_ = nullptr;
  std::array<FrameSlot, kFramesInFlight> slots_;
  int next_ = 0;
};

}  // namespace ossa::gpu
