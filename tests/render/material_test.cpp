// Materials on real frames: the GGX highlight where the BRDF peaks,
// blending over what is behind, cutouts, sRGB textures and output, mip chains.
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/gpu/gpu_testing.hpp"
#include "ossa/render/camera.hpp"
#include "support/gpu_fixture.hpp"
#include "support/sphere.hpp"

namespace ossa {
namespace {

constexpr int kSize = 128;

/// A quad in the plane z = z0 over [x0,x1] x [y0,y1], facing +Z, uv (0,0) at the top left.
MeshData quad(float x0, float x1, float y0, float y1, float z0) {
  MeshData m;
  m.name = "quad";
  m.positions = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}};
  m.normals.assign(4, vec3(0, 0, 1));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

MeshData sphere(int rings = 48, int segments = 96) { return test::uvSphere(rings, segments); }

/// A frame looking down -Z from `eye` at the origin, with one identity palette entry.
struct Frame {
  mat4 identity{1.0f};
  Camera cam;
  gpu::FrameDesc f;
  explicit Frame(vec3 eye = {0, 0, 4}) {
    cam.eye = eye;
    cam.target = {0, 0, 0};
    f.view = viewMatrix(cam);
    f.proj = projectionMatrix(cam, 1.0f);
    f.palettes = std::span<const mat4>(&identity, 1);
  }
  vec2 pixel(vec3 p) const { return projectToPixel(f.proj * f.view, p, kSize, kSize); }
};

gpu::DrawItem draw(MeshHandle mesh, vec4 color, AlphaMode mode = AlphaMode::opaque, bool unlit = true) {
  gpu::DrawItem d{mesh, {}, color, 0, 1, 1, false};
  d.shading.alpha_mode = mode;
  d.shading.unlit = unlit;
  return d;
}

ImageData image(int w, int h, std::vector<std::uint8_t> rgba) {
  ImageData img;
  img.name = "test";
  img.found = true;
  img.width = w;
  img.height = h;
  img.rgba = std::move(rgba);
  return img;
}

int luma(const gpu::ImageRgba8& img, int x, int y) {
  const auto* p = img.at(x, y);
  return p[0] + p[1] + p[2];
}

// The highlight of a smooth surface sits where n = normalize(l + v) (GGX peaks at n = h):
// found by iterating on the unit sphere. F0 = 1 against F0 = 0 (Fresnel's grazing share only).
TEST(RenderMaterial, SpecularHighlightWhereGgxPeaks) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(sphere());
  ASSERT_TRUE(mesh);
  Frame fr;
  fr.f.light_dir = glm::normalize(vec3(-1.0f, -0.6f, -0.8f));
  gpu::DrawItem d = draw(*mesh, vec4(0.2f, 0.05f, 0.05f, 1.0f), AlphaMode::opaque, false);
  d.shading.f0 = vec3(1.0f);
  d.shading.roughness = 0.25f;
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 phong, lambert;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &phong).ok());
  d.shading.f0 = vec3(0.0f);
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &lambert).ok());
  test::dump(phong, "material_phong");
  test::dump(lambert, "material_lambert");

  const vec3 l = -fr.f.light_dir;
  vec3 n = glm::normalize(l + vec3(0, 0, 1));
  for (int i = 0; i < 20; ++i) n = glm::normalize(l + glm::normalize(fr.cam.eye - n));
  const vec2 want = fr.pixel(n);
  int bx = 0, by = 0, best = -1;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (luma(phong, x, y) > best) best = luma(phong, x, y), bx = x, by = y;
  // The brightest pixels saturate over a small disc: its centre, not its first pixel.
  float cx = 0, cy = 0, count = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (luma(phong, x, y) >= best - 6) cx += float(x) + 0.5f, cy += float(y) + 0.5f, count += 1;
  cx /= count;
  cy /= count;
  EXPECT_LT(glm::length(vec2(cx, cy) - want), 2.5f) << "highlight at " << cx << "," << cy << " (brightest " << bx
                                                     << "," << by << "), GGX predicts " << want.x << ","
                                                     << want.y;
  EXPECT_GT(best, 3 * 235) << "no highlight";
  const int px = int(want.x), py = int(want.y);
  EXPECT_GT(luma(phong, px, py), luma(lambert, px, py) + 200) << "the highlight is the specular term's";
  // Away from the highlight (the sphere's lower left) specular adds nothing visible.
  const vec2 far = fr.pixel(glm::normalize(vec3(-0.5f, -0.6f, 0.6f)));
  EXPECT_NEAR(luma(phong, int(far.x), int(far.y)), luma(lambert, int(far.x), int(far.y)), 6);
  test::expectNoValidationMessages(*gpu);
}

