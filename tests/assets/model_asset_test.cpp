#include "ossa/assets/model_asset.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <functional>
#include <limits>

namespace ossa {
namespace {

/// A small valid asset: a 2-joint skeleton, one skinned triangle pair, one clip.
ModelAsset validAsset() {
  ModelAsset a;
  a.skeleton.names = {"root", "arm"};
  a.skeleton.parents = {-1, 0};
  a.skeleton.rest = {Trs{}, Trs{vec3(0, 1, 0)}};
  a.skeleton.rest_matrix = {mat4(1.0f), glm::translate(mat4(1.0f), vec3(0, 1, 0))};
  a.skeleton.is_joint = {true, true};

  MeshData m;
  m.name = "body";
  m.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)};
  m.normals.assign(4, vec3(0, 0, 1));
  m.uvs.assign(4, vec2(0.5f));
  m.joints.assign(4, u16vec4(0, 1, 0, 0));
  m.weights.assign(4, vec4(0.5f, 0.5f, 0, 0));
  m.indices = {0, 1, 2, 0, 2, 3};
  m.source_index = {0, 1, 2, 3};
  m.source_positions = 4;
  m.max_influences = 2;
  m.material = 0;
  m.skin.joints = {0, 1};
  m.skin.inverse_bind = {mat4(1.0f), mat4(1.0f)};
  a.meshes.push_back(m);

  a.materials.push_back(MaterialData{"skin", vec4(1.0f), 0, "tex.png"});
  ImageData img;
  img.name = "tex";
  a.images.push_back(img);

