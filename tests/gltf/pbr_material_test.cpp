// glTF materials as the metallic-roughness model: factors, the texture slots with
// texCoord 0/1 and KHR_texture_transform, KHR_materials_emissive_strength,
// KHR_materials_unlit, KHR_materials_pbrSpecularGlossiness converted, hostile
// values (warnings with a fallback, naming the JSON pointer), TEXCOORD_1 and TANGENT.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "gltf_builder.hpp"
#include "ossa/assets/image_io.hpp"

namespace ossa::test {
namespace {

/// `n` textures, each over its own 1x1 PNG data URI.
void addTextures(GltfBuilder& b, int n) {
  const auto p = gltfScratch() / "px.png";
  const std::vector<std::uint8_t> rgba{10, 20, 30, 255};
  EXPECT_TRUE(writePng(p, 1, 1, rgba));
  std::ifstream in(p, std::ios::binary);
  const std::vector<std::uint8_t> png{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  b.doc["images"] = json::array();
  b.doc["textures"] = json::array();
  for (int i = 0; i < n; ++i) {
    b.doc["images"].push_back({{"uri", "data:image/png;base64," + base64(png)}});
    b.doc["textures"].push_back({{"source", i}});
  }
}

/// A quad in the z = 0 plane facing +Z (two triangles), UVs v down, and `material`.
GltfBuilder quadWith(const json& material, bool second_uvs = false) {
  GltfBuilder b;
  b.doc["materials"] = json::array({material});
  const std::vector<std::uint16_t> idx{0, 1, 2, 0, 2, 3};
  json attrs = {{"POSITION", b.quad()},
                {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")},
                {"TEXCOORD_0", b.floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2")}};
  if (second_uvs) attrs["TEXCOORD_1"] = b.floats({0.5f, 0.5f, 1, 0.5f, 1, 0, 0.5f, 0}, "VEC2");
  b.singleMesh({{"attributes", attrs}, {"indices", b.accessor(idx, 5123, "SCALAR", 6)}, {"material", 0}});
  addTextures(b, 4);
  return b;
}

/// Imports `b`, with every 12345.5 in its text written as 1e999 (infinity when read).
ModelAsset importOk(const GltfBuilder& b) {
  GltfBuilder copy = b;
  const auto path = copy.writeEmbedded();
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (std::size_t at; (at = text.find("12345.5")) != std::string::npos;) text.replace(at, 7, "1e999");
  std::ofstream(path, std::ios::binary) << text;
  auto r = importGltf(path);
  EXPECT_TRUE(r) << errorOf(r);
  if (!r) return {};
  EXPECT_TRUE(r->validate()) << r->validate().error().str();
  return std::move(*r);
}

TEST(GltfPbr, FactorsAndEveryTextureSlotArrive) {
  const json mat = {{"pbrMetallicRoughness",
                     {{"baseColorFactor", {0.9, 0.5, 0.1, 1}}, {"metallicFactor", 0.3}, {"roughnessFactor", 0.6},
                      {"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 1}, {"texCoord", 1}}}}},
                    {"normalTexture", {{"index", 2}, {"scale", 0.5}}},
                    {"occlusionTexture", {{"index", 3}, {"strength", 0.25}, {"texCoord", 1}}},
                    {"emissiveTexture", {{"index", 1}}},
                    {"emissiveFactor", {1, 1, 1}}};
  const ModelAsset a = importOk(quadWith(mat, true));
  ASSERT_EQ(a.materials.size(), 1u);
  const MaterialData& m = a.materials[0];
  EXPECT_EQ(m.base_color, vec4(0.9f, 0.5f, 0.1f, 1.0f));  // the spec's base colour, not a diffuse
  EXPECT_FLOAT_EQ(m.metallic, 0.3f);
  EXPECT_FLOAT_EQ(m.roughness, 0.6f);
  EXPECT_EQ(m.f0, vec3(0.04f));
  EXPECT_EQ(m.image, 0);
  EXPECT_EQ(m.image_uv.tex_coord, 0);
  EXPECT_EQ(m.metallic_roughness.image, 1);
  EXPECT_EQ(m.metallic_roughness.uv.tex_coord, 1);
  EXPECT_EQ(m.normal.image, 2);
  EXPECT_FLOAT_EQ(m.normal_scale, 0.5f);
  EXPECT_EQ(m.occlusion.image, 3);
  EXPECT_EQ(m.occlusion.uv.tex_coord, 1);
  EXPECT_FLOAT_EQ(m.occlusion_strength, 0.25f);
  EXPECT_EQ(m.emission_image, 1);
  EXPECT_TRUE(m.image_uv.transform.identity());
  for (const std::string& w : a.warnings) EXPECT_EQ(w.find("not drawn"), std::string::npos) << w;
  ASSERT_EQ(a.meshes.size(), 1u);
  ASSERT_EQ(a.meshes[0].uvs1.size(), 4u);
  EXPECT_EQ(a.meshes[0].uvs1[1], vec2(1.0f, 0.5f));
}

TEST(GltfPbr, MetallicAndRoughnessDefaultToOne) {
  const ModelAsset none = importOk(quadWith(json::object()));
  EXPECT_EQ(none.materials[0].metallic, 1.0f);
  EXPECT_EQ(none.materials[0].roughness, 1.0f);
  const ModelAsset empty = importOk(quadWith({{"pbrMetallicRoughness", json::object()}}));
  EXPECT_EQ(empty.materials[0].metallic, 1.0f);
  EXPECT_EQ(empty.materials[0].roughness, 1.0f);
  EXPECT_EQ(empty.materials[0].occlusion_strength, 1.0f);
  EXPECT_EQ(empty.materials[0].normal_scale, 1.0f);
  EXPECT_FALSE(empty.materials[0].normal.present());
}

TEST(GltfPbr, TextureTransformIsReadAndItsTexCoordWins) {
  const json tt = {{"offset", {0.5, -0.25}}, {"rotation", 1.5}, {"scale", {2, 3}}, {"texCoord", 1}};
  GltfBuilder b = quadWith({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 0},
                                                                            {"extensions", {{"KHR_texture_transform", tt}}}}}}}},
                           true);
  b.doc["extensionsUsed"] = {"KHR_texture_transform"};
  b.doc["extensionsRequired"] = {"KHR_texture_transform"};
  const ModelAsset a = importOk(b);
  const TextureMapping& uv = a.materials[0].image_uv;
  EXPECT_EQ(uv.tex_coord, 1);
  EXPECT_EQ(uv.transform.offset, vec2(0.5f, -0.25f));
  EXPECT_FLOAT_EQ(uv.transform.rotation, 1.5f);
  EXPECT_EQ(uv.transform.scale, vec2(2.0f, 3.0f));
  EXPECT_FALSE(uv.transform.identity());
  EXPECT_FALSE(hasWarning(a, "KHR_texture_transform")) << ::testing::PrintToString(a.warnings);
  // The extension's matrices, T x R x S, each written out as its rows say.
  const float c = std::cos(1.5f), s = std::sin(1.5f);
  const mat3 t = glm::transpose(mat3(1, 0, 0.5f, 0, 1, -0.25f, 0, 0, 1));
  const mat3 r = glm::transpose(mat3(c, s, 0, -s, c, 0, 0, 0, 1));
  const mat3 sc = glm::transpose(mat3(2, 0, 0, 0, 3, 0, 0, 0, 1));
  const mat3 want = t * r * sc;
  const mat3 got = uv.transform.matrix();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) EXPECT_NEAR(got[col][row], want[col][row], 1e-6f) << col << "," << row;
  const vec2 p = uv.transform.apply(vec2(1.0f, 0.0f));  // scaled to (2, 0), turned, moved
  EXPECT_NEAR(p.x, 2.0f * c + 0.5f, 1e-6f);
  EXPECT_NEAR(p.y, -2.0f * s - 0.25f, 1e-6f);
}

TEST(GltfPbr, EmissiveStrengthMultipliesAndUnlitIsConstant) {
  GltfBuilder b = quadWith({{"emissiveFactor", {1, 0.5, 0.25}},
                            {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}},
                                            {"KHR_materials_unlit", json::object()}}}});
  b.doc["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_unlit"};
  b.doc["extensionsRequired"] = {"KHR_materials_emissive_strength"};
  const ModelAsset a = importOk(b);
  EXPECT_EQ(a.materials[0].emission, vec3(4.0f, 2.0f, 1.0f));
  EXPECT_EQ(a.materials[0].model, ShadingModel::constant);
  EXPECT_TRUE(shadingOf(a.materials[0]).unlit);
  EXPECT_FALSE(hasWarning(a, "not supported")) << ::testing::PrintToString(a.warnings);
}

