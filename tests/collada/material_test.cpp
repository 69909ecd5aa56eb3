// Materials and images: diffuse colour, 1.4 and 1.5 texture chains, URI
// resolution (percent-decoding, file://, backslashes, case), refused paths.
#include "ossa/assets/image_io.hpp"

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

TEST(ColladaMaterial, DiffuseColour) {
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

TEST(ColladaMaterial, MissingImageWarnsAndKeepsColour) {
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
