#pragma once
// StagingRing: uploads batched through one persistently mapped host buffer.
//
// Resource creation copies its bytes into the ring (stage()) and records the
// copy into the open batch's command buffer (commands()). A batch is submitted
// with a fence of its own by flush(): every queue submission of the GPU layer
// flushes first (the frame's, FrameRecorder::submit; Device::waitIdle), so a
// resource created before a frame is ready when that frame draws: the batch
// ends with a memory barrier and the queue runs it first. When the ring has no
// room left the batch is submitted and the ring waits for its batches' fences
// and starts over; an upload larger than the whole ring gets a staging buffer
// of its own, freed with its batch. Nothing waits for the queue per resource.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "gpu/buffers.hpp"

namespace ossa::gpu {

/// Where stage() put the bytes, and the command buffer to record their copy into.
struct Staged {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
};

class StagingRing {
 public:
  static constexpr VkDeviceSize kCapacity = VkDeviceSize(16) << 20;

  StagingRing() = default;
  StagingRing(const StagingRing&) = delete;
  StagingRing& operator=(const StagingRing&) = delete;
  ~StagingRing();  ///< frees the command buffers (the Device has waited for the queue)

  /// The ring buffer of `capacity` bytes (host-visible, mapped).
  Status create(Device& dev, VkDeviceSize capacity);
  /// Copies `size` bytes of `data` into the ring for a copy the caller records into `cmd`.
  /// On failure nothing was staged (the open batch is as it was, or was submitted).
  Result<Staged> stage(const void* data, VkDeviceSize size);
  /// The open batch's command buffer (begun on first use), for uploads and layout changes.
  Result<VkCommandBuffer> commands();
  /// Submits the open batch with its fence (nothing when none is open) and retires finished
  /// batches. After a failed submit the batch is dropped: none of its copies will run.
  Status flush();
  /// flush() and waits for every batch's fence.
  Status finish();
  /// Frees the batches whose fence has signalled.
  void retire();
  std::uint64_t batchesSubmitted() const { return submitted_; }

 private:
  struct Batch {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    Owned<VkFence> fence;
    std::vector<Buffer> own_staging;  ///< uploads larger than the ring
  };
  Status submit();
  Status waitAll();
  void drop(Batch& b);
  Result<Owned<VkFence>> fence();

  Device* dev_ = nullptr;
  Buffer ring_;
  VkDeviceSize head_ = 0;                 ///< the next free byte; bytes before it belong to batches
  VkDeviceSize alignment_ = 16;           ///< of each staged range (texel copies need 4)
  std::optional<Batch> open_;
  std::deque<Batch> in_flight_;
  std::vector<Owned<VkFence>> spare_fences_;
  std::uint64_t submitted_ = 0;
};

/// Waits for the uploads of a half-built resource when its creation fails, before the
/// resource's buffers and images go (its copies may be in the open batch). Declare it
/// after the resource; call done() on success.
class UploadGuard {
 public:
  explicit UploadGuard(StagingRing& ring) : ring_(ring) {}
  UploadGuard(const UploadGuard&) = delete;
  UploadGuard& operator=(const UploadGuard&) = delete;
  ~UploadGuard() {
    if (!done_) (void)ring_.finish();
  }
  void done() { done_ = true; }

 private:
  StagingRing& ring_;
  bool done_ = false;
};

}  // namespace ossa::gpu
