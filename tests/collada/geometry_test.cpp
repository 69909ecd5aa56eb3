// Geometry: primitives, inputs, triangulation, dedupe, normals, uv sets, axes.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

/// A document with one geometry whose <mesh> body is `mesh`, instanced by one node.
std::string geometryDoc(const std::string& mesh, const std::string& asset = "<up_axis>Y_UP</up_axis>", const std::string& bind = "") {
  return doc("<library_geometries><geometry id=\"g\" name=\"g\"><mesh>\n" + mesh +
                 "\n</mesh></geometry></library_geometries>\n"
                 "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\">" + bind +
                 "</instance_geometry></node></visual_scene></library_visual_scenes>\n<scene><instance_visual_scene url=\"#s\"/></scene>",
             asset);
}

std::string source(const std::string& id, const std::string& values, int count, int stride) {
  return "<source id=\"" + id + "\"><float_array id=\"" + id + "-a\" count=\"" + std::to_string(count * stride) + "\">" + values +
         "</float_array><technique_common><accessor source=\"#" + id + "-a\" count=\"" + std::to_string(count) + "\" stride=\"" +
         std::to_string(stride) + "\"/></technique_common></source>\n";
}

const std::string kQuadPositions = source("pos", "0 0 0 1 0 0 1 1 0 0 1 0", 4, 3);
const std::string kVertices = "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n";

float triangleArea(vec3 a, vec3 b, vec3 c) { return 0.5f * glm::length(glm::cross(b - a, c - a)); }

