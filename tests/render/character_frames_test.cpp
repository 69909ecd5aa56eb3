// Frames of skinned characters on the device: animation moves the limbs,
// rendering is deterministic, the GPU silhouette matches the CPU-skinned
// triangles, and skinned normals light a rotated limb like the CPU reference.
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/brdf.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

constexpr int kW = 192, kH = 256;

struct Scene {
  std::shared_ptr<const ModelResources> model;
  World world;
  Entity root;
  Camera camera;
};

void loadSample(gpu::Gpu& gpu, Scene& s, const std::string& clip) {
  auto asset = test::importFile(test::sampleCharacter());
  ASSERT_TRUE(asset) << asset.error().str();
  auto model = createModelResources(gpu, std::move(*asset));
  ASSERT_TRUE(model) << model.error().str();
  s.model = *model;
  auto c = s.model->findClip(clip);
  ASSERT_TRUE(c) << "sample has no clip " << clip;
  s.root = spawnCharacter(s.world, s.model, Trs{}, c);
  Aabb b = s.model->bind_bounds;
  b.add(b.min - vec3(0.3f));  // room for swinging limbs
  b.add(b.max + vec3(0.3f));
  s.camera = Orbit::framing(b, 0.8f, 0.5f, 0.15f).camera();
}

gpu::ImageRgba8 frameAt(gpu::Gpu& gpu, Scene& s, float t) {
  auto& p = s.world.get<AnimationPlayer>(s.root);
  p.time = p.clip->start() + t;
  p.playing = false;
  updateScene(s.world, 0.0f);
  SceneRenderer r;
  gpu::ImageRgba8 img;
  RenderSettings full;
  full.lod = false;  // the CPU silhouette below rasterises every triangle of the mesh
  EXPECT_TRUE(r.renderOffscreen(gpu, s.world, s.camera, kW, kH, &img, full).ok());
  return img;
}

std::vector<std::uint8_t> mask(const gpu::ImageRgba8& img, vec4 clear) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.at(x, y);
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(p[k]) - int(std::lround(clear[k] * 255))));
      m[static_cast<std::size_t>(y) * img.width + x] = d > 2 ? 1 : 0;
    }
  return m;
}

std::size_t count(const std::vector<std::uint8_t>& m) {
  std::size_t n = 0;
  for (auto v : m) n += v;
  return n;
}

TEST(RenderCharacter, TwoTimesDifferInTheLimbsAndSameTimeIsIdentical) {
  OSSA_REQUIRE_GPU(gpu);
  Scene s;
  loadSample(*gpu, s, "walk");
  if (HasFatalFailure()) return;
  auto a = frameAt(*gpu, s, 0.0f);
  auto b = frameAt(*gpu, s, 0.5f);
  auto a2 = frameAt(*gpu, s, 0.0f);
  test::dump(a, "walk_t0");
  test::dump(b, "walk_t05");
  EXPECT_EQ(a.pixels, a2.pixels) << "the same time must render the same frame";
  const vec4 clear = test::displayed(RenderSettings{}.clear_color);
  auto ma = mask(a, clear), mb = mask(b, clear);
  EXPECT_GT(count(ma), std::size_t(kW * kH / 50)) << "the character covers too little of the frame";
  // Differences concentrate in the lower half (legs swing) more than around the head.
  std::size_t legs = 0, head = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = std::size_t(y) * kW + x;
      if (ma[i] == mb[i]) continue;
      (y > kH / 2 ? legs : head) += 1;
    }
  EXPECT_GT(legs, std::size_t(100)) << "the legs did not move between t=0 and t=0.5";
  EXPECT_GT(legs, head);
  test::expectNoValidationMessages(*gpu);
}

// Rasterizes CPU-skinned triangles (pixel centres, edge functions) into a coverage mask.
std::vector<std::uint8_t> cpuSilhouette(World& world, const mat4& vp) {
  std::vector<std::uint8_t> m(std::size_t(kW) * kH, 0);
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    const auto pos = test::cpuSkin(*mesh.data, mesh.palette);
    std::vector<vec2> px(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) px[i] = projectToPixel(vp, pos[i], kW, kH);
    const auto& idx = mesh.data->indices;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const vec2 a = px[idx[t]], b = px[idx[t + 1]], c = px[idx[t + 2]];
      const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (std::abs(area) < 1e-12f) continue;
      const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
      const int x1 = std::min(kW - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
      const int y1 = std::min(kH - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const vec2 p(float(x) + 0.5f, float(y) + 0.5f);
          float w0 = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
          float w1 = (c.x - b.x) * (p.y - b.y) - (c.y - b.y) * (p.x - b.x);
          float w2 = (a.x - c.x) * (p.y - c.y) - (a.y - c.y) * (p.x - c.x);
          if (area < 0) { w0 = -w0; w1 = -w1; w2 = -w2; }
          if (w0 >= 0 && w1 >= 0 && w2 >= 0) m[std::size_t(y) * kW + x] = 1;
        }
    }
  }
  return m;
}

