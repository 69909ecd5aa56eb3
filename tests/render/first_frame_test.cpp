// The first frame: a lit cube behind a quad, a back-facing quad that must be
// culled, offscreen at 256x256 with the validation layer on.
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/render/camera.hpp"
#include "support/brdf.hpp"
#include "support/gpu_fixture.hpp"

namespace ossa {
namespace {

MeshData cube(float h) {
  MeshData m;
  m.name = "cube";
  const vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const vec3& f : n) {
    // Two tangents with u x v = n so that (0,1,2),(0,2,3) is counter-clockwise seen from outside.
    vec3 u = std::abs(f.y) > 0.5f ? vec3(1, 0, 0) : vec3(0, 1, 0);
    vec3 v = glm::cross(f, u);
    u = glm::cross(v, f);
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const vec3 c = f * h;
    for (vec2 s : {vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)}) {
      m.positions.push_back(c + (u * s.x + v * s.y) * h);
      m.normals.push_back(f);
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
  }
  return m;
}

// A quad in the plane z = z0 spanning [x0,x1]x[y0,y1], facing +Z (or -Z when `away`).
MeshData quad(float x0, float x1, float y0, float y1, float z0, bool away) {
  MeshData m;
  m.name = away ? "quad_away" : "quad";
  m.positions = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}};
  const vec3 n = away ? vec3(0, 0, -1) : vec3(0, 0, 1);
  m.normals.assign(4, n);
  m.indices = away ? std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
  return m;
}

/// The default material (Shading{}) at world point p with normal n under the key light.
vec3 lit(vec4 albedo, vec3 p, vec3 n, const gpu::FrameDesc& f) { return test::keyLight(f, vec3(albedo), Shading{}, p, n); }

// `want` is linear; the target stores its sRGB encoding.
void expectPixel(const gpu::ImageRgba8& img, vec2 px, vec3 linear, const char* what) {
  const vec3 want = test::displayed(linear);
  const auto* p = img.at(int(px.x), int(px.y));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p[k] / 255.0f, want[k], 3.0f / 255.0f) << what << " channel " << k << " at " << px.x << "," << px.y;
}

TEST(Render, FirstFrameLitCubeQuadDepthAndCulling) {
  OSSA_REQUIRE_GPU(gpu);
  gpu->setMsaa(1);  // pixel-exact edges (MSAA has its own test)
  auto cube_h = gpu->createMesh(cube(0.5f));
  auto quad_h = gpu->createMesh(quad(0.05f, 0.45f, 0.0f, 0.4f, 0.7f, false));
  auto away_h = gpu->createMesh(quad(-1.6f, -1.0f, -0.3f, 0.3f, 0.0f, true));
  ASSERT_TRUE(cube_h && quad_h && away_h);

  Camera cam;
  cam.eye = {2.4f, 1.6f, 2.6f};
  cam.target = {0.0f, 0.0f, 0.0f};
  gpu::FrameDesc f;
  f.view = viewMatrix(cam);
  f.proj = projectionMatrix(cam, 1.0f);
  f.light_dir = glm::normalize(vec3(-0.3f, -0.6f, -0.75f));
  f.clear_color = {0.1f, 0.2f, 0.3f, 1.0f};
  const mat4 identity(1.0f);
  const vec4 red{0.9f, 0.2f, 0.15f, 1.0f}, green{0.1f, 0.85f, 0.2f, 1.0f}, blue{0.2f, 0.3f, 0.95f, 1.0f};
  // The quad is drawn first: only the depth test keeps the cube from painting over it.
  gpu::DrawItem draws[3];
  draws[0] = {*quad_h, {}, green, 0, 1, 1, false};
  draws[1] = {*cube_h, {}, red, 0, 1, 1, false};
  draws[2] = {*away_h, {}, blue, 0, 1, 1, false};
  f.palettes = std::span<const mat4>(&identity, 1);
  f.draws = draws;

  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(f, 256, 256, &img).ok());
  ASSERT_EQ(img.width, 256);
  auto path = test::dump(img, "first_frame.actual");
  SCOPED_TRACE("frame written to " + path.string());

  const mat4 vp = f.proj * f.view;
  // Background: exactly the clear colour.
  expectPixel(img, {2, 2}, vec3(f.clear_color), "background");
  // The cube's +Z face where the quad does not cover it, its +Y and +X faces.
  expectPixel(img, projectToPixel(vp, {-0.3f, -0.3f, 0.5f}, 256, 256), lit(red, {-0.3f, -0.3f, 0.5f}, {0, 0, 1}, f), "cube +Z face");
  expectPixel(img, projectToPixel(vp, {-0.2f, 0.5f, -0.2f}, 256, 256), lit(red, {-0.2f, 0.5f, -0.2f}, {0, 1, 0}, f), "cube +Y face");
  expectPixel(img, projectToPixel(vp, {0.5f, -0.3f, -0.25f}, 256, 256), lit(red, {0.5f, -0.3f, -0.25f}, {1, 0, 0}, f), "cube +X face");
  // The quad in front of the cube occludes it (drawn first, so depth did it).
  expectPixel(img, projectToPixel(vp, {0.25f, 0.2f, 0.7f}, 256, 256), lit(green, {0.25f, 0.2f, 0.7f}, {0, 0, 1}, f), "quad over cube");
  // The back-facing quad is culled: background shows through.
  expectPixel(img, projectToPixel(vp, {-1.3f, 0.0f, 0.0f}, 256, 256), vec3(f.clear_color), "culled quad");
  test::expectNoValidationMessages(*gpu);
}

