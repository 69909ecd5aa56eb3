// Materials and images: diffuse colour, 1.4 and 1.5 texture chains, URI
// resolution (percent-decoding, file://, backslashes, case), refused paths;
// shading models, <transparent>/<transparency>, texture alpha, hostile values.
#include "ossa/assets/image_io.hpp"

#include <cctype>
#include <cmath>
#include <functional>

#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;

/// kBase with the effect's diffuse replaced by `diffuse`, plus `images` and extra newparams.
std::string materialDoc(const std::string& diffuse, const std::string& images, const std::string& newparams = "") {
  std::string text = replaced(kBase, "<profile_COMMON><technique sid=\"common\"><lambert><diffuse><color>0.5 0.25 1 1</color></diffuse>",
                              "<profile_COMMON>" + newparams + "<technique sid=\"common\"><lambert><diffuse>" + diffuse + "</diffuse>");
  return replaced(text, "<library_effects>", "<library_images>" + images + "</library_images>\n<library_effects>");
}

void writeImage(const fs::path& p, int w = 2, int h = 3) {
  fs::create_directories(p.parent_path());
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * 4), 200);
  ASSERT_TRUE(writePng(p, w, h, px).ok());
}

const std::string k14Params =
    "<newparam sid=\"surf\"><surface type=\"2D\"><init_from>img</init_from></surface></newparam>"
    "<newparam sid=\"samp\"><sampler2D><source>surf</source></sampler2D></newparam>";
const std::string kTexture = "<texture texture=\"samp\" texcoord=\"UV\"/>";

std::string image(const std::string& uri) { return "<image id=\"img\" name=\"img\"><init_from>" + uri + "</init_from></image>"; }

TEST(ColladaMaterial, DiffuseColor) {
  auto r = importText(kBase);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].name, "mat");
  EXPECT_EQ(r->materials[0].base_color, vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(r->materials[0].image, -1);
}

TEST(ColladaMaterial, Texture14SamplerSurfaceChain) {
  auto path = writeFixture(materialDoc(kTexture, image("tex.png"), k14Params));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->images.size(), 1u);
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
  EXPECT_EQ(r->images[0].width, 2);
  EXPECT_EQ(r->images[0].height, 3);
  EXPECT_EQ(r->materials[0].image, 0);
  EXPECT_EQ(r->materials[0].texture, "tex.png");
}

TEST(ColladaMaterial, Texture15InstanceImage) {
  std::string params = "<newparam sid=\"samp\"><sampler2D><instance_image url=\"#img\"/></sampler2D></newparam>";
  auto path = writeFixture(materialDoc(kTexture, "<image id=\"img\"><init_from><ref>tex.png</ref></init_from></image>", params));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->images.size(), 1u);
  EXPECT_TRUE(r->images[0].found);
  EXPECT_EQ(r->materials[0].image, 0);
}

TEST(ColladaMaterial, TextureNamingTheImageDirectly) {
  auto path = writeFixture(materialDoc("<texture texture=\"img\" texcoord=\"UV\"/>", image("tex.png")));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->materials[0].image, 0);
}

