// Valid COLLADA 1.4 documents that conformance suites hold and exporters write:
// external documents, a morph of a morph or of a skin, 2-D positions, a
// float_array count below its values, NaN and infinities, an accessor that
// reads another source's array, a VERTEX input naming another mesh's
// <vertices>, and skin joints in <library_nodes>. Each imports and poses as
// computed by hand; the hostile sides of external documents are here too.
#include <chrono>
#include <fstream>

#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"
#include "collada/morph_fixture.hpp"
#include "ossa/anim/morph_job.hpp"

namespace ossa::test {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(OSSA_SOURCE_DIR) / "tests/data/conformance";
const fs::path kHostile = fs::path(OSSA_SOURCE_DIR) / "tests/hostile";

std::string warningsOf(const ModelAsset& a) { return ::testing::PrintToString(a.warnings); }

/// Positions sorted (x, then y, then z): a mesh's vertices without their order.
std::vector<vec3> sorted(std::vector<vec3> v) {
  std::sort(v.begin(), v.end(), [](const vec3& a, const vec3& b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  });
  return v;
}

void expectPositions(std::vector<vec3> got, std::vector<vec3> want, const std::string& what) {
  got = sorted(got);
  want = sorted(want);
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_LT(glm::distance(got[i], want[i]), 1e-5f)
        << what << " vertex " << i << ": " << got[i].x << " " << got[i].y << " " << got[i].z << " vs " << want[i].x << " "
        << want[i].y << " " << want[i].z;
}

/// Every mesh's skinned (or rigidly bound) positions at the rest pose, or at `time` of clip 0.
std::vector<std::vector<vec3>> posed(const ModelAsset& a, bool clip = false, float time = 0.0f) {
  const std::vector<mat4> model = modelMatrices(a, clip ? &a.clips.at(0) : nullptr, time);
  std::vector<std::vector<vec3>> out;
  for (const MeshData& m : a.meshes) out.push_back(skinPositions(m, model));
  return out;
}

/// Mesh 0 with its morph targets at `weights` applied to the positions, then skinned at rest.
std::vector<vec3> morphedThenPosed(const ModelAsset& a, std::vector<float> weights) {
  MeshData m = a.meshes.at(0);
  std::vector<vec3> p(m.positions.size()), n(m.normals.size());
  anim::MorphJob job = anim::MorphJob::forMesh(m);
  job.weights = weights;
  job.out_positions = p;
  job.out_normals = n;
  EXPECT_TRUE(job.run());
  m.positions = p;
  return skinPositions(m, modelMatrices(a));
}

/// A triangle geometry: `positions` (count values), read through an accessor of `stride`.
std::string triangle(const std::string& id, const std::string& positions, int values, int stride, const std::string& params) {
  const std::string n = std::to_string(values);
  return "<geometry id=\"" + id + "\" name=\"" + id + "\"><mesh><source id=\"" + id + "-pos\"><float_array id=\"" + id +
         "-pos-array\" count=\"" + n + "\">" + positions + "</float_array><technique_common><accessor source=\"#" + id +
         "-pos-array\" count=\"3\" stride=\"" + std::to_string(stride) + "\">" + params +
         "</accessor></technique_common></source><vertices id=\"" + id + "-vtx\"><input semantic=\"POSITION\" source=\"#" + id +
         "-pos\"/></vertices><triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#" + id +
         "-vtx\" offset=\"0\"/><p>0 1 2</p></triangles></mesh></geometry>\n";
}

const std::string kXyz = "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>";

/// A scene of one node at `translate` instancing geometry `url`.
std::string sceneOf(const std::string& url, const std::string& translate = "0 0 0") {
  return "<library_visual_scenes><visual_scene id=\"vs\"><node id=\"n\" name=\"n\"><translate>" + translate +
         "</translate><instance_geometry url=\"" + url + "\"/></node></visual_scene></library_visual_scenes>"
         "<scene><instance_visual_scene url=\"#vs\"/></scene>";
}

// ---- 1. external documents ---------------------------------------------------

TEST(ColladaConformance, ExternalDocumentsForGeometryControllersAndNodes) {
  auto r = importFile(kData / "external/self.dae");
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_FALSE(hasWarning(*r, "reference")) << warningsOf(*r);
  // Instances in scene order: library_geometries.dae#cube at (1,0,0), self.dae#cube at
  // (0,0,-1), one_dot's node at (0,2,0) with ../library_geometries.dae#cube and, through
  // ../two_dots/two_dots.dae, a node at (0,0,3) below it; a skin in library_controllers.dae
  // over library_geometries.dae#cube, its joint at (5,0,0) with an identity inverse bind.
  ASSERT_EQ(r->meshes.size(), 5u);
  const auto p = posed(*r);
  expectPositions(p[0], {{1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, "library_geometries.dae#cube");
  expectPositions(p[1], {{0, 0, -1}, {0, 0, 0}, {1, 0, -1}}, "self.dae#cube");
  expectPositions(p[2], {{0, 2, 0}, {1, 2, 0}, {0, 3, 0}}, "./one_dot/one_dot.dae#VisualSceneNode");
  expectPositions(p[3], {{0, 2, 3}, {2, 2, 3}, {0, 4, 3}}, "../two_dots/two_dots.dae#VisualSceneNode");
  expectPositions(p[4], {{5, 0, 0}, {6, 0, 0}, {5, 1, 0}}, "library_controllers.dae#skin");
  EXPECT_TRUE(r->meshes[4].skinned() && !r->meshes[4].skin.rigid);
  // The first instance binds library_materials.dae#blue; the others the default material.
  ASSERT_GE(r->meshes[0].material, 0);
  const MaterialData& blue = r->materials.at(static_cast<std::size_t>(r->meshes[0].material));
  EXPECT_EQ(blue.name, "blue");
  EXPECT_NEAR(blue.base_color.g, 0.5f, 1e-6f);
}

TEST(ColladaConformance, ExternalVisualScene) {
  auto r = importFile(kData / "external/scene_ref.dae");
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  expectPositions(posed(*r)[0], {{0, 0, 7}, {1, 0, 7}, {0, 1, 7}}, "library_visual_scenes.dae#vs");
}

TEST(ColladaConformance, ExternalDocumentMissingNamesIt) {
  auto r = importText(doc(sceneOf("nowhere.dae#cube")));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().str().find("external document 'nowhere.dae' not found"), std::string::npos) << r.error().str();
}

TEST(ColladaConformance, ExternalDocumentElementMissingNamesTheDocument) {
  const fs::path dir = writeFixture(doc("<library_geometries>" + triangle("cube", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) +
                                        "</library_geometries>"),
                                    "lib.dae")
                           .parent_path();
  std::ofstream(dir / "model.dae") << doc(sceneOf("lib.dae#sphere"));
  auto r = importFile(dir / "model.dae");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("reference 'lib.dae#sphere' names no element in 'lib.dae'"), std::string::npos) << r.error().str();
}

TEST(ColladaConformance, ExternalReferenceLoopNamesTheChain) {
  auto r = importFile(kHostile / "external_loop/a.dae");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("external references form a loop: a.dae -> b.dae -> a.dae"), std::string::npos) << r.error().str();
  EXPECT_NE(r.error().file.find("b.dae"), std::string::npos) << r.error().str();
  EXPECT_GT(r.error().line, 0);
}

