// Malformed input: every broken file gives an Error naming the file, the line,
// the element and what is wrong — never a crash, never a partial asset.
#include <algorithm>

#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"
#include "support/privileges.hpp"

namespace ossa::test {
namespace {

struct Expected {
  Errc code;
  int line;
  std::string message;   ///< substring of Error::message
  std::string element;   ///< substring of Error::element ("" = not checked)
};

void expectError(const std::string& text, const Expected& want) {
  auto path = writeFixture(text);
  auto r = importFile(path);
  ASSERT_FALSE(r.ok()) << "imported although broken";
  const Error& e = r.error();
  EXPECT_EQ(e.code, want.code) << e.str();
  EXPECT_EQ(e.line, want.line) << e.str();
  EXPECT_NE(e.message.find(want.message), std::string::npos) << "message: " << e.message << "\nwanted: " << want.message;
  EXPECT_NE(e.element.find(want.element), std::string::npos) << "element: " << e.element << "\nwanted: " << want.element;
  EXPECT_EQ(e.file, path.string());
}

/// kBase with `from` replaced by `to`; the error is expected on the line of `at` in the result.
void expectBroken(const std::string& from, const std::string& to, const std::string& at, Errc code, const std::string& message,
                  const std::string& element = "") {
  std::string text = replaced(kBase, from, to);
  int line = lineOf(text, at);
  ASSERT_GT(line, 0) << "marker not in fixture: " << at;
  expectError(text, {code, line, message, element});
}

TEST(ColladaErrors, BaseFixtureImports) {
  auto r = importText(kBase);
  ASSERT_TRUE(r.ok()) << r.error().str();
}

TEST(ColladaErrors, MalformedXml) {
  expectBroken("<vcount>4</vcount>", "<vcount>4</vcountt>", "<vcount>4</vcountt>", Errc::parse, "malformed XML");
}

TEST(ColladaErrors, UnclosedRootReportsLastLine) {
  std::string text = kBase.substr(0, kBase.find("</COLLADA>"));
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::parse);
  EXPECT_NE(r.error().message.find("malformed XML"), std::string::npos);
  EXPECT_GE(r.error().line, lineOf(kBase, "</COLLADA>") - 1);
}

TEST(ColladaErrors, EmptyFile) {
  auto r = importText("");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::io);
  EXPECT_EQ(r.error().line, 0);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
}

TEST(ColladaErrors, Directory) {
  auto r = importFile(scratchDir());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::io);
  EXPECT_NE(r.error().message.find("directory"), std::string::npos);
}

TEST(ColladaErrors, MissingFile) {
  auto r = importFile(scratchDir() / "no_such_file.dae");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::io);
  EXPECT_NE(r.error().message.find("does not exist"), std::string::npos);
  EXPECT_NE(r.error().file.find("no_such_file.dae"), std::string::npos);
}

TEST(ColladaErrors, UnreadableFile) {
  auto path = writeFixture(kBase);
  std::filesystem::permissions(path, std::filesystem::perms::none);
  auto r = [&] {
    test::WithoutFileOverride as_a_user;  // root too: no permission override
    EXPECT_TRUE(as_a_user.ok()) << as_a_user.error();
    return importFile(path);
  }();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::io);
  EXPECT_NE(r.error().message.find("cannot be opened"), std::string::npos);
}

TEST(ColladaErrors, NotCollada) {
  expectError("<?xml version=\"1.0\"?>\n<svg>\n</svg>\n", {Errc::parse, 2, "not a COLLADA document", ""});
}

