// The conformance corpus: every file imports; verified counts for several.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

std::vector<std::string> manifestFiles() {
  std::vector<std::string> files;
  std::ifstream in(corpusDir() + "/MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    files.push_back(line.substr(0, line.find('\t')));
  }
  return files;
}

// Files whose every feature is supported import without a single warning.
const char* const kClean[] = {
    "duck.dae", "Cinema4D.dae", "ConcavePolygon.dae", "cube_tristrips.dae", "library_animation_clips.dae", "simpleBone.dae",
    "walk.dae", "skinnedcube.dae", "skin_4_influence.dae", "kinect.dae", "wam.dae"};

TEST(ColladaCorpus, EveryFileImports) {
  if (!std::filesystem::exists(corpusDir() + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << corpusDir();
  auto files = manifestFiles();
  ASSERT_GE(files.size(), 16u);
  for (const std::string& f : files) {
    auto r = importFile(corpusDir() + "/" + f);
    ASSERT_TRUE(r.ok()) << f << ": " << r.error().str();
    EXPECT_FALSE(r->meshes.empty()) << f;
    for (const MeshData& m : r->meshes) {
      EXPECT_GT(m.triangleCount(), 0u) << f;
      EXPECT_EQ(m.normals.size(), m.vertexCount()) << f;
      EXPECT_GE(m.max_influences, 1) << f;
      EXPECT_LE(m.max_influences, kMaxInfluences) << f;
    }
    const std::string name = std::filesystem::path(f).filename().string();
    if (std::find(std::begin(kClean), std::end(kClean), name) != std::end(kClean)) {
      EXPECT_TRUE(r->warnings.empty()) << f << ": " << ::testing::PrintToString(r->warnings);
    }
  }
}

struct Counts {
  std::size_t meshes = 0, triangles = 0, skinned = 0, joints = 0;
  int max_influences = 0;
  std::size_t images_found = 0;
};

Counts count(const ModelAsset& a) {
  Counts c;
  c.meshes = a.meshes.size();
  for (const MeshData& m : a.meshes) {
    c.triangles += m.triangleCount();
    if (m.skinned()) {
      ++c.skinned;
      c.joints = std::max(c.joints, m.skin.joints.size());
    }
    c.max_influences = std::max(c.max_influences, m.max_influences);
  }
  for (const ImageData& i : a.images) c.images_found += i.found ? 1 : 0;
  return c;
}

Result<ModelAsset> corpus(const std::string& rel) { return importFile(corpusDir() + "/" + rel); }

#define OSSA_NEED_CORPUS() \
  if (!std::filesystem::exists(corpusDir() + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << corpusDir()

// Numbers below were read from the files themselves (python3 over the XML:
// triangle counts from count/vcount, joints from the JOINT Name_array, influences
// from vertex_weights/vcount), not from the importer.

TEST(ColladaCorpus, AstroBoyWalk) {
  OSSA_NEED_CORPUS();
  auto r = corpus("SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(c.meshes, 4u);  // 4 <triangles> groups of one skinned geometry
  EXPECT_EQ(c.triangles, 4881u);
  EXPECT_EQ(c.skinned, 4u);
  EXPECT_EQ(c.joints, 44u);
  EXPECT_EQ(c.max_influences, 3);
  EXPECT_EQ(r->meshes[0].source_positions, 2619u);
  EXPECT_EQ(r->up_axis, "Z_UP");
  EXPECT_FLOAT_EQ(r->unit_meter, 0.0254f);
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].name, "astroBoy_walk");
  EXPECT_EQ(r->clips[0].tracks.size(), 24u);  // 384 element channels over 24 joints
  EXPECT_FLOAT_EQ(r->clips[0].start, 0.0f);
  EXPECT_NEAR(r->clips[0].end, 35.0f / 30.0f, 1e-4f);
  EXPECT_EQ(r->images.size(), 1u);
  EXPECT_EQ(c.images_found, 0u);  // an absolute C:/ path: refused
  EXPECT_TRUE(hasWarning(*r, "blendParent1"));  // the one channel that targets no transform
  // All four meshes share one skeleton.
  for (const MeshData& m : r->meshes) EXPECT_EQ(m.skin.joints, r->meshes[0].skin.joints);
  for (std::int32_t j : r->meshes[0].skin.joints) EXPECT_TRUE(r->skeleton.is_joint[static_cast<std::size_t>(j)]);
  EXPECT_GE(r->skeleton.find("Bone1"), 0);  // joints named by the skin's Name_array (sids)
}

TEST(ColladaCorpus, Seymour) {
  OSSA_NEED_CORPUS();
  auto r = corpus("rdiankov_collada-dom/dom/test/1.4/data/Seymour.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(c.meshes, 4u);
  EXPECT_EQ(c.triangles, 4881u);
  EXPECT_EQ(c.joints, 19u);
  EXPECT_EQ(c.max_influences, 4);  // the file has up to 5
  EXPECT_TRUE(hasWarning(*r, "62 vertices have more than 4 influences"));
  EXPECT_EQ(r->up_axis, "Y_UP");
  EXPECT_FLOAT_EQ(r->unit_meter, 0.01f);
  ASSERT_EQ(r->clips.size(), 1u);
  // 24 channels: 18 rotateN.ANGLE on 12 joints, 6 translate on 6 mesh nodes.
  EXPECT_EQ(r->clips[0].tracks.size(), 18u);
  EXPECT_EQ(c.images_found, 1u);
}

TEST(ColladaCorpus, LibraryAnimationClips) {
  OSSA_NEED_CORPUS();
  auto r = corpus("assimp_assimp/test/models/Collada/library_animation_clips.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(c.meshes, 1u);
  EXPECT_EQ(c.triangles, 52u);
  EXPECT_EQ(c.joints, 5u);
  EXPECT_EQ(c.max_influences, 2);
  ASSERT_EQ(r->clips.size(), 2u);
  EXPECT_EQ(r->clips[0].name, "bend");
  EXPECT_NEAR(r->clips[0].start, 0.0416667f, 1e-6f);
  EXPECT_NEAR(r->clips[0].end, 0.625f, 1e-6f);
  EXPECT_EQ(r->clips[1].name, "turn");
  EXPECT_NEAR(r->clips[1].end, 0.833333f, 1e-6f);
  EXPECT_EQ(r->clips[0].tracks.size(), 6u);  // 5 bones + the Armature node
  EXPECT_EQ(r->clips[1].tracks.size(), 6u);
}

TEST(ColladaCorpus, JointsInLibraryNodes) {
  OSSA_NEED_CORPUS();
  auto r = corpus("KhronosGroup_COLLADA-CTS/StandardDataSets/collada/library_nodes/node/JointsInLN/JointsInLN.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(c.meshes, 4u);
  EXPECT_EQ(c.triangles, 4881u);
  EXPECT_EQ(c.joints, 19u);
  EXPECT_EQ(c.max_influences, 4);
  EXPECT_TRUE(hasWarning(*r, "60 vertices have more than 4 influences"));
  EXPECT_TRUE(r->clips.empty());
  EXPECT_EQ(c.images_found, 1u);  // ./boy_10.png
}

TEST(ColladaCorpus, TeapotsDecimalCommaUnit) {
  OSSA_NEED_CORPUS();
  auto r = corpus("assimp_assimp/test/models/Collada/teapots.DAE");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_FLOAT_EQ(r->unit_meter, 0.01f);  // meter="0,010000"
  EXPECT_EQ(r->up_axis, "Z_UP");
  EXPECT_EQ(c.meshes, 3u);
  EXPECT_EQ(c.triangles, 2976u);
  EXPECT_EQ(c.skinned, 0u);
  // The first teapot node is at (1.450607, 26.647949, 0) cm in Z_UP: engine (0.0145, 0, -0.2665) m.
  const std::int32_t n = r->skeleton.find("Teapot01");
  ASSERT_GE(n, 0);
  EXPECT_NEAR(glm::distance(r->skeleton.rest[static_cast<std::size_t>(n)].translation, vec3(0.01450607f, 0.0f, -0.26647949f)), 0.0f, 1e-6f);
  EXPECT_TRUE(hasWarning(*r, "leaves the model's folder"));  // ..\LWO\... is refused
}

TEST(ColladaCorpus, ConcavePolygonStaysInside) {
  OSSA_NEED_CORPUS();
  const std::string path = corpusDir() + "/assimp_assimp/test/models/Collada/ConcavePolygon.dae";
  auto r = importFile(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  const MeshData& m = r->meshes[0];
  EXPECT_EQ(m.triangleCount(), 64u);  // one 66-gon (with a bridge edge)
  // The polygon's own area, straight from the file (Newell's vector area).
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  auto between = [&](const std::string& open, const std::string& close) {
    std::size_t a = text.find(open);
    a = text.find('>', a) + 1;
    return text.substr(a, text.find(close, a) - a);
  };
  std::istringstream fa(between("<float_array id=\"Mesh_Object_positions_array\"", "</float_array>"));
  std::vector<vec3> pos;
  for (float x, y, z; fa >> x >> y >> z;) pos.emplace_back(x, y, z);
  std::istringstream pa(between("<p>", "</p>"));
  std::vector<std::size_t> ring;
  for (std::size_t i; pa >> i;) ring.push_back(i);
  ASSERT_EQ(ring.size(), 66u);
  glm::dvec3 newell(0.0);
  for (std::size_t i = 0; i < ring.size(); ++i) newell += glm::cross(glm::dvec3(pos[ring[i]]), glm::dvec3(pos[ring[(i + 1) % ring.size()]]));
  const double polygonArea = glm::length(newell) / 2.0;
  const glm::dvec3 up = glm::normalize(newell);
  double triArea = 0.0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    glm::dvec3 n = glm::cross(b - a, c - a);
    triArea += glm::length(n) / 2.0;
    if (glm::length(n) > 1e-9) {
      EXPECT_GT(glm::dot(n, up), 0.0) << "triangle " << t / 3 << " is flipped: it leaves the polygon";
    }
  }
  // Triangles that left the polygon would overlap others and add area.
  EXPECT_NEAR(triArea, polygonArea, 1e-4 * polygonArea);
}

TEST(ColladaCorpus, ThinMatrixModel) {
  OSSA_NEED_CORPUS();
  auto r = corpus("TheThinMatrix_OpenGL-Animation/Resources/res/model.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(c.meshes, 1u);
  EXPECT_EQ(c.triangles, 1420u);
  EXPECT_EQ(r->meshes[0].source_positions, 740u);
  EXPECT_EQ(c.joints, 16u);
  EXPECT_EQ(c.max_influences, 4);  // the file has up to 6
  EXPECT_TRUE(hasWarning(*r, "25 vertices have more than 4 influences"));
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].name, "model");
  EXPECT_EQ(r->clips[0].tracks.size(), 16u);
  EXPECT_NEAR(r->clips[0].end, 0.833333f, 1e-5f);
  EXPECT_EQ(c.images_found, 0u);  // "character Texture.png" is not in the repository
  EXPECT_TRUE(hasWarning(*r, "character%20Texture.png"));
}

TEST(ColladaCorpus, KinectWithoutUpAxis) {
  OSSA_NEED_CORPUS();
  auto r = corpus("turtlebot_turtlebot/turtlebot_description/meshes/sensors/kinect.dae");
  ASSERT_TRUE(r.ok()) << r.error().str();
  Counts c = count(*r);
  EXPECT_EQ(r->up_axis, "Y_UP");  // absent: Y_UP
  EXPECT_EQ(c.meshes, 1u);
  EXPECT_EQ(c.triangles, 6418u);
  EXPECT_EQ(c.skinned, 0u);
  EXPECT_TRUE(r->meshes[0].skin.rigid);
  EXPECT_EQ(c.images_found, 1u);  // kinect.jpg
  EXPECT_EQ(r->materials[0].image, 0);
}

TEST(ColladaCorpus, DuckAndTristrips) {
  OSSA_NEED_CORPUS();
  auto duck = corpus("assimp_assimp/test/models/Collada/duck.dae");
  ASSERT_TRUE(duck.ok()) << duck.error().str();
  EXPECT_EQ(count(*duck).triangles, 4212u);
  EXPECT_EQ(count(*duck).images_found, 1u);  // ./duckCM.tga
  auto cube = corpus("assimp_assimp/test/models/Collada/cube_tristrips.dae");
  ASSERT_TRUE(cube.ok()) << cube.error().str();
  EXPECT_EQ(count(*cube).triangles, 12u);
}

// Materials of real exporters (values read from the files): the spec formulas,
// and the inverted transparency convention of ColladaMaya and the FBX exporter.
TEST(ColladaCorpus, MaterialsAsTheFilesSay) {
  OSSA_NEED_CORPUS();
  auto seymour = corpus("rdiankov_collada-dom/dom/test/1.4/data/Seymour.dae");  // ColladaMaya: transparency 0, black
  ASSERT_TRUE(seymour.ok()) << seymour.error().str();
  ASSERT_EQ(seymour->materials.size(), 4u);
  for (const MaterialData& m : seymour->materials) {
    EXPECT_EQ(m.model, ShadingModel::phong) << m.name;
    EXPECT_EQ(m.opacity, 1.0f) << m.name;
    EXPECT_EQ(m.alpha_mode, AlphaMode::opaque) << m.name;
  }
  EXPECT_EQ(seymour->materials[0].name, "face");
  EXPECT_NEAR(seymour->materials[0].shininess, 4.0f * 5.24f, 1e-4f);  // phong 5.24 as Blinn-Phong
  EXPECT_NEAR(seymour->materials[0].specular.g, 0.203184f, 1e-6f);
  EXPECT_TRUE(hasWarning(*seymour, "inverted convention"));

  auto teapots = corpus("assimp_assimp/test/models/Collada/teapots.DAE");  // FBX exporter: 0, 0.2, 0 on white
  ASSERT_TRUE(teapots.ok()) << teapots.error().str();
  ASSERT_EQ(teapots->materials.size(), 3u);
  EXPECT_EQ(teapots->materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_NEAR(teapots->materials[1].opacity, 0.8f, 1e-6f);
  EXPECT_EQ(teapots->materials[1].alpha_mode, AlphaMode::blend);
  EXPECT_EQ(teapots->materials[2].alpha_mode, AlphaMode::opaque);
  EXPECT_NEAR(teapots->materials[2].specular.r, 0.9f, 1e-6f);

  auto astro = corpus("SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae");  // ColladaMax: A_ONE white, 1
  ASSERT_TRUE(astro.ok()) << astro.error().str();
  for (const MaterialData& m : astro->materials) EXPECT_EQ(m.alpha_mode, AlphaMode::opaque) << m.name;
  EXPECT_FALSE(hasWarning(*astro, "inverted convention"));

  auto kinect = corpus("turtlebot_turtlebot/turtlebot_description/meshes/sensors/kinect.dae");
  ASSERT_TRUE(kinect.ok()) << kinect.error().str();
  EXPECT_EQ(kinect->materials[0].model, ShadingModel::blinn);
  EXPECT_NEAR(kinect->materials[0].shininess, 10.0f, 1e-5f);  // blinn 9.999999 as written
  EXPECT_EQ(kinect->materials[0].alpha_mode, AlphaMode::opaque);

  auto cts = corpus("KhronosGroup_COLLADA-CTS/StandardDataSets/collada/library_controllers/controller/skin/skin_4_influence/"
                    "skin_4_influence.dae");  // RGB_ZERO black: opaque by the spec
  ASSERT_TRUE(cts.ok()) << cts.error().str();
  for (const MaterialData& m : cts->materials) EXPECT_EQ(m.alpha_mode, AlphaMode::opaque) << m.name;
}

}  // namespace
}  // namespace ossa::test
