// Valid glTF 2.0 files that conformance suites hold: asset.minVersion, and
// KHR_materials_pbrSpecularGlossiness converted to metallic-roughness.
#include <gtest/gtest.h>

#include "gltf_builder.hpp"
#include "ossa/assets/image_io.hpp"

namespace ossa::test {
namespace {

GltfBuilder quadWith(const json& material) {
  GltfBuilder b;
  b.doc["materials"] = json::array({material});
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}, {"material", 0}});
  return b;
}

TEST(GltfConformance, MinVersionAboveTwoZeroIsOneErrorLine) {
  GltfBuilder b = quadWith(json::object());
  b.doc["asset"]["minVersion"] = "2.1";
  auto r = importGltf(b.writeEmbedded());
  ASSERT_FALSE(r);
  const std::string e = r.error().str();
  EXPECT_EQ(r.error().code, Errc::unsupported);
  EXPECT_NE(e.find("/asset/minVersion: the file needs glTF 2.1 or later (minVersion); this importer reads glTF 2.0"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(GltfConformance, MinVersionTwoZeroLoads) {
  GltfBuilder b = quadWith(json::object());
  b.doc["asset"]["minVersion"] = "2.0";
  auto r = importGltf(b.writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes.size(), 1u);
}

TEST(GltfConformance, SpecularGlossinessLoadsConvertedWithItsDiffuseTexture) {
  const std::filesystem::path dir = gltfScratch();
  const std::vector<std::uint8_t> rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  ASSERT_TRUE(writePng(dir / "diffuse.png", 2, 2, rgba));
  json sg = {{"diffuseFactor", {0.5, 0.25, 1.0, 1.0}}, {"specularFactor", {0.5, 0.5, 0.5}}, {"glossinessFactor", 0.5},
             {"diffuseTexture", {{"index", 0}}}};
  GltfBuilder b = quadWith({{"name", "sg"}, {"extensions", {{"KHR_materials_pbrSpecularGlossiness", sg}}}});
  b.doc["images"] = json::array({{{"uri", "diffuse.png"}}});
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["extensionsUsed"] = json::array({"KHR_materials_pbrSpecularGlossiness"});
  b.doc["extensionsRequired"] = json::array({"KHR_materials_pbrSpecularGlossiness"});
  std::filesystem::path file = b.writeEmbedded();
  std::filesystem::copy_file(dir / "diffuse.png", file.parent_path() / "diffuse.png", std::filesystem::copy_options::overwrite_existing);
  auto r = importGltf(file);
  ASSERT_TRUE(r) << errorOf(r);
  const MaterialData& m = r->materials.at(0);
  EXPECT_EQ(m.image, 0);  // the diffuse texture is the base colour's
  EXPECT_NEAR(m.roughness, 0.5f, 1e-6f);  // 1 - glossinessFactor
  EXPECT_GT(m.metallic, 0.0f);  // a grey 0.5 specular is brighter than any dielectric's
  EXPECT_LT(m.metallic, 1.0f);
  EXPECT_FLOAT_EQ(m.opacity, 1.0f);
  EXPECT_FALSE(hasWarning(*r, "KHR_materials_pbrSpecularGlossiness")) << ::testing::PrintToString(r->warnings);
  // Posing: the mesh is drawn where the file puts it (the material changes nothing else).
  ASSERT_EQ(r->meshes.size(), 1u);
  EXPECT_FALSE(r->meshes[0].positions.empty());
}

TEST(GltfConformance, SpecularGlossinessOverridesMetallicRoughness) {
  json sg = {{"diffuseFactor", {0.2, 0.4, 0.6, 0.5}}};
  auto r = importGltf(quadWith({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}},
                                {"extensions", {{"KHR_materials_pbrSpecularGlossiness", sg}}}})
                          .writeEmbedded());
  ASSERT_TRUE(r) << errorOf(r);
  // specularFactor and glossinessFactor default to 1: a white, mirror-smooth metal.
  EXPECT_NEAR(r->materials[0].metallic, 1.0f, 1e-5f);
  EXPECT_NEAR(r->materials[0].roughness, 0.0f, 1e-6f);
  EXPECT_NEAR(r->materials[0].base_color.g, 1.0f, 1e-5f);
  EXPECT_NEAR(r->materials[0].opacity, 0.5f, 1e-6f);
}

// The fuzz seeds (tests/fuzz/seeds-gltf) import, or fail with an Error naming the file;
// the specular-glossiness seed imports and the minVersion 2.1 seed does not.
TEST(GltfConformance, FuzzSeedsImportOrFailCleanly) {
  const std::filesystem::path dir = std::filesystem::path(OSSA_SOURCE_DIR) / "tests/fuzz/seeds-gltf";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    auto r = importGltf(e.path());
    if (!r) {
      EXPECT_FALSE(r.error().file.empty()) << e.path() << ": " << r.error().str();
    }
  }
  auto sg = importGltf(dir / "specular_glossiness.gltf");
  EXPECT_TRUE(sg) << errorOf(sg);
  EXPECT_FALSE(importGltf(dir / "min_version_2_1.gltf"));
}

}  // namespace
}  // namespace ossa::test