TEST(ColladaConformance, ExternalReferenceOutOfTheFolderIsRefused) {
  auto r = importFile(kHostile / "external_outside_folder.dae");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("external document '../valid.dae' leaves the model's folder and is refused"), std::string::npos)
      << r.error().str();
  ImportOptions o;
  o.allow_outside_paths = true;  // the option that lets images out lets documents out too
  auto allowed = importFile(kHostile / "external_outside_folder.dae", o);
  EXPECT_FALSE(allowed);  // ../valid.dae does not exist beside tests/
}

TEST(ColladaConformance, ExternalReferenceThroughASymlinkOutOfTheFolderIsRefused) {
  const fs::path out = writeFixture(doc("<library_geometries>" + triangle("cube", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) +
                                        "</library_geometries>"),
                                    "outside.dae");
  const fs::path dir = writeFixture(doc(sceneOf("link.dae#cube")), "model.dae").parent_path();
  std::error_code ec;
  fs::remove(dir / "link.dae", ec);  // from an earlier run
  fs::create_symlink(out, dir / "link.dae", ec);
  if (ec) GTEST_SKIP() << "no symbolic links here: " << ec.message();
  auto r = importFile(dir / "model.dae");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("external document 'link.dae' leads out of the model's folder through a symbolic link"),
            std::string::npos)
      << r.error().str();
}

