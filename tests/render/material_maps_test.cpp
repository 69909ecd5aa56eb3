// Every material texture on real frames: small glTF files written here (a square facing the
// camera, flat or with a bump as geometry, and its PNG textures) are imported, uploaded by
// createModelResources and drawn through an orthographic front view, so pixel (x, y) sees
// the square's uv ((x + 0.5) / kSize, (y + 0.5) / kSize). The frames are written to
// OSSA_TEST_OUT (material_maps_*.png).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gltf/gltf_builder.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/render/environment.hpp"
#include "ossa/render/model_resources.hpp"
#include "support/gpu_fixture.hpp"

namespace ossa {
namespace {

constexpr int kSize = 64;
using test::json;
using ivec2 = glm::ivec2;
using mat2 = glm::mat2;
using Texels = std::function<std::array<std::uint8_t, 4>(int x, int y)>;

/// The bump of the geometry and normal-map tests: z = A exp(-(x^2 + y^2) / s^2).
constexpr float kBumpHeight = 0.15f, kBumpWidth = 0.4f;
float bump(float x, float y) { return kBumpHeight * std::exp(-(x * x + y * y) / (kBumpWidth * kBumpWidth)); }
vec3 bumpNormal(float x, float y) {
  const float k = -2.0f * bump(x, y) / (kBumpWidth * kBumpWidth);  // dz/dx = k x, dz/dy = k y
  return glm::normalize(vec3(-k * x, -k * y, 1.0f));
}

/// A glTF file of the square [-1, 1]^2 (z = height(x, y)) facing +Z, `cells` x `cells` quads,
/// TEXCOORD_0 = uv0((x + 1) / 2, (1 - y) / 2) (v down, as glTF), TEXCOORD_1 the plain uv when
/// `uv1` is set, one material and its PNG images (textures i = images i).
struct SquareFile {
  int cells = 1;
  std::function<float(float, float)> height = [](float, float) { return 0.0f; };
  std::function<vec3(float, float)> normal = [](float, float) { return vec3(0, 0, 1); };
  std::function<vec2(vec2)> uv0 = [](vec2 uv) { return uv; };
  bool uv1 = false;
  json material = json::object();
  std::vector<std::pair<int, Texels>> images;  ///< size (square), texels
  json extensions_used = json::array();

  std::filesystem::path write() const {
    test::GltfBuilder b;
    std::vector<float> pos, nrm, t0, t1;
    std::vector<std::uint32_t> idx;
    const int n = cells + 1;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const vec2 uv(float(i) / float(cells), float(j) / float(cells));
        const float x = 2.0f * uv.x - 1.0f, y = 1.0f - 2.0f * uv.y;
        const vec3 nn = normal(x, y);
        pos.insert(pos.end(), {x, y, height(x, y)});
        nrm.insert(nrm.end(), {nn.x, nn.y, nn.z});
        const vec2 a = uv0(uv);
        t0.insert(t0.end(), {a.x, a.y});
        t1.insert(t1.end(), {uv.x, uv.y});
      }
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {  // counter-clockwise seen from +Z (row j + 1 is lower)
        const auto v = std::uint32_t(j * n + i);
        const auto below = v + std::uint32_t(n);
        idx.insert(idx.end(), {below, below + 1, v + 1, below, v + 1, v});
      }
    json attrs = {{"POSITION", b.floats(pos, "VEC3")}, {"NORMAL", b.floats(nrm, "VEC3")}, {"TEXCOORD_0", b.floats(t0, "VEC2")}};
    if (uv1) attrs["TEXCOORD_1"] = b.floats(t1, "VEC2");
    b.singleMesh({{"attributes", attrs}, {"indices", b.accessor(idx, 5125, "SCALAR", idx.size())}, {"material", 0}});
    b.doc["materials"] = json::array({material});
    for (std::size_t k = 0; k < images.size(); ++k) {
      b.doc["images"].push_back({{"uri", "image" + std::to_string(k) + ".png"}});
      b.doc["textures"].push_back({{"source", k}});
    }
    if (!extensions_used.empty()) b.doc["extensionsUsed"] = extensions_used;
    const auto path = b.writeEmbedded();
    for (std::size_t k = 0; k < images.size(); ++k) {
      const int size = images[k].first;
      std::vector<std::uint8_t> px;
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          const auto t = images[k].second(x, y);
          px.insert(px.end(), t.begin(), t.end());
        }
      EXPECT_TRUE(writePng(path.parent_path() / ("image" + std::to_string(k) + ".png"), size, size, px).ok());
    }
    return path;
  }
};

