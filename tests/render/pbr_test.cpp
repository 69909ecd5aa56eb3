// The metallic-roughness BRDF and image-based lighting on real frames: spheres under one
// directional light against the BRDF evaluated here (support/brdf.hpp) at each pixel's
// normal, and the white furnace (a uniform environment, no light).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "ossa/render/camera.hpp"
#include "ossa/render/environment.hpp"
#include "support/brdf.hpp"
#include "support/gpu_fixture.hpp"
#include "support/sphere.hpp"

namespace ossa {
namespace {

constexpr int kW = 640, kH = 160;
constexpr float kRadius = 0.5f;

MeshData sphere(int rings = 128, int segments = 256) { return test::uvSphere(rings, segments); }

/// Five spheres of radius kRadius in a row along x, seen from +Z; one static draw each.
struct Row {
  static constexpr int kCount = 5;
  std::array<mat4, kCount> models;
  std::array<gpu::DrawItem, kCount> draws;
  gpu::FrameDesc f;
  Row(MeshHandle mesh, const std::array<vec4, kCount>& colors, const std::array<Shading, kCount>& shading) {
    Camera cam;
    cam.eye = {0.0f, 0.0f, 2.2f};
    cam.target = {0.0f, 0.0f, 0.0f};
    f.view = viewMatrix(cam);
    f.proj = projectionMatrix(cam, float(kW) / float(kH));
    for (int i = 0; i < kCount; ++i) {
      models[std::size_t(i)] = glm::scale(glm::translate(mat4(1.0f), centre(i)), vec3(kRadius));
      gpu::DrawItem& d = draws[std::size_t(i)];
      d = gpu::DrawItem{mesh, {}, colors[std::size_t(i)], std::uint32_t(i), 1, 1, false};
      d.shading = shading[std::size_t(i)];
    }
    f.palettes = models;
    f.draws = draws;
  }
  static vec3 centre(int i) { return {1.2f * float(i - 2), 0.0f, 0.0f}; }
  vec3 eye() const { return vec3(glm::inverse(f.view)[3]); }
  /// The sphere pixel (x, y)'s centre sees, and where (the nearest hit), when the hit is away from
  /// the silhouette (n.v > 0.3: no pixel there straddles the tessellated edge).
  std::optional<std::pair<int, vec3>> hit(int x, int y) const {
    const mat4 inv = glm::inverse(f.proj * f.view);
    const vec2 ndc((float(x) + 0.5f) / float(kW) * 2.0f - 1.0f, (float(y) + 0.5f) / float(kH) * 2.0f - 1.0f);
    const vec4 far = inv * vec4(ndc, 1.0f, 1.0f);
    const vec3 o = eye(), d = glm::normalize(vec3(far) / far.w - o);
    int nearest = -1;
    float t_near = 1e30f;
    for (int i = 0; i < kCount; ++i) {
      const vec3 oc = o - centre(i);
      const float b = glm::dot(oc, d), c = glm::dot(oc, oc) - kRadius * kRadius, disc = b * b - c;
      if (disc >= 0.0f && -b - std::sqrt(disc) < t_near) t_near = -b - std::sqrt(disc), nearest = i;
    }
    if (nearest < 0) return std::nullopt;
    const vec3 p = o + d * t_near;
    if (glm::dot(glm::normalize(p - centre(nearest)), -d) < 0.3f) return std::nullopt;
    return std::make_pair(nearest, p);
  }
};

Shading pbr(float metallic, float roughness) {
  Shading s;
  s.metallic = metallic;
  s.roughness = roughness;
  return s;
}

float linearAt(const gpu::ImageRgba8& img, int x, int y, int k) { return test::fromSrgb(img.at(x, y)[k] / 255.0f); }

// One directional light, no environment, no tone mapping, 1 sample per pixel: every
// sphere pixel is the BRDF (with the multiple-scattering compensation of the DFG table
// the Gpu was given, read as its sampler reads it)
// at the analytic normal of the point its centre sees, within 2/255 after sRGB encoding.
TEST(RenderPbr, AnalyticLightMatchesTheBrdfAtEveryPixel) {
  OSSA_REQUIRE_GPU(gpu);
  gpu->setMsaa(1);
  const gpu::EnvironmentMaps black = environmentMaps(uniformRadiance(0.0f), {16, 3, 8});
  ASSERT_TRUE(gpu->setEnvironment(black).ok());
  auto mesh = gpu->createMesh(sphere());
  ASSERT_TRUE(mesh);
  const std::array<vec4, Row::kCount> colors = {vec4(0.8f, 0.3f, 0.2f, 1), vec4(0.2f, 0.5f, 0.8f, 1),
                                                vec4(0.9f, 0.9f, 0.9f, 1), vec4(1.0f, 0.78f, 0.34f, 1),
                                                vec4(0.95f, 0.64f, 0.54f, 1)};
  const std::array<Shading, Row::kCount> shading = {pbr(0, 0.3f), pbr(0, 0.6f), pbr(0, 1.0f), pbr(1, 0.35f),
                                                    pbr(1, 0.75f)};
  Row row(*mesh, colors, shading);
  row.f.light_dir = glm::normalize(vec3(-0.5f, -0.6f, -0.7f));
  row.f.clear_color = vec4(0, 0, 0, 1);
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(row.f, kW, kH, &img).ok());
  const auto path = test::dump(img, "pbr_analytic");
  SCOPED_TRACE("frame written to " + path.string());
  std::array<int, Row::kCount> compared{};
  float brightest = 0.0f, worst = 0.0f;
  int bad = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto h = row.hit(x, y);
      if (!h) continue;
      const auto [i, p] = *h;
      const vec3 want = test::keyLight(row.f, vec3(colors[std::size_t(i)]), shading[std::size_t(i)], p,
                                       p - Row::centre(i), &black.dfg);
      const vec3 shown = test::displayed(vec4(want, 1.0f));
      for (int k = 0; k < 3; ++k) {
        const float err = std::abs(img.at(x, y)[k] / 255.0f - shown[k]);
        worst = std::max(worst, err);
        if (err > 2.0f / 255.0f && ++bad <= 8)
          ADD_FAILURE() << "sphere " << i << " pixel " << x << "," << y << " channel " << k << ": "
                        << int(img.at(x, y)[k]) << ", the BRDF says " << shown[k] * 255.0f;
      }
      brightest = std::max(brightest, shown.g);
      ++compared[std::size_t(i)];
    }
  EXPECT_EQ(bad, 0) << "pixels off by more than 2/255 (worst " << worst * 255.0f << "/255)";
  for (int i = 0; i < Row::kCount; ++i) EXPECT_GT(compared[std::size_t(i)], 1500) << "sphere " << i;
  EXPECT_GT(brightest, 0.8f) << "the frame is too dark to tell anything";
  test::expectNoValidationMessages(*gpu);
}