TEST(ColladaGeometry, TrianglesBasic) {
  auto r = importText(geometryDoc(kQuadPositions + source("nrm", "0 0 1", 1, 3) + source("uv", "0 0 1 0 1 1 0 1", 4, 2) + kVertices +
                                  "<triangles count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                                  "<input semantic=\"NORMAL\" source=\"#nrm\" offset=\"1\"/><input semantic=\"TEXCOORD\" source=\"#uv\" offset=\"2\" set=\"0\"/>"
                                  "<p>0 0 0 1 0 1 2 0 2 0 0 0 2 0 2 3 0 3</p></triangles>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  const MeshData& m = r->meshes[0];
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.vertexCount(), 4u);  // deduplicated by (position, normal, texcoord)
  EXPECT_EQ(m.source_positions, 4u);
  EXPECT_EQ(m.source_index, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  ASSERT_EQ(m.uvs.size(), 4u);
  EXPECT_EQ(m.uvs[2], vec2(1.0f, 0.0f));  // v flipped for Vulkan: (1, 1) -> (1, 0)
  EXPECT_EQ(m.uvs[0], vec2(0.0f, 1.0f));
  for (const vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(ColladaGeometry, PolylistQuadIsTriangulated) {
  auto r = importText(kBase);
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.vertexCount(), 4u);
}

TEST(ColladaGeometry, InputsAtAnyOffsetsAndSharedOffsets) {
  // NORMAL at offset 0, VERTEX at 2, TEXCOORD shares offset 0 with the normal.
  auto r = importText(geometryDoc(kQuadPositions + source("nrm", "0 0 1 0 0 1 0 0 1 0 0 1", 4, 3) + source("uv", "0 0 1 0 1 1 0 1", 4, 2) +
                                  kVertices +
                                  "<polylist count=\"1\"><input semantic=\"NORMAL\" source=\"#nrm\" offset=\"0\"/>"
                                  "<input semantic=\"TEXCOORD\" source=\"#uv\" offset=\"0\"/><input semantic=\"VERTEX\" source=\"#v\" offset=\"2\"/>"
                                  "<vcount>4</vcount><p>3 9 0 2 9 1 1 9 2 0 9 3</p></polylist>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.vertexCount(), 4u);
  // Corner k uses position 3-k? no: position = p[2] = k, normal/uv = 3-k.
  for (std::size_t v = 0; v < 4; ++v) {
    std::uint32_t pos = m.source_index[v];
    std::uint32_t uvIndex = 3 - pos;
    const float uvs[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    EXPECT_EQ(m.uvs[v], vec2(uvs[uvIndex][0], 1.0f - uvs[uvIndex][1]));
  }
}

TEST(ColladaGeometry, TexcoordSetChosenByBindVertexInput) {
  std::string mesh = kQuadPositions + source("uv0", "0 0 0 0 0 0 0 0", 4, 2) + source("uv1", "0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5", 4, 2) + kVertices +
                     "<triangles count=\"2\" material=\"m\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                     "<input semantic=\"TEXCOORD\" source=\"#uv0\" offset=\"1\" set=\"0\"/><input semantic=\"TEXCOORD\" source=\"#uv1\" offset=\"1\" set=\"1\"/>"
                     "<p>0 0 1 1 2 2 0 0 2 2 3 3</p></triangles>";
  auto first = importText(geometryDoc(mesh));
  ASSERT_TRUE(first.ok()) << first.error().str();
  EXPECT_EQ(first->meshes[0].uvs[0], vec2(0.0f, 1.0f));  // no binding: the first set
  std::string bind =
      "<bind_material><technique_common><instance_material symbol=\"m\" target=\"#mat\">"
      "<bind_vertex_input semantic=\"UV\" input_semantic=\"TEXCOORD\" input_set=\"1\"/></instance_material></technique_common></bind_material>";
  auto bound = importText(geometryDoc(mesh, "<up_axis>Y_UP</up_axis>", bind));
  ASSERT_TRUE(bound.ok()) << bound.error().str();
  EXPECT_EQ(bound->meshes[0].uvs[0], vec2(0.5f, 0.5f));
}

TEST(ColladaGeometry, ConcavePolygonTrianglesStayInside) {
  // An L-shaped hexagon, concave at (1,1).
  const std::vector<vec2> poly = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::string pos;
  for (const vec2& p : poly) pos += std::to_string(p.x) + " " + std::to_string(p.y) + " 0 ";
  // Start the ring at the reflex vertex, the worst case for a naive fan.
  auto r = importText(geometryDoc(source("pos", pos, 6, 3) + kVertices +
                                  "<polylist count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>6</vcount><p>3 4 5 0 1 2</p></polylist>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.triangleCount(), 4u);
  float area = 0.0f;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    area += triangleArea(a, b, c);
    vec3 centroid = (a + b + c) / 3.0f;
    EXPECT_FALSE(centroid.x > 1.0f && centroid.y > 1.0f) << "triangle leaves the L";
    EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << "winding kept counter-clockwise";
  }
  EXPECT_NEAR(area, 3.0f, 1e-5f);
}

TEST(ColladaGeometry, ConcaveCombTriangulation) {
  // A comb with three teeth: many reflex vertices.
  const std::vector<vec2> poly = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  std::string pos, p;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    pos += std::to_string(poly[i].x) + " 0 " + std::to_string(-poly[i].y) + " ";  // in the XZ plane, still counter-clockwise seen from +Y
    p += std::to_string(i) + " ";
  }
  auto r = importText(geometryDoc(source("pos", pos, static_cast<int>(poly.size()), 3) + kVertices +
                                  "<polylist count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>12</vcount><p>" + p + "</p></polylist>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.triangleCount(), 10u);
  float area = 0.0f;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    area += triangleArea(a, b, c);
    vec3 g = (a + b + c) / 3.0f;
    float x = g.x, y = -g.z;
    bool inGap = y > 1.0f && ((x > 1.0f && x < 2.0f) || (x > 3.0f && x < 4.0f));
    EXPECT_FALSE(inGap) << "triangle centroid (" << x << ", " << y << ") is outside the comb";
    EXPECT_GT(glm::cross(b - a, c - a).y, 0.0f);
  }
  EXPECT_NEAR(area, 5.0f * 1.0f + 3.0f * 2.0f, 1e-4f);
}

TEST(ColladaGeometry, PolygonHolesAreCut) {
  // A 4 x 4 square with a 2 x 2 square hole (<ph>), next to a plain triangle (<p>).
  auto r = importText(geometryDoc(source("pos", "0 0 0 4 0 0 4 4 0 0 4 0 1 1 0 3 1 0 3 3 0 1 3 0 5 0 0 6 0 0 5 1 0", 11, 3) +
                                  kVertices +
                                  "<polygons count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>8 9 10</p>"
                                  "<ph><p>0 1 2 3</p><h>4 5 6 7</h></ph></polygons>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  EXPECT_EQ(m.triangleCount(), 1u + 8u);
  EXPECT_TRUE(r->warnings.empty()) << ::testing::PrintToString(r->warnings);
  float area = 0.0f;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    const vec3 g = (a + b + c) / 3.0f;
    EXPECT_FALSE(g.x > 1 && g.x < 3 && g.y > 1 && g.y < 3) << "a triangle covers the hole";
    EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f);
    area += triangleArea(a, b, c);
  }
  EXPECT_NEAR(area, 0.5f + 16.0f - 4.0f, 1e-4f);
}

TEST(ColladaGeometry, PolygonHoleThatCannotBeCutUsesTheOuterRingAndWarns) {
  // The "hole" (0 1 2) lies outside its ring (0 2 3): no bridge reaches it.
  auto r = importText(geometryDoc(kQuadPositions + kVertices +
                                  "<polygons count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p>"
                                  "<ph><p>0 2 3</p><h>0 1 2</h></ph></polygons>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->meshes[0].triangleCount(), 2u);
  EXPECT_TRUE(hasWarning(*r, "1 of 1 polygon holes")) << ::testing::PrintToString(r->warnings);
}

TEST(ColladaGeometry, Tristrips) {
  auto r = importText(geometryDoc(source("pos", "0 0 0 1 0 0 0 1 0 1 1 0 0 2 0", 5, 3) + kVertices +
                                  "<tristrips count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2 3 4</p></tristrips>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.triangleCount(), 3u);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << "strip triangle " << t / 3 << " keeps the front face";
  }
}

TEST(ColladaGeometry, Trifans) {
  auto r = importText(geometryDoc(source("pos", "0 0 0 1 0 0 1 1 0 0 1 0 -1 1 0", 5, 3) + kVertices +
                                  "<trifans count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2 3 4</p></trifans>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.triangleCount(), 3u);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) EXPECT_EQ(m.source_index[m.indices[t]], 0u);
}

TEST(ColladaGeometry, GeneratedNormalsAreSmoothAndAngleWeighted) {
  // Three faces of a unit cube meeting at the origin corner; without normals in
  // the file the shared corner gets the normalised angle-weighted mean.
  auto r = importText(geometryDoc(source("pos", "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 0 1 1", 7, 3) + kVertices +
                                  "<polylist count=\"3\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>4 4 4</vcount>"
                                  "<p>0 3 2 1 0 1 5 4 0 4 6 3</p></polylist>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-5f);
    if (m.source_index[v] == 0) {
      // Faces point -z, -y, -x; each has a 90 degree corner at the origin.
      EXPECT_NEAR(glm::distance(m.normals[v], -glm::normalize(vec3(1, 1, 1))), 0.0f, 1e-5f);
    }
  }
}

TEST(ColladaGeometry, MaterialGroupsBecomeMeshes) {
  auto r = importText(geometryDoc(kQuadPositions + kVertices +
                                  "<triangles count=\"1\" material=\"a\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p></triangles>"
                                  "<triangles count=\"1\" material=\"b\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 2 3</p></triangles>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 2u);
  EXPECT_EQ(r->meshes[0].name, "g/a");
  EXPECT_EQ(r->meshes[1].name, "g/b");
  EXPECT_EQ(r->meshes[0].source_positions, 4u);
}

TEST(ColladaGeometry, NormalsInsideVertices) {
  auto r = importText(geometryDoc(kQuadPositions + source("nrm", "0 0 -1 0 0 -1 0 0 -1 0 0 -1", 4, 3) +
                                  "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/><input semantic=\"NORMAL\" source=\"#nrm\"/></vertices>"
                                  "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p></triangles>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->meshes[0].normals[0], vec3(0, 0, -1));  // taken from the file, not generated
}

TEST(ColladaGeometry, ZUpAndUnitAreConverted) {
  std::string mesh = source("pos", "1 2 3 0 0 0 1 0 0", 3, 3) + source("nrm", "0 0 1", 1, 3) + kVertices +
                     "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><input semantic=\"NORMAL\" source=\"#nrm\" offset=\"1\"/><p>0 0 1 0 2 0</p></triangles>";
  auto z = importText(geometryDoc(mesh, "<unit meter=\"0.01\"/><up_axis>Z_UP</up_axis>"));
  ASSERT_TRUE(z.ok()) << z.error().str();
  EXPECT_EQ(z->up_axis, "Z_UP");
  EXPECT_FLOAT_EQ(z->unit_meter, 0.01f);
  EXPECT_NEAR(glm::distance(z->meshes[0].positions[0], vec3(0.01f, 0.03f, -0.02f)), 0.0f, 1e-7f);  // (x, z, -y) * unit
  EXPECT_NEAR(glm::distance(z->meshes[0].normals[0], vec3(0, 1, 0)), 0.0f, 1e-6f);                // +Z up becomes +Y
  auto x = importText(geometryDoc(mesh, "<up_axis>X_UP</up_axis>"));
  ASSERT_TRUE(x.ok()) << x.error().str();
  EXPECT_NEAR(glm::distance(x->meshes[0].positions[0], vec3(-2, 1, 3)), 0.0f, 1e-6f);  // (-y, x, z)
  auto none = importText(geometryDoc(mesh, ""));
  ASSERT_TRUE(none.ok()) << none.error().str();
  EXPECT_EQ(none->up_axis, "Y_UP");
  EXPECT_EQ(none->meshes[0].positions[0], vec3(1, 2, 3));
}

TEST(ColladaGeometry, DecimalCommaUnit) {
  auto r = importText(geometryDoc(source("pos", "1 0 0 0 1 0 0 0 1", 3, 3) + kVertices +
                                  "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p></triangles>",
                                  "<unit meter=\"0,010000\"/>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FLOAT_EQ(r->unit_meter, 0.01f);
  EXPECT_NEAR(r->meshes[0].positions[0].x, 0.01f, 1e-8f);
}

// The same character as <triangles> and as <polylist> imports to identical meshes
// (corpus model.dae, all of whose polygons are triangles, rewritten as <triangles>).
TEST(ColladaGeometry, TrianglesAndPolylistAreIdentical) {
  const std::string path = corpusDir() + "/TheThinMatrix_OpenGL-Animation/Resources/res/model.dae";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "corpus not found at " << corpusDir();
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string poly = ss.str();
  std::string tri = poly;
  for (std::size_t at = tri.find("<polylist"); at != std::string::npos; at = tri.find("<polylist", at)) {
    std::size_t vc = tri.find("<vcount>", at), vcEnd = tri.find("</vcount>", at);
    ASSERT_NE(vcEnd, std::string::npos);
    tri.erase(vc, vcEnd + 9 - vc);
    tri.replace(at, 9, "<triangles");
    std::size_t close = tri.find("</polylist>", at);
    tri.replace(close, 11, "</triangles>");
  }
  ASSERT_NE(tri, poly);
  auto a = importFile(writeFixture(poly, "model.dae"));
  auto b = importFile(writeFixture(tri, "model.dae"));
  ASSERT_TRUE(a.ok()) << a.error().str();
  ASSERT_TRUE(b.ok()) << b.error().str();
  ASSERT_EQ(a->meshes.size(), b->meshes.size());
  for (std::size_t i = 0; i < a->meshes.size(); ++i) {
    const MeshData &x = a->meshes[i], &y = b->meshes[i];
    EXPECT_EQ(x.positions, y.positions);
    EXPECT_EQ(x.normals, y.normals);
    EXPECT_EQ(x.uvs, y.uvs);
    EXPECT_EQ(x.indices, y.indices);
    EXPECT_EQ(x.source_index, y.source_index);
    EXPECT_EQ(x.joints, y.joints);
    EXPECT_EQ(x.weights, y.weights);
    EXPECT_EQ(x.triangleCount(), 1420u);
  }
}

/// Numbers are read exactly as std::from_chars reads them (correctly rounded
/// floats), whatever form an exporter writes: %g, %.9g, %e, %f, signs, long
/// mantissas, large exponents, values on a float rounding midpoint.
// Identical array texts are parsed once (the importer keeps the last few), but
// each array's own count attribute is still checked, and the values are equal.
TEST(ColladaGeometry, RepeatedArrayTextsReadTheSameAndCheckTheirOwnCount) {
  const std::string same = "0 0 1 0 0 1 0 0 1 0 0 1";
  auto good = importText(geometryDoc(source("pos", same, 4, 3) + source("nrm", same, 4, 3) + kVertices +
                                     "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                                     "<input semantic=\"NORMAL\" source=\"#nrm\" offset=\"0\"/><p>0 1 2</p></triangles>"));
  ASSERT_TRUE(good.ok()) << good.error().str();
  for (const vec3& n : good->meshes[0].normals) EXPECT_EQ(n, vec3(0, 0, 1));
  std::string nrm = source("nrm", same, 4, 3);
  nrm.replace(nrm.find("count=\"12\""), 10, "count=\"13\"");
  auto bad = importText(geometryDoc(source("pos", same, 4, 3) + nrm + kVertices +
                                    "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                                    "<input semantic=\"NORMAL\" source=\"#nrm\" offset=\"0\"/><p>0 1 2</p></triangles>"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("count=13 but the element holds 12 values"), std::string::npos) << bad.error().str();
}

TEST(ColladaGeometry, FloatsAreCorrectlyRounded) {
  std::vector<std::string> texts = {"0", "-0", "1", "-1.5", "0.1", "3.4028234e38", "1.17549435e-38", "1e-45", "123456789012345678901234",
                                    "0.30000001192092896", "16777217", "16777219", "1.00000005960464477539062", "2.866397500038147", "60.02480506896973", "17.10482692718506", "169.9067611694336", "-358.1523895263672", ".5", "5.", "+2.5",
                                    "1E3", "2.5e+2", "7e-3", "33554434", "9007199254740993", "4.2e22", "4.2e23", "1e-22", "1e-23",
                                    // the edges of the one-read path (up to 7 + 7 digits) and of its midpoint check
                                    "8388608.5", "8388609.5", "1234567.1234567", "-1234567.7654321", "12345678.5", "1234567.12345678",
                                    "0.0000001", "-0.", "-.25", "1234567", "12345678", "9999999.9999999"};
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> mag(-30.0f, 30.0f);
  char buf[64];
  for (int i = 0; i < 3000; ++i) {
    const float x = std::ldexp(std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng), static_cast<int>(mag(rng)));
    const char* fmt[] = {"%g", "%.9g", "%.6e", "%f", "%.17g", "%.3f"};
    std::snprintf(buf, sizeof buf, fmt[i % 6], static_cast<double>(x));
    texts.push_back(buf);
  }
  while (texts.size() % 9 != 0) texts.push_back("0");
  const int n = static_cast<int>(texts.size() / 3);
  std::string values, indices;
  for (const std::string& t : texts) values += t + " ";
  for (int i = 0; i < n; ++i) indices += std::to_string(i) + " ";
  auto r = importText(geometryDoc(source("pos", values, n, 3) + kVertices + "<triangles count=\"" + std::to_string(n / 3) +
                                  "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" + indices + "</p></triangles>"));
  ASSERT_TRUE(r.ok()) << r.error().str();
  ASSERT_EQ(r->meshes.size(), 1u);
  const MeshData& m = r->meshes[0];
  ASSERT_EQ(m.positions.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string& t = texts[i];
    const char* b = t.c_str() + (t[0] == '+' ? 1 : 0);
    float want = 0.0f;
    auto [ptr, ec] = std::from_chars(b, t.c_str() + t.size(), want);
    if (ec == std::errc::result_out_of_range) want = 0.0f;  // underflow reads as 0 (1e-45 is the only such value here)
    const float got = m.positions[i / 3][static_cast<int>(i % 3)];
    EXPECT_EQ(std::memcmp(&got, &want, sizeof got) == 0 || (got == 0.0f && want == 0.0f), true)
        << "'" << t << "' read as " << got << ", std::from_chars gives " << want;
  }
}

}  // namespace
}  // namespace ossa::test