TEST(ColladaErrors, EmptyRootFollowedByCommentsImportsEmpty) {
  // The id walk must stop at the root, not wander into what follows it.
  auto r = importText("<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"/>\n<!-- a --><?pi x?><!-- b -->\n");
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_TRUE(r->meshes.empty());
  auto nested = importText("<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"><asset/><library_geometries/></COLLADA><!-- c -->\n");
  ASSERT_TRUE(nested.ok()) << nested.error().str();
  EXPECT_TRUE(nested->meshes.empty());
}

TEST(ColladaErrors, DoctypeWithEntities) {
  std::string text = "<?xml version=\"1.0\"?>\n<!DOCTYPE COLLADA [\n<!ENTITY boom \"x\">\n]>\n" + kBase.substr(kBase.find("<COLLADA"));
  expectError(text, {Errc::unsupported, 3, "ENTITY", ""});
}

TEST(ColladaErrors, FloatArrayCountTooLarge) {
  expectBroken("count=\"12\">0 0 0 1 0 0 1 1 0 0 1 0<", "count=\"13\">0 0 0 1 0 0 1 1 0 0 1 0<", "quad-pos-array\" count", Errc::invalid_data,
               "count=13 but the element holds 12 values", "library_geometries/geometry[@id='quad']/mesh/source[@id='quad-pos']/float_array[@id='quad-pos-array']");
}

TEST(ColladaErrors, FloatArrayCountTooSmallLeavesTheAccessorShort) {
  // count values are read (with a warning): the accessor then reads past them.
  expectBroken("count=\"8\">0 0 1 0 1 1 0 1<", "count=\"7\">0 0 1 0 1 1 0 1<", "<accessor source=\"#quad-uv-array\"",
               Errc::invalid_data, "reads past the end of its array of 7 values");
}

TEST(ColladaErrors, NaNNumber) {
  expectBroken(">0 0 0 1 0 0 1 1 0 0 1 0<", ">0 0 0 1 0 0\n1 nan 0 0 1 0<", "1 nan 0", Errc::invalid_data, "NaN or infinite");
}

TEST(ColladaErrors, InfiniteNumber) {
  // Inverse bind matrices take no NaN or infinity (texture coordinates do: ColladaConformance).
  expectBroken(">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 0", ">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1e999 1 0", "1e999", Errc::invalid_data,
               "NaN or infinite number '1e999'");
}

TEST(ColladaErrors, GarbageNumber) {
  expectBroken(">0 0 1 0 1 1 0 1<", ">0 0 1 0 1 1.2.3 0 1<", "1.2.3", Errc::parse, "not a valid floating-point number: '1.2.3'");
}

TEST(ColladaErrors, NegativeCount) {
  expectBroken("<polylist count=\"1\"", "<polylist count=\"-1\"", "<polylist", Errc::invalid_data, "count=-1 is negative");
}

TEST(ColladaErrors, AbsurdCountDoesNotAllocate) {
  expectBroken("quad-pos-array\" count=\"12\"", "quad-pos-array\" count=\"9000000000000\"", "quad-pos-array\" count", Errc::invalid_data,
               "larger than the file can describe");
}

TEST(ColladaErrors, AbsurdCountWithinFileSize) {
  expectBroken("quad-pos-array\" count=\"12\"", "quad-pos-array\" count=\"4000\"", "quad-pos-array\" count", Errc::invalid_data,
               "count=4000 but the element holds 12 values");
}

TEST(ColladaErrors, AccessorStridePastArray) {
  expectBroken("<accessor source=\"#quad-pos-array\" count=\"4\" stride=\"3\">", "<accessor source=\"#quad-pos-array\" count=\"4\" stride=\"4\">",
               "<accessor source=\"#quad-pos-array\"", Errc::invalid_data, "reads past the end of its array of 12 values");
}

TEST(ColladaErrors, AccessorOffsetPastArray) {
  expectBroken("<accessor source=\"#quad-uv-array\" count=\"4\" stride=\"2\">", "<accessor source=\"#quad-uv-array\" count=\"4\" stride=\"2\" offset=\"1\">",
               "<accessor source=\"#quad-uv-array\"", Errc::invalid_data, "offset=1) reads past the end");
}

TEST(ColladaErrors, IndexOutOfRangeInP) {
  expectBroken("<p>0 0 1 1 2 2 3 3</p>", "<p>0 0 1 1 2 2 7 3</p>", "<p>0 0 1 1 2 2 7 3</p>", Errc::invalid_data,
               "index 7 of the POSITION input is out of range (the source has 4 elements)", "polylist/p");
}

TEST(ColladaErrors, NegativeIndexInP) {
  expectBroken("<p>0 0 1 1 2 2 3 3</p>", "<p>0 0 1 1 2 -2 3 3</p>", "<p>0 0 1 1 2 -2", Errc::invalid_data, "index -2 of the TEXCOORD input");
}

TEST(ColladaErrors, VcountSumVersusP) {
  expectBroken("<vcount>4</vcount>", "<vcount>5</vcount>", "<p>0 0 1 1 2 2 3 3</p>", Errc::invalid_data,
               "<vcount> sums to 5 vertices (10 indices) but <p> holds 8 indices");
}

TEST(ColladaErrors, TrianglesCountVersusP) {
  std::string text = replaced(kBase, "<polylist count=\"1\"", "<triangles count=\"2\"");
  text = replaced(text, "<vcount>4</vcount>\n", "");
  text = replaced(text, "<p>0 0 1 1 2 2 3 3</p></polylist>", "<p>0 0 1 1 2 2</p></triangles>");
  expectError(text, {Errc::invalid_data, lineOf(text, "<p>0 0 1 1 2 2</p>"), "count=2 triangles with 2 inputs need 12", "triangles/p"});
}

TEST(ColladaErrors, PNotMultipleOfInputs) {
  expectBroken("<p>0 0 1 1 2 2 3 3</p>", "<p>0 0 1 1 2 2 3</p>", "<p>0 0 1 1 2 2 3</p>", Errc::invalid_data, "not a multiple of the 2 inputs");
}

TEST(ColladaErrors, MissingSourceReference) {
  expectBroken("<input semantic=\"TEXCOORD\" source=\"#quad-uv\"", "<input semantic=\"TEXCOORD\" source=\"#quad-uvx\"",
               "source=\"#quad-uvx\"", Errc::not_found, "source '#quad-uvx' names no element");
}

TEST(ColladaErrors, MissingGeometryReference) {
  expectBroken("<instance_geometry url=\"#quad\"/>", "<instance_geometry url=\"#nothing\"/>", "<instance_geometry url=\"#nothing\"/>",
               Errc::not_found, "reference '#nothing' names no element");
}

TEST(ColladaErrors, ExternalReferenceToAMissingDocument) {
  expectBroken("<instance_geometry url=\"#quad\"/>", "<instance_geometry url=\"other.dae#quad\"/>", "<instance_geometry url=\"other.dae",
               Errc::not_found, "external document 'other.dae' not found");
}

TEST(ColladaErrors, UnknownSkinJoint) {
  expectBroken(">J0 J1</Name_array>", ">J0 Jx</Name_array>", "<joints>", Errc::not_found, "skin joint 'Jx' names no node",
               "library_controllers/controller[@id='skin']/skin/joints");
}

TEST(ColladaErrors, InstanceNodeCycle) {
  std::string text = replaced(kBase, "<node id=\"libnode\" name=\"libnode\"><translate>0 0 1</translate></node>",
                              "<node id=\"libnode\" name=\"libnode\"><translate>0 0 1</translate>\n<node id=\"inner\"><instance_node url=\"#libnode\"/></node></node>");
  expectError(text, {Errc::invalid_data, lineOf(text, "<node id=\"inner\">"), "instantiates one of its own ancestors (a cycle)", ""});
}

TEST(ColladaErrors, JointIndexOutOfRangeInV) {
  expectBroken("<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 0 0 0 0 1 5 1 1 0</v>", "<v>0 0 0 0 0 1 5", Errc::invalid_data,
               "joint index 5 in <v> is out of range (the skin has 2 joints)", "skin/vertex_weights/v");
}

TEST(ColladaErrors, WeightIndexOutOfRangeInV) {
  expectBroken("<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 0 0 0 0 1 1 9 1 0</v>", "<v>0 0 0 0 0 1 1 9", Errc::invalid_data,
               "weight index 9 in <v> is out of range");
}

TEST(ColladaErrors, WeightVcountSumVersusV) {
  expectBroken("<vcount>1 1 2 1</vcount>", "<vcount>1 1 2 2</vcount>", "<v>0 0 0 0", Errc::invalid_data,
               "<vcount> sums to 6 influences (12 indices) but <v> holds 10 indices");
}

TEST(ColladaErrors, VertexWeightsCountVersusPositions) {
  std::string text = replaced(kBase, "<vertex_weights count=\"4\">", "<vertex_weights count=\"3\">");
  text = replaced(text, "<vcount>1 1 2 1</vcount>", "<vcount>1 1 2</vcount>");
  text = replaced(text, "<v>0 0 0 0 0 1 1 1 1 0</v>", "<v>0 0 0 0 0 1 1 1</v>");
  expectError(text, {Errc::invalid_data, lineOf(text, "<vertex_weights count"), "but the geometry has 4 positions", ""});
}

TEST(ColladaErrors, InverseBindCountVersusJoints) {
  expectBroken("<accessor source=\"#skin-ibm-array\" count=\"2\"", "<accessor source=\"#skin-ibm-array\" count=\"1\"", "<source id=\"skin-ibm\">",
               Errc::invalid_data, "INV_BIND_MATRIX has 1 matrices for 2 joints");
}

TEST(ColladaErrors, BindShapeMatrixTooShort) {
  expectBroken("<bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1<", "<bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0<", "<bind_shape_matrix>",
               Errc::invalid_data, "count=16 but the element holds 15 values");
}

TEST(ColladaErrors, TransformWithTooFewValues) {
  expectBroken("<rotate sid=\"rz\">0 0 1 0</rotate>", "<rotate sid=\"rz\">0 0 1</rotate>", "<rotate sid=\"rz\">", Errc::invalid_data,
               "count=4 but the element holds 3 values");
}

TEST(ColladaErrors, MissingVertices) {
  expectBroken("<vertices id=\"quad-vtx\"><input semantic=\"POSITION\" source=\"#quad-pos\"/></vertices>", "", "<mesh>", Errc::invalid_data,
               "has no <vertices>");
}

TEST(ColladaErrors, SamplerInputOutputMismatch) {
  std::string text = replaced(kBase, "count=\"2\">0 90</float_array>", "count=\"3\">0 90 180</float_array>");
  text = replaced(text, "<accessor source=\"#anim-out-array\" count=\"2\"", "<accessor source=\"#anim-out-array\" count=\"3\"");
  expectError(text, {Errc::invalid_data, lineOf(text, "<sampler id=\"anim-s\">"), "the sampler has 2 INPUT times but 3 OUTPUT values", "sampler"});
}

TEST(ColladaErrors, DecreasingKeyTimes) {
  expectBroken(">0 1</float_array>", ">1 0</float_array>", "<source id=\"anim-in\">", Errc::invalid_data, "INPUT times decrease at key 1");
}

TEST(ColladaErrors, ChannelSourceMissing) {
  expectBroken("<channel source=\"#anim-s\"", "<channel source=\"#anim-x\"", "<channel source", Errc::not_found,
               "reference '#anim-x' names no element");
}

TEST(ColladaErrors, VcountNegative) {
  expectBroken("<vcount>4</vcount>", "<vcount>-4</vcount>", "<vcount>-4", Errc::invalid_data, "negative vertex count -4");
}

TEST(ColladaErrors, DeeplyNestedGarbageDoesNotCrash) {
  std::string text = "<?xml version=\"1.0\"?>\n<COLLADA>";
  for (int i = 0; i < 50000; ++i) text += "<a>";
  text += "\n";
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::parse);
}

TEST(ColladaErrors, BinaryGarbage) {
  std::string text(4096, '\0');
  for (std::size_t i = 0; i < text.size(); ++i) text[i] = static_cast<char>((i * 131 + 7) % 251);
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::parse);
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

TEST(ColladaErrors, AccessorWithFewParamsStillNeedsThreeValues) {
  // One <param> and stride 3 but the array ends early: POSITION reads 3 values per element.
  std::string text = replaced(kBase, "count=\"12\">0 0 0 1 0 0 1 1 0 0 1 0<", "count=\"10\">0 0 0 1 0 0 1 1 0 0<");
  text = replaced(text, "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>",
                  "<param name=\"X\" type=\"float\"/>");
  expectError(text, {Errc::invalid_data, lineOf(text, "<source id=\"quad-pos\">"), "reads past the end of its array of 10 values", "source[@id='quad-pos']"});
}

TEST(ColladaErrors, AnimationOutputTooNarrow) {
  std::string text = replaced(kBase, "target=\"j1/rz.ANGLE\"", "target=\"j1/rz\"");
  expectError(text, {Errc::invalid_data, lineOf(text, "<source id=\"anim-out\">"), "OUTPUT has stride 1 but target 'j1/rz' needs 4", ""});
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

// Deterministic mutations of the base document (truncations, digit and
// punctuation swaps): every one either imports or fails with an Error that has a
// message; none crashes (run this under OSSA_SANITIZE to catch memory errors).
/// Deterministic mutations: every `truncate_every`-th one cuts the text short,
/// the others overwrite 1 to `max_swaps` characters with ones from `swaps`.
struct Mutator {
  std::uint32_t seed;
  std::string_view swaps;
  int truncate_every;
  int max_swaps;

  std::uint32_t next() { return seed = seed * 1664525u + 1013904223u; }
  std::string operator()(const std::string& original, int i) {
    std::string text = original;
    if (i % truncate_every == 0) {
      text.resize(next() % text.size());
    } else {
      for (int k = 0, n = 1 + static_cast<int>(next() % static_cast<std::uint32_t>(max_swaps)); k < n; ++k)
        text[next() % text.size()] = swaps[next() % swaps.size()];
    }
    return text;
  }
};

TEST(ColladaErrors, MutationsNeverCrash) {
  Mutator mutate{12345, "-90<>\"# e.x/", 5, 4};
  int failures = 0, successes = 0;
  const auto path = writeFixture(kBase);
  for (int i = 0; i < 1000; ++i) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << mutate(kBase, i);
    auto r = importFile(path);
    if (r.ok()) {
      ++successes;
    } else {
      ++failures;
      EXPECT_FALSE(r.error().message.empty());
    }
  }
  EXPECT_GT(failures, 0);
  EXPECT_GT(successes, 0);
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

TEST(ColladaErrors, BezierBakingIsBounded) {
  // A Bezier segment of 10^9 seconds would bake to 6 * 10^10 keys at 60 Hz.
  std::string text = replaced(kBase, ">0 1</float_array>", ">0 1000000000</float_array>");
  text = replaced(text, "<sampler id=\"anim-s\"><input semantic=\"INPUT\" source=\"#anim-in\"/><input semantic=\"OUTPUT\" source=\"#anim-out\"/></sampler>",
                  "<source id=\"anim-ip\"><Name_array id=\"anim-ip-a\" count=\"2\">BEZIER BEZIER</Name_array></source>\n"
                  "<source id=\"anim-t\"><float_array id=\"anim-t-a\" count=\"2\">0 0</float_array></source>\n"
                  "<sampler id=\"anim-s\"><input semantic=\"INPUT\" source=\"#anim-in\"/><input semantic=\"OUTPUT\" source=\"#anim-out\"/>"
                  "<input semantic=\"INTERPOLATION\" source=\"#anim-ip\"/><input semantic=\"IN_TANGENT\" source=\"#anim-t\"/>"
                  "<input semantic=\"OUT_TANGENT\" source=\"#anim-t\"/></sampler>");
  expectError(text, {Errc::invalid_data, lineOf(text, "<channel source"), "would bake to more than 1000000 keys", "channel"});
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

TEST(ColladaErrors, InstanceNodeBombIsBounded) {
  // 24 levels of library nodes, each instancing the next twice: 2^24 leaves.
  std::string lib = "<library_nodes>\n";
  for (int i = 0; i < 24; ++i)
    lib += "<node id=\"L" + std::to_string(i) + "\"><instance_node url=\"#L" + std::to_string(i + 1) + "\"/><instance_node url=\"#L" +
           std::to_string(i + 1) + "\"/></node>\n";
  lib += "<node id=\"L24\"><instance_geometry url=\"#quad\"/></node>\n</library_nodes>\n";
  std::string text = replaced(kBase, "<library_nodes>", lib + "<library_nodes>");
  text = replaced(text, "<instance_node url=\"#libnode\"/>", "<instance_node url=\"#L0\"/>");
  auto r = importText(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::invalid_data);
  EXPECT_NE(r.error().message.find("the scene instantiates more than"), std::string::npos) << r.error().str();
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

// The same for small real files (skins, matrix animations, clips, polygons).
TEST(ColladaErrors, CorpusMutationsNeverCrash) {
  const char* files[] = {"assimp_assimp/test/models/Collada/simpleBone.dae", "cpvrlab_SLProject/data/models/DAE/SkinnedCube/skinnedcube.dae",
                         "assimp_assimp/test/models/Collada/library_animation_clips.dae", "assimp_assimp/test/models/Collada/ConcavePolygon.dae"};
  if (!std::filesystem::exists(corpusDir() + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << corpusDir();
  Mutator mutate{777, "-90<>\"# e1/", 7, 6};
  const auto path = writeFixture("");
  for (const char* f : files) {
    std::ifstream in(corpusDir() + "/" + f, std::ios::binary);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(original.empty()) << f;
    for (int i = 0; i < 150; ++i) {
      std::ofstream(path, std::ios::binary | std::ios::trunc) << mutate(original, i);
      auto r = importFile(path);
      if (!r.ok()) {
        EXPECT_FALSE(r.error().message.empty()) << f;
      }
    }
  }
}

}  // namespace
}  // namespace ossa::test
