// Real files: the Blender-exported Fox and some Khronos sample models from shared/corpus-gltf.
#include <gtest/gtest.h>

#include "gltf_builder.hpp"

namespace ossa::test {
namespace {

std::filesystem::path corpus(const std::string& rel) {
  return std::filesystem::path(OSSA_CORPUS_DIR).parent_path() / "corpus-gltf" / rel;
}

TEST(GltfCorpus, FoxImports) {
  const auto p = corpus("fox/Fox.glb");
  if (!std::filesystem::exists(p)) GTEST_SKIP() << "no corpus at " << p;
  auto r = importGltf(p);
  ASSERT_TRUE(r) << errorOf(r);
  ASSERT_EQ(r->meshes.size(), 1u);  // what assimp reads too
  EXPECT_EQ(r->meshes[0].vertexCount(), 1728u);
  EXPECT_EQ(r->meshes[0].triangleCount(), 576u);
  EXPECT_EQ(r->meshes[0].skin.joints.size(), 23u);
  EXPECT_TRUE(r->meshes[0].skinned());
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].tracks.size(), 23u);
  EXPECT_GT(r->clips[0].duration(), 15.0f);
  EXPECT_GE(r->skeleton.find("b_Head"), 0);
}

TEST(GltfCorpus, KhronosSamples) {
  const auto box = corpus("assimp/BoxTextured-glTF/BoxTextured.gltf");
  if (!std::filesystem::exists(box)) GTEST_SKIP() << "no corpus";
  for (const char* f : {"assimp/BoxTextured-glTF/BoxTextured.gltf", "assimp/BoxTextured-glTF-Binary/BoxTextured.glb",
                        "assimp/BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
    auto r = importGltf(corpus(f));
    ASSERT_TRUE(r) << errorOf(r);
    EXPECT_EQ(r->meshes[0].triangleCount(), 12u) << f;
    ASSERT_EQ(r->images.size(), 1u) << f;
    EXPECT_TRUE(r->images[0].found) << f;
    EXPECT_EQ(r->materials[0].image, 0) << f;
  }
  auto morph = importGltf(corpus("assimp/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf"));
  ASSERT_TRUE(morph) << errorOf(morph);
  EXPECT_EQ(morph->morph_channels.size(), 2u);
  ASSERT_EQ(morph->clips.size(), 1u);
  EXPECT_EQ(morph->clips[0].weight_tracks.size(), 2u);
  auto skin = importGltf(corpus("assimp/simple_skin/simple_skin.gltf"));
  ASSERT_TRUE(skin) << errorOf(skin);
  EXPECT_TRUE(skin->meshes[0].skinned());
  EXPECT_EQ(skin->meshes[0].skin.joints.size(), 2u);
  const std::string cyc = errorOf(importGltf(corpus("assimp/RecursiveNodes/RecursiveNodes.gltf")));
  EXPECT_NE(cyc.find("a node cycle"), std::string::npos) << cyc;
}

TEST(GltfCorpus, PluginModuleLoads) {
  ImporterRegistry reg;
  ASSERT_TRUE(reg.loadModule(OSSA_GLTF_PLUGIN));
  ASSERT_EQ(reg.importers().size(), 1u);
  EXPECT_EQ(reg.importers()[0]->name(), "gltf");
  GltfBuilder b;
  b.singleMesh({{"attributes", {{"POSITION", b.quad()}}}});
  auto r = reg.import(b.writeGlb());
  ASSERT_TRUE(r) << errorOf(r);
  EXPECT_EQ(r->meshes.size(), 1u);
}

}  // namespace
}  // namespace ossa::test