TEST(ColladaConformance, ExternalSelfReferenceOfANodeIsACycle) {
  auto r = importFile(kHostile / "external_self_reference.dae");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("(a cycle)"), std::string::npos) << r.error().str();
}

TEST(ColladaConformance, ChainOfTenThousandDocumentsStopsAtTheDepthBudget) {
  const fs::path dir = writeFixture(doc(""), "unused.dae").parent_path();
  constexpr int kDocuments = 10'000;
  for (int i = 0; i < kDocuments; ++i) {
    const std::string next = i + 1 < kDocuments ? "<instance_node url=\"d" + std::to_string(i + 1) + ".dae#n\"/>" : "";
    std::ofstream(dir / ("d" + std::to_string(i) + ".dae"))
        << doc("<library_nodes><node id=\"n\">" + next + "</node></library_nodes>" +
               (i == 0 ? "<library_visual_scenes><visual_scene id=\"vs\"><node id=\"top\"><instance_node url=\"#n\"/></node>"
                         "</visual_scene></library_visual_scenes>"
                       : ""));
  }
  const auto start = std::chrono::steady_clock::now();
  auto r = importFile(dir / "d0.dae");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_NE(r.error().str().find("external references nest more than 32 documents deep: d0.dae -> d1.dae -> d2.dae -> d3.dae -> ... ("),
            std::string::npos)
      << r.error().str();
  EXPECT_NE(r.error().str().find("-> d32.dae"), std::string::npos) << r.error().str();
  EXPECT_LT(seconds, 2.0);
  std::error_code ec;
  fs::remove_all(dir, ec);  // 10 000 files
}

TEST(ColladaConformance, ExternalDocumentsShareTheSizeBudget) {
  ImportOptions o;
  auto full = importFile(kData / "external/self.dae", o);
  ASSERT_TRUE(full) << full.error().str();
  o.limits.max_file_bytes = fs::file_size(kData / "external/self.dae") + 100;  // the model fits, its documents do not
  auto r = importFile(kData / "external/self.dae", o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_NE(r.error().str().find("bytes in all (max_file_bytes): self.dae -> "), std::string::npos)
      << r.error().str();
}

// A document that two instances reference is read once: the size budget counts it once.
TEST(ColladaConformance, ExternalDocumentIsParsedOnce) {
  const fs::path lib = writeFixture(doc("<library_geometries>" + triangle("cube", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) +
                                        "</library_geometries>"),
                                    "lib.dae");
  const fs::path model = lib.parent_path() / "model.dae";
  std::ofstream(model) << doc("<library_visual_scenes><visual_scene id=\"vs\"><node id=\"a\"><instance_geometry url=\"lib.dae#cube\"/>"
                              "</node><node id=\"b\"><translate>0 0 1</translate><instance_geometry url=\"./lib.dae#cube\"/></node>"
                              "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene>");
  ImportOptions o;
  o.limits.max_file_bytes = fs::file_size(model) + fs::file_size(lib) + 16;  // room for lib.dae once, not twice
  auto r = importFile(model, o);
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 2u);
  expectPositions(posed(*r)[1], {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, "the second instance");
}

TEST(ColladaConformance, AbsoluteExternalDocumentIsRefused) {
  auto r = importText(doc(sceneOf("file:///etc/passwd#cube")));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("external document 'file:///etc/passwd' is absolute and is refused"), std::string::npos)
      << r.error().str();
  EXPECT_EQ(r.error().str().find("root:"), std::string::npos);
}

