#pragma once
// MemoryPool: device memory for buffers and images, sub-allocated from large
// blocks, one list of blocks per memory type (docs/rendering.md, "GPU memory").
// A hand-written allocator because Debian 12 packages no VulkanMemoryAllocator.
//
// Each block is one vkAllocateMemory of blockSize() bytes with a RangeAllocator
// over it; a resource larger than half a block gets a dedicated allocation of
// its own. Blocks of host-visible types are mapped once, when they are made,
// and stay mapped. A block that empties is freed unless it is its type's only
// empty block (kept for the next load). Memory is the handle to one range.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gpu/range_allocator.hpp"
#include "gpu/vk.hpp"

namespace ossa::gpu {

class Device;
class MemoryPool;

/// One vkAllocateMemory shared by many resources.
struct MemoryBlock {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  std::uint32_t type = 0;
  void* mapped = nullptr;  ///< the whole block, for host-visible types
  RangeAllocator ranges;
};

/// One buffer's or image's memory: a range of a pool block, or a dedicated allocation.
/// Move-only; gives its range back to the pool when it goes.
class Memory {
 public:
  Memory() = default;
  Memory(Memory&& o) noexcept { *this = std::move(o); }
  Memory& operator=(Memory&& o) noexcept;
  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;
  ~Memory() { reset(); }
  void reset();
  VkDeviceMemory get() const { return memory_; }
  VkDeviceSize offset() const { return offset_; }  ///< where the resource binds inside get()
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }         ///< host address of offset() (host-visible types), else null

 private:
  friend class MemoryPool;
  MemoryBlock* block_ = nullptr;  ///< null: a dedicated allocation, freed with this
  MemoryPool* pool_ = nullptr;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize offset_ = 0, size_ = 0;
  void* mapped_ = nullptr;
};

class MemoryPool {
 public:
  static constexpr VkDeviceSize kBlockSize = VkDeviceSize(64) << 20;

  MemoryPool() = default;
  MemoryPool(const MemoryPool&) = delete;
  MemoryPool& operator=(const MemoryPool&) = delete;
  ~MemoryPool();  ///< frees every block (every Memory must be gone)

  /// Reads the memory types and bufferImageGranularity of `dev`'s physical device.
  void init(Device& dev);
  /// A range for `req` in memory type `type`: from a block with room, a new block, or a
  /// dedicated allocation; `linear` says a buffer (true) or an optimal-tiling image.
  /// Counts each vkAllocateMemory in the Device's counters. On failure nothing is allocated.
  Result<Memory> allocate(std::uint32_t type, const VkMemoryRequirements& req, bool linear,
                          const std::string& debug_name);
  /// Bytes of the blocks of memory type `type` (smaller than kBlockSize on a small heap).
  VkDeviceSize blockSize(std::uint32_t type) const;
  std::size_t blocks() const;  ///< blocks alive now, every type

 private:
  friend class Memory;
  void release(Memory& m);
  /// One vkAllocateMemory of `size` bytes of `type`, mapped when the type is host-visible.
  Result<std::pair<VkDeviceMemory, void*>> allocateDevice(std::uint32_t type, VkDeviceSize size, const std::string& name);
  void freeDevice(VkDeviceMemory memory, VkDeviceSize size);
  Result<Memory> fromBlocks(std::uint32_t type, const VkMemoryRequirements& req, RangeKind kind);

  Device* dev_ = nullptr;
  VkPhysicalDeviceMemoryProperties props_{};
  VkDeviceSize granularity_ = 1;
  std::vector<std::unique_ptr<MemoryBlock>> blocks_;
  mutable std::mutex mutex_;
};

}  // namespace ossa::gpu
