// MemoryPool: blocks per memory type, ranges inside them, dedicated allocations for big resources.
#include "gpu/memory_pool.hpp"

#include <algorithm>
#include <utility>

#include "gpu/device.hpp"

namespace ossa::gpu {

Memory& Memory::operator=(Memory&& o) noexcept {
  if (this != &o) {
    reset();
    block_ = std::exchange(o.block_, nullptr);
    pool_ = std::exchange(o.pool_, nullptr);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    offset_ = std::exchange(o.offset_, 0);
    size_ = std::exchange(o.size_, 0);
    mapped_ = std::exchange(o.mapped_, nullptr);
  }
  return *this;
}

void Memory::reset() {
  if (pool_ && memory_ != VK_NULL_HANDLE) pool_->release(*this);
  block_ = nullptr;
  pool_ = nullptr;
  memory_ = VK_NULL_HANDLE;
  offset_ = size_ = 0;
  mapped_ = nullptr;
}

MemoryPool::~MemoryPool() {
  for (const auto& b : blocks_) freeDevice(b->memory, b->ranges.size());
}

void MemoryPool::init(Device& dev) {
  dev_ = &dev;
  vkGetPhysicalDeviceMemoryProperties(dev.physical(), &props_);
  granularity_ = std::max<VkDeviceSize>(dev.properties().limits.bufferImageGranularity, 1);
}

VkDeviceSize MemoryPool::blockSize(std::uint32_t type) const {
  const VkDeviceSize heap = props_.memoryHeaps[props_.memoryTypes[type].heapIndex].size;
  return std::max<VkDeviceSize>(std::min(kBlockSize, heap / 8), VkDeviceSize(1) << 20);
}

std::size_t MemoryPool::blocks() const {
  std::lock_guard lock(mutex_);
  return blocks_.size();
}

Result<std::pair<VkDeviceMemory, void*>> MemoryPool::allocateDevice(std::uint32_t type, VkDeviceSize size,
                                                                     const std::string& name) {
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = size;
  ai.memoryTypeIndex = type;
  VkDeviceMemory mem;
  OSSA_VK(vkAllocateMemory(dev_->get(), &ai, nullptr, &mem), "vkAllocateMemory for " + name);
  ++dev_->counters.device_allocations;
  dev_->counters.device_memory_bytes += size;
  dev_->name(VK_OBJECT_TYPE_DEVICE_MEMORY, mem, name);
  void* mapped = nullptr;
  if (props_.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    if (VkResult r = vkMapMemory(dev_->get(), mem, 0, VK_WHOLE_SIZE, 0, &mapped); r != VK_SUCCESS) {
      freeDevice(mem, size);
      return vkError(r, "vkMapMemory for " + name);
    }
  }
  return std::pair{mem, mapped};
}

void MemoryPool::freeDevice(VkDeviceMemory memory, VkDeviceSize size) {
  vkFreeMemory(dev_->get(), memory, nullptr);  // unmaps a mapped block too
  dev_->counters.device_memory_bytes -= size;
}

Result<Memory> MemoryPool::fromBlocks(std::uint32_t type, const VkMemoryRequirements& req, RangeKind kind) {
  Memory m;
  auto take = [&](MemoryBlock& b) {
    auto offset = b.ranges.allocate(req.size, req.alignment, kind);
    if (!offset) return false;
    m.block_ = &b;
    m.memory_ = b.memory;
    m.offset_ = *offset;
    m.mapped_ = b.mapped ? static_cast<char*>(b.mapped) + *offset : nullptr;
    return true;
  };
  for (const auto& b : blocks_)
    if (b->type == type && take(*b)) break;
  if (!m.block_) {
    const VkDeviceSize size = blockSize(type);
    auto mem = allocateDevice(type, size, "ossa.memory.type" + std::to_string(type) + ".block" + std::to_string(blocks_.size()));
    if (!mem) return mem.error();
    blocks_.push_back(std::make_unique<MemoryBlock>(MemoryBlock{mem->first, type, mem->second, RangeAllocator(size, granularity_)}));
    if (!take(*blocks_.back()))  // an empty block holds anything up to half its size
      return makeError(Errc::vulkan, "a new memory block does not hold " + std::to_string(req.size) + " bytes");
  }
  m.pool_ = this;
  m.size_ = req.size;
  return m;
}

Result<Memory> MemoryPool::allocate(std::uint32_t type, const VkMemoryRequirements& req, bool linear,
                                    const std::string& debug_name) {
  std::lock_guard lock(mutex_);
  if (req.size <= blockSize(type) / 2) return fromBlocks(type, req, linear ? RangeKind::linear : RangeKind::optimal);
  auto mem = allocateDevice(type, req.size, debug_name + ".memory");
  if (!mem) return mem.error();
  Memory m;
  m.pool_ = this;
  m.memory_ = mem->first;
  m.mapped_ = mem->second;
  m.size_ = req.size;
  return m;
}

void MemoryPool::release(Memory& m) {
  std::lock_guard lock(mutex_);
  if (!m.block_) {
    freeDevice(m.memory_, m.size_);
    return;
  }
  MemoryBlock& b = *m.block_;
  b.ranges.free(m.offset_);
  if (!b.ranges.empty()) return;
  // Keep one empty block per type for the next load; free the others.
  const bool other_empty = std::any_of(blocks_.begin(), blocks_.end(), [&](const auto& o) {
    return o.get() != &b && o->type == b.type && o->ranges.empty();
  });
  if (!other_empty) return;
  freeDevice(b.memory, b.ranges.size());
  std::erase_if(blocks_, [&](const auto& o) { return o.get() == &b; });
}

}  // namespace ossa::gpu