Texels flat(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return [=](int, int) { return std::array<std::uint8_t, 4>{r, g, b, 255}; };
}

/// How a frame is lit: the key light (0: none) and the environment (0: none), no tone mapping.
struct Lights {
  vec3 light_dir{-0.5f, -0.35f, -0.8f};
  float light = 0.0f;
  float environment = 0.0f;
  float exposure = 0.0f;
};

/// The file drawn in the front view; every part of its model one static draw.
gpu::ImageRgba8 render(gpu::Gpu& gpu, const std::filesystem::path& file, const Lights& lights, const std::string& name) {
  auto asset = test::importGltf(file);
  EXPECT_TRUE(asset) << asset.error().str();
  if (!asset) return {};
  UploadOptions upload;
  upload.lod = false;
  auto model = createModelResources(gpu, std::move(*asset), upload);
  EXPECT_TRUE(model) << model.error().str();
  if (!model) return {};
  std::vector<gpu::DrawItem> draws;
  for (const ModelResources::Part& p : (*model)->parts) {
    gpu::DrawItem d{p.gpu_mesh, p.texture, p.base_color, 0, 1, 1, false, p.shading};
    d.emission_texture = p.emission_texture;
    d.maps = p.maps;
    draws.push_back(d);
  }
  const mat4 palette[1] = {mat4(1.0f)};
  gpu::FrameDesc f;
  f.view = glm::lookAt(vec3(0, 0, 3), vec3(0), vec3(0, 1, 0));
  f.proj = glm::orthoRH_ZO(-1.0f, 1.0f, -1.0f, 1.0f, 0.1f, 10.0f);
  f.proj[1][1] *= -1.0f;  // Vulkan clip space: y down
  f.light_dir = glm::normalize(lights.light_dir);
  f.light_color = vec3(lights.light);
  f.environment_intensity = lights.environment;
  f.exposure = lights.exposure;
  f.clear_color = vec4(0, 0, 0, 1);
  f.palettes = palette;
  f.draws = draws;
  gpu::ImageRgba8 img;
  EXPECT_TRUE(gpu.renderOffscreen(f, kSize, kSize, &img).ok());
  test::dump(img, "material_maps_" + name);
  return img;
}

std::unique_ptr<gpu::Gpu> makeGpu(float radiance) {
  auto gpu = test::makeGpu();
  if (!gpu) return gpu;
  gpu->setMsaa(1);
  EXPECT_TRUE(gpu->setEnvironment(environmentMaps(uniformRadiance(radiance), {16, 3, 8})).ok());
  return gpu;
}

