// Steady-state frames allocate nothing, counted at malloc on every thread: this
// executable defines malloc, calloc, realloc, posix_memalign, aligned_alloc and
// memalign (forwarding to glibc's __libc_* entry points) and operator new, so every
// allocation of the process reaches the counter, C code and the driver's threads
// included. An allocation is the engine's when its caller (the return address of
// malloc or operator new) lies in this executable's code, where the engine's static
// libraries are linked; the Vulkan loader, lavapipe and libstdc++'s own internals are
// shared libraries. Over 50 frames of support/alloc_scene.hpp's scene the engine must
// allocate nothing on any thread; what the driver allocates is printed.
//
// Not built under the sanitizers: AddressSanitizer owns malloc there.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "support/alloc_scene.hpp"

extern "C" {
extern const char __executable_start[];
extern const char etext[];
}

namespace {

std::atomic<bool> g_armed{false};
std::atomic<std::uint64_t> g_all{0}, g_ours{0};
thread_local std::uint64_t t_all = 0;

/// Counts what happens while it lives.
struct Counting {
  std::uint64_t all0 = g_all.load(), ours0 = g_ours.load(), mine0 = t_all;
  Counting() { g_armed = true; }
  ~Counting() { g_armed = false; }
  std::uint64_t all() const { return g_all.load() - all0; }
  std::uint64_t ours() const { return g_ours.load() - ours0; }
  std::uint64_t mine() const { return t_all - mine0; }
};

}  // namespace

void allocNote(const void* caller);
void allocNote(const void* caller) {
  if (!g_armed.load(std::memory_order_relaxed)) return;
  g_all.fetch_add(1, std::memory_order_relaxed);
  ++t_all;
  const char* c = static_cast<const char*>(caller);
  if (c >= __executable_start && c < etext) g_ours.fetch_add(1, std::memory_order_relaxed);
}

#include "support/malloc_interpose.hpp"

namespace ossa {
namespace {

[[gnu::noinline]] void* engineSideMalloc(std::size_t n) { return std::malloc(n); }

TEST(AllThreadsAlloc, TheCounterSeesEveryThreadAndTellsTheEngineFromLibraries) {
  void* a = nullptr;
  char* b = nullptr;
  std::uint64_t all = 0, ours = 0, mine = 0;
  {
    Counting c;
    std::thread t([&] { a = engineSideMalloc(64); });
    t.join();
    b = strdup("a library's own malloc");  // libc calls malloc: not the engine's
    all = c.all();
    ours = c.ours();
    mine = c.mine();
  }
  std::free(a);
  std::free(b);
  EXPECT_GE(ours, 1u) << "the other thread's malloc from this executable";
  EXPECT_GE(all, ours + 1) << "strdup's malloc counts for all, not for the engine";
  EXPECT_GE(mine, 1u) << "strdup ran on this thread";
}

TEST(AllThreadsAlloc, TheEngineAllocatesNothingPerFrameOnAnyThread) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  test::AllocScene scene;
  const std::string failed = test::makeAllocScene(scene);
  ASSERT_TRUE(failed.empty()) << failed;
  std::uint64_t all = 0, ours = 0, mine = 0;
  {
    Counting c;
    for (int i = 0; i < 50;) if (!scene.frame(i++)) break;
    all = c.all();
    ours = c.ours();
    mine = c.mine();
  }
  EXPECT_EQ(ours, 0u) << "allocations by the engine's code, any thread, over 50 frames";
  std::printf("[ alloc    ] 50 frames: engine %llu; every allocation of the process %llu (frame thread %llu), "
              "the rest by the Vulkan loader and lavapipe\n",
              static_cast<unsigned long long>(ours), static_cast<unsigned long long>(all),
              static_cast<unsigned long long>(mine));
}

}  // namespace
}  // namespace ossa