// ---- 2. morph on morph, morph of a skin -----------------------------------------

TEST(ColladaConformance, MorphOnMorphPosesAllTargets) {
  MorphDocOptions o;
  o.use = "nested";
  auto r = importText(morphDoc(o));
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->morph_channels.size(), 3u);
  // up (position 2 by (0,1,0)) x 0.5, side (position 3 by (-1,0,0)) x 0.25, far (position 0 by (0,0,3)) x 1.
  expectPositions(morphedThenPosed(*r, {0.5f, 0.25f, 1.0f}), {{0, 0, 3}, {1, 0, 0}, {1, 1.5f, 0}, {-0.25f, 1, 0}}, "morph on morph");
}

TEST(ColladaConformance, MorphOfASkinnedMesh) {
  const std::string skin = oneJointSkin("base");
  const std::string text = doc(
      "<library_geometries>" + morphGeometry("base", "0 0 0 1 0 0 1 1 0 0 1 0", 4, true) +
      morphGeometry("up", "0 0 0 1 0 0 1 2 0 0 1 0", 4, false) + "</library_geometries><library_controllers>" + skin +
      morphController("m", "skin", "NORMALIZED", "up", "0.5", 1) +
      "</library_controllers><library_visual_scenes><visual_scene id=\"vs\"><node id=\"j0\" sid=\"J0\" type=\"JOINT\">"
      "<translate>2 0 0</translate></node><node id=\"body\"><instance_controller url=\"#m\"><skeleton>#j0</skeleton>"
      "</instance_controller></node></visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene>");
  auto r = importText(text);
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  EXPECT_TRUE(r->meshes[0].skinned() && !r->meshes[0].skin.rigid);
  ASSERT_EQ(r->morph_channels.size(), 1u);
  // The morph moves position 2 by (0, 0.5, 0); the joint then moves everything by (2, 0, 0).
  expectPositions(morphedThenPosed(*r, {0.5f}), {{2, 0, 0}, {3, 0, 0}, {3, 1.5f, 0}, {2, 1, 0}}, "morph of a skin");
}

// ---- 3. 2-D positions --------------------------------------------------------------

TEST(ColladaConformance, TwoDimensionalPositionsGetZZero) {
  const std::string xy = "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>";
  auto r = importText(doc("<library_geometries>" + triangle("flat", "0 0 1 0 0 1", 6, 2, xy) + "</library_geometries>" +
                          sceneOf("#flat", "0 0 2")));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "source 'flat-pos' holds 2-D positions (X, Y); Z is 0")) << warningsOf(*r);
  ASSERT_EQ(r->meshes.size(), 1u);
  expectPositions(posed(*r)[0], {{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, "2-D positions");
}

// ---- 4. float_array count below its values ---------------------------------------------

TEST(ColladaConformance, FloatArrayCountBelowItsValuesReadsCount) {
  auto r = importText(doc("<library_geometries>" + triangle("t", "0 0 0 1 0 0 0 1 0 7 7", 9, 3, kXyz) + "</library_geometries>" +
                          sceneOf("#t", "1 0 0")));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "<float_array id='t-pos-array'> holds 11 values but count=9; the first 9 are read")) << warningsOf(*r);
  expectPositions(posed(*r)[0], {{1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, "count below the values");
}

TEST(ColladaConformance, NameArrayCountBelowItsNamesReadsCount) {
  auto r = importText(replaced(kBase, "<Name_array id=\"skin-joints-array\" count=\"2\">J0 J1<",
                               "<Name_array id=\"skin-joints-array\" count=\"2\">J0 J1 J7<"));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "<Name_array id='skin-joints-array'> holds 3 values but count=2; the first 2 are read")) << warningsOf(*r);
  expectPositions(posed(*r, true, 1.0f)[0], {{0, 0, 0}, {1, 0, 0}, {0.5f, 1.5f, 0}, {0, 1, 0}}, "t = 1");
}

