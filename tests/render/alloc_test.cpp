// Steady-state frames allocate nothing: after warm-up, 50 frames of 16
// characters (updateScene + SceneRenderer::renderOffscreen, with and without
// a read-back image that is reused) make no heap allocation on the frame's
// thread and no Vulkan memory allocation or buffer creation.
//
// Heap allocations are counted by replacing the global operator new of this
// executable (every test of test_render links it). The counter costs one
// relaxed atomic load per allocation while disarmed; only this test arms it.
// It counts per thread (the frame's thread is the one that must not
// allocate) and in total, so what the driver's own threads do is reported too.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/alloc_scene.hpp"

namespace {

std::atomic<bool> g_armed{false};
std::atomic<std::uint64_t> g_total{0};
thread_local std::uint64_t t_mine = 0;

inline void count() {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_total.fetch_add(1, std::memory_order_relaxed);
    ++t_mine;
  }
}

void* allocate(std::size_t n) {
  count();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(std::size_t n, std::align_val_t a) {
  count();
  void* p = nullptr;
  const std::size_t al = std::max(static_cast<std::size_t>(a), sizeof(void*));
  if (posix_memalign(&p, al, n ? n : 1) == 0) return p;
  throw std::bad_alloc();
}

/// Counts the allocations made on this thread (and on all threads) while alive.
struct AllocationScope {
  std::uint64_t mine0, total0;
  AllocationScope() : mine0(t_mine), total0(g_total.load()) { g_armed.store(true); }
  ~AllocationScope() { g_armed.store(false); }
  std::uint64_t mine() const { return t_mine - mine0; }
  std::uint64_t total() const { return g_total.load() - total0; }
};

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  count();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  count();
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) { return allocateAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocateAligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace ossa {
namespace {

TEST(RenderAlloc, CounterSeesAnAllocation) {
  AllocationScope scope;
  auto* v = new std::vector<int>(100);
  delete v;
  EXPECT_GE(scope.mine(), 2u);  // the vector object and its buffer
}

TEST(RenderAlloc, NoHeapOrVulkanAllocationsPerFrameAfterWarmUp) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  test::AllocScene scene;
  const std::string failed = test::makeAllocScene(scene);
  ASSERT_TRUE(failed.empty()) << failed;
  gpu::Gpu& gpu = *scene.gpu;
  const gpu::GpuCounters before = gpu.counters();
  std::uint64_t mine = 0, total = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < 50;) if (!scene.frame(i++)) break;
    mine = scope.mine();
    total = scope.total();
  }
  gpu.waitIdle();
  const gpu::GpuCounters after = gpu.counters();
  EXPECT_EQ(mine, 0u) << "heap allocations on the frame's thread over 50 frames";
  EXPECT_EQ(after.device_allocations, before.device_allocations) << "vkAllocateMemory during frames";
  EXPECT_EQ(after.buffer_creations, before.buffer_creations) << "vkCreateBuffer during frames";
  EXPECT_GT(after.palette_bytes_uploaded, before.palette_bytes_uploaded);
  EXPECT_GE(scene.renderer.paletteCount(), std::size_t{test::AllocScene::kCharacters});
  RecordProperty("heap_allocations_all_threads", static_cast<int>(total));
  std::printf("[ alloc    ] frame thread: %llu, all threads (driver included): %llu over 50 frames\n",
              static_cast<unsigned long long>(mine), static_cast<unsigned long long>(total));
}

}  // namespace
}  // namespace ossa