#define OSSA_REQUIRE_LIT_GPU(var, radiance)                                                   \
  auto var = makeGpu(radiance);                                                               \
  if (!var) {                                                                                 \
    if (!::ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine"; \
    return;                                                                                   \
  }

float linearAt(const gpu::ImageRgba8& img, int x, int y, int k) { return test::fromSrgb(img.at(x, y)[k] / 255.0f); }

/// The largest difference of two frames over every pixel and channel, in 1/255.
int maxDifference(const gpu::ImageRgba8& a, const gpu::ImageRgba8& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    if (i % 4 != 3) worst = std::max(worst, std::abs(int(a.pixels[i]) - int(b.pixels[i])));
  return worst;
}

double meanDifference(const gpu::ImageRgba8& a, const gpu::ImageRgba8& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if (i % 4 != 3) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / (double(a.pixels.size()) * 0.75);
}

/// The range of the green channel over the frame, in 1/255: a frame that shows something has one.
int contrast(const gpu::ImageRgba8& img) {
  int lo = 255, hi = 0;
  for (std::size_t i = 1; i < img.pixels.size(); i += 4) lo = std::min<int>(lo, img.pixels[i]), hi = std::max<int>(hi, img.pixels[i]);
  return hi - lo;
}

json unlitMaterial(json base_texture) {
  return {{"pbrMetallicRoughness", {{"baseColorTexture", base_texture}}}, {"extensions", {{"KHR_materials_unlit", json::object()}}}};
}

// ---- KHR_texture_transform ----------------------------------------------------------------

/// The spec's transform uv' = T R S uv, with R = [cos sin; -sin cos] (rows), written out here.
vec2 specTransform(vec2 uv, vec2 offset, float rotation, vec2 scale) {
  const vec2 s = uv * scale;
  const float c = std::cos(rotation), n = std::sin(rotation);
  return vec2(c * s.x + n * s.y, -n * s.x + c * s.y) + offset;
}

/// Where in the square's uv the marker texel (the texture's texel `marker` of kTexture) shows:
/// every uv in the square whose transform lands on its centre or a repeat of it (the map is affine).
std::vector<vec2> markerUvs(ivec2 marker, vec2 offset, float rotation, vec2 scale) {
  constexpr int kTexture = 16;
  const vec2 centre = (vec2(marker) + 0.5f) / float(kTexture);
  // The map is affine: its columns are the images of the unit vectors.
  const vec2 o = specTransform(vec2(0), offset, rotation, scale);
  const mat2 m(specTransform(vec2(1, 0), offset, rotation, scale) - o, specTransform(vec2(0, 1), offset, rotation, scale) - o);
  std::vector<vec2> out;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const vec2 uv = glm::inverse(m) * (centre + vec2(i, j) - o);
      if (uv.x > 0.0f && uv.x < 1.0f && uv.y > 0.0f && uv.y < 1.0f) out.push_back(uv);
    }
  return out;
}

/// The centroid (in uv) of the frame's reddish pixels (r high, g below 200/255: the bilinear
/// footprint of the marker where its weight is above about 0.4, symmetric about its centre), and
/// how many there are.
std::pair<vec2, int> redCentroid(const gpu::ImageRgba8& img) {
  vec2 sum(0.0f);
  int count = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y)[0] > 200 && img.at(x, y)[1] < 200) sum += vec2(float(x) + 0.5f, float(y) + 0.5f) / float(kSize), ++count;
  return {count ? sum / float(count) : vec2(-1.0f), count};
}

struct TransformCase {
  const char* name;
  ivec2 marker;
  vec2 offset{0.0f};
  float rotation = 0.0f;
  vec2 scale{1.0f};
};

void PrintTo(const TransformCase& c, std::ostream* os) { *os << c.name; }

class TextureTransformTest : public ::testing::TestWithParam<TransformCase> {};

// A white 16 x 16 texture with one red texel, on an unlit square: the marker shows where the
// spec's T R S puts it (one texel is 4 pixels without the transform; the centroid of its
// bilinear footprint is its centre), within 1.5 pixels.
TEST_P(TextureTransformTest, MovesTheMarkerWhereTheSpecSays) {
  const TransformCase& c = GetParam();
  OSSA_REQUIRE_LIT_GPU(gpu, 0.0f);
  SquareFile file;
  const ivec2 marker = c.marker;
  file.images.push_back({16, [marker](int x, int y) {
                           return ivec2(x, y) == marker ? std::array<std::uint8_t, 4>{255, 0, 0, 255}
                                                        : std::array<std::uint8_t, 4>{255, 255, 255, 255};
                         }});
  const json transform = {{"offset", {c.offset.x, c.offset.y}}, {"rotation", c.rotation}, {"scale", {c.scale.x, c.scale.y}}};
  file.material = unlitMaterial({{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}});
  file.extensions_used = {"KHR_materials_unlit", "KHR_texture_transform"};
  const gpu::ImageRgba8 img = render(*gpu, file.write(), {}, std::string("transform_") + c.name);
  const std::vector<vec2> want = markerUvs(c.marker, c.offset, c.rotation, c.scale);
  ASSERT_EQ(want.size(), 1u) << "the case puts exactly one copy of the marker in the square";
  const auto [got, count] = redCentroid(img);
  ASSERT_GT(count, 0) << "no marker in the frame";
  EXPECT_NEAR(got.x * kSize, want[0].x * kSize, 1.5f) << c.name;
  EXPECT_NEAR(got.y * kSize, want[0].y * kSize, 1.5f) << c.name;
  // And the untransformed place is not where it went (each case moves it by more than 4 pixels).
  const vec2 plain = (vec2(c.marker) + 0.5f) / 16.0f;
  EXPECT_GT(glm::length(got - plain) * kSize, 4.0f) << c.name << ": the marker did not move";
  test::expectNoValidationMessages(*gpu);
}

