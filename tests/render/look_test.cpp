// What `ossa view`/`render` show by default, on real frames: MSAA against a
// supersampled reference, and golden images of the sample with shadows, ground,
// the studio environment's light, PBR Neutral tone mapping and 4x MSAA. Goldens live in tests/render/golden; OSSA_UPDATE_GOLDENS=1 rewrites them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "ossa/render/camera.hpp"
#include "ossa/render/environment.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/golden.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

/// The sample walking, framed with room for the ground, at clip time `t`.
struct Sample {
  std::shared_ptr<const ModelResources> model;
  World world;
  Entity root;
  Camera camera;
};

/// The sample under the studio environment (what `ossa view` and `render` light with).
void loadSample(gpu::Gpu& gpu, Sample& s) {
  ASSERT_TRUE(gpu.setEnvironment(environmentMaps(studioRadiance())).ok());
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  s.model = *model;
  s.root = spawnCharacter(s.world, s.model, Trs{}, s.model->findClip("walk"));
  updateScene(s.world, 0.0f);
  Orbit orbit = Orbit::framing(posedBounds(s.world), 0.8f, 0.6f, 0.3f);
  orbit.distance *= 1.15f;
  s.camera = orbit.camera();
}

gpu::ImageRgba8 frameAt(gpu::Gpu& gpu, Sample& s, float t, int w, int h, const RenderSettings& settings) {
  auto& p = s.world.get<AnimationPlayer>(s.root);
  p.time = p.clip->start() + t;
  p.playing = false;
  updateScene(s.world, 0.0f);
  SceneRenderer r;
  gpu::ImageRgba8 img;
  EXPECT_TRUE(r.renderOffscreen(gpu, s.world, s.camera, w, h, &img, settings).ok());
  return img;
}

/// The app's defaults: shadows and ground on, the studio's light (loadSample), PBR Neutral.
RenderSettings defaults() {
  RenderSettings r;
  r.shadows = true;
  r.ground = true;
  r.tonemap = gpu::Tonemap::neutral;
  return r;
}

// The reference: the same frame at 4x the size, each 4x4 block averaged in linear
// space. Along the silhouette (blocks with both background and character) 4x MSAA
// must be closer to it than 1 sample per pixel.
// GpuOptions::msaa = 0 is the device's default: 1 on a CPU device (lavapipe), 4 on a GPU
// (clamped like any count); an explicit count is kept.
TEST(RenderMsaa, ZeroPicksTheDevicesDefaultOneOnACpuDevice) {
  if (!gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine";
  for (int asked : {0, 4}) {
    gpu::GpuOptions o;
    o.msaa = asked;
    auto g = gpu::Gpu::create(o);
    ASSERT_TRUE(g) << g.error().str();
    const gpu::Gpu& gpu = **g;
    const bool llvmpipe = gpu.deviceName().find("llvmpipe") != std::string::npos;
    if (llvmpipe) {
      EXPECT_TRUE(gpu.cpuDevice()) << "lavapipe is VK_PHYSICAL_DEVICE_TYPE_CPU";
    }
    EXPECT_EQ(gpu.defaultMsaa(), gpu.cpuDevice() ? 1 : 4);
    const int want = asked == 0 ? gpu.defaultMsaa() : std::min(asked, gpu.maxMsaa());
    EXPECT_EQ(gpu.msaa(), want) << "asked " << asked << " on " << gpu.deviceName();
  }
}

TEST(RenderMsaa, FourSamplesAreCloserToASupersampledReferenceAlongSilhouettes) {
  OSSA_REQUIRE_GPU(gpu);
  if (gpu->maxMsaa() < 4) GTEST_SKIP() << "the device has no 4x MSAA";
  Sample s;
  loadSample(*gpu, s);
  if (HasFatalFailure()) return;
  RenderSettings look;  // no ground: the silhouette is against the clear colour
  look.clear_color = vec4(0, 0, 0, 1);
  constexpr int kN = 96, kS = 4;
  ASSERT_EQ(gpu->setMsaa(1), 1);
  const auto ref_hi = frameAt(*gpu, s, 0.4f, kN * kS, kN * kS, look);
  const auto one = frameAt(*gpu, s, 0.4f, kN, kN, look);
  ASSERT_EQ(gpu->setMsaa(4), 4);
  const auto four = frameAt(*gpu, s, 0.4f, kN, kN, look);
  test::dump(one, "msaa_1x");
  test::dump(four, "msaa_4x");
  double err1 = 0, err4 = 0;
  int edges = 0;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      vec3 sum(0.0f);
      int covered = 0;
      for (int j = 0; j < kS; ++j)
        for (int i = 0; i < kS; ++i) {
          const auto* p = ref_hi.at(x * kS + i, y * kS + j);
          covered += (p[0] | p[1] | p[2]) != 0;
          for (int k = 0; k < 3; ++k) sum[k] += test::fromSrgb(p[k] / 255.0f);
        }
      if (covered == 0 || covered == kS * kS) continue;  // not on the silhouette
      ++edges;
      const vec3 ref = test::displayed(sum / float(kS * kS)) * 255.0f;
      for (int k = 0; k < 3; ++k) {
        err1 += std::abs(one.at(x, y)[k] - ref[k]);
        err4 += std::abs(four.at(x, y)[k] - ref[k]);
      }
    }
  ASSERT_GT(edges, 100) << "too little silhouette to measure";
  err1 /= 3.0 * edges;
  err4 /= 3.0 * edges;
  RecordProperty("mae_1x", std::to_string(err1));
  RecordProperty("mae_4x", std::to_string(err4));
  EXPECT_LT(err4, 0.7 * err1) << "mean absolute error on " << edges << " silhouette pixels: 4x " << err4 << ", 1x "
                              << err1;
  test::expectNoValidationMessages(*gpu);
}

TEST(RenderGolden, SampleAtThreePosesWithShadowsGroundAndMsaa) {
  OSSA_REQUIRE_GPU(gpu);
  gpu->setMsaa(4);
  Sample s;
  loadSample(*gpu, s);
  if (HasFatalFailure()) return;
  for (float t : {0.0f, 0.4f, 0.8f}) {
    const auto img = frameAt(*gpu, s, t, 256, 256, defaults());
    test::compareWithGolden(img, "sample_walk_t" + std::to_string(int(std::lround(t * 10))));
  }
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
