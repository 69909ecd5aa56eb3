// glTF materials and images.
#include <gtest/gtest.h>

#include <fstream>

#include "gltf_builder.hpp"
#include "ossa/assets/image_io.hpp"
#include "support/jpeg_writer.hpp"

namespace ossa::test {
namespace {

GltfBuilder withMaterial(const json& material) {
  GltfBuilder b;
  b.doc["materials"] = json::array({material});
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}, {"material", 0}});
  return b;
}

TEST(GltfMaterial, AlphaModesEmissionAndMetallicRoughness) {
  auto r = importGltf(withMaterial({{"name", "m"}, {"alphaMode", "MASK"}, {"alphaCutoff", 0.3}, {"emissiveFactor", {1, 0.5, 0}},
                                    {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.2, 0.6}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}}})
                          .writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MaterialData& m = r->materials[0];
  EXPECT_EQ(m.alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.3f);
  EXPECT_EQ(m.emission, vec3(1, 0.5f, 0));
  EXPECT_NEAR(m.base_color.r, 0.8f, 1e-6f);  // dielectric: the base colour is the diffuse
  EXPECT_FLOAT_EQ(m.opacity, 0.6f);
  EXPECT_EQ(m.model, ShadingModel::blinn);
  EXPECT_NEAR(m.specular.r, 0.02f, 1e-6f);   // F0 0.04 x (1 - roughness)
  EXPECT_NEAR(m.shininess, 2.0f / 0.0625f - 2.0f, 1e-3f);
  auto blend = importGltf(withMaterial({{"alphaMode", "BLEND"}}).writeEmbedded());
  ASSERT_TRUE(blend) << errorOf(blend);
  EXPECT_EQ(blend->materials[0].alpha_mode, AlphaMode::blend);
  auto bad = importGltf(withMaterial({{"alphaMode", "CLIP"}}).writeEmbedded());
  EXPECT_NE(errorOf(bad).find("/materials/0/alphaMode: alphaMode 'CLIP' is not OPAQUE, MASK or BLEND"), std::string::npos) << errorOf(bad);
}

TEST(GltfMaterial, ExtensionsWarnedRequiredOnesRefused) {
  GltfBuilder b = withMaterial({{"extensions", {{"KHR_materials_clearcoat", json::object()}}}});
  b.doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_texture_transform"};
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_TRUE(hasWarning(*r, "KHR_materials_clearcoat is not supported"));
  EXPECT_TRUE(hasWarning(*r, "extension KHR_materials_clearcoat is not supported"));
  EXPECT_FALSE(hasWarning(*r, "KHR_texture_transform")) << ::testing::PrintToString(r->warnings);  // read
  b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  auto e = importGltf(b.writeEmbedded());
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, Errc::unsupported);
  EXPECT_NE(errorOf(e).find("/extensionsRequired/0: required extension KHR_draco_mesh_compression is not supported"), std::string::npos);
}

std::vector<std::uint8_t> pngBytes(const std::filesystem::path& p) {
  std::vector<std::uint8_t> rgba{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
  EXPECT_TRUE(writePng(p, 2, 2, rgba));
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(GltfMaterial, TexturesFromFileDataUriAndBufferView) {
  GltfBuilder b = withMaterial({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const auto dir = gltfScratch();
  const std::vector<std::uint8_t> png = pngBytes(dir / "tex.png");
  const int view = b.view(png.data(), png.size());
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["images"] = json::array({{{"uri", "tex.png"}}, {{"uri", "data:image/png;base64," + base64(png)}},
                                 {{"bufferView", view}, {"mimeType", "image/png"}}});
  json d = b.doc;
  d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(b.bin)}}});
  std::ofstream(dir / "m.gltf") << d.dump();
  auto r = importGltf(dir / "m.gltf");
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->images.size(), 3u);
  for (const ImageData& im : r->images) {
    EXPECT_TRUE(im.found) << im.name;
    ASSERT_EQ(im.rgba.size(), 16u);
    EXPECT_EQ(im.rgba[0], 255);
    EXPECT_EQ(im.rgba[15], 128);
  }
  EXPECT_EQ(r->materials[0].image, 0);
}