INSTANTIATE_TEST_SUITE_P(RenderTextureTransform, TextureTransformTest,
                         ::testing::Values(TransformCase{"offset", {3, 3}, {0.3f, -0.2f}},
                                           TransformCase{"rotation", {8, 2}, {0.0f, 0.0f}, 0.5f},
                                           TransformCase{"scale", {3, 2}, {0.0f, 0.0f}, 0.0f, {0.5f, 0.25f}},
                                           TransformCase{"all", {5, 4}, {0.1f, 0.05f}, 0.3f, {0.8f, 0.6f}}),
                         [](const ::testing::TestParamInfo<TransformCase>& param) { return std::string(param.param.name); });

// ---- texCoord 1 ---------------------------------------------------------------------------

// TEXCOORD_0 reads the texture's left (red) half everywhere; TEXCOORD_1 spans it. A base colour
// texture with texCoord 1 shows both halves, with texCoord 0 only red.
TEST(RenderMaterialMaps, TexCoordOneSelectsTheSecondUvSet) {
  OSSA_REQUIRE_LIT_GPU(gpu, 0.0f);
  for (int set : {0, 1}) {
    SquareFile file;
    file.uv1 = true;
    file.uv0 = [](vec2) { return vec2(0.25f, 0.5f); };
    file.images.push_back({16, [](int x, int) {
                             return x < 8 ? std::array<std::uint8_t, 4>{255, 0, 0, 255} : std::array<std::uint8_t, 4>{0, 255, 0, 255};
                           }});
    file.material = unlitMaterial({{"index", 0}, {"texCoord", set}});
    file.extensions_used = {"KHR_materials_unlit"};
    const gpu::ImageRgba8 img = render(*gpu, file.write(), {}, "texcoord" + std::to_string(set));
    ASSERT_EQ(img.width, kSize);
    const std::uint8_t* left = img.at(kSize / 4, kSize / 2);
    const std::uint8_t* right = img.at(3 * kSize / 4, kSize / 2);
    EXPECT_GT(left[0], 240) << "texCoord " << set;
    EXPECT_LT(left[1], 15) << "texCoord " << set;
    if (set == 1) {
      EXPECT_LT(right[0], 15) << "texCoord 1 reads the right half (green) there";
      EXPECT_GT(right[1], 240);
    } else {
      EXPECT_GT(right[0], 240) << "texCoord 0 reads the red half everywhere";
      EXPECT_LT(right[1], 15);
    }
  }
  test::expectNoValidationMessages(*gpu);
}

// ---- occlusion ----------------------------------------------------------------------------

// An occlusion texture of R = 64 on the left half, 255 on the right (strength 1): under the
// environment alone the left half is 64/255 of the right (so the texture is read linear, not
// sRGB); under the key light alone the halves match (occlusion is indirect light only).
TEST(RenderMaterialMaps, OcclusionDarkensIndirectLightOnly) {
  OSSA_REQUIRE_LIT_GPU(gpu, 1.0f);
  SquareFile file;
  file.images.push_back({16, [](int x, int) {
                           const std::uint8_t r = x < 8 ? 64 : 255;
                           return std::array<std::uint8_t, 4>{r, 255, 255, 255};
                         }});
  file.material = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                   {"occlusionTexture", {{"index", 0}, {"strength", 1.0}}}};
  const auto path = file.write();
  Lights env;
  env.environment = 1.0f;
  const gpu::ImageRgba8 indirect = render(*gpu, path, env, "occlusion_environment");
  Lights key;
  key.light = 2.0f;
  const gpu::ImageRgba8 direct = render(*gpu, path, key, "occlusion_light");
  ASSERT_EQ(indirect.width, kSize);
  ASSERT_EQ(direct.width, kSize);
  const int yl = kSize / 2, xl = kSize / 8, xr = 7 * kSize / 8;  // away from the bilinear seam at u = 0.5
  for (int k = 0; k < 3; ++k) {
    const float l = linearAt(indirect, xl, yl, k), r = linearAt(indirect, xr, yl, k);
    ASSERT_GT(r, 0.1f) << "the environment lights the square";
    EXPECT_NEAR(l / r, 64.0f / 255.0f, 0.03f) << "channel " << k;
    EXPECT_NEAR(direct.at(xl, yl)[k], direct.at(xr, yl)[k], 2) << "channel " << k;
  }
  EXPECT_GT(direct.at(xr, yl)[1], 40) << "the key light lights the square";
  test::expectNoValidationMessages(*gpu);
}