/// A material of KHR_materials_pbrSpecularGlossiness with these factors.
MaterialData specGloss(const json& diffuse, const json& specular, double glossiness) {
  GltfBuilder b = quadWith({{"extensions", {{"KHR_materials_pbrSpecularGlossiness",
                                             {{"diffuseFactor", diffuse}, {"specularFactor", specular}, {"glossinessFactor", glossiness}}}}}});
  b.doc["extensionsRequired"] = {"KHR_materials_pbrSpecularGlossiness"};
  const ModelAsset a = importOk(b);
  return a.materials.empty() ? MaterialData{} : a.materials[0];
}

TEST(GltfPbr, SpecularGlossinessOfAPureMetalIsMetallic) {
  // Gold: no diffuse, the specular colour is the metal's reflectance.
  const MaterialData m = specGloss({0, 0, 0, 1}, {1.0, 0.766, 0.336}, 0.8);
  EXPECT_NEAR(m.metallic, 1.0f, 1e-4f);
  EXPECT_NEAR(m.roughness, 0.2f, 1e-6f);
  EXPECT_NEAR(m.base_color.r, 1.0f, 1e-3f);
  EXPECT_NEAR(m.base_color.g, 0.766f, 1e-3f);
  EXPECT_NEAR(m.base_color.b, 0.336f, 1e-3f);
}