// A half-transparent red quad in front of an opaque blue one, listed first: the
// blend pass draws it after the opaque pass, blended in linear space.
TEST(RenderMaterial, BlendedShowsTheBackgroundThroughIt) {
  OSSA_REQUIRE_GPU(gpu);
  auto front = gpu->createMesh(quad(-1.0f, 0.5f, -0.5f, 0.5f, 0.5f));
  auto back = gpu->createMesh(quad(-0.2f, 1.2f, -0.8f, 0.8f, 0.0f));
  ASSERT_TRUE(front && back);
  Frame fr;
  fr.f.clear_color = vec4(0, 0, 0, 1);
  const gpu::DrawItem draws[2] = {draw(*front, vec4(1, 0, 0, 0.5f), AlphaMode::blend),
                                  draw(*back, vec4(0, 0, 1, 1))};
  fr.f.draws = draws;
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &img).ok());
  test::dump(img, "material_blend");
  const vec2 both = fr.pixel({0.2f, 0.0f, 0.5f}), red_only = fr.pixel({-0.7f, 0.0f, 0.5f});
  const vec2 blue_only = fr.pixel({0.9f, 0.0f, 0.0f});
  const auto* p = img.at(int(both.x), int(both.y));
  const int half = int(std::lround(test::toSrgb(0.5f) * 255));  // 0.5 red + 0.5 blue, linear
  EXPECT_NEAR(p[0], half, 3);
  EXPECT_NEAR(p[1], 0, 2);
  EXPECT_NEAR(p[2], half, 3) << "the blue quad behind does not show through";
  const auto* r = img.at(int(red_only.x), int(red_only.y));
  EXPECT_NEAR(r[0], half, 3);  // over the black background
  EXPECT_NEAR(r[2], 0, 2);
  EXPECT_EQ(img.at(int(blue_only.x), int(blue_only.y))[2], 255);
  test::expectNoValidationMessages(*gpu);
}

// A 4x1 texture whose left half is transparent: a mask material drops those
// texels (the quad behind shows), an opaque one draws them.
TEST(RenderMaterial, CutoutDropsItsTransparentTexels) {
  OSSA_REQUIRE_GPU(gpu);
  auto front = gpu->createMesh(quad(-1.0f, 1.0f, -0.5f, 0.5f, 0.5f));
  auto back = gpu->createMesh(quad(-1.2f, 1.2f, -0.8f, 0.8f, 0.0f));
  auto tex = gpu->createTexture(image(4, 1, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255}));
  ASSERT_TRUE(front && back && tex);
  Frame fr;
  gpu::DrawItem draws[2] = {draw(*front, vec4(1), AlphaMode::mask), draw(*back, vec4(0, 0, 1, 1))};
  draws[0].texture = *tex;
  fr.f.draws = draws;
  gpu::ImageRgba8 cut, opaque;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &cut).ok());
  draws[0].shading.alpha_mode = AlphaMode::opaque;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &opaque).ok());
  test::dump(cut, "material_cutout");
  const vec2 left = fr.pixel({-0.75f, 0.0f, 0.5f}), right = fr.pixel({0.75f, 0.0f, 0.5f});
  const auto* l = cut.at(int(left.x), int(left.y));
  EXPECT_EQ(l[0], 0);
  EXPECT_EQ(l[2], 255) << "the transparent texels were drawn";
  const auto* r = cut.at(int(right.x), int(right.y));
  EXPECT_EQ(r[0], 255);
  EXPECT_EQ(r[1], 255) << "the opaque texels were dropped";
  const auto* o = opaque.at(int(left.x), int(left.y));
  EXPECT_EQ(o[0], 255);
  EXPECT_LT(o[2], 40) << "opaque mode must ignore the alpha";  // (a few % of the wrapped white texel)
  test::expectNoValidationMessages(*gpu);
}