// ---- metallic-roughness -------------------------------------------------------------------

// A metallic-roughness texture (G = roughness, B = metallic, linear) times factors of 1 draws
// what those values as factors draw, within 2/255; and not what the factors alone draw.
TEST(RenderMaterialMaps, MetallicRoughnessTextureActsAsItsFactors) {
  OSSA_REQUIRE_LIT_GPU(gpu, 0.6f);
  struct Texel { std::uint8_t g, b; };
  for (const Texel t : {Texel{77, 255}, Texel{200, 0}}) {
    const std::string tag = std::to_string(t.g) + "_" + std::to_string(t.b);
    SquareFile textured;
    textured.cells = 16;
    textured.height = bump;
    textured.normal = bumpNormal;
    textured.images.push_back({4, flat(0, t.g, t.b)});
    const json base = {0.9, 0.6, 0.3, 1.0};
    textured.material = {{"pbrMetallicRoughness", {{"baseColorFactor", base}, {"metallicFactor", 1.0}, {"roughnessFactor", 1.0},
                                                   {"metallicRoughnessTexture", {{"index", 0}}}}}};
    SquareFile factors = textured;
    factors.images.clear();
    factors.material = {{"pbrMetallicRoughness", {{"baseColorFactor", base}, {"metallicFactor", t.b / 255.0}, {"roughnessFactor", t.g / 255.0}}}};
    SquareFile ones = factors;
    ones.material = {{"pbrMetallicRoughness", {{"baseColorFactor", base}, {"metallicFactor", 1.0}, {"roughnessFactor", 1.0}}}};
    Lights lights;
    lights.light = 2.5f;
    lights.environment = 1.0f;
    const gpu::ImageRgba8 a = render(*gpu, textured.write(), lights, "mr_texture_" + tag);
    const gpu::ImageRgba8 b = render(*gpu, factors.write(), lights, "mr_factors_" + tag);
    const gpu::ImageRgba8 c = render(*gpu, ones.write(), lights, "mr_ones_" + tag);
    ASSERT_EQ(a.width, kSize);
    EXPECT_GT(contrast(b), 20) << tag << ": the frame shows the bump's shading";
    EXPECT_LE(maxDifference(a, b), 2) << tag;
    EXPECT_GT(maxDifference(a, c), 20) << tag << ": the texture changed nothing";
  }
  test::expectNoValidationMessages(*gpu);
}

// ---- normal map ---------------------------------------------------------------------------