  ClipData c;
  c.name = "wave";
  c.start = 0.0f;
  c.end = 1.0f;
  JointTrack t;
  t.node = 1;
  t.name = "arm";
  t.rotation.times = {0.0f, 0.5f, 1.0f};
  t.rotation.values.assign(3, quat(1, 0, 0, 0));
  c.tracks.push_back(t);
  a.clips.push_back(c);
  return a;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

struct Violation {
  const char* what;
  std::function<void(ModelAsset&)> breakIt;
  const char* expect;  ///< a piece of the message
};
void PrintTo(const Violation& v, std::ostream* os) { *os << v.what; }

class ModelAssetValidate : public ::testing::TestWithParam<Violation> {};

TEST(ModelAssetValidateOk, AcceptsAValidAsset) {
  const auto a = validAsset();
  const auto st = a.validate();
  EXPECT_TRUE(st.ok()) << st.error().str();
}

TEST(ModelAssetValidateOk, AcceptsAnEmptyAsset) { EXPECT_TRUE(ModelAsset{}.validate().ok()); }

TEST(ModelAssetValidateOk, AcceptsMaterialBounds) {
  auto a = validAsset();
  MaterialData& m = a.materials[0];
  m.model = ShadingModel::blinn;
  m.specular = vec3(0.0f, 1.0f, kMaxColorComponent);
  m.emission = vec3(kMaxColorComponent, 0.0f, 2.5f);  // HDR emission is allowed
  m.shininess = kMaxShininess;
  m.opacity = 0.0f;
  m.alpha_mode = AlphaMode::blend;
  m.alpha_cutoff = 1.0f;
  auto st = a.validate();
  EXPECT_TRUE(st.ok()) << st.error().str();
  m.shininess = 0.0f;
  m.opacity = 1.0f;
  m.alpha_cutoff = 0.0f;
  st = a.validate();
  EXPECT_TRUE(st.ok()) << st.error().str();
}

TEST(MaterialData, DefaultsAreAnOpaqueWhiteLambert) {
  const MaterialData m;
  EXPECT_EQ(m.model, ShadingModel::lambert);
  EXPECT_EQ(m.specular, vec3(0.0f));
  EXPECT_EQ(m.emission, vec3(0.0f));
  EXPECT_EQ(m.opacity, 1.0f);
  EXPECT_EQ(m.alpha_mode, AlphaMode::opaque);
  EXPECT_EQ(m.alpha_cutoff, 0.5f);
  EXPECT_STREQ(shadingModelName(ShadingModel::phong), "phong");
  EXPECT_STREQ(shadingModelName(ShadingModel::constant), "constant");
  EXPECT_STREQ(alphaModeName(AlphaMode::mask), "mask");
  EXPECT_STREQ(alphaModeName(AlphaMode::blend), "blend");
}

TEST(ModelAssetValidateOk, HeaderOnlyImageHasSizesAndNoPixels) {
  ModelAsset a;
  ImageData im;
  im.found = true;
  im.header_only = true;  // ImportOptions::decode_images false
  im.width = 4;
  im.height = 2;
  a.images.push_back(im);
  EXPECT_TRUE(a.validate().ok());
  EXPECT_EQ(a.images[0].decodedBytes(), 32u);
  a.images[0].rgba.assign(32, 0);  // header-only yet with pixels: inconsistent
  EXPECT_FALSE(a.validate().ok());
  a.images[0].rgba.clear();
  a.images[0].width = 0;
  EXPECT_FALSE(a.validate().ok());
}

TEST(ModelAssetValidateOk, AcceptsEmptyOptionalStreams) {
  auto a = validAsset();
  a.meshes[0].uvs.clear();
  a.meshes[0].source_index.clear();
  EXPECT_TRUE(a.validate().ok());
}

TEST_P(ModelAssetValidate, RejectsViolation) {
  auto a = validAsset();
  GetParam().breakIt(a);
  const auto st = a.validate();
  ASSERT_FALSE(st.ok()) << GetParam().what;
  EXPECT_EQ(st.error().code, Errc::invalid_data);
  EXPECT_NE(st.error().message.find(GetParam().expect), std::string::npos)
      << GetParam().what << ": " << st.error().message;
}

// clang-format off
const Violation kViolations[] = {
  {"normals size", [](ModelAsset& a) { a.meshes[0].normals.pop_back(); }, "mesh 0 'body': normals"},
  {"uvs size", [](ModelAsset& a) { a.meshes[0].uvs.pop_back(); }, "uvs"},
  {"colors size", [](ModelAsset& a) { a.meshes[0].colors.assign(3, vec4(1.0f)); }, "colors"},
  {"colors finite", [](ModelAsset& a) { a.meshes[0].colors.assign(4, vec4(1.0f)); a.meshes[0].colors[1].g = kInf; }, "colors[1]"},
  {"joints size", [](ModelAsset& a) { a.meshes[0].joints.pop_back(); }, "joints has"},
  {"weights size", [](ModelAsset& a) { a.meshes[0].weights.push_back(vec4(1, 0, 0, 0)); }, "weights has"},
  {"source_index size", [](ModelAsset& a) { a.meshes[0].source_index.pop_back(); }, "source_index"},
  {"source_index range", [](ModelAsset& a) { a.meshes[0].source_index[2] = 4; }, "source_index[2]"},
  {"index range", [](ModelAsset& a) { a.meshes[0].indices[4] = 4; }, "index[4]"},
  {"index multiple of 3", [](ModelAsset& a) { a.meshes[0].indices.pop_back(); }, "multiple of 3"},
  {"skin joint slot", [](ModelAsset& a) { a.meshes[0].joints[1][1] = 2; }, "vertex 1 joint slot 1"},
  {"skin joint node", [](ModelAsset& a) { a.meshes[0].skin.joints[1] = 2; }, "skin joint 1"},
  {"negative skin joint node", [](ModelAsset& a) { a.meshes[0].skin.joints[0] = -1; }, "skin joint 0"},
  {"inverse bind count", [](ModelAsset& a) { a.meshes[0].skin.inverse_bind.pop_back(); }, "inverse bind"},
  {"inverse bind finite", [](ModelAsset& a) { a.meshes[0].skin.inverse_bind[1][3][0] = kInf; }, "inverse_bind[1]"},
  {"bind shape finite", [](ModelAsset& a) { a.meshes[0].skin.bind_shape[0][0] = kNaN; }, "bind_shape"},
  {"no skin joints", [](ModelAsset& a) { a.meshes[0].skin.joints.clear(); a.meshes[0].skin.inverse_bind.clear(); }, "no joints"},
  {"position NaN", [](ModelAsset& a) { a.meshes[0].positions[3].y = kNaN; }, "positions[3]"},
  {"normal Inf", [](ModelAsset& a) { a.meshes[0].normals[0].z = kInf; }, "normals[0]"},
  {"uv NaN", [](ModelAsset& a) { a.meshes[0].uvs[1].x = kNaN; }, "uvs[1]"},
  {"weight NaN", [](ModelAsset& a) { a.meshes[0].weights[2].x = kNaN; }, "weights[2]"},
  {"weight negative", [](ModelAsset& a) { a.meshes[0].weights[2].y = -0.1f; }, "vertex 2 has a negative weight"},
  {"material range", [](ModelAsset& a) { a.meshes[0].material = 1; }, "material 1"},
  {"material below -1", [](ModelAsset& a) { a.meshes[0].material = -2; }, "material -2"},
  {"max influences", [](ModelAsset& a) { a.meshes[0].max_influences = 5; }, "max_influences"},
  {"image range", [](ModelAsset& a) { a.materials[0].image = 1; }, "material 0 'skin': image 1"},
  {"base colour", [](ModelAsset& a) { a.materials[0].base_color.r = kNaN; }, "base_color"},
  {"normal image range", [](ModelAsset& a) { a.materials[0].normal.image = 3; }, "normal image 3 is out of range (1 images)"},
  {"tex coord set", [](ModelAsset& a) { a.materials[0].occlusion.uv.tex_coord = 2; }, "occlusion image's texture coordinate set 2"},
  {"texture transform NaN", [](ModelAsset& a) { a.materials[0].image_uv.transform.rotation = kNaN; }, "image's texture transform is not finite"},
  {"metallic above 1", [](ModelAsset& a) { a.materials[0].metallic = 1.5f; }, "metallic 1.5 is outside 0..1"},
  {"roughness NaN", [](ModelAsset& a) { a.materials[0].roughness = kNaN; }, "roughness is not finite"},
  {"f0 negative", [](ModelAsset& a) { a.materials[0].f0.g = -0.1f; }, "f0 -0.1 is outside 0..1"},
  {"normal scale Inf", [](ModelAsset& a) { a.materials[0].normal_scale = kInf; }, "normal_scale is not finite"},
  {"occlusion strength", [](ModelAsset& a) { a.materials[0].occlusion_strength = 2.0f; }, "occlusion_strength 2 is outside"},
  {"uvs1 size", [](ModelAsset& a) { a.meshes[0].uvs1.assign(1, vec2(0.0f)); }, "uvs1 has 1 entries"},
  {"tangents size", [](ModelAsset& a) { a.meshes[0].tangents.assign(1, vec4(1, 0, 0, 1)); }, "tangents has 1 entries"},
  {"tangent handedness", [](ModelAsset& a) { a.meshes[0].tangents.assign(a.meshes[0].positions.size(), vec4(1, 0, 0, 1)); a.meshes[0].tangents[1].w = 0.5f; }, "tangents[1].w is not +1 or -1"},
  {"tangent NaN", [](ModelAsset& a) { a.meshes[0].tangents.assign(a.meshes[0].positions.size(), vec4(1, 0, 0, 1)); a.meshes[0].tangents[2].x = kNaN; }, "tangents[2]"},
  {"specular NaN", [](ModelAsset& a) { a.materials[0].specular.g = kNaN; }, "material 0 'skin': specular is not finite"},
  {"specular negative", [](ModelAsset& a) { a.materials[0].specular.b = -0.5f; }, "specular component 2 = -0.5 is outside"},
  {"emission Inf", [](ModelAsset& a) { a.materials[0].emission.r = kInf; }, "emission is not finite"},
  {"emission huge", [](ModelAsset& a) { a.materials[0].emission.g = 1e30f; }, "emission component 1"},
  {"shininess NaN", [](ModelAsset& a) { a.materials[0].shininess = kNaN; }, "shininess is not finite"},
  {"shininess negative", [](ModelAsset& a) { a.materials[0].shininess = -1.0f; }, "shininess -1 is outside 0..4096"},
  {"shininess huge", [](ModelAsset& a) { a.materials[0].shininess = 5000.0f; }, "shininess 5000 is outside"},
  {"opacity above 1", [](ModelAsset& a) { a.materials[0].opacity = 1.5f; }, "opacity 1.5 is outside 0..1"},
  {"opacity negative", [](ModelAsset& a) { a.materials[0].opacity = -0.1f; }, "opacity -0.1"},
  {"opacity NaN", [](ModelAsset& a) { a.materials[0].opacity = kNaN; }, "opacity is not finite"},
  {"alpha cutoff", [](ModelAsset& a) { a.materials[0].alpha_cutoff = 2.0f; }, "alpha_cutoff 2 is outside 0..1"},
  {"alpha cutoff NaN", [](ModelAsset& a) { a.materials[0].alpha_cutoff = kNaN; }, "alpha_cutoff is not finite"},
  {"shading model", [](ModelAsset& a) { a.materials[0].model = static_cast<ShadingModel>(9); }, "shading model 9"},
  {"alpha mode", [](ModelAsset& a) { a.materials[0].alpha_mode = static_cast<AlphaMode>(7); }, "alpha mode 7"},
  {"image bytes", [](ModelAsset& a) { a.images[0].found = true; a.images[0].width = 2; a.images[0].height = 2; }, "image 0 'tex'"},
  {"parent order", [](ModelAsset& a) { a.skeleton.parents[1] = 1; }, "joint 1 'arm' has parent 1"},
  {"parent forward", [](ModelAsset& a) { a.skeleton.parents[0] = 1; }, "joint 0 'root' has parent 1"},
  {"parent below -1", [](ModelAsset& a) { a.skeleton.parents[0] = -2; }, "joint 0 'root'"},
  {"parents size", [](ModelAsset& a) { a.skeleton.parents.pop_back(); }, "parents"},
  {"rest size", [](ModelAsset& a) { a.skeleton.rest.pop_back(); }, "rest has"},
  {"rest_matrix size", [](ModelAsset& a) { a.skeleton.rest_matrix.pop_back(); }, "rest_matrix"},
  {"is_joint size", [](ModelAsset& a) { a.skeleton.is_joint.pop_back(); }, "is_joint"},
  {"rest finite", [](ModelAsset& a) { a.skeleton.rest[1].translation.x = kInf; }, "joint 1 'arm' rest transform"},
  {"rest matrix finite", [](ModelAsset& a) { a.skeleton.rest_matrix[0][1][1] = kNaN; }, "joint 0 'root' rest matrix"},
  {"clip start after end", [](ModelAsset& a) { a.clips[0].start = 2.0f; }, "clip 0 'wave': start"},
  {"clip node range", [](ModelAsset& a) { a.clips[0].tracks[0].node = 2; }, "clip 0 'wave' track 0 ('arm'): node 2"},
  {"clip node negative", [](ModelAsset& a) { a.clips[0].tracks[0].node = -1; }, "node -1"},
  {"clip times increasing", [](ModelAsset& a) { a.clips[0].tracks[0].rotation.times.edit()[2] = 0.5f; }, "not strictly increasing at key 2"},
  {"clip values size", [](ModelAsset& a) { a.clips[0].tracks[0].rotation.values.edit().pop_back(); }, "3 times but 2 values"},
  {"clip value finite", [](ModelAsset& a) { a.clips[0].tracks[0].rotation.values.edit()[1].x = kNaN; }, "rotation value 1"},
  {"clip time finite", [](ModelAsset& a) { a.clips[0].tracks[0].rotation.times.edit()[0] = kNaN; }, "rotation time 0"},
  {"translation track", [](ModelAsset& a) { a.clips[0].tracks[0].translation.times = {0.0f}; }, "translation has 1 times but 0 values"},
  {"scale track", [](ModelAsset& a) { a.clips[0].tracks[0].scale.values = {vec3(1.0f)}; }, "scale has 0 times but 1 values"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Each, ModelAssetValidate, ::testing::ValuesIn(kViolations),
                         [](const ::testing::TestParamInfo<Violation>& p) {
                           std::string n = p.param.what;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(SkeletonData, FindByName) {
  const auto a = validAsset();
  EXPECT_EQ(a.skeleton.find("root"), 0);
  EXPECT_EQ(a.skeleton.find("arm"), 1);
  EXPECT_EQ(a.skeleton.find("leg"), -1);
  EXPECT_EQ(a.skeleton.find(""), -1);
}

}  // namespace
}  // namespace ossa