TEST(ColladaConformance, FloatArrayCountAboveItsValuesStaysAnError) {
  auto r = importText(doc("<library_geometries>" + triangle("t", "0 0 0 1 0 0 0 1", 9, 3, kXyz) + "</library_geometries>" +
                          sceneOf("#t")));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("count=9 but the element holds 8 values"), std::string::npos) << r.error().str();
}

// ---- 5. NaN, INF, -INF ------------------------------------------------------------------

TEST(ColladaConformance, NonFiniteTexcoordsDropTheAttribute) {
  auto r = importText(replaced(kBase, ">0 0 1 0 1 1 0 1<", ">0 0 1 NaN 1 -INF 0 1<"));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "source 'quad-uv' holds NaN or infinite values ('NaN', line")) << warningsOf(*r);
  EXPECT_TRUE(hasWarning(*r, "its TEXCOORD input is dropped")) << warningsOf(*r);
  for (const MeshData& m : r->meshes) EXPECT_TRUE(m.uvs.empty());
  expectPositions(posed(*r)[0], {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, "rest pose");
}

TEST(ColladaConformance, NonFiniteWeightsAreReadAsZero) {
  // v3's weight is INF: read as 0, so v3 has no weight and stays in the bind shape.
  std::string text = replaced(kBase, "count=\"2\">1 0.5</float_array>", "count=\"3\">1 0.5 INF</float_array>");
  text = replaced(text, "<accessor source=\"#skin-w-array\" count=\"2\"", "<accessor source=\"#skin-w-array\" count=\"3\"");
  text = replaced(text, "<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 0 0 0 0 1 1 1 1 2</v>");
  auto r = importText(text);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "controller 'skin': 1 joint weights are NaN or infinite ('INF'); they are read as 0")) << warningsOf(*r);
  ASSERT_FALSE(r->clips.empty());
  // At t = 1, J1 has turned 90 degrees about z at (0, 1, 0): v2 (half J0, half J1) goes to
  // 0.5 (1,1,0) + 0.5 (0,2,0); v3, unweighted, stays at (0, 1, 0).
  expectPositions(posed(*r, true, 1.0f)[0], {{0, 0, 0}, {1, 0, 0}, {0.5f, 1.5f, 0}, {0, 1, 0}}, "t = 1");
}

TEST(ColladaConformance, NonFinitePositionsDropTheirFaces) {
  std::string text = replaced(kBase, "<vcount>4</vcount>\n<p>0 0 1 1 2 2 3 3</p>", "<vcount>3 3</vcount>\n<p>0 0 1 1 2 2 0 0 2 2 3 3</p>");
  text = replaced(text, "<polylist count=\"1\"", "<polylist count=\"2\"");
  text = replaced(text, ">0 0 0 1 0 0 1 1 0 0 1 0<", ">0 0 0 1 0 0 1 1 0 nan 1 0<");
  auto r = importText(text);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "geometry 'quad': 1 faces use NaN or infinite positions ('nan', line")) << warningsOf(*r);
  ASSERT_FALSE(r->meshes.empty());
  EXPECT_EQ(r->meshes[0].indices.size(), 3u);
  expectPositions(posed(*r)[0], {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, "the face without NaN");
}

TEST(ColladaConformance, NonFinitePositionsInEveryFaceAreAnError) {
  const std::string text = replaced(kBase, ">0 0 0 1 0 0 1 1 0 0 1 0<", ">0 0 0 1 0 0 1 1 0 0 INF 0<");
  auto r = importText(text);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("NaN or infinite number 'INF' in the positions: the faces that use such values are dropped, and "
                                 "nothing drawable is left"),
            std::string::npos)
      << r.error().str();
  EXPECT_EQ(r.error().line, lineOf(text, "<float_array id=\"quad-pos-array\""));
}

// ---- 6. an accessor that reads another source's array ---------------------------------

