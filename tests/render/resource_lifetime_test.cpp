// Model resources are released: loading the sample character, drawing it and
// dropping it 200 times in one Gpu brings the device memory in use and the
// process's resident memory back to their level after the first cycle, and a
// released handle is refused instead of drawing freed memory.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

/// Resident set size of this process in bytes (/proc/self/statm).
std::uint64_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096u;
}

/// One cycle: import, upload, spawn, draw a frame, drop everything.
void loadDrawRelease(gpu::Gpu& gpu) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  EXPECT_GT(gpu.counters().meshes, 0u) << "the model is on the GPU";
  World world;
  spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
  updateScene(world, 0.1f);
  SceneRenderer renderer;
  ASSERT_TRUE(renderer.renderOffscreen(gpu, world, Orbit::framing(posedBounds(world)).camera(), 64, 64, nullptr).ok());
}

TEST(ResourceLifetime, TwoHundredLoadReleaseCyclesReturnMemoryToItsLevel) {
  OSSA_REQUIRE_GPU(gpu);
  const gpu::GpuCounters empty = gpu->counters();
  loadDrawRelease(*gpu);
  if (HasFatalFailure()) return;
  gpu->waitIdle();
  const gpu::GpuCounters first = gpu->counters();
  const std::uint64_t rss_first = residentBytes();
  EXPECT_EQ(first.meshes, empty.meshes) << "the model's meshes were released";
  EXPECT_EQ(first.textures, empty.textures) << "the model's textures were released";
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kCycles = 40;  // the plain build runs 200; ASan makes each load several times slower
#else
  constexpr int kCycles = 200;
#endif
  for (int i = 1; i < kCycles; ++i) {
    loadDrawRelease(*gpu);
    if (HasFatalFailure()) return;
  }
  gpu->waitIdle();
  const gpu::GpuCounters last = gpu->counters();
  const std::uint64_t rss_last = residentBytes();
  std::printf("[ lifetime ] device memory in use: empty %llu, after 1 cycle %llu, after %d %llu bytes; "
              "resident: after 1 cycle %.1f MiB, after %d %.1f MiB\n",
              static_cast<unsigned long long>(empty.device_memory_bytes),
              static_cast<unsigned long long>(first.device_memory_bytes), kCycles,
              static_cast<unsigned long long>(last.device_memory_bytes), double(rss_first) / 1048576.0, kCycles,
              double(rss_last) / 1048576.0);
  EXPECT_EQ(last.device_memory_bytes, first.device_memory_bytes);
  EXPECT_EQ(last.meshes, empty.meshes);
  EXPECT_EQ(last.textures, empty.textures);
  // The heap keeps what a cycle freed for the next one (keepFrameMemoryInHeap), so
  // resident memory stays flat rather than dropping; a leak of one model per cycle
  // (~several MiB of meshes, textures and asset data) would add hundreds of MiB.
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_LE(rss_last, rss_first + (8u << 20)) << "resident memory grew over 199 cycles";
#else
  // ASan keeps freed memory in its quarantine (256 MiB by default), so resident
  // memory says nothing there; LeakSanitizer checks for leaks in that build instead.
  (void)rss_last;
#endif
  test::expectNoValidationMessages(*gpu);
}

TEST(ResourceLifetime, AReleasedMeshIsRefusedAndItsSlotReusedUnderANewHandle) {
  OSSA_REQUIRE_GPU(gpu);
  MeshData m;
  m.name = "tri";
  m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0}};
  m.indices = {0, 1, 2};
  auto a = gpu->createMesh(m);
  ASSERT_TRUE(a);
  EXPECT_EQ(gpu->counters().meshes, 1u);
  gpu->destroyMesh(*a);
  EXPECT_EQ(gpu->counters().meshes, 0u);
  EXPECT_EQ(gpu->meshVertexCount(*a), 0u);
  auto b = gpu->createMesh(m);
  ASSERT_TRUE(b);
  EXPECT_NE(a->id, b->id) << "a reused slot gets a new generation";
  const mat4 palette(1.0f);
  gpu::DrawItem d{*a, {}, vec4(1), 0, 1, 1, true};
  gpu::FrameDesc f;
  f.draws = std::span<const gpu::DrawItem>(&d, 1);
  f.palettes = std::span<const mat4>(&palette, 1);
  auto st = gpu->renderOffscreen(f, 16, 16, nullptr);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::invalid_argument);
  d.mesh = *b;
  EXPECT_TRUE(gpu->renderOffscreen(f, 16, 16, nullptr).ok());
  gpu->destroyMesh(*a);  // twice: ignored
  test::expectNoValidationMessages(*gpu);
}

TEST(ResourceLifetime, GpuResourcesOutlivingTheGpuDoNothing) {
  std::unique_ptr<gpu::GpuResources> owner;
  {
    OSSA_REQUIRE_GPU(gpu);
    MeshData m;
    m.name = "tri";
    m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0}};
    m.indices = {0, 1, 2};
    auto mesh = gpu->createMesh(m);
    ASSERT_TRUE(mesh);
    owner = std::make_unique<gpu::GpuResources>(*gpu);
    owner->own(*mesh);
  }
  owner.reset();  // the Gpu is gone: nothing to release, no crash
  SUCCEED();
}

}  // namespace
}  // namespace ossa
