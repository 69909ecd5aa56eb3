#pragma once
// Process-wide allocator settings for programs that render frames.

namespace ossa {

/// Keeps the memory that a frame frees in the C heap for the next frame.
///
/// The CPU Vulkan driver lavapipe allocates and frees scratch buffers of several
/// MiB on every frame. glibc's defaults then hand that memory back to the
/// kernel at each free (mmap'd blocks, or trimming the top of the heap) and
/// page-fault it in again on the next frame; on a 16-character frame that makes
/// the frame 6x slower, mostly in kernel time (docs/performance.md). This
/// raises glibc's mmap threshold to 32 MiB and its trim threshold to 64 MiB,
/// so such blocks are reused instead. Peak memory stays the same; at most 64
/// MiB of freed memory stays resident.
///
/// Call it once at the start of main(); `ossa`, the tests and the benchmarks
/// do. It does nothing with a C library other than glibc. Returns true when
/// the settings were applied.
bool keepFrameMemoryInHeap();

}  // namespace ossa