/// A horizontal quad at height y0 over [x0,x1] x [z0,z1], facing +Y, u along x (u = 0 at x0).
MeshData floorQuad(float x0, float x1, float z0, float z1, float y0) {
  MeshData m;
  m.name = "floor_quad";
  m.positions = {{x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}, {x0, y0, z0}};
  m.normals.assign(4, vec3(0, 1, 0));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// The cutout's shadow: a quad whose left half is transparent texels hangs over the
// ground; the light falls steeply toward -z, so its shadow lies beside it on the
// ground. As a mask (and as blended) only the opaque half casts; as opaque, both.
TEST(RenderMaterial, CutoutCastsNoShadowFromItsTransparentTexels) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(floorQuad(-1.0f, 1.0f, -0.25f, 0.25f, 0.5f));
  auto tex = gpu->createTexture(image(4, 1, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255}));
  ASSERT_TRUE(mesh && tex);
  Frame fr({0.0f, 4.0f, 1.5f});
  fr.f.light_dir = glm::normalize(vec3(0.0f, -1.0f, -2.0f));  // the shadow lands 1 m toward -z
  fr.f.ground = vec4(0.0f, 0.0f, 0.0f, 3.0f);
  fr.f.shadows = true;
  const float r = 3.0f;  // the light's orthographic view around the origin (as SceneRenderer fits it)
  const vec3 dir = fr.f.light_dir;
  fr.f.shadow_view_proj = glm::ortho(-r, r, -r, r, 0.5f * r, 3.5f * r) *
                          glm::lookAt(-dir * (2.0f * r), vec3(0.0f), vec3(0, 1, 0));
  gpu::DrawItem d = draw(*mesh, vec4(1), AlphaMode::mask, false);
  d.texture = *tex;
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 cut, blended, opaque, unshadowed;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &cut).ok());
  d.shading.alpha_mode = AlphaMode::blend;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &blended).ok());
  d.shading.alpha_mode = AlphaMode::opaque;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &opaque).ok());
  fr.f.shadows = false;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &unshadowed).ok());
  test::dump(cut, "material_cutout_shadow");
  test::dump(opaque, "material_cutout_shadow_opaque");
  // Ground points under the light's path through each half of the quad.
  const vec2 clear = fr.pixel({-0.5f, 0.0f, -1.0f}), solid = fr.pixel({0.5f, 0.0f, -1.0f});
  const int lit_clear = luma(unshadowed, int(clear.x), int(clear.y));
  const int lit_solid = luma(unshadowed, int(solid.x), int(solid.y));
  ASSERT_GT(lit_clear, 60) << "the ground is not lit where the test looks";
  // In shadow the ground gets no key light (and there is no environment here).
  for (const gpu::ImageRgba8* img : {&cut, &blended}) {
    EXPECT_NEAR(luma(*img, int(clear.x), int(clear.y)), lit_clear, 3) << "the transparent texels cast a shadow";
    EXPECT_LT(luma(*img, int(solid.x), int(solid.y)), lit_solid * 4 / 5) << "the opaque texels cast none";
  }
  EXPECT_LT(luma(opaque, int(clear.x), int(clear.y)), lit_clear * 4 / 5) << "an opaque quad casts all of its shadow";
  test::expectNoValidationMessages(*gpu);
}

// Texels are sRGB, output is sRGB: an unlit white quad with a texel shows the texel's bytes.
TEST(RenderMaterial, SrgbTextureThroughUnlitMaterialKeepsItsBytes) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(quad(-1.0f, 1.0f, -1.0f, 1.0f, 0.0f));
  auto tex = gpu->createTexture(image(1, 1, {128, 64, 200, 255}));
  ASSERT_TRUE(mesh && tex);
  Frame fr;
  gpu::DrawItem d = draw(*mesh, vec4(1));
  d.texture = *tex;
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &img).ok());
  const auto* p = img.at(kSize / 2, kSize / 2);
  EXPECT_NEAR(p[0], 128, 1);
  EXPECT_NEAR(p[1], 64, 1);
  EXPECT_NEAR(p[2], 200, 1);
  // A linear base colour of 0.5 is displayed as its sRGB encoding (188), not 128.
  d.texture = {};
  d.base_color = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &img).ok());
  EXPECT_NEAR(img.at(kSize / 2, kSize / 2)[0], std::lround(test::toSrgb(0.5f) * 255), 1);
  test::expectNoValidationMessages(*gpu);
}

// A quad turned away from the camera (its front faces -Z, the camera looks at it from +Z):
// a one-sided material culls it; a double-sided one draws it, lit with the flipped
// normal (towards the camera and the light) rather than left dark.
TEST(RenderMaterial, DoubleSidedDrawsItsBackFacesLitWithTheFlippedNormal) {
  OSSA_REQUIRE_GPU(gpu);
  MeshData away = quad(-1.0f, 1.0f, -1.0f, 1.0f, 0.0f);
  away.indices = {0, 2, 1, 0, 3, 2};  // clockwise from +Z: its front faces -Z
  away.normals.assign(4, vec3(0, 0, -1));
  auto mesh = gpu->createMesh(away);
  ASSERT_TRUE(mesh);
  Frame fr;
  fr.f.clear_color = vec4(0, 0, 0, 1);
  fr.f.light_dir = vec3(0, 0, -1);  // travels -Z: lights what faces +Z, the camera's side
  gpu::DrawItem d = draw(*mesh, vec4(1, 1, 1, 1), AlphaMode::opaque, false);
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 one, two;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &one).ok());
  d.shading.double_sided = true;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &two).ok());
  test::dump(two, "material_double_sided");
  EXPECT_EQ(luma(one, kSize / 2, kSize / 2), 0) << "a one-sided quad seen from behind is culled";
  // Facing the light: (1 - F) / pi x 3 x n.l, about 0.93 linear, 247 in sRGB.
  EXPECT_GT(luma(two, kSize / 2, kSize / 2), 3 * 240) << "double-sided: drawn, and lit as facing the light";
  test::expectNoValidationMessages(*gpu);
}