TEST(RenderCharacter, GpuSilhouetteMatchesCpuSkinnedTriangles) {
  OSSA_REQUIRE_GPU(gpu);
  gpu->setMsaa(1);  // coverage at pixel centres, as the CPU rasterizer below
  Scene s;
  loadSample(*gpu, s, "wave");
  if (HasFatalFailure()) return;
  for (float t : {0.3f, 1.1f}) {
    auto img = frameAt(*gpu, s, t);
    test::dump(img, "wave_t" + std::to_string(int(t * 10)));
    const mat4 vp = projectionMatrix(s.camera, float(kW) / kH) * viewMatrix(s.camera);
    auto gpu_mask = mask(img, test::displayed(RenderSettings{}.clear_color));
    auto cpu_mask = cpuSilhouette(s.world, vp);
    std::size_t inter = 0, uni = 0;
    for (std::size_t i = 0; i < gpu_mask.size(); ++i) {
      inter += gpu_mask[i] & cpu_mask[i];
      uni += gpu_mask[i] | cpu_mask[i];
    }
    ASSERT_GT(uni, std::size_t(500));
    const double iou = double(inter) / double(uni);
    EXPECT_GE(iou, 0.98) << "at t=" << t << ": " << inter << " / " << uni;
  }
  test::expectNoValidationMessages(*gpu);
}

// Two boxes: [-1,0] bound to joint 0, [0,1] to joint 1. Joint 1 turns -90 deg
// about +Y so the second box points at the camera; its end cap (normal +X in
// the bind pose) now faces +Z. The frame must shade it with the skinned normal.
TEST(RenderCharacter, RotatedLimbIsShadedWithSkinnedNormals) {
  OSSA_REQUIRE_GPU(gpu);
  MeshData m;
  m.name = "bar";
  auto box = [&](vec3 lo, vec3 hi, std::uint16_t joint) {
    const vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const vec3 c = (lo + hi) * 0.5f, h = (hi - lo) * 0.5f;
    for (const vec3& f : n) {
      vec3 u = std::abs(f.y) > 0.5f ? vec3(1, 0, 0) : vec3(0, 1, 0);
      vec3 v = glm::cross(f, u);
      u = glm::cross(v, f);
      const auto base = static_cast<std::uint32_t>(m.positions.size());
      for (vec2 q : {vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)}) {
        m.positions.push_back(c + (f + u * q.x + v * q.y) * h);
        m.normals.push_back(f);
        m.joints.push_back(u16vec4(joint, 0, 0, 0));
        m.weights.push_back(vec4(1, 0, 0, 0));
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  };
  box({-1.0f, -0.2f, -0.2f}, {0.0f, 0.2f, 0.2f}, 0);
  box({0.0f, -0.2f, -0.2f}, {1.0f, 0.2f, 0.2f}, 1);
  auto mesh = gpu->createMesh(m);
  ASSERT_TRUE(mesh);
  const mat4 palette[2] = {mat4(1.0f), glm::rotate(mat4(1.0f), glm::radians(-90.0f), vec3(0, 1, 0))};

  Camera cam;
  cam.eye = {0.6f, 0.5f, 4.0f};
  cam.target = {0.0f, 0.0f, 0.3f};
  gpu::FrameDesc f;
  f.view = viewMatrix(cam);
  f.proj = projectionMatrix(cam, 1.0f);
  f.light_dir = glm::normalize(vec3(0.5f, -0.3f, -0.8f));
  const vec4 albedo{0.8f, 0.7f, 0.6f, 1.0f};
  gpu::DrawItem d{*mesh, {}, albedo, 0, 2, 1, true};
  f.palettes = palette;
  f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(f, 256, 256, &img).ok());
  test::dump(img, "rotated_limb");

  std::vector<vec3> normals;
  const auto pos = test::cpuSkin(m, palette, &normals);
  const mat4 vp = f.proj * f.view;
  auto shade = [&](vec3 n, vec3 p) { return test::keyLight(f, vec3(albedo), Shading{}, p, n); };
  // The end cap of box 2 is face 0 (+X) of the second box: vertices 24..27.
  vec3 cap(0.0f);
  for (int i = 24; i < 28; ++i) cap += pos[std::size_t(i)] * 0.25f;
  const vec3 want = shade(normals[24], cap);
  const vec3 unskinned = shade(m.normals[24], cap);
  ASSERT_GT(glm::length(want - unskinned), 0.1f) << "the fixture would not tell skinned normals from raw ones";
  EXPECT_NEAR(normals[24].z, 1.0f, 1e-5f);
  const vec2 px = projectToPixel(vp, cap, 256, 256);
  const auto* p = img.at(int(px.x), int(px.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k] / 255.0f, test::toSrgb(want[k]), 3.0f / 255.0f) << "channel " << k;
  // The front face of box 1 (normal +Z, unrotated) as a second reference.
  const vec2 px1 = projectToPixel(vp, {-0.5f, 0.0f, 0.2f}, 256, 256);
  const vec3 want1 = shade({0, 0, 1}, {-0.5f, 0.0f, 0.2f});
  const auto* p1 = img.at(int(px1.x), int(px1.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p1[k] / 255.0f, test::toSrgb(want1[k]), 3.0f / 255.0f) << "channel " << k;
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