TEST(GltfPbr, SpecularGlossinessOfAPureDielectricKeepsItsDiffuse) {
  const MaterialData m = specGloss({0.6, 0.3, 0.2, 0.5}, {0.04, 0.04, 0.04}, 0.25);
  EXPECT_NEAR(m.metallic, 0.0f, 1e-6f);
  EXPECT_NEAR(m.roughness, 0.75f, 1e-6f);
  EXPECT_NEAR(m.base_color.r, 0.6f, 1e-5f);
  EXPECT_NEAR(m.base_color.g, 0.3f, 1e-5f);
  EXPECT_NEAR(m.base_color.b, 0.2f, 1e-5f);
  EXPECT_NEAR(m.opacity, 0.5f, 1e-6f);
  EXPECT_EQ(m.f0, vec3(0.04f));
  // Below the dielectric's reflectance: still no metal.
  EXPECT_EQ(specGloss({0.5, 0.5, 0.5, 1}, {0.01, 0.01, 0.01}, 1.0).metallic, 0.0f);
}

TEST(GltfPbr, SpecularGlossinessTextureIsConvertedTexelByTexel) {
  // Texel 0: white specular, glossiness 0.8 (a white metal); texel 1: black (no specular, glossy).
  const auto png = gltfScratch() / "sg.png";
  ASSERT_TRUE(writePng(png, 2, 1, std::vector<std::uint8_t>{255, 255, 255, 204, 0, 0, 0, 255}));
  std::ifstream in(png, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  GltfBuilder b = quadWith({{"extensions", {{"KHR_materials_pbrSpecularGlossiness",
                                             {{"diffuseFactor", {0.5, 0.5, 0.5, 0.75}}, {"specularGlossinessTexture", {{"index", 0}}}}}}}});
  b.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(bytes)}}});
  b.doc["textures"] = json::array({{{"source", 0}}});
  const ModelAsset a = importOk(b);
  ASSERT_EQ(a.images.size(), 3u);  // the file's, then the baked base colour and metallic-roughness
  const MaterialData& m = a.materials[0];
  ASSERT_EQ(m.image, 1);
  ASSERT_EQ(m.metallic_roughness.image, 2);
  EXPECT_EQ(m.metallic, 1.0f);  // the factors are in the texels
  EXPECT_EQ(m.roughness, 1.0f);
  const std::vector<std::uint8_t>& mr = a.images[2].rgba;
  ASSERT_EQ(mr.size(), 8u);
  EXPECT_EQ(mr[2], 255);  // texel 0: metal
  EXPECT_EQ(mr[1], 51);   // roughness 1 - 0.8
  EXPECT_EQ(mr[6], 0);    // texel 1: a dielectric (its specular is below 0.04)
  EXPECT_EQ(mr[5], 0);    // glossiness 1
  const std::vector<std::uint8_t>& base = a.images[1].rgba;
  EXPECT_EQ(base[0], 255);  // the white metal's base colour is its specular
  EXPECT_NEAR(base[4], 191, 1);  // the dielectric: its diffuse 0.5 / 0.96 (no specular to take from it), sRGB 191
  EXPECT_EQ(base[3], 191);  // diffuse alpha 0.75
  EXPECT_FALSE(hasWarning(a, "specularGlossinessTexture")) << ::testing::PrintToString(a.warnings);
}