TEST(ColladaConformance, AccessorReadsAnotherSourcesArray) {
  const std::string g =
      "<geometry id=\"g\"><mesh><source id=\"shared\"><float_array id=\"shared-array\" count=\"18\">0 0 0 1 0 0 0 1 0 "
      "0 0 5 2 0 5 0 2 5</float_array><technique_common><accessor source=\"#shared-array\" count=\"3\" stride=\"3\">" + kXyz +
      "</accessor></technique_common></source><source id=\"second\"><technique_common><accessor source=\"#shared-array\" "
      "count=\"3\" offset=\"9\" stride=\"3\">" + kXyz + "</accessor></technique_common></source>"
      "<vertices id=\"g-vtx\"><input semantic=\"POSITION\" source=\"#second\"/></vertices><triangles count=\"1\">"
      "<input semantic=\"VERTEX\" source=\"#g-vtx\" offset=\"0\"/><p>0 1 2</p></triangles></mesh></geometry>";
  auto r = importText(doc("<library_geometries>" + g + "</library_geometries>" + sceneOf("#g")));
  ASSERT_TRUE(r) << r.error().str();
  expectPositions(posed(*r)[0], {{0, 0, 5}, {2, 0, 5}, {0, 2, 5}}, "the second source's view of the array");
}

// A long array (its text handed back to the kernel once parsed) read by a second source.
TEST(ColladaConformance, AccessorReadsAnotherSourcesLongArray) {
  constexpr int kPositions = 250'000;  // a file over 2 MiB: its buffer is mapped, parsed texts are discarded
  std::string values;
  for (int i = 0; i < kPositions; ++i) values += std::to_string(i) + " 1 0 ";
  const std::string n = std::to_string(kPositions);
  const std::string big =
      "<geometry id=\"big\"><mesh><source id=\"big-pos\"><float_array id=\"big-array\" count=\"" + std::to_string(3 * kPositions) +
      "\">" + values + "</float_array><technique_common><accessor source=\"#big-array\" count=\"" + n + "\" stride=\"3\">" + kXyz +
      "</accessor></technique_common></source><vertices id=\"big-vtx\"><input semantic=\"POSITION\" source=\"#big-pos\"/></vertices>"
      "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#big-vtx\" offset=\"0\"/><p>0 1 2</p></triangles></mesh></geometry>";
  const std::string view =
      "<geometry id=\"view\"><mesh><source id=\"view-pos\"><technique_common><accessor source=\"#big-array\" count=\"3\" "
      "offset=\"30000\" stride=\"3\">" + kXyz + "</accessor></technique_common></source><vertices id=\"view-vtx\"><input "
      "semantic=\"POSITION\" source=\"#view-pos\"/></vertices><triangles count=\"1\"><input semantic=\"VERTEX\" "
      "source=\"#view-vtx\" offset=\"0\"/><p>0 1 2</p></triangles></mesh></geometry>";
  auto r = importText(doc("<library_geometries>" + big + view + "</library_geometries><library_visual_scenes><visual_scene id=\"vs\">"
                          "<node id=\"a\"><instance_geometry url=\"#big\"/></node><node id=\"b\"><instance_geometry url=\"#view\"/>"
                          "</node></visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene>"));
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 2u);
  expectPositions(posed(*r)[1], {{10000, 1, 0}, {10001, 1, 0}, {10002, 1, 0}}, "positions 10000..10002 of the long array");
}

// ---- 7. a VERTEX input naming another mesh's <vertices> -----------------------------------

TEST(ColladaConformance, VertexInputNamingAnotherMeshsVerticesIsResolvedById) {
  std::string b = triangle("b", "9 9 9 9 9 9 9 9 9", 9, 3, kXyz);
  b = replaced(b, "<input semantic=\"VERTEX\" source=\"#b-vtx\"", "<input semantic=\"VERTEX\" source=\"#a-vtx\"");
  auto r = importText(doc("<library_geometries>" + triangle("a", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) + b + "</library_geometries>" +
                          sceneOf("#b", "0 3 0")));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "VERTEX input source '#a-vtx' is not the enclosing mesh's <vertices>; it is resolved by id")) << warningsOf(*r);
  expectPositions(posed(*r)[0], {{0, 3, 0}, {1, 3, 0}, {0, 4, 0}}, "a's positions under b's node");
}

