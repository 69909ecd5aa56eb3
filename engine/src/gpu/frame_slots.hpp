#pragma once
// Frame slots: what each frame in flight owns — its command buffer, fence and
// semaphores, and a host-visible buffer for each per-frame buffer the passes and the
// recorder core declared (FrameDecls), with its set-0 descriptor set written from the
// declared bindings. Buffers grow by doubling, only after the slot's fence has
// signalled; a failed growth keeps the old buffer and returns the error.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "gpu/buffers.hpp"
#include "gpu/frame_bindings.hpp"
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
  std::vector<GrowableBuffer> buffers;  ///< the declared per-frame buffers, by FrameBufferHandle
  VkDescriptorSet set0 = VK_NULL_HANDLE;
  bool submitted = false;             ///< the fence will signal
  std::uint32_t index = 0;
  /// The declared buffer `h` (PassBuilder::bindsBuffer, createsBuffer).
  const GrowableBuffer& buffer(FrameBufferHandle h) const { return buffers[h.index]; }
};

class FrameSlots {
 public:
  /// Slots with a buffer for each of `decls.buffers` and set 0 (pipes.frameSetLayout()) binding
  /// `decls.bindings` (at most kMaxBindings).
  Status create(Device& dev, PipelineCache& pipes, const FrameDecls& decls);
  static constexpr std::size_t kMaxBindings = 16;
  /// The declared buffer named `name` (FrameBufferDesc::name), or an invalid handle.
  FrameBufferHandle find(std::string_view name) const;
  /// Writes every slot's set 0 again (after a bound image changed; no frame in flight).
  void rewriteSets();
  /// The slot the next frame records into.
  FrameSlot& current() { return slots_[next_]; }
  void advance() { next_ = (next_ + 1) % kFramesInFlight; }
  /// Waits for the slot's last submission.
  Status wait(FrameSlot& slot);
  /// Checks the frame against the tables, grows each buffer of `slot` to what the frame needs
  /// (FrameBufferDesc::count) and fills it (FrameBufferDesc::fill).
  Status upload(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, const MeshTable& meshes,
                const TextureTable& textures);

 private:
  Status createSlot(FrameSlot& s, std::uint32_t i);
  Status grow(GrowableBuffer& b, const FrameBufferDecl& decl, std::uint32_t count, bool& grown);
  Status growAll(FrameSlot& slot, const FrameDesc& frame, const FrameExtras& extras, bool& grown);
  void writeSet(const FrameSlot& s);
  static Status check(const FrameDesc& frame, const MeshTable& meshes, const TextureTable& textures);

  Device* dev_ = nullptr;
  PipelineCache* pipes_ = nullptr;
  FrameDecls decls_;
  std::array<FrameSlot, kFramesInFlight> slots_;
  int next_ = 0;
};

}  // namespace ossa::gpu
