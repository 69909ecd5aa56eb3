// Soak: 5000 headless frames of 16 characters. Resident memory must not grow
// by more than 1 MiB after warm-up, the validation layer stays silent and
// frame times stay stable (CPU time of the whole process per frame, so that
// other processes on a busy machine do not count). Under ASan (CI's second pass) the same frames run
// with LeakSanitizer and ASan as the memory checks.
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
  for (int f = 0; f < kFrames; ++f) {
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
  const long window = std::min<long>(500, (kFrames - kWarmup) / 2);
  const std::vector<double> early(times.begin() + kWarmup, times.begin() + kWarmup + window);
  const std::vector<double> late(times.end() - window, times.end());
  const double me = median(early), ml = median(late);
  std::printf("soak: rss growth %ld bytes, median frame %.3f ms CPU early, %.3f ms CPU late\n", growth, me * 1e3, ml * 1e3);
  EXPECT_LT(ml, me * 2.0) << "frame time drifted from " << me << " s to " << ml << " s";
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