TEST(Render, ReadbackOfTwoSizesAndRepeatedFramesIsStable) {
  OSSA_REQUIRE_GPU(gpu);
  auto cube_h = gpu->createMesh(cube(0.5f));
  ASSERT_TRUE(cube_h);
  Camera cam;
  cam.eye = {0, 0, 3};
  cam.target = {0, 0, 0};
  const mat4 identity(1.0f);
  gpu::DrawItem d{*cube_h, {}, vec4(1), 0, 1, 1, false};
  gpu::FrameDesc f;
  f.view = viewMatrix(cam);
  f.palettes = std::span<const mat4>(&identity, 1);
  f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 a, b, c;
  f.proj = projectionMatrix(cam, 2.0f);
  ASSERT_TRUE(gpu->renderOffscreen(f, 128, 64, &a).ok());
  f.proj = projectionMatrix(cam, 1.0f);
  ASSERT_TRUE(gpu->renderOffscreen(f, 64, 64, &b).ok());
  ASSERT_TRUE(gpu->renderOffscreen(f, 64, 64, &c).ok());
  EXPECT_EQ(a.width, 128);
  EXPECT_EQ(a.height, 64);
  EXPECT_EQ(b.pixels, c.pixels);
  // Centre pixel is the lit cube, not the clear colour.
  EXPECT_NE(b.at(32, 32)[0], static_cast<std::uint8_t>(std::lround(test::toSrgb(f.clear_color.r) * 255)));
  test::expectNoValidationMessages(*gpu);
}

TEST(Render, InvalidDrawIsAnErrorNotACrash) {
  OSSA_REQUIRE_GPU(gpu);
  gpu::DrawItem d{MeshHandle{42}, {}, vec4(1), 0, 1, 1, false};
  const mat4 identity(1.0f);
  gpu::FrameDesc f;
  f.palettes = std::span<const mat4>(&identity, 1);
  f.draws = std::span<const gpu::DrawItem>(&d, 1);
  auto st = gpu->renderOffscreen(f, 32, 32, nullptr);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::invalid_argument);
  EXPECT_FALSE(gpu->renderOffscreen(f, 0, 32, nullptr).ok());
}

}  // namespace
}  // namespace ossa