TEST(GltfPbr, HostileValuesAreWarnedWithAFallback) {
  const json mat = {{"pbrMetallicRoughness", {{"metallicFactor", 3}, {"roughnessFactor", -1}, {"baseColorFactor", {2, 0.5, 12345.5, 1}},
                                              {"baseColorTexture", {{"index", 9}}}, {"metallicRoughnessTexture", {{"index", 1}, {"texCoord", 5}}}}},
                    {"occlusionTexture", {{"index", 3}, {"strength", 2}}},
                    {"normalTexture", {{"index", 2}, {"scale", 12345.5}}},
                    {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", -2}}}}},
                    {"emissiveFactor", {1, 1, 1}}};
  const ModelAsset a = importOk(quadWith(mat));
  ASSERT_EQ(a.materials.size(), 1u);
  const MaterialData& m = a.materials[0];
  const std::string pbr = "/materials/0/pbrMetallicRoughness/";
  EXPECT_TRUE(hasWarning(a, pbr + "metallicFactor: 3 is outside 0..1; 1 is used")) << ::testing::PrintToString(a.warnings);
  EXPECT_EQ(m.metallic, 1.0f);
  EXPECT_TRUE(hasWarning(a, pbr + "roughnessFactor: -1 is outside 0..1; 0 is used"));
  EXPECT_EQ(m.roughness, 0.0f);
  EXPECT_TRUE(hasWarning(a, pbr + "baseColorFactor/0: 2 is not in 0..1; 1 is used"));
  EXPECT_TRUE(hasWarning(a, pbr + "baseColorFactor/2: inf is not in 0..1; 1 is used"));
  EXPECT_EQ(m.base_color, vec4(1.0f, 0.5f, 1.0f, 1.0f));
  EXPECT_TRUE(hasWarning(a, pbr + "baseColorTexture/index: texture 9 does not exist (4 textures)"));
  EXPECT_EQ(m.image, -1);
  EXPECT_TRUE(hasWarning(a, pbr + "metallicRoughnessTexture/texCoord: TEXCOORD_5 is not read"));
  EXPECT_EQ(m.metallic_roughness.uv.tex_coord, 0);
  EXPECT_EQ(m.metallic_roughness.image, 1);
  EXPECT_TRUE(hasWarning(a, "/materials/0/occlusionTexture/strength: 2 is outside 0..1; 1 is used"));
  EXPECT_EQ(m.occlusion_strength, 1.0f);
  EXPECT_TRUE(hasWarning(a, "/materials/0/normalTexture/scale: is not a finite number; 1 is used"));
  EXPECT_EQ(m.normal_scale, 1.0f);
  EXPECT_TRUE(hasWarning(a, "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength: -2 is outside"));
  EXPECT_EQ(m.emission, vec3(0.0f));
}

TEST(GltfPbr, TexCoordOfTheWrongTypeIsStillAnError) {
  auto r = importGltf(quadWith({{"normalTexture", {{"index", 0}, {"texCoord", "one"}}}}).writeEmbedded());
  EXPECT_NE(errorOf(r).find("/materials/0/normalTexture/texCoord"), std::string::npos) << errorOf(r);
}

TEST(GltfPbr, TangentsFromTheFileAreKept) {
  GltfBuilder b = quadWith({{"normalTexture", {{"index", 2}}}});
  b.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] =
      b.floats({0, 2, 0, 1, 0, 1, 0, -1, 0, 1, 0, 1, 0, 1, 0, -0.5f}, "VEC4");
  const ModelAsset a = importOk(b);
  ASSERT_EQ(a.meshes[0].tangents.size(), 4u);
  EXPECT_EQ(a.meshes[0].tangents[0], vec4(0, 1, 0, 1));  // normalised
  EXPECT_EQ(a.meshes[0].tangents[1], vec4(0, 1, 0, -1));
  EXPECT_EQ(a.meshes[0].tangents[3], vec4(0, 1, 0, -1));  // w as its sign
}

TEST(GltfPbr, TangentsAreGeneratedForANormalMapOnly) {
  const ModelAsset a = importOk(quadWith({{"normalTexture", {{"index", 2}}}}));
  ASSERT_EQ(a.meshes[0].tangents.size(), 4u);
  for (const vec4& t : a.meshes[0].tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6f);  // +U is +X on this quad
    EXPECT_NEAR(t.y, 0.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);
  }
  EXPECT_TRUE(importOk(quadWith(json::object())).meshes[0].tangents.empty());
  // The map reads TEXCOORD_1, which the primitive lacks: warned, no tangents.
  const ModelAsset missing = importOk(quadWith({{"normalTexture", {{"index", 2}, {"texCoord", 1}}}}));
  EXPECT_TRUE(missing.meshes[0].tangents.empty());
  EXPECT_TRUE(hasWarning(missing, "/meshes/0/primitives/0: the material's normal map reads TEXCOORD_1")) << ::testing::PrintToString(missing.warnings);
}

}  // namespace
}  // namespace ossa::test