// ---- 8. skin joints in <library_nodes> ----------------------------------------------------

TEST(ColladaConformance, SkinJointsInLibraryNodesThroughInstanceNode) {
  const std::string skin =
      "<controller id=\"skin\"><skin source=\"#t\"><source id=\"sj\"><Name_array id=\"sj-a\" count=\"2\">J0 J1</Name_array>"
      "<technique_common><accessor source=\"#sj-a\" count=\"2\" stride=\"1\"><param name=\"JOINT\" type=\"name\"/></accessor>"
      "</technique_common></source><source id=\"sw\"><float_array id=\"sw-a\" count=\"1\">1</float_array><technique_common>"
      "<accessor source=\"#sw-a\" count=\"1\" stride=\"1\"><param name=\"WEIGHT\" type=\"float\"/></accessor></technique_common>"
      "</source><joints><input semantic=\"JOINT\" source=\"#sj\"/></joints><vertex_weights count=\"3\">"
      "<input semantic=\"JOINT\" source=\"#sj\" offset=\"0\"/><input semantic=\"WEIGHT\" source=\"#sw\" offset=\"1\"/>"
      "<vcount>1 1 1</vcount><v>0 0 1 0 1 0</v></vertex_weights></skin></controller>";
  const std::string text = doc(
      "<library_geometries>" + triangle("t", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) + "</library_geometries><library_controllers>" + skin +
      "</library_controllers><library_nodes><node id=\"skel\" sid=\"J0\" name=\"J0\" type=\"JOINT\"><translate>1 0 0</translate>"
      "<node id=\"skel-child\" sid=\"J1\" name=\"J1\" type=\"JOINT\"><translate>0 1 0</translate></node></node></library_nodes>"
      "<library_visual_scenes><visual_scene id=\"vs\"><node id=\"rig\"><instance_node url=\"#skel\"/></node>"
      "<node id=\"body\"><instance_controller url=\"#skin\"><skeleton>#skel</skeleton></instance_controller></node>"
      "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene>");
  auto r = importText(text);
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  // Identity inverse binds: v0 follows J0 (1,0,0); v1 and v2 follow J1 (1,1,0).
  expectPositions(posed(*r)[0], {{1, 0, 0}, {2, 1, 0}, {1, 2, 0}}, "joints in library_nodes");
}

// JointsInLN.dae (Khronos CTS): a Maya skeleton in <library_nodes>, placed by an
// instance_node under the node group1. Every skin joint is a node of that instanced copy.
TEST(ColladaConformance, CorpusJointsInLibraryNodesAreTheInstancedCopy) {
  const fs::path f = fs::path(corpusDir()) / "KhronosGroup_COLLADA-CTS/StandardDataSets/collada/library_nodes/node/JointsInLN/JointsInLN.dae";
  if (!fs::exists(f)) GTEST_SKIP() << "corpus not found: " << f;
  auto r = importFile(f);
  ASSERT_TRUE(r) << r.error().str();
  const SkeletonData& sk = r->skeleton;
  const auto group = static_cast<std::int32_t>(std::find(sk.names.begin(), sk.names.end(), "group1") - sk.names.begin());
  ASSERT_LT(static_cast<std::size_t>(group), sk.names.size());
  ASSERT_FALSE(r->meshes.empty());
  for (const MeshData& m : r->meshes) {
    ASSERT_EQ(m.skin.joints.size(), 19u) << m.name;
    for (std::int32_t j : m.skin.joints) {
      std::int32_t p = j;
      while (p >= 0 && p != group) p = sk.parents[static_cast<std::size_t>(p)];
      EXPECT_EQ(p, group) << sk.names[static_cast<std::size_t>(j)] << " is not under group1";
    }
  }
}

// ---- beyond the list: other valid forms, the fuzz seeds ------------------------------