// A flat square whose normal map encodes the bump (tangent space; the file has no TANGENT, so
// the importer generates it) shades like the bump modelled as geometry: under a grazing key
// light, within 12/255 at every pixel and 2/255 on average; and unlike the flat square.
TEST(RenderMaterialMaps, NormalMapShadesLikeTheGeometry) {
  OSSA_REQUIRE_LIT_GPU(gpu, 0.0f);
  constexpr int kMap = 64;
  const json base = {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
  SquareFile geometry;
  geometry.cells = 64;
  geometry.height = bump;
  geometry.normal = bumpNormal;
  geometry.material = {{"pbrMetallicRoughness", base}};
  SquareFile mapped;
  mapped.cells = 8;
  mapped.images.push_back({kMap, [](int x, int y) {
                             // Texel centre -> the square's point; tangent space = (x, y, z) here (T = +x, B = +y).
                             const float px = 2.0f * (float(x) + 0.5f) / kMap - 1.0f, py = 1.0f - 2.0f * (float(y) + 0.5f) / kMap;
                             const vec3 n = bumpNormal(px, py) * 0.5f + 0.5f;
                             return std::array<std::uint8_t, 4>{std::uint8_t(std::lround(n.x * 255.0f)), std::uint8_t(std::lround(n.y * 255.0f)),
                                                                std::uint8_t(std::lround(n.z * 255.0f)), 255};
                           }});
  mapped.material = {{"pbrMetallicRoughness", base}, {"normalTexture", {{"index", 0}, {"scale", 1.0}}}};
  SquareFile plain = mapped;
  plain.images.clear();
  plain.material = {{"pbrMetallicRoughness", base}};
  const auto mapped_path = mapped.write();
  {
    auto asset = test::importGltf(mapped_path);
    ASSERT_TRUE(asset) << asset.error().str();
    const MeshData& m = asset->meshes.at(0);
    ASSERT_EQ(m.tangents.size(), m.positions.size()) << "the importer generates tangents for a normal map";
    for (const vec4& t : m.tangents) {
      EXPECT_NEAR(t.x, 1.0f, 1e-4f);
      EXPECT_EQ(t.w, 1.0f);
    }
  }
  Lights lights;
  lights.light = 2.5f;
  lights.light_dir = vec3(0.8f, -0.5f, -0.45f);
  const gpu::ImageRgba8 want = render(*gpu, geometry.write(), lights, "normal_geometry");
  const gpu::ImageRgba8 got = render(*gpu, mapped_path, lights, "normal_map");
  const gpu::ImageRgba8 flat_square = render(*gpu, plain.write(), lights, "normal_flat");
  ASSERT_EQ(got.width, kSize);
  EXPECT_GT(contrast(want), 40) << "the bump shows under the light";
  EXPECT_LE(maxDifference(got, want), 12);
  EXPECT_LT(meanDifference(got, want), 2.0);
  EXPECT_GT(maxDifference(got, flat_square), 40) << "the normal map changed nothing";
  test::expectNoValidationMessages(*gpu);
}

// ---- KHR_materials_pbrSpecularGlossiness --------------------------------------------------

// A specular-glossiness material renders as its metallic-roughness equivalent (the
// extension's conversion: a dielectric keeps its diffuse; a metal's base colour is its
// specular), on the bump under the environment and the key light, within 2/255.
TEST(RenderMaterialMaps, SpecularGlossinessRendersAsItsMetallicRoughnessEquivalent) {
  OSSA_REQUIRE_LIT_GPU(gpu, 0.8f);
  struct Case { const char* name; json spec_gloss; json metal_rough; };
  const Case cases[] = {
      {"dielectric",
       {{"diffuseFactor", {0.7, 0.3, 0.2, 1.0}}, {"specularFactor", {0.04, 0.04, 0.04}}, {"glossinessFactor", 0.6}},
       {{"baseColorFactor", {0.7, 0.3, 0.2, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.4}}},
      {"metal",
       {{"diffuseFactor", {0.0, 0.0, 0.0, 1.0}}, {"specularFactor", {0.95, 0.64, 0.54}}, {"glossinessFactor", 0.7}},
       {{"baseColorFactor", {0.95, 0.64, 0.54, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.3}}}};
  for (const Case& c : cases) {
    SquareFile sg;
    sg.cells = 32;
    sg.height = bump;
    sg.normal = bumpNormal;
    sg.material = {{"extensions", {{"KHR_materials_pbrSpecularGlossiness", c.spec_gloss}}}};
    sg.extensions_used = {"KHR_materials_pbrSpecularGlossiness"};
    SquareFile mr = sg;
    mr.extensions_used = json::array();
    mr.material = {{"pbrMetallicRoughness", c.metal_rough}};
    Lights lights;
    lights.light = 2.0f;
    lights.environment = 1.0f;
    const gpu::ImageRgba8 a = render(*gpu, sg.write(), lights, std::string("specgloss_") + c.name);
    const gpu::ImageRgba8 b = render(*gpu, mr.write(), lights, std::string("metalrough_") + c.name);
    ASSERT_EQ(a.width, kSize);
    EXPECT_GT(contrast(b), 20) << c.name << ": the frame shows the bump's shading";
    EXPECT_LE(maxDifference(a, b), 2) << c.name;
  }
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