TEST(GltfMaterial, EmbeddedJpegInAGlbDecodesOrIsProbed) {
  GltfBuilder b = withMaterial({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const std::string jpg = jpegBytes(300, 120, 3, flatPixels(300, 120, {200, 100, 50}));
  const int view = b.view(jpg.data(), jpg.size());
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/jpeg"}}});
  const auto glb = b.writeGlb();
  ImportOptions o;
  o.max_texture_size = 64;
  auto r = importGltf(glb, o);
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->images.size(), 1u);
  const ImageData& im = r->images[0];
  EXPECT_TRUE(im.found);
  EXPECT_FALSE(im.header_only);
  EXPECT_EQ(im.width, 64);
  EXPECT_EQ(im.height, 25);  // 120 * 64 / 300, rounded down as fitWithin does
  EXPECT_EQ(im.source_width, 300);
  EXPECT_EQ(im.source_height, 120);
  ASSERT_EQ(im.rgba.size(), 64u * 25u * 4u);
  EXPECT_NEAR(im.rgba[0], 200, 4);
  EXPECT_NEAR(im.rgba[1], 100, 4);
  EXPECT_NEAR(im.rgba[2], 50, 4);

  o.decode_images = false;  // as ossa inspect reads it: the same sizes, no pixels
  auto h = importGltf(glb, o);
  ASSERT_TRUE(h) << errorOf(h);
  const ImageData& hi = h->images[0];
  EXPECT_TRUE(hi.found);
  EXPECT_TRUE(hi.header_only);
  EXPECT_TRUE(hi.rgba.empty());
  EXPECT_EQ(hi.width, im.width);
  EXPECT_EQ(hi.height, im.height);
  EXPECT_EQ(hi.decodedBytes(), im.rgba.size());
  EXPECT_TRUE(h->validate());
}

TEST(GltfMaterial, DoubleSidedAndEmissiveTextureAreReadWithoutAWarning) {
  GltfBuilder b = withMaterial({{"doubleSided", true},
                                {"emissiveFactor", {1, 1, 0.5}},
                                {"emissiveTexture", {{"index", 1}}},
                                {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const auto dir = gltfScratch();
  const std::vector<std::uint8_t> png = pngBytes(dir / "tex.png");
  b.doc["textures"] = json::array({{{"source", 0}}, {{"source", 1}}});
  b.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(png)}}, {{"uri", "data:image/png;base64," + base64(png)}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  const MaterialData& m = r->materials[0];
  EXPECT_TRUE(m.double_sided);
  EXPECT_EQ(m.image, 0);
  EXPECT_EQ(m.emission_image, 1);
  EXPECT_EQ(m.emission, vec3(1, 1, 0.5f));
  EXPECT_EQ(shadingOf(m).double_sided, true);
  for (const std::string& w : r->warnings)  // (the test quad's own warning about a trailing index is not about these)
    EXPECT_TRUE(w.find("doubleSided") == std::string::npos && w.find("emissive") == std::string::npos) << w;
  auto one = importGltf(withMaterial({{"doubleSided", false}}).writeEmbedded());
  ASSERT_TRUE(one) << errorOf(one);
  EXPECT_FALSE(one->materials[0].double_sided);
  EXPECT_EQ(one->materials[0].emission_image, -1);
  auto bad = importGltf(withMaterial({{"doubleSided", 1}}).writeEmbedded());
  EXPECT_NE(errorOf(bad).find("/materials/0/doubleSided"), std::string::npos) << errorOf(bad);
}

TEST(GltfMaterial, ImageOutsideTheFolderIsRefusedWithAWarning) {
  GltfBuilder b = withMaterial({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["images"] = json::array({{{"uri", "../secret.png"}}});
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_FALSE(r->images[0].found);
  EXPECT_TRUE(hasWarning(*r, "leaves the model's folder"));
}

}  // namespace
}  // namespace ossa::test