// An emission texture: a lit black quad without reflectance (F0 = 0) shows exactly
// emission x texel (sRGB decoded, then encoded again by the target); without the
// texture the emission colour alone.
TEST(RenderMaterial, EmissionTextureIsEmittedTexelByTexel) {
  OSSA_REQUIRE_GPU(gpu);
  auto mesh = gpu->createMesh(quad(-1.0f, 1.0f, -1.0f, 1.0f, 0.0f));
  // Red, red, green, green: the points sampled below lie between two texels of one colour.
  auto tex = gpu->createTexture(image(4, 1, {255, 0, 0, 255, 255, 0, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255}));
  ASSERT_TRUE(mesh && tex);
  Frame fr;
  fr.f.clear_color = vec4(0, 0, 0, 1);
  gpu::DrawItem d = draw(*mesh, vec4(0, 0, 0, 1), AlphaMode::opaque, false);
  d.shading.f0 = vec3(0.0f);
  d.shading.emission = vec3(1.0f, 1.0f, 0.5f);
  d.emission_texture = *tex;
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 img, plain;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &img).ok());
  test::dump(img, "material_emission_texture");
  d.emission_texture = {};
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &plain).ok());
  const vec2 left = fr.pixel({-0.5f, 0.0f, 0.0f}), right = fr.pixel({0.5f, 0.0f, 0.0f});
  const auto* l = img.at(int(left.x), int(left.y));
  const auto* r = img.at(int(right.x), int(right.y));
  EXPECT_EQ(l[0], 255);
  EXPECT_LT(l[1], 4) << "the left texel is red";
  EXPECT_LT(r[0], 4);
  EXPECT_EQ(r[1], 255) << "the right texel is green";
  EXPECT_LT(l[2] + r[2], 4);
  const auto* p = plain.at(int(left.x), int(left.y));
  EXPECT_EQ(p[0], 255);
  EXPECT_EQ(p[1], 255);
  EXPECT_NEAR(p[2], std::lround(test::toSrgb(0.5f) * 255), 1) << "no texture: the emission colour alone";
  test::expectNoValidationMessages(*gpu);
}

// A 256x256 one-texel checkerboard drawn over ~40x40 pixels: with the mip chain the
// minified texels average to grey (linear 0.5); without it they would alias.
TEST(RenderTexture, MipChainAndAMinifiedCheckerboardIsGrey) {
  OSSA_REQUIRE_GPU(gpu);
  std::vector<std::uint8_t> px(256 * 256 * 4);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const std::uint8_t v = ((x + y) & 1) ? 255 : 0;
      std::uint8_t* p = &px[std::size_t(y * 256 + x) * 4];
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  auto tex = gpu->createTexture(image(256, 256, std::move(px)));
  auto mesh = gpu->createMesh(quad(-0.6f, 0.6f, -0.6f, 0.6f, 0.0f));
  ASSERT_TRUE(tex && mesh);
  EXPECT_EQ(gpu::testing::textureMipLevels(*gpu, *tex), 9u) << "256 -> 1 is 9 levels";
  Frame fr;
  gpu::DrawItem d = draw(*mesh, vec4(1));
  d.texture = *tex;
  fr.f.draws = std::span<const gpu::DrawItem>(&d, 1);
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(fr.f, kSize, kSize, &img).ok());
  test::dump(img, "mip_checkerboard");
  const vec2 lo = fr.pixel({-0.4f, 0.4f, 0.0f}), hi = fr.pixel({0.4f, -0.4f, 0.0f});
  ASSERT_GT(hi.x - lo.x, 20.0f);
  double sum = 0, sq = 0, n = 0;
  for (int y = int(lo.y); y < int(hi.y); ++y)
    for (int x = int(lo.x); x < int(hi.x); ++x) {
      const double v = img.at(x, y)[0];
      sum += v;
      sq += v * v;
      n += 1;
    }
  const double mean = sum / n, sd = std::sqrt(std::max(sq / n - mean * mean, 0.0));
  EXPECT_NEAR(mean, test::toSrgb(0.5f) * 255.0, 6.0) << "not the linear average of black and white";
  EXPECT_LT(sd, 6.0) << "the minified checkerboard aliases";
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