// The white furnace: base colour 1 under a uniform environment of radiance 1 (shown as
// the background, then measured over a black one), no light, no tone mapping, exposure -1 EV
// (so that 2x would show), roughness 0 to 1, each draw shaded by `program` (FrameDesc's
// lod_shading_level: kNoLodShading = lit, 0 = lit_lod for every draw). Metals reflect all
// of it: mean within `mean_tol` of the background, each pixel within `pixel_tol`.
// Dielectrics stay within the energy bound (diffuse + specular <= 1).
void expectWhiteFurnace(gpu::Gpu& gpu, MeshHandle mesh, float metallic, std::uint8_t program, double mean_tol,
                        float pixel_tol, const char* dump_name) {
  std::array<Shading, Row::kCount> shading;
  for (int i = 0; i < Row::kCount; ++i) shading[std::size_t(i)] = pbr(metallic, 0.25f * float(i));
  Row row(mesh, {vec4(1), vec4(1), vec4(1), vec4(1), vec4(1)}, shading);
  row.f.light_color = vec3(0.0f);
  row.f.environment_intensity = 1.0f;
  row.f.exposure = -1.0f;
  row.f.lod_shading_level = program;
  gpu::ImageRgba8 shown, img;
  row.f.environment_background = true;  // the look of the furnace: spheres (nearly) invisible
  ASSERT_TRUE(gpu.renderOffscreen(row.f, kW, kH, &shown).ok());
  test::dump(shown, dump_name);
  ASSERT_NEAR(linearAt(shown, 2, 2, 1), 0.5f, 0.01f) << "the background is the environment at -1 EV";
  row.f.environment_background = false;  // measured against a black clear colour: the spheres are drawn
  row.f.clear_color = vec4(0, 0, 0, 1);
  ASSERT_TRUE(gpu.renderOffscreen(row.f, kW, kH, &img).ok());
  ASSERT_EQ(img.at(2, 2)[1], 0);
  const float background = 0.5f;  // the environment's radiance 1 at -1 EV
  std::array<double, Row::kCount> sum{};
  std::array<int, Row::kCount> n{};
  std::array<float, Row::kCount> lo, hi;
  lo.fill(1e9f), hi.fill(0.0f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (const auto h = row.hit(x, y)) {
        const float v = linearAt(img, x, y, 1) / background;
        const auto i = std::size_t(h->first);
        sum[i] += v, ++n[i], lo[i] = std::min(lo[i], v), hi[i] = std::max(hi[i], v);
      }
  for (std::size_t i = 0; i < Row::kCount; ++i) {
    ASSERT_GT(n[i], 1000);
    const double mean = sum[i] / n[i];
    SCOPED_TRACE("metallic " + std::to_string(metallic) + ", roughness " + std::to_string(0.25f * float(i)));
    if (metallic > 0.5f) {
      EXPECT_NEAR(mean, 1.0, mean_tol);
      EXPECT_GT(lo[i], 1.0f - pixel_tol);
      EXPECT_LT(hi[i], 1.0f + pixel_tol);
    } else {
      EXPECT_LT(hi[i], 1.05f) << "a white dielectric reflects more than it receives";
      EXPECT_GT(mean, 0.9) << "a white dielectric loses energy";
    }
  }
}

TEST(RenderPbr, WhiteFurnaceKeepsTheEnergyOfRoughMetals) {
  OSSA_REQUIRE_GPU(gpu);
  ASSERT_TRUE(gpu->setEnvironment(environmentMaps(uniformRadiance(1.0f))).ok());
  auto mesh = gpu->createMesh(sphere(64, 128));
  ASSERT_TRUE(mesh);
  expectWhiteFurnace(*gpu, *mesh, 1.0f, gpu::kNoLodShading, 0.05, 0.1f, "pbr_furnace_metal");
  expectWhiteFurnace(*gpu, *mesh, 0.0f, gpu::kNoLodShading, 0.05, 0.1f, "pbr_furnace_dielectric");
  test::expectNoValidationMessages(*gpu);
}

// The same furnace through the shading level of detail (lit_lod: the analytic DFG and the
// environment's specular light from SH9), with the same bounds.
TEST(RenderPbr, WhiteFurnaceHoldsForTheShadingLevelOfDetail) {
  OSSA_REQUIRE_GPU(gpu);
  ASSERT_TRUE(gpu->setEnvironment(environmentMaps(uniformRadiance(1.0f))).ok());
  auto mesh = gpu->createMesh(sphere(64, 128));
  ASSERT_TRUE(mesh);
  expectWhiteFurnace(*gpu, *mesh, 1.0f, 0, 0.05, 0.1f, "pbr_furnace_lod_metal");
  expectWhiteFurnace(*gpu, *mesh, 0.0f, 0, 0.05, 0.1f, "pbr_furnace_lod_dielectric");
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
