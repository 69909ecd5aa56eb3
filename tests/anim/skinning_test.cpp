// Ground truth: a 2-joint bar bent 90 degrees, skinned on the CPU, against positions computed by hand.
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/palette_job.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/systems.hpp"

#include <gtest/gtest.h>

#include "anim/bar.hpp"

namespace ossa {
namespace {

struct Skinned {
  std::vector<vec3> p, n;
};

Skinned skin(const MeshData& mesh, const std::vector<mat4>& model) {
  std::vector<mat4> palette(mesh.skin.joints.size());
  EXPECT_TRUE((anim::PaletteJob{model, &mesh.skin, palette}.run()));
  Skinned s{std::vector<vec3>(mesh.vertexCount()), std::vector<vec3>(mesh.vertexCount())};
  EXPECT_TRUE((anim::SkinningJob{{mesh.positions, mesh.normals, mesh.joints, mesh.weights, s.p, s.n}, palette}.run()));
  return s;
}

// Bone 1 bent by an exact rest matrix (entries 0, +-1): every step is exact in float.
TEST(GroundTruth, BarBent90DegreesIsExact) {
  SkeletonData bent = test::barSkeleton();
  bent.rest_matrix[1] = mat4(vec4(0, 1, 0, 0), vec4(-1, 0, 0, 0), vec4(0, 0, 1, 0), vec4(0, 1, 0, 1));  // T(0,1,0) Rz(90)
  const Skeleton skel = makeSkeleton(std::make_shared<const SkeletonData>(bent));  // unanimated: rest_matrix
  const MeshData mesh = test::barMesh();
  const Skinned s = skin(mesh, skel.model);
  const std::vector<vec3> expected = {{-0.25f, 0, 0},      {0.25f, 0, 0},     // root: unmoved
                                      {-0.125f, 0.875f, 0}, {0.125f, 1.125f, 0},  // half/half
                                      {-1, 0.75f, 0},       {-1, 1.25f, 0}};   // tip: rotated about (0,1,0)
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(s.p[i], expected[i]) << "vertex " << i;
  EXPECT_EQ(s.n[0], vec3(1, 0, 0));
  EXPECT_EQ(s.n[5], vec3(0, 1, 0));  // +X normal turned to +Y
  EXPECT_NEAR(s.n[3].x, std::sqrt(0.5f), 1e-7f);
  EXPECT_NEAR(s.n[3].y, std::sqrt(0.5f), 1e-7f);
}

// The same bend driven by a clip (quaternion keys): equal up to the rounding of cos/sin 45.
TEST(GroundTruth, BarBentByAClip) {
  const SkeletonData s = test::barSkeleton();
  auto clip = AnimationClip::bind(test::bendClip(), s);
  ASSERT_TRUE(clip.ok());
  std::vector<Trs> local(2);
  std::vector<mat4> model(2);
  const MeshData mesh = test::barMesh();
  ASSERT_TRUE((anim::SamplingJob{&*clip, 1.0f, s.rest, local}.run()));
  ASSERT_TRUE((anim::LocalToModelJob{s.parents, local, s.rest_matrix, clip->animated(), mat4(1), model}.run()));
  Skinned r = skin(mesh, model);
  EXPECT_NEAR(glm::distance(r.p[5], vec3(-1, 1.25f, 0)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::distance(r.p[3], vec3(0.125f, 1.125f, 0)), 0.0f, 1e-6f);
  ASSERT_TRUE((anim::SamplingJob{&*clip, 0.5f, s.rest, local}.run()));  // 45 degrees
  ASSERT_TRUE((anim::LocalToModelJob{s.parents, local, s.rest_matrix, clip->animated(), mat4(1), model}.run()));
  r = skin(mesh, model);
  const float h = std::sqrt(0.5f);
  // tip vertex (0.25, 2): (0.25, 1) about (0,1) by 45 degrees.
  EXPECT_NEAR(glm::distance(r.p[5], vec3(0.25f * h - h, 1 + 0.25f * h + h, 0)), 0.0f, 1e-6f);
}

TEST(Skinning, ValidateRejectsOutOfRangeJoints) {
  MeshData mesh = test::barMesh();
  mesh.joints[0] = u16vec4(7, 0, 0, 0);
  std::vector<mat4> palette(2);
  std::vector<vec3> p(mesh.vertexCount()), n(mesh.vertexCount());
  EXPECT_FALSE((anim::SkinningJob{{mesh.positions, mesh.normals, mesh.joints, mesh.weights, p, n}, palette}.validate()));
}

}  // namespace
}  // namespace ossa

// MorphJob: base + sum w * delta over the listed vertices, zero weights skipped.
namespace ossa {
namespace {

TEST(MorphJob, AddsWeightedSparseDeltas) {
  MeshData m = test::barMesh();
  m.morph_targets.push_back({"a", 0, {1, 5}, {{0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 0}}});
  m.morph_targets.push_back({"b", 1, {5}, {{0, 0, 2}}, {{0, 1, 0}}});
  std::vector<vec3> p(m.vertexCount()), n(m.vertexCount());
  anim::MorphJob job = anim::MorphJob::forMesh(m);
  const float w[2] = {0.5f, -1.0f};
  job.weights = w;
  job.out_positions = p;
  job.out_normals = n;
  ASSERT_TRUE(job.run());
  EXPECT_EQ(p[0], m.positions[0]);
  EXPECT_EQ(p[1], m.positions[1] + vec3(0, 0.5f, 0));
  EXPECT_EQ(p[5], m.positions[5] + vec3(0.5f, 0, -2));
  EXPECT_EQ(n[1], m.normals[1] + vec3(0, 0, 0.5f));
  EXPECT_EQ(n[5], m.normals[5] + vec3(0, -1, 0));
}

TEST(MorphJob, RefusesMismatchedInputs) {
  MeshData m = test::barMesh();
  m.morph_targets.push_back({"a", 3, {1}, {{0, 1, 0}}, {{0, 0, 0}}});
  std::vector<vec3> p(m.vertexCount()), n(m.vertexCount());
  anim::MorphJob job = anim::MorphJob::forMesh(m);
  const float w[2] = {1.0f, 1.0f};
  job.weights = w;  // channel 3 is outside
  job.out_positions = p;
  job.out_normals = n;
  EXPECT_FALSE(job.run());
  m.morph_targets[0].channel = 0;
  m.morph_targets[0].vertices = {6};  // past the mesh
  job = anim::MorphJob::forMesh(m);
  job.weights = w;
  job.out_positions = p;
  job.out_normals = n;
  EXPECT_FALSE(job.run());
}

}  // namespace
}  // namespace ossa