TEST(ColladaMaterial, PercentDecodingBackslashesAndSubfolder) {
  auto path = writeFixture(materialDoc(kTexture, image("textures\\my%20tex.png"), k14Params));
  writeImage(path.parent_path() / "textures" / "my tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
  EXPECT_EQ(r->images[0].uri, "textures\\my%20tex.png");
}

TEST(ColladaMaterial, FileUriRelative) {
  auto path = writeFixture(materialDoc(kTexture, image("file://./tex.png"), k14Params));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, CaseInsensitiveFallback) {
  auto path = writeFixture(materialDoc(kTexture, image("Textures/TEX.PNG"), k14Params));
  writeImage(path.parent_path() / "textures" / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, MissingImageWarnsAndKeepsColor) {
  auto r = importText(materialDoc("<color>0.1 0.2 0.3 1</color>" + kTexture, image("nothere.png"), k14Params));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(r->images[0].found);
  EXPECT_EQ(r->materials[0].image, -1);
  EXPECT_EQ(r->materials[0].base_color, vec4(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_TRUE(hasWarning(*r, "'nothere.png' not found")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, UnreadableImageWarns) {
  auto path = writeFixture(materialDoc(kTexture, image("broken.png"), k14Params));
  std::ofstream(path.parent_path() / "broken.png") << "not a png";
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(r->images[0].found);
  EXPECT_EQ(r->materials[0].image, -1);
  EXPECT_TRUE(hasWarning(*r, "image 'img'")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, AbsolutePathRefusedUnlessAllowed) {
  fs::path outside = scratchDir() / "outside_abs" / "abs.png";
  writeImage(outside);
  std::string text = materialDoc(kTexture, image("file://" + outside.string()), k14Params);
  auto refused = importText(text);
  ASSERT_TRUE(refused.ok()) << refused.error().str();
  EXPECT_FALSE(refused->images[0].found);
  EXPECT_TRUE(hasWarning(*refused, "is absolute and is refused")) << ::testing::PrintToString(refused->warnings);
  ImportOptions allow;
  allow.allow_outside_paths = true;
  auto allowed = importText(text, allow);
  ASSERT_TRUE(allowed.ok()) << allowed.error().str();
  EXPECT_TRUE(allowed->images[0].found) << ::testing::PrintToString(allowed->warnings);
}

TEST(ColladaMaterial, ClimbingPathRefusedUnlessAllowed) {
  auto path = writeFixture(materialDoc(kTexture, image("../up.png"), k14Params));
  writeImage(path.parent_path().parent_path() / "up.png");
  auto refused = importFile(path);
  ASSERT_TRUE(refused.ok()) << refused.error().str();
  EXPECT_FALSE(refused->images[0].found);
  EXPECT_TRUE(hasWarning(*refused, "leaves the model's folder")) << ::testing::PrintToString(refused->warnings);
  ImportOptions allow;
  allow.allow_outside_paths = true;
  auto allowed = importFile(path, allow);
  ASSERT_TRUE(allowed.ok()) << allowed.error().str();
  EXPECT_TRUE(allowed->images[0].found);
}

/// `link` made fresh (fixture folders outlive a run): a symbolic link to `target`,
/// a directory link, or a hard link.
enum class Link { symbolic, directory, hard };
void makeLink(Link kind, const fs::path& target, const fs::path& link) {
  fs::remove(link);
  if (kind == Link::symbolic) fs::create_symlink(target, link);
  if (kind == Link::directory) fs::create_directory_symlink(target, link);
  if (kind == Link::hard) fs::create_hard_link(target, link);
}

TEST(ColladaMaterial, SymlinkedTextureOutsideRefusedUnlessAllowed) {
  auto path = writeFixture(materialDoc(kTexture, image("tex.png"), k14Params));
  const fs::path outside = path.parent_path().parent_path() / (path.parent_path().filename().string() + "_secret.png");
  writeImage(outside);
  makeLink(Link::symbolic, outside, path.parent_path() / "tex.png");
  auto refused = importFile(path);
  ASSERT_TRUE(refused.ok()) << refused.error().str();
  EXPECT_FALSE(refused->images[0].found);
  EXPECT_TRUE(hasWarning(*refused, "through a symbolic link and is refused (pass allow_outside_paths"))
      << ::testing::PrintToString(refused->warnings);
  ImportOptions allow;
  allow.allow_outside_paths = true;
  auto allowed = importFile(path, allow);
  ASSERT_TRUE(allowed.ok()) << allowed.error().str();
  EXPECT_TRUE(allowed->images[0].found) << ::testing::PrintToString(allowed->warnings);
}

TEST(ColladaMaterial, SymlinkedDirectoryOnThePathRefused) {
  auto path = writeFixture(materialDoc(kTexture, image("textures/tex.png"), k14Params));
  const fs::path outside = path.parent_path().parent_path() / (path.parent_path().filename().string() + "_elsewhere");
  writeImage(outside / "tex.png");
  makeLink(Link::directory, outside, path.parent_path() / "textures");
  auto refused = importFile(path);
  ASSERT_TRUE(refused.ok()) << refused.error().str();
  EXPECT_FALSE(refused->images[0].found);
  EXPECT_TRUE(hasWarning(*refused, "through a symbolic link and is refused")) << ::testing::PrintToString(refused->warnings);
}

TEST(ColladaMaterial, SymlinkInsideTheFolderAllowed) {
  auto path = writeFixture(materialDoc(kTexture, image("alias.png"), k14Params));
  writeImage(path.parent_path() / "sub" / "tex.png");
  makeLink(Link::symbolic, "sub/tex.png", path.parent_path() / "alias.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, HardLinkIsInside) {
  auto path = writeFixture(materialDoc(kTexture, image("tex.png"), k14Params));
  const fs::path outside = path.parent_path().parent_path() / (path.parent_path().filename().string() + "_linked.png");
  writeImage(outside);
  makeLink(Link::hard, outside, path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->images[0].found) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, ByNameFallbackFollowsTheSymlinkRule) {
  fs::path absolute = scratchDir() / "outside_abs_link" / "abs.png";
  writeImage(absolute);
  auto path = writeFixture(materialDoc(kTexture, image("file://" + absolute.string()), k14Params));
  makeLink(Link::symbolic, absolute, path.parent_path() / "abs.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(r->images[0].found);
  EXPECT_TRUE(hasWarning(*r, "is absolute and is refused")) << ::testing::PrintToString(r->warnings);
  EXPECT_FALSE(hasWarning(*r, "beside the model is used")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaMaterial, LoadImagesOffOnlyResolves) {
  auto path = writeFixture(materialDoc(kTexture, image("tex.png"), k14Params));
  writeImage(path.parent_path() / "tex.png");
  ImportOptions o;
  o.load_images = false;
  auto r = importFile(path, o);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(r->images[0].found);
  EXPECT_TRUE(r->images[0].rgba.empty());
  EXPECT_EQ(r->images[0].resolved, path.parent_path() / "tex.png");
}

}  // namespace
}  // namespace ossa::test

// ---- shading models, transparency and alpha modes ----------------

namespace ossa::test {
namespace {

const std::string kLambert = "<lambert><diffuse><color>0.5 0.25 1 1</color></diffuse></lambert>";

/// kBase with the technique's shading element replaced by `shading`, plus `images` and extra newparams.
std::string effectDoc(const std::string& shading, const std::string& images = "", const std::string& newparams = "") {
  std::string text = replaced(kBase, "<profile_COMMON><technique sid=\"common\">" + kLambert,
                              "<profile_COMMON>" + newparams + "<technique sid=\"common\">" + shading);
  if (images.empty()) return text;
  return replaced(text, "<library_effects>", "<library_images>" + images + "</library_images>\n<library_effects>");
}

/// effectDoc(first) with a second material "mat2" whose effect's shading element is `second`.
std::string twoMaterialDoc(const std::string& first, const std::string& second) {
  std::string text = replaced(effectDoc(first), "</library_effects>",
                              "<effect id=\"fx2\"><profile_COMMON><technique sid=\"common\">" + second +
                                  "</technique></profile_COMMON></effect>\n</library_effects>");
  return replaced(text, "</library_materials>",
                  "<material id=\"mat2-id\" name=\"mat2\"><instance_effect url=\"#fx2\"/></material></library_materials>");
}

/// A lambert with a diffuse colour and the given transparency elements.
std::string lambertWith(const std::string& transparency) {
  return "<lambert><diffuse><color>0.5 0.5 0.5 1</color></diffuse>" + transparency + "</lambert>";
}

/// The 1-based line of the first `needle` in `text`.
int lineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

/// Imports `text`, expecting success; the asset validates (the importer calls validate()).
ModelAsset importOk(const std::string& text, const ImportOptions& o = {}) {
  auto r = importText(text, o);
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? std::move(*r) : ModelAsset{};
}

TEST(ColladaShading, LambertIsTheDefaultAndHasNoSpecular) {
  auto a = importOk(effectDoc("<lambert><emission><color>0.1 0.2 0.3 1</color></emission>"
                              "<diffuse><color>0.5 0.25 1 1</color></diffuse></lambert>"));
  ASSERT_EQ(a.materials.size(), 1u);
  const MaterialData& m = a.materials[0];
  EXPECT_EQ(m.model, ShadingModel::lambert);
  EXPECT_EQ(m.base_color, vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(m.emission, vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(m.specular, vec3(0.0f));
  EXPECT_EQ(m.opacity, 1.0f);
  EXPECT_EQ(m.alpha_mode, AlphaMode::opaque);
  EXPECT_TRUE(a.warnings.empty()) << ::testing::PrintToString(a.warnings);
}

TEST(ColladaShading, PhongShininessIsFourTimesAsBlinnPhong) {
  auto a = importOk(effectDoc("<phong><emission><color>0 0 0.5 1</color></emission><diffuse><color>1 1 1 1</color></diffuse>"
                              "<specular><color>0.9 0.8 0.7 1</color></specular><shininess><float>10</float></shininess></phong>"));
  const MaterialData& m = a.materials[0];
  EXPECT_EQ(m.model, ShadingModel::phong);
  EXPECT_EQ(m.specular, vec3(0.9f, 0.8f, 0.7f));
  EXPECT_FLOAT_EQ(m.shininess, 40.0f);
  EXPECT_EQ(m.emission, vec3(0.0f, 0.0f, 0.5f));
}

TEST(ColladaShading, BlinnShininessIsKept) {
  auto a = importOk(effectDoc("<blinn><diffuse><color>1 1 1 1</color></diffuse>"
                              "<specular><color>0.25 0.25 0.25</color></specular><shininess><float>10</float></shininess></blinn>"));
  const MaterialData& m = a.materials[0];
  EXPECT_EQ(m.model, ShadingModel::blinn);
  EXPECT_EQ(m.specular, vec3(0.25f));
  EXPECT_FLOAT_EQ(m.shininess, 10.0f);
}

// The conversion onto metallic-roughness (docs/collada.md "Onto metallic-roughness"):
// roughness = sqrt(alpha), alpha = sqrt(2 / (n + 2)) of the Blinn-Phong exponent n;
// f0 = 0.08 x specular in [0.02, 0.08]; metallic 0; lambert and constant rough, f0 0.04.
float roughnessOfExponent(float n) { return std::sqrt(std::sqrt(2.0f / (n + 2.0f))); }

TEST(ColladaShading, BlinnAndPhongConvertToRoughnessAndF0) {
  auto b = importOk(effectDoc("<blinn><diffuse><color>0.7 0.1 0.1 1</color></diffuse>"
                              "<specular><color>0.5 0.25 0</color></specular><shininess><float>30</float></shininess></blinn>"));
  const MaterialData& m = b.materials[0];
  EXPECT_EQ(m.metallic, 0.0f);
  EXPECT_NEAR(m.roughness, roughnessOfExponent(30.0f), 1e-6f);
  EXPECT_NEAR(m.roughness, 0.5f, 1e-6f);  // n = 30: alpha = 1/4
  EXPECT_NEAR(m.f0.r, 0.04f, 1e-7f);      // 0.5 -> the common dielectric
  EXPECT_NEAR(m.f0.g, 0.02f, 1e-7f);      // 0.25 -> 0.02, the floor
  EXPECT_NEAR(m.f0.b, 0.02f, 1e-7f);      // a black component -> 0.02
  EXPECT_EQ(m.base_color, vec4(0.7f, 0.1f, 0.1f, 1.0f));
  auto p = importOk(effectDoc("<phong><specular><color>4 1 0.75 1</color></specular><shininess><float>7.5</float></shininess></phong>"));
  EXPECT_NEAR(p.materials[0].roughness, roughnessOfExponent(30.0f), 1e-6f);  // a phong exponent x 4
  EXPECT_NEAR(p.materials[0].f0.r, 0.08f, 1e-7f);  // brighter than white: the ceiling
  EXPECT_NEAR(p.materials[0].f0.g, 0.08f, 1e-7f);
  EXPECT_NEAR(p.materials[0].f0.b, 0.06f, 1e-7f);
  auto black = importOk(effectDoc("<blinn><specular><color>0 0 0 1</color></specular><shininess><float>30</float></shininess></blinn>"));
  EXPECT_EQ(black.materials[0].roughness, 1.0f);  // no highlight: drawn as its lambert
  EXPECT_EQ(black.materials[0].f0, vec3(0.04f));
  auto sharp = importOk(effectDoc("<blinn><specular><color>1 1 1 1</color></specular><shininess><float>4096</float></shininess></blinn>"));
  EXPECT_NEAR(sharp.materials[0].roughness, roughnessOfExponent(4096.0f), 1e-6f);
  EXPECT_GT(sharp.materials[0].roughness, 0.045f);
  auto dull = importOk(effectDoc("<blinn><specular><color>1 1 1 1</color></specular><shininess><float>0</float></shininess></blinn>"));
  EXPECT_FLOAT_EQ(dull.materials[0].roughness, 1.0f);
}

TEST(ColladaShading, LambertAndConstantAreRoughDielectrics) {
  for (const char* shading : {"<lambert><diffuse><color>0.2 0.3 0.4 1</color></diffuse></lambert>",
                              "<constant><emission><color>0.2 0.3 0.4 1</color></emission></constant>"}) {
    auto a = importOk(effectDoc(shading));
    const MaterialData& m = a.materials[0];
    EXPECT_EQ(m.metallic, 0.0f) << shading;
    EXPECT_EQ(m.roughness, 1.0f) << shading;
    EXPECT_EQ(m.f0, vec3(0.04f)) << shading;
    EXPECT_EQ(m.base_color, vec4(0.2f, 0.3f, 0.4f, 1.0f)) << shading;
  }
}

TEST(ColladaShading, PhongWithoutShininessGetsTheDefault) {
  auto a = importOk(effectDoc("<phong><specular><color>1 1 1 1</color></specular></phong>"));
  EXPECT_EQ(a.materials[0].model, ShadingModel::phong);
  EXPECT_FLOAT_EQ(a.materials[0].shininess, MaterialData{}.shininess);
  EXPECT_EQ(a.materials[0].base_color, vec4(1.0f));  // no diffuse: white
}

TEST(ColladaShading, ConstantColorIsItsEmission) {
  auto a = importOk(effectDoc("<constant><emission><color>1 0.5 0 1</color></emission></constant>"));
  const MaterialData& m = a.materials[0];
  EXPECT_EQ(m.model, ShadingModel::constant);
  EXPECT_EQ(m.base_color, vec4(1.0f, 0.5f, 0.0f, 1.0f));
  EXPECT_EQ(m.emission, vec3(0.0f));  // not added twice
  EXPECT_EQ(m.specular, vec3(0.0f));
}

TEST(ColladaShading, ConstantEmissionTextureIsTheTexture) {
  auto path = writeFixture(effectDoc("<constant><emission>" + kTexture + "</emission></constant>", image("tex.png"), k14Params));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->materials[0].model, ShadingModel::constant);
  EXPECT_EQ(r->materials[0].image, 0);
  EXPECT_EQ(r->materials[0].texture, "tex.png");
}

TEST(ColladaShading, LitEmissionTextureIsTheEmissionImage) {
  auto path = writeFixture(effectDoc("<phong><emission>" + kTexture + "</emission><diffuse><color>0.2 0.2 0.2 1</color></diffuse></phong>",
                                     image("tex.png"), k14Params));
  writeImage(path.parent_path() / "tex.png");
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MaterialData& m = r->materials[0];
  EXPECT_EQ(m.emission_image, 0);
  EXPECT_EQ(m.image, -1) << "the diffuse is a colour";
  EXPECT_EQ(m.emission, vec3(1.0f)) << "the texture is emitted as it is";
  EXPECT_TRUE(r->warnings.empty()) << ::testing::PrintToString(r->warnings);
  auto missing = importOk(effectDoc("<phong><emission><texture texture=\"nothing\" texcoord=\"UV\"/></emission></phong>"));
  EXPECT_EQ(missing.materials[0].emission_image, -1);
  EXPECT_EQ(missing.materials[0].emission, vec3(0.0f));
  ASSERT_EQ(missing.warnings.size(), 1u);
  EXPECT_NE(missing.warnings[0].find("emission texture 'nothing' names no image"), std::string::npos) << missing.warnings[0];
}

TEST(ColladaShading, DoubleSidedFromAnExtraTechnique) {
  EXPECT_FALSE(importOk(effectDoc(kLambert)).materials[0].double_sided);
  const std::string max3d = replaced(effectDoc(kLambert), "</profile_COMMON>",
                                     "</profile_COMMON><extra><technique profile=\"MAX3D\"><double_sided>1</double_sided></technique></extra>");
  EXPECT_TRUE(importOk(max3d).materials[0].double_sided);
  const std::string earth = replaced(effectDoc(kLambert), "</technique></profile_COMMON>",
                                     "</technique><extra><technique profile=\"GOOGLEEARTH\"><double_sided>1</double_sided></technique></extra>"
                                     "</profile_COMMON>");
  EXPECT_TRUE(importOk(earth).materials[0].double_sided);
  const std::string off = replaced(effectDoc(kLambert), "</profile_COMMON>",
                                   "</profile_COMMON><extra><technique profile=\"MAX3D\"><double_sided>0</double_sided></technique></extra>");
  EXPECT_FALSE(importOk(off).materials[0].double_sided);
}

TEST(ColladaShading, ParamRefReadsTheNewparam) {
  const std::string params = "<newparam sid=\"spec\"><float4>0.5 0.5 0.5 1</float4></newparam>"
                             "<newparam sid=\"shine\"><float>8</float></newparam>";
  auto a = importOk(effectDoc("<blinn><specular><param ref=\"spec\"/></specular><shininess><param ref=\"shine\"/></shininess></blinn>",
                              "", params));
  EXPECT_EQ(a.materials[0].specular, vec3(0.5f));
  EXPECT_FLOAT_EQ(a.materials[0].shininess, 8.0f);
}

// ---- <transparent> / <transparency> -----------------------------------------

struct OpacityCase {
  const char* what;
  std::string elements;  ///< <transparent>/<transparency> inside the lambert
  float opacity;
  AlphaMode mode;
};
void PrintTo(const OpacityCase& c, std::ostream* os) { *os << c.what; }

class ColladaOpacity : public ::testing::TestWithParam<OpacityCase> {};

TEST_P(ColladaOpacity, FollowsTheSpecFormula) {
  const OpacityCase& c = GetParam();
  auto a = importOk(effectDoc(lambertWith(c.elements)));
  ASSERT_EQ(a.materials.size(), 1u);
  EXPECT_NEAR(a.materials[0].opacity, c.opacity, 1e-5f);
  EXPECT_EQ(a.materials[0].alpha_mode, c.mode) << alphaModeName(a.materials[0].alpha_mode);
  EXPECT_TRUE(a.warnings.empty()) << ::testing::PrintToString(a.warnings);
}

std::string transparent(const std::string& mode, const std::string& color) {
  return "<transparent" + (mode.empty() ? "" : " opaque=\"" + mode + "\"") + "><color>" + color + "</color></transparent>";
}
std::string transparency(const std::string& v) { return "<transparency><float>" + v + "</float></transparency>"; }

// clang-format off
const OpacityCase kOpacityCases[] = {
  {"A_ONE default attribute", transparent("", "1 1 1 0.25") + transparency("1"), 0.25f, AlphaMode::blend},
  {"A_ONE times transparency", transparent("A_ONE", "0 0 0 1") + transparency("0.5"), 0.5f, AlphaMode::blend},
  {"A_ONE white opaque", transparent("A_ONE", "1 1 1 1") + transparency("1"), 1.0f, AlphaMode::opaque},
  {"RGB_ZERO black opaque", transparent("RGB_ZERO", "0 0 0 1") + transparency("1"), 1.0f, AlphaMode::opaque},
  {"RGB_ZERO grey", transparent("RGB_ZERO", "0.5 0.5 0.5 1") + transparency("1"), 0.5f, AlphaMode::blend},
  {"RGB_ZERO luminance", transparent("RGB_ZERO", "1 0 0 1") + transparency("1"), 1.0f - 0.212671f, AlphaMode::blend},
  {"RGB_ZERO transparency scales", transparent("RGB_ZERO", "1 1 1 1") + transparency("0.25"), 0.75f, AlphaMode::blend},
  {"A_ZERO", transparent("A_ZERO", "0 0 0 0.25") + transparency("1"), 0.75f, AlphaMode::blend},
  {"A_ZERO zero alpha opaque", transparent("A_ZERO", "1 1 1 0") + transparency("1"), 1.0f, AlphaMode::opaque},
  {"RGB_ONE", transparent("RGB_ONE", "0 1 0 1") + transparency("0.5"), 0.5f * 0.715160f, AlphaMode::blend},
  {"transparency alone", transparency("0.4"), 0.4f, AlphaMode::blend},
  {"transparent alone", transparent("A_ONE", "1 1 1 0.3"), 0.3f, AlphaMode::blend},
  {"transparent three numbers", transparent("A_ONE", "1 1 1") + transparency("0.6"), 0.6f, AlphaMode::blend},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Each, ColladaOpacity, ::testing::ValuesIn(kOpacityCases),
                         [](const ::testing::TestParamInfo<OpacityCase>& p) {
                           std::string n = p.param.what;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(ColladaTransparency, InvertedConventionWhenNothingIsOpaque) {
  // ColladaMaya (Seymour.dae): black A_ONE with transparency 0 on every material.
  auto maya = importOk(effectDoc(lambertWith(transparent("", "0 0 0 1") + transparency("0"))));
  EXPECT_FLOAT_EQ(maya.materials[0].opacity, 1.0f);
  EXPECT_EQ(maya.materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_TRUE(hasWarning(maya, "inverted convention")) << ::testing::PrintToString(maya.warnings);
  // The FBX exporter (teapots.DAE): white A_ONE, transparency 0 opaque, 0.2 slightly transparent.
  auto fbx = importOk(twoMaterialDoc(lambertWith(transparent("", "1 1 1 1") + transparency("0")),
                                     lambertWith(transparent("", "1 1 1 1") + transparency("0.2"))));
  ASSERT_EQ(fbx.materials.size(), 2u);
  EXPECT_FLOAT_EQ(fbx.materials[0].opacity, 1.0f);
  EXPECT_EQ(fbx.materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_NEAR(fbx.materials[1].opacity, 0.8f, 1e-6f);
  EXPECT_EQ(fbx.materials[1].alpha_mode, AlphaMode::blend);
}

TEST(ColladaTransparency, SpecConventionWhenSomethingIsOpaque) {
  auto a = importOk(twoMaterialDoc(lambertWith(transparent("A_ONE", "1 1 1 1") + transparency("1")),
                                   lambertWith(transparent("A_ONE", "1 1 1 1") + transparency("0"))));
  ASSERT_EQ(a.materials.size(), 2u);
  EXPECT_FLOAT_EQ(a.materials[0].opacity, 1.0f);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_FLOAT_EQ(a.materials[1].opacity, 0.0f);  // as the file says: invisible
  EXPECT_EQ(a.materials[1].alpha_mode, AlphaMode::blend);
  EXPECT_FALSE(hasWarning(a, "inverted convention"));
}

TEST(ColladaTransparency, MaterialsWithoutTransparencyDoNotDecideTheConvention) {
  auto a = importOk(twoMaterialDoc(kLambert, lambertWith(transparency("0"))));
  EXPECT_EQ(a.materials[0].opacity, 1.0f);
  EXPECT_FLOAT_EQ(a.materials[1].opacity, 1.0f);  // inverted: the lambert without transparency is no evidence
  EXPECT_EQ(a.materials[1].alpha_mode, AlphaMode::opaque);
}

// ---- texture alpha -------------------------------------------------------------

/// A 10x10 RGBA PNG whose alpha is alpha(x, y).
void writeAlphaImage(const fs::path& p, const std::function<std::uint8_t(int, int)>& alpha) {
  fs::create_directories(p.parent_path());
  std::vector<std::uint8_t> px;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) px.insert(px.end(), {100, 150, 200, alpha(x, y)});
  ASSERT_TRUE(writePng(p, 10, 10, px).ok());
}

ModelAsset importTextured(const std::function<std::uint8_t(int, int)>& alpha, const std::string& extra = "",
                          const ImportOptions& o = {}) {
  auto path = writeFixture(effectDoc("<lambert><diffuse>" + kTexture + "</diffuse>" + extra + "</lambert>", image("tex.png"),
                                     k14Params));
  writeAlphaImage(path.parent_path() / "tex.png", alpha);
  auto r = importFile(path, o);
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? std::move(*r) : ModelAsset{};
}

TEST(ColladaTextureAlpha, OpaqueTextureIsOpaque) {
  auto a = importTextured([](int, int) { return std::uint8_t{255}; });
  EXPECT_EQ(a.materials[0].image, 0);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::opaque);
}

TEST(ColladaTextureAlpha, BinaryAlphaIsACutout) {
  auto a = importTextured([](int x, int) { return std::uint8_t(x < 5 ? 0 : 255); });
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::mask);
  EXPECT_EQ(a.materials[0].alpha_cutoff, 0.5f);
  EXPECT_EQ(a.materials[0].opacity, 1.0f);
}

TEST(ColladaTextureAlpha, NearlyBinaryAlphaWithSoftEdgesIsACutout) {
  // 50 clear texels, 5 antialiased edge texels (9 % of the non-solid ones), the rest solid.
  auto a = importTextured([](int x, int y) { return std::uint8_t(x < 5 ? 0 : x == 5 && y < 5 ? 128 : 250); });
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::mask);
}

TEST(ColladaTextureAlpha, SmoothAlphaIsBlended) {
  auto a = importTextured([](int x, int) { return std::uint8_t(x * 25); });
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::blend);
  auto half = importTextured([](int, int) { return std::uint8_t{128}; });
  EXPECT_EQ(half.materials[0].alpha_mode, AlphaMode::blend);
}

TEST(ColladaTextureAlpha, CutoutTimesTransparencyIsBlended) {
  auto a = importTextured([](int x, int) { return std::uint8_t(x < 5 ? 0 : 255); }, transparency("0.5"));
  EXPECT_FLOAT_EQ(a.materials[0].opacity, 0.5f);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::blend);
}

TEST(ColladaTextureAlpha, TransparentTextureOfTheDiffuseIsItsAlpha) {
  auto a = importTextured([](int x, int) { return std::uint8_t(x < 5 ? 0 : 255); },
                          "<transparent opaque=\"A_ONE\">" + kTexture + "</transparent>" + transparency("1"));
  EXPECT_EQ(a.materials[0].opacity, 1.0f);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::mask);
  EXPECT_TRUE(a.warnings.empty()) << ::testing::PrintToString(a.warnings);
}

TEST(ColladaTextureAlpha, OtherTransparentTextureIsReadAsOpaque) {
  auto a = importTextured([](int, int) { return std::uint8_t{255}; },
                          "<transparent opaque=\"RGB_ZERO\">" + kTexture + "</transparent>" + transparency("1"));
  EXPECT_EQ(a.materials[0].opacity, 1.0f);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_TRUE(hasWarning(a, "<transparent> texture other than the diffuse")) << ::testing::PrintToString(a.warnings);
}

TEST(ColladaTextureAlpha, UndecodedTextureDoesNotDecide) {
  ImportOptions o;
  o.load_images = false;
  auto a = importTextured([](int x, int) { return std::uint8_t(x * 25); }, "", o);
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::opaque);
}

// ---- hostile values --------------------------------------------------------------

struct HostileCase {
  const char* what;
  std::string shading;  ///< the technique's shading element
  std::string at;       ///< the text whose line the warning names
  std::string warning;  ///< a piece of the warning
  std::function<void(const MaterialData&)> check;
};
void PrintTo(const HostileCase& c, std::ostream* os) { *os << c.what; }

class ColladaHostileMaterial : public ::testing::TestWithParam<HostileCase> {};

TEST_P(ColladaHostileMaterial, WarnsWithTheLineAndFallsBack) {
  const HostileCase& c = GetParam();
  const std::string text = effectDoc(c.shading);
  const fs::path path = writeFixture(text);
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->materials.size(), 1u);
  const std::string where = path.string() + ":" + std::to_string(lineOf(text, c.at)) + ":";
  bool found = false;
  for (const std::string& w : r->warnings)
    found = found || (w.find(c.warning) != std::string::npos && w.find(where) != std::string::npos &&
                      w.find("material 'mat'") != std::string::npos);
  EXPECT_TRUE(found) << "want '" << c.warning << "' at " << where << " in " << ::testing::PrintToString(r->warnings);
  c.check(r->materials[0]);
}

// Each shading element is on its own lines so that the warning's line is checked.
// clang-format off
const HostileCase kHostileCases[] = {
  {"NaN specular", "<phong>\n<specular><color>nan 0 0 1</color></specular>\n</phong>", "<specular>", "NaN or infinite",
   [](const MaterialData& m) { EXPECT_EQ(m.specular, vec3(0.0f)); }},
  {"overflowing shininess", "<phong>\n<shininess><float>1e60</float></shininess>\n</phong>", "<shininess>", "<shininess>",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, MaterialData{}.shininess); }},
  {"negative shininess", "<blinn>\n<shininess><float>-5</float></shininess>\n</blinn>", "<shininess>", "-5 is negative; 32 is used",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, 32.0f); }},
  {"huge shininess", "<blinn>\n<shininess><float>1e30</float></shininess>\n</blinn>", "<shininess>", "above the largest exponent",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, kMaxShininess); EXPECT_EQ(m.roughness, 1.0f); }},  // black specular
  {"huge phong shininess", "<phong>\n<shininess><float>2000</float></shininess>\n</phong>", "<shininess>", "4096 is used",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, kMaxShininess); }},
  {"shininess not a number", "<phong>\n<shininess><float>shiny</float></shininess>\n</phong>", "<float>shiny", "not a valid floating-point number",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, 32.0f); }},
  {"negative emission", "<lambert>\n<emission><color>-1 0.5 2 1</color></emission>\n</lambert>", "<emission>", "components outside 0..65504",
   [](const MaterialData& m) { EXPECT_EQ(m.emission, vec3(0.0f, 0.5f, 2.0f)); }},
  {"huge specular", "<phong>\n<specular><color>1e20 0 0 1</color></specular>\n</phong>", "<specular>", "clamped",
   [](const MaterialData& m) { EXPECT_EQ(m.specular, vec3(kMaxColorComponent, 0.0f, 0.0f)); EXPECT_EQ(m.f0, vec3(0.08f, 0.02f, 0.02f)); }},
  {"specular of two numbers", "<phong>\n<specular><color>1 1</color></specular>\n</phong>", "<color>1 1<", "holds 2 numbers, not 3 or 4",
   [](const MaterialData& m) { EXPECT_EQ(m.specular, vec3(0.0f)); }},
  {"diffuse of five numbers", "<lambert>\n<diffuse><color>1 1 1 1 1</color></diffuse>\n</lambert>", "<color>1 1 1 1 1", "white is used",
   [](const MaterialData& m) { EXPECT_EQ(m.base_color, vec4(1.0f)); }},
  {"transparency above 1", "<lambert>\n<transparency><float>5</float></transparency>\n</lambert>", "<transparency>", "5 is outside 0..1; 1 is used",
   [](const MaterialData& m) { EXPECT_EQ(m.opacity, 1.0f); EXPECT_EQ(m.alpha_mode, AlphaMode::opaque); }},
  {"negative transparency", "<lambert>\n<transparent><color>1 1 1 1</color></transparent>\n<transparency><float>-2</float></transparency>\n</lambert>",
   "<transparency>", "-2 is outside 0..1",
   [](const MaterialData& m) { EXPECT_EQ(m.opacity, 1.0f); }},  // 0 by the formula, then the inverted convention
  {"NaN transparency", "<lambert>\n<transparency><float>NaN</float></transparency>\n</lambert>", "<transparency>", "NaN or infinite",
   [](const MaterialData& m) { EXPECT_EQ(m.opacity, 1.0f); }},
  {"transparent out of range", "<lambert>\n<transparent><color>2 2 2 0.5</color></transparent>\n</lambert>", "<transparent>", "clamped",
   [](const MaterialData& m) { EXPECT_FLOAT_EQ(m.opacity, 0.5f); }},
  {"unknown opaque mode", "<lambert>\n<transparent opaque=\"HALF\"><color>1 1 1 0.5</color></transparent>\n</lambert>", "<transparent", "opaque=\"HALF\"",
   [](const MaterialData& m) { EXPECT_FLOAT_EQ(m.opacity, 0.5f); }},
  {"dangling param ref", "<blinn>\n<shininess><param ref=\"nothere\"/></shininess>\n</blinn>", "<param", "names no <newparam>",
   [](const MaterialData& m) { EXPECT_EQ(m.shininess, 32.0f); }},
  {"specular texture", "<phong>\n<specular><texture texture=\"x\" texcoord=\"UV\"/></specular>\n</phong>", "<texture", "is not supported; black",
   [](const MaterialData& m) { EXPECT_EQ(m.specular, vec3(0.0f)); }},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Each, ColladaHostileMaterial, ::testing::ValuesIn(kHostileCases),
                         [](const ::testing::TestParamInfo<HostileCase>& p) {
                           std::string n = p.param.what;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace ossa::test
