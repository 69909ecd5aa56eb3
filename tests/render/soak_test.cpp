// Soak: 5000 headless frames of 16 characters. Resident memory must not grow
// by more than 1 MiB after warm-up, the validation layer stays silent, and the
// per-frame work must not drift: no Vulkan allocation, buffer, mesh or texture
// appears after warm-up, and the last frames upload exactly as many palette
// bytes as the first ones. Under ASan (CI's second pass) the same frames run
// with LeakSanitizer and ASan as the memory checks.
//
// Frame CPU times are printed and recorded, not asserted: an earlier version
// asserted that the late median stayed under twice the early one, and CI's ASan
// pass failed it at 2.005x while a neighbour test loaded the 2-core machine
// (docs/reliability.md section 9). Timing belongs in bench/, not in a test.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <time.h>
#include <unistd.h>

#include "ossa/anim/systems.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

long residentBytes() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

/// CPU seconds of every thread of this process (lavapipe's rasterizer threads
/// included); unlike wall time it does not grow when other programs load the machine.
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Soak, FiveThousandFramesOfSixteenCharacters) {
  OSSA_REQUIRE_GPU(gpu);
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(*gpu, std::move(*asset));
  ASSERT_TRUE(model);
  World world;
  for (int i = 0; i < 16; ++i) {
    Trs t;
    t.translation = vec3(float(i % 4) - 1.5f, 0.0f, float(i / 4) - 1.5f);
    Entity e = spawnCharacter(world, *model, t, (*model)->clips[std::size_t(i) % (*model)->clips.size()]);
    world.get<AnimationPlayer>(e).time += 0.1f * float(i);
  }
  const Camera cam = Orbit{vec3(0, 0.9f, 0), 0.5f, 0.4f, 7.0f}.camera();
  SceneRenderer renderer;
  gpu::ImageRgba8 img;
  const int kFrames = std::getenv("OSSA_SOAK_FRAMES") ? std::atoi(std::getenv("OSSA_SOAK_FRAMES")) : 5000;
  constexpr int kWarmup = 300;
  ASSERT_GE(kFrames, kWarmup + 400) << "OSSA_SOAK_FRAMES: at least " << kWarmup + 400 << " frames";
  // Resident memory sampled every 50 frames; lavapipe and malloc make single
  // readings jumpy, so the peak of the first and of the last quarter after
  // warm-up are compared.
  std::vector<long> rss;
  std::vector<double> times;
  times.reserve(kFrames);
  const long window = std::min<long>(500, (kFrames - kWarmup) / 2);
  gpu::GpuCounters warm{}, early_end{}, late_start{};
  for (int f = 0; f < kFrames; ++f) {
    if (f == kWarmup) warm = gpu->counters();
    if (f == kWarmup + window) early_end = gpu->counters();
    if (f == kFrames - window) late_start = gpu->counters();
    const double t0 = processCpuSeconds();
    updateScene(world, 1.0f / 60.0f);
    if (f % 500 == 250) {
      // Switch clips now and then: crossfades must not leak either.
      for (auto [e, p] : world.view<AnimationPlayer>()) play(p, (*model)->clips[std::size_t(f / 500) % 3], 0.2f);
    }
    // Read back every 100th frame (the readback path is part of the soak).
    ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, cam, 96, 96, f % 100 == 0 ? &img : nullptr).ok()) << f;
    times.push_back(processCpuSeconds() - t0);
    if (f >= kWarmup && f % 50 == 0) rss.push_back(residentBytes());
  }
  gpu->waitIdle();
  const gpu::GpuCounters end = gpu->counters();
  EXPECT_EQ(end.device_allocations, warm.device_allocations) << "vkAllocateMemory after warm-up";
  EXPECT_EQ(end.buffer_creations, warm.buffer_creations) << "vkCreateBuffer after warm-up";
  EXPECT_EQ(end.device_memory_bytes, warm.device_memory_bytes) << "device memory grew after warm-up";
  EXPECT_EQ(end.meshes, warm.meshes);
  EXPECT_EQ(end.textures, warm.textures);
  const std::uint64_t early_bytes = early_end.palette_bytes_uploaded - warm.palette_bytes_uploaded;
  const std::uint64_t late_bytes = end.palette_bytes_uploaded - late_start.palette_bytes_uploaded;
  EXPECT_GT(early_bytes, 0u);
  EXPECT_EQ(late_bytes, early_bytes) << "palette bytes per " << window << " frames changed between the first and the last frames";
  ASSERT_GE(rss.size(), 8u);
  const std::size_t q = rss.size() / 4;
  const long growth = *std::max_element(rss.end() - static_cast<long>(q), rss.end()) -
                      *std::max_element(rss.begin(), rss.begin() + static_cast<long>(q));
  RecordProperty("rss_growth_bytes", std::to_string(growth));
#if defined(__SANITIZE_ADDRESS__)
  // Under ASan the freed-memory quarantine grows the resident set by design
  // (~2 MiB here); there LeakSanitizer checks these 5000 frames for leaks at exit
  // instead, and the normal build asserts the 1 MiB bound.
#else
  EXPECT_LE(growth, 1L << 20) << "resident memory grew by " << growth << " bytes after warm-up";
#endif
  const std::vector<double> early(times.begin() + kWarmup, times.begin() + kWarmup + window);
  const std::vector<double> late(times.end() - window, times.end());
  const double me = median(early), ml = median(late);
  std::printf("soak: rss growth %ld bytes, median frame %.3f ms CPU early, %.3f ms CPU late\n", growth, me * 1e3, ml * 1e3);
  RecordProperty("median_frame_cpu_ms_early", std::to_string(me * 1e3));
  RecordProperty("median_frame_cpu_ms_late", std::to_string(ml * 1e3));
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