// The fuzz seeds (tests/fuzz/seeds) import, or fail with an Error naming the file.
TEST(ColladaConformance, FuzzSeedsImportOrFailCleanly) {
  std::size_t seeds = 0;
  for (const auto& e : fs::directory_iterator(fs::path(OSSA_SOURCE_DIR) / "tests/fuzz/seeds")) {
    if (e.path().extension() != ".dae") continue;
    ++seeds;
    auto r = importFile(e.path());
    if (!r) EXPECT_FALSE(r.error().file.empty()) << e.path() << ": " << r.error().str();
    else EXPECT_TRUE(r->validate()) << e.path();
  }
  EXPECT_GE(seeds, 8u);
  for (const char* seed : {"nonfinite_sources.dae", "conformance_sources.dae", "morph_of_skin.dae"}) {
    auto r = importFile(fs::path(OSSA_SOURCE_DIR) / "tests/fuzz/seeds" / seed);
    EXPECT_TRUE(r) << seed << ": " << (r ? "" : r.error().str());
  }
}

TEST(ColladaConformance, ReferenceWithoutHashIsResolvedById) {
  auto r = importText(doc("<library_geometries>" + triangle("t", "0 0 0 1 0 0 0 1 0", 9, 3, kXyz) + "</library_geometries>" +
                          sceneOf("t", "0 0 4")));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(hasWarning(*r, "reference 't' has no '#'; the element with that id is used")) << warningsOf(*r);
  expectPositions(posed(*r)[0], {{0, 0, 4}, {1, 0, 4}, {0, 1, 4}}, "bare id");
}

// Conformance documents that hold no geometry (cameras, lights, an empty scene) load.
TEST(ColladaConformance, DocumentWithoutGeometryLoads) {
  auto r = importText(doc("<library_cameras><camera id=\"cam\"><optics><technique_common><perspective><yfov>45</yfov>"
                          "<aspect_ratio>1</aspect_ratio><znear>0.1</znear><zfar>100</zfar></perspective></technique_common>"
                          "</optics></camera></library_cameras><library_visual_scenes><visual_scene id=\"vs\"><node id=\"c\">"
                          "<instance_camera url=\"#cam\"/></node></visual_scene></library_visual_scenes>"
                          "<scene><instance_visual_scene url=\"#vs\"/></scene>"));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(r->meshes.empty());
}

// XML allows UTF-16 with a byte order mark; the document reads as its UTF-8 twin.
TEST(ColladaConformance, Utf16DocumentLoads) {
  std::string utf16 = "\xff\xfe";
  for (char c : kBase) {
    utf16 += c;
    utf16 += '\0';
  }
  auto r = importText(utf16);
  ASSERT_TRUE(r) << r.error().str();
  auto twin = importText(kBase);
  ASSERT_TRUE(twin) << twin.error().str();
  ASSERT_EQ(r->meshes.size(), twin->meshes.size());
  expectPositions(posed(*r, true, 1.0f)[0], posed(*twin, true, 1.0f)[0], "UTF-16 vs UTF-8");
  // An error in a UTF-16 document names the element, not a line.
  std::string broken = "\xff\xfe";
  for (char c : replaced(kBase, "url=\"#quad\"", "url=\"#nothing\"")) {
    broken += c;
    broken += '\0';
  }
  auto e = importText(broken);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().line, 0);
  EXPECT_NE(e.error().str().find("reference '#nothing' names no element in the file"), std::string::npos) << e.error().str();
}

// An unnamed <param> is a value the accessor skips: positions read from the named ones.
TEST(ColladaConformance, UnnamedAccessorParamsAreSkipped) {
  const std::string params = "<param type=\"float\"/><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
                             "<param name=\"Z\" type=\"float\"/>";
  auto r = importText(doc("<library_geometries>" + triangle("t", "9 0 0 0 9 1 0 0 9 0 1 0", 12, 4, params) +
                          "</library_geometries>" + sceneOf("#t")));
  ASSERT_TRUE(r) << r.error().str();
  expectPositions(posed(*r)[0], {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "X Y Z after a skipped value");
}

}  // namespace
}  // namespace ossa::test
