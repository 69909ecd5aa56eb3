// The environment's maps on the CPU (ossa/render/environment.hpp): the DFG table against
// a brute-force quadrature, SH9 irradiance against direct integration, prefiltering that
// keeps a uniform environment uniform and the studio's mean.
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/render/environment.hpp"
#include "support/brdf.hpp"

namespace ossa {
namespace {

float shEval(const std::array<vec3, gpu::kShCoefficients>& c, vec3 n, int k) {
  const auto y = shBasis(n);
  float s = 0.0f;
  for (int i = 0; i < gpu::kShCoefficients; ++i) s += c[std::size_t(i)][k] * y[std::size_t(i)];
  return s;
}

TEST(Environment, EquirectMappingRoundTrips) {
  for (const vec3 d : {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), glm::normalize(vec3(-0.3f, 0.4f, -0.8f))}) {
    const vec2 uv = equirectUv(d);
    EXPECT_LT(glm::length(equirectDirection(uv.x, uv.y) - d), 1e-5f);
  }
  EXPECT_NEAR(equirectUv({0, 1, 0}).y, 0.0f, 1e-6f) << "+Y is the top row";
}

// y = integral of D G_vis n.l over the hemisphere (F = 1), by a 400 x 800 midpoint grid in
// (theta, phi); x the same with Fc = (1 - v.h)^5.
vec2 bruteDfg(float ndv, float roughness) {
  const vec3 n(0, 0, 1), v(std::sqrt(1 - ndv * ndv), 0, ndv);
  Shading s;
  s.roughness = roughness;
  s.metallic = 0.0f;
  vec2 sum(0.0f);
  constexpr int kT = 400, kP = 800;
  for (int i = 0; i < kT; ++i)
    for (int j = 0; j < kP; ++j) {
      const float th = (float(i) + 0.5f) / kT * 0.5f * test::kPi, ph = (float(j) + 0.5f) / kP * 2.0f * test::kPi;
      const vec3 l(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      const float dw = std::sin(th) * (0.5f * test::kPi / kT) * (2.0f * test::kPi / kP);
      // directLight with base 0, F0 = 1: F = 1, the specular lobe alone (e = 1, n.l included).
      s.f0 = vec3(1.0f);
      const float f1 = test::directLight(vec3(0.0f), s, n, v, l, vec3(1.0f), nullptr).x;
      s.f0 = vec3(0.0f);
      const float fc = test::directLight(vec3(0.0f), s, n, v, l, vec3(1.0f), nullptr).x;
      sum += vec2(fc, f1) * dw;
    }
  return sum;
}

TEST(Environment, DfgMatchesABruteForceIntegral) {
  const vec2 mirror = integrateDfg(1.0f, 0.0f);
  EXPECT_NEAR(mirror.y, 1.0f, 1e-3f);
  EXPECT_NEAR(mirror.x, 0.0f, 1e-3f);
  for (const vec2 at : {vec2(0.7f, 0.5f), vec2(0.4f, 0.8f), vec2(0.9f, 1.0f)}) {
    const vec2 want = bruteDfg(at.x, at.y), got = integrateDfg(at.x, at.y, 1024);
    EXPECT_NEAR(got.y, want.y, 0.01f) << "n.v " << at.x << " roughness " << at.y;
    EXPECT_NEAR(got.x, want.x, 0.01f) << "n.v " << at.x << " roughness " << at.y;
    EXPECT_LT(got.y, 1.0f) << "a single-scattering lobe loses energy";
  }
  const gpu::FloatImage t = dfgTable(16, 64);
  ASSERT_EQ(t.width, 16);
  ASSERT_EQ(t.rgba.size(), 16u * 16u * 4u);
  EXPECT_GT(t.rgba[(0 * 16 + 15) * 4 + 1], 0.95f) << "a smooth lobe seen head-on keeps its energy";
  // A rough lobe (alpha = 1) seen head-on: D = 1/pi, y = 1 - ln 2 = 0.307 (at roughness 31.5/32: a little more).
  EXPECT_NEAR(t.rgba[(15 * 16 + 15) * 4 + 1], 1.0f - std::log(2.0f), 0.06f);
}

TEST(Environment, IrradianceShOfAUniformEnvironmentIsItsRadiance) {
  const auto c = irradianceSh(uniformRadiance(2.0f));
  for (const vec3 n : {vec3(0, 1, 0), vec3(1, 0, 0), glm::normalize(vec3(1, -1, 1))})
    EXPECT_NEAR(shEval(c, n, 0), 2.0f, 0.01f);
}

// The studio's irradiance / pi by direct integration of the image at a few normals.
TEST(Environment, IrradianceShMatchesDirectIntegrationOfTheStudio) {
  const gpu::FloatImage img = studioRadiance(128);
  const auto c = irradianceSh(img);
  float peak = 0.0f;
  std::vector<std::pair<vec3, float>> cases;
  for (const vec3 n0 : {vec3(0, 1, 0), vec3(0, -1, 0), vec3(-0.6f, 0.55f, 0.6f), vec3(1, 0, 0), vec3(0, 0, -1)}) {
    const vec3 n = glm::normalize(n0);
    double e = 0.0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const float v = (float(y) + 0.5f) / float(img.height);
        const vec3 d = equirectDirection((float(x) + 0.5f) / float(img.width), v);
        const float dw = (2.0f * test::kPi / float(img.width)) * (test::kPi / float(img.height)) * std::sin(v * test::kPi);
        e += double(img.rgba[(std::size_t(y) * img.width + x) * 4 + 1]) * std::max(glm::dot(n, d), 0.0f) * dw;
      }
    cases.emplace_back(n, float(e / test::kPi));
    peak = std::max(peak, float(e / test::kPi));
  }
  for (const auto& [n, want] : cases)
    EXPECT_NEAR(shEval(c, n, 1), want, 0.08f * peak) << "normal " << n.x << "," << n.y << "," << n.z;
  EXPECT_GT(cases[0].second, 2.0f * cases[1].second) << "the studio is brighter above than below";
}

// Mean of channel g over the sphere, the image read bilinearly (as the GPU reads it) on a
// 256 x 128 grid of directions weighted by their solid angles.
double meanRadiance(const gpu::FloatImage& img) {
  double sum = 0.0, w = 0.0;
  for (int y = 0; y < 128; ++y) {
    const float v = (float(y) + 0.5f) / 128.0f;
    const double s = std::sin(v * test::kPi);
    for (int x = 0; x < 256; ++x) sum += s * sampleEquirect(img, equirectDirection((float(x) + 0.5f) / 256.0f, v)).g, w += s;
  }
  return sum / w;
}

TEST(Environment, PrefilteringKeepsUniformUniformAndTheStudiosMean) {
  const gpu::EnvironmentMaps flat = environmentMaps(uniformRadiance(1.0f), {32, 4, 16});
  ASSERT_EQ(flat.specular.size(), 4u);
  for (const auto& level : flat.specular)
    for (float v : level.rgba) EXPECT_NEAR(v, 1.0f, 1e-4f);
  EXPECT_EQ(flat.specular[3].width, 4);
  const gpu::FloatImage studio = studioRadiance(128);
  const gpu::EnvironmentMaps maps = environmentMaps(studio, {128, 5, 48});
  const double mean = meanRadiance(studio);
  for (std::size_t i = 0; i < maps.specular.size(); ++i)
    EXPECT_NEAR(meanRadiance(maps.specular[i]), mean, 0.06 * mean) << "level " << i;
  float peak0 = 0.0f, peak4 = 0.0f;
  for (float v : maps.specular[0].rgba) peak0 = std::max(peak0, v);
  for (float v : maps.specular[4].rgba) peak4 = std::max(peak4, v);
  EXPECT_LT(peak4, 0.5f * peak0) << "the roughest level blurs the key light";
}

}  // namespace
}  // namespace ossa
